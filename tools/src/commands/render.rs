//! `ssgi render`: one screen-space technique on one backend, as EXR (`Y`, `A`) + PNG.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use ssgi_gpu::GpuContext;
use ssgi_gpu::gbuffer::{GBufferPass, GpuMesh};
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::image::png::Rgb8;

use crate::cli::{Backend, SceneArgs};
use crate::output::{check_exr_path, write_with_preview};
use crate::scenes;
use crate::techniques::{GpuTechniques, Technique, TechniqueName};

pub fn run(
    args: &SceneArgs,
    name: TechniqueName,
    backend: Backend,
    sets: &[String],
    out: &Path,
) -> Result<()> {
    check_exr_path(out)?;
    let scene = scenes::load(args)?;
    let technique = Technique::configure(name, &scene, sets)?;
    let cam = scene.matrices()?;
    let start = Instant::now();
    let (ao, device) = match backend {
        Backend::Cpu => {
            let g = GBuffer::rasterize(&scene.mesh, &cam);
            (technique.run_cpu(&g, &cam)?, "cpu".to_string())
        }
        Backend::Gpu => {
            let ctx = GpuContext::new()?;
            eprintln!("adapter: {}", ctx.description);
            let gb = GBufferPass::new(&ctx)?.render_for_passes(
                &ctx,
                &GpuMesh::upload(&ctx, &scene.mesh),
                &cam,
            )?;
            let passes = GpuTechniques::new(&ctx)?;
            (
                passes.run(&ctx, &technique, &gb, &cam, None)?.image,
                ctx.description.name.clone(),
            )
        }
    };
    let elapsed = start.elapsed();
    let preview = Rgb8::scalar(ao.width, ao.height, &ao.coverage, &ao.value);
    write_with_preview(out, &ao.to_image(), &preview)?;
    let covered: Vec<f64> = (0..ao.value.len())
        .filter(|&i| ao.coverage[i])
        .map(|i| ao.value[i] as f64)
        .collect();
    eprintln!(
        "render {}: {} {}×{} on {device}, {:.1} ms (G-buffer included), mean A = {:.4} → {}",
        name.as_str(),
        scene.name,
        ao.width,
        ao.height,
        elapsed.as_secs_f64() * 1e3,
        covered.iter().sum::<f64>() / covered.len().max(1) as f64,
        out.display()
    );
    Ok(())
}
