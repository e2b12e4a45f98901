//! `ssgi gbuffer`: the G-buffer as EXR, with a preview of the shading normals.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use ssgi_gpu::GpuContext;
use ssgi_gpu::gbuffer::{GBufferPass, GpuMesh};
use ssgi_reference::gbuffer::GBuffer;

use crate::cli::{Backend, SceneArgs};
use crate::output::{check_exr_path, write_with_preview};
use crate::{scenes, views};

pub fn run(args: &SceneArgs, backend: Backend, out: &Path) -> Result<()> {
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
    let normal = views::gbuffer_views(&g)
        .into_iter()
        .find(|(name, _)| *name == "normal")
        .map(|(_, v)| v)
        .expect("gbuffer_views always has a normal view");
    write_with_preview(out, &g.to_image(), &normal)?;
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
