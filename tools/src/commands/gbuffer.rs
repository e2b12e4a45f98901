//! `ssgi gbuffer`: the G-buffer as EXR, with a preview of the shading normals.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use serde::Serialize;
use ssgi_gpu::GpuContext;
use ssgi_gpu::gbuffer::{GBufferPass, GpuMesh};
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::scene::Scene;

use crate::cli::{Backend, Preview, SceneArgs};
use crate::output::{check_exr_path, write_with_preview};
use crate::{scenes, views};

/// The view as another engine needs it to render the same image (`docs/pass-interface-v1.md`,
/// "Images from another engine").
#[derive(Serialize)]
struct CameraJson {
    conventions: &'static str,
    width: u32,
    height: u32,
    eye: [f32; 3],
    target: [f32; 3],
    up: [f32; 3],
    fov_y_degrees: f32,
    near: f32,
    far: f32,
    /// World → view, column-major (16 numbers, column after column).
    view: [f32; 16],
    /// View → clip (wgpu: NDC z in [0, 1]), column-major.
    proj: [f32; 16],
}

fn camera_json(scene: &Scene, cam: &CameraMatrices) -> Result<String> {
    let c = &scene.camera;
    Ok(serde_json::to_string_pretty(&CameraJson {
        conventions: "right-handed world and view space, +Y up, metres; the view looks down -Z; \
                      clip space as wgpu/Vulkan/D3D/Metal (NDC z in [0, 1], y up); pixel (0, 0) \
                      is the top-left pixel and its centre is at (0.5, 0.5); matrices column-major",
        width: cam.width,
        height: cam.height,
        eye: c.eye.to_array(),
        target: c.target.to_array(),
        up: c.up.to_array(),
        fov_y_degrees: c.fov_y_degrees,
        near: cam.near,
        far: cam.far,
        view: cam.view.to_cols_array(),
        proj: cam.proj.to_cols_array(),
    })?)
}

pub fn run(args: &SceneArgs, backend: Backend, preview: Preview, out: &Path) -> Result<()> {
    check_exr_path(out)?;
    let scene = scenes::load(args)?;
    let cam = scene.matrices()?;
    let start = Instant::now();
    let (g, device) = match backend {
        Backend::Cpu => (GBuffer::rasterize(&scene.mesh, &cam), "cpu".to_string()),
        Backend::Gpu => {
            let ctx = GpuContext::new()?;
            eprintln!("adapter: {}", ctx.description);
            let pass = GBufferPass::new(&ctx)?;
            let mesh = GpuMesh::upload(&ctx, &scene.mesh);
            (
                pass.render(&ctx, &mesh, &cam)?,
                ctx.description.name.clone(),
            )
        }
    };
    let elapsed = start.elapsed();
    let picture = views::gbuffer_views(&g)
        .into_iter()
        .find(|(name, _)| *name == preview.view_name())
        .map(|(_, v)| v)
        .expect("gbuffer_views has every Preview's view");
    let camera = camera_json(&scene, &cam)?;
    write_with_preview(out, &g.to_image(), &picture)?;
    let camera_path = out.with_extension("camera.json");
    std::fs::write(&camera_path, camera)
        .with_context(|| format!("writing {}", camera_path.display()))?;
    eprintln!(
        "gbuffer: {} {}×{}, {} triangles ({} degenerate skipped), {:.1}% covered, {:.1} ms on {device} → {}",
        scene.name,
        g.width,
        g.height,
        scene.mesh.triangle_count(),
        scene.mesh.degenerate_skipped,
        100.0 * g.coverage_count() as f64 / g.len() as f64,
        elapsed.as_secs_f64() * 1e3,
        out.display()
    );
    Ok(())
}
