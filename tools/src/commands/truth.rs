//! `ssgi truth`: ray-traced ground truth as EXR: `Y` and `Y.var` (AO) or `R`, `G`, `B` and
//! their `.var` (direct, one-bounce), with the coverage `A`.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use ssgi_reference::bvh::Tracer;
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::image::png::Rgb8;
use ssgi_reference::scene::Scene;
use ssgi_reference::truth::ao::{AoTruthSettings, ao_truth};
use ssgi_reference::truth::bounce::{Visibility, bounce_truth};
use ssgi_reference::truth::direct::{DirectSources, direct_truth};
use ssgi_reference::truth::{ColorEstimate, Estimate};

use crate::cli::{AoArgs, Backend, Quantity, SceneArgs};
use crate::output::{check_exr_path, write_with_preview};
use crate::{progress, scenes};

pub fn run(
    args: &SceneArgs,
    quantity: Quantity,
    ao: &AoArgs,
    backend: Backend,
    out: &Path,
) -> Result<()> {
    let visibility = ao.visibility;
    let AoArgs {
        spp,
        seed,
        radius,
        weight,
        falloff,
        ..
    } = *ao;
    check_exr_path(out)?;
    let settings = AoTruthSettings {
        spp,
        seed,
        radius: radius.unwrap_or(f32::INFINITY),
        weight: weight.into(),
        falloff: falloff.into(),
    };
    settings.validate().context("ground-truth settings")?;
    if let crate::cli::TruthVisibility::Screen(v) = visibility {
        if quantity != Quantity::Ao || backend != Backend::Cpu {
            anyhow::bail!(
                "--visibility {v:?}: the screen-space truths are AO's on the CPU so far \
                 (give --quantity ao and --backend cpu)"
            );
        }
        let scene = scenes::load(args)?;
        return screen_truth(&scene, &settings, v, out);
    }
    let scene = scenes::load(args)?;
    let mut on = "cpu".to_string();
    let result = match quantity {
        Quantity::Ao if backend == Backend::Gpu => {
            let (run, adapter) = truth_ao_gpu(&scene, &settings)?;
            on = adapter;
            run
        }
        Quantity::Ao => truth_ao(&scene, &settings)?,
        Quantity::Direct | Quantity::Onebounce | Quantity::OnebounceNovis => {
            let sources = ao.sources();
            if ao.environment_only && quantity != Quantity::Direct {
                anyhow::bail!("--environment-only applies to --quantity direct only");
            }
            // The bounce's senders are lit by the lights alone without the environment.
            let scene = if ao.lights_only {
                scene.lights_only()
            } else {
                scene
            };
            return truth_light(&scene, quantity, &settings, sources, backend, out);
        }
    };
    let e = &result.estimate;
    let cov = &e.coverage;
    let preview = Rgb8::scalar(e.width, e.height, cov, &e.mean);
    write_with_preview(out, &e.to_image(), &preview)?;
    eprintln!(
        "truth ao: {} {}×{} on {on}, {} spp, R = {} m, {:?} weight, {:?} falloff: mean A = {:.4}, \
         mean std. error {:.2e}; BVH {:.1} ms, {:.2} s, {:.1} Mrays/s → {}",
        scene.name,
        e.width,
        e.height,
        spp,
        settings.radius,
        settings.weight,
        settings.falloff,
        result.mean(),
        result.mean_std_error(),
        result.bvh_ms,
        result.seconds,
        result.rays as f64 / result.seconds / 1e6,
        out.display()
    );
    Ok(())
}

/// The screen-space AO truth (`ssgi_reference::truth::screen`), written as EXR + PNG.
fn screen_truth(
    scene: &Scene,
    s: &AoTruthSettings,
    visibility: ssgi_reference::truth::screen::ScreenVisibility,
    out: &Path,
) -> Result<()> {
    use ssgi_reference::truth::screen::{ScreenScene, screen_ao_truth};
    let cam = scene.matrices()?;
    let (g, back) = GBuffer::rasterize_layers(&scene.mesh, &cam);
    let start = Instant::now();
    let e = screen_ao_truth(
        &ScreenScene {
            g: &g,
            back: Some(&back),
            cam: &cam,
            visibility,
        },
        s,
    )?;
    let preview = Rgb8::scalar(e.width, e.height, &e.coverage, &e.mean);
    write_with_preview(out, &e.to_image(), &preview)?;
    let covered: Vec<f32> = (0..e.mean.len())
        .filter(|&k| e.coverage[k])
        .map(|k| e.mean[k])
        .collect();
    let mean = covered.iter().map(|&v| v as f64).sum::<f64>() / covered.len().max(1) as f64;
    eprintln!(
        "truth ao, screen-space ({visibility:?}): {} {}×{}, {} spp, R = {} m: mean A = {mean:.4}, {:.2} s → {}",
        scene.name,
        e.width,
        e.height,
        s.spp,
        s.radius,
        start.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}

/// Direct or one-bounce radiance (RGB) with a progress bar, written as EXR + PNG.
fn truth_light(
    scene: &Scene,
    quantity: Quantity,
    s: &AoTruthSettings,
    sources: DirectSources,
    backend: Backend,
    out: &Path,
) -> Result<()> {
    let cam = scene.matrices()?;
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let mut on = "cpu".to_string();
    let name = match quantity {
        Quantity::Direct => "direct",
        Quantity::Onebounce => "onebounce",
        _ => "onebounce-novis",
    };
    let bar = progress::bar(g.height as u64, name);
    let start = Instant::now();
    let step = &|rows| bar.inc(rows);
    let e = match quantity {
        Quantity::Direct if backend == Backend::Gpu => {
            let ctx = ssgi_gpu::GpuContext::new()?;
            on = ctx.description.to_string();
            direct_on_gpu(&ctx, scene, &tracer, &g, &cam, s, sources)?
        }
        Quantity::Direct => direct_truth(scene, &tracer, &g, &cam, s, sources, step)?,
        _ if backend == Backend::Gpu => {
            let ctx = ssgi_gpu::GpuContext::new()?;
            on = ctx.description.to_string();
            let bvh = ssgi_gpu::truth::GpuBvh::upload(&ctx, &tracer)?;
            let pass = ssgi_gpu::truth::BounceTruthPass::new(&ctx)?;
            pass.run(&ctx, &bvh, scene, &g, &cam, s, visibility(quantity))?
                .0
        }
        _ => bounce_truth(scene, &tracer, &g, &cam, s, visibility(quantity), step)?,
    };
    let seconds = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let preview = Rgb8::color(e.width, e.height, &e.coverage, &e.mean);
    write_with_preview(out, &e.to_image(), &preview)?;
    let covered: Vec<usize> = (0..e.mean.len()).filter(|&k| e.coverage[k]).collect();
    let mean = covered
        .iter()
        .map(|&k| e.mean[k].as_dvec3())
        .sum::<glam::DVec3>()
        / covered.len().max(1) as f64;
    eprintln!(
        "truth {name}: {} {}×{} on {on}, {} spp: mean radiance ({:.4}, {:.4}, {:.4}); {:.2} s → {}",
        scene.name,
        e.width,
        e.height,
        s.spp,
        mean.x,
        mean.y,
        mean.z,
        seconds,
        out.display()
    );
    Ok(())
}

/// The visibility a one-bounce quantity asks for.
fn visibility(quantity: Quantity) -> Visibility {
    match quantity {
        Quantity::OnebounceNovis => Visibility::None,
        _ => Visibility::Full,
    }
}

/// The direct light on the GPU, as `direct_truth` composes it: the lights exact (no variance)
/// plus the environment's Monte Carlo estimate, whichever `sources` asks for.
fn direct_on_gpu(
    ctx: &ssgi_gpu::GpuContext,
    scene: &Scene,
    tracer: &Tracer,
    g: &GBuffer,
    cam: &ssgi_reference::camera::CameraMatrices,
    s: &AoTruthSettings,
    sources: DirectSources,
) -> Result<ColorEstimate> {
    use ssgi_gpu::truth::{DirectTruthPass, EnvironmentTruthPass};
    let bvh = ssgi_gpu::truth::GpuBvh::upload(ctx, tracer)?;
    let lights = match sources {
        DirectSources::EnvironmentOnly => None,
        _ => Some(
            DirectTruthPass::new(ctx)?
                .run(ctx, &bvh, &scene.lights, g, cam)?
                .0,
        ),
    };
    let mut e = match sources {
        DirectSources::LightsOnly => ColorEstimate::black(g),
        _ => {
            let pass = EnvironmentTruthPass::new(ctx)?;
            pass.run(ctx, &bvh, &scene.environment, g, cam, s)?.0
        }
    };
    if let Some(lights) = lights {
        for (m, l) in e.mean.iter_mut().zip(&lights.value) {
            // As the CPU: the lights, then the environment's mean.
            *m = *l + *m;
        }
    }
    Ok(e)
}

/// A truth image with the figures of how it was made.
pub struct TruthRun {
    pub estimate: Estimate,
    pub bvh_ms: f64,
    pub seconds: f64,
    pub rays: u64,
}

impl TruthRun {
    fn covered(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.estimate.mean.len()).filter(|&i| self.estimate.coverage[i])
    }

    pub fn mean(&self) -> f64 {
        let n = self.covered().count().max(1);
        self.covered()
            .map(|i| self.estimate.mean[i] as f64)
            .sum::<f64>()
            / n as f64
    }

    pub fn mean_std_error(&self) -> f64 {
        let n = self.covered().count().max(1);
        self.covered()
            .map(|i| (self.estimate.variance[i] as f64).sqrt())
            .sum::<f64>()
            / n as f64
    }
}

/// Rasterize, build the BVH and trace the AO truth with a progress bar.
/// The AO truth traced on the GPU (the CPU's BVH uploaded), its time the pass's (upload of
/// the receivers and readback included, BVH upload not), and the adapter's name.
pub fn truth_ao_gpu(scene: &Scene, settings: &AoTruthSettings) -> Result<(TruthRun, String)> {
    let ctx = ssgi_gpu::GpuContext::new()?;
    let cam = scene.matrices()?;
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let bvh = ssgi_gpu::truth::GpuBvh::upload(&ctx, &tracer)?;
    let pass = ssgi_gpu::truth::AoTruthPass::new(&ctx)?;
    let start = Instant::now();
    let (estimate, _) = pass.run(&ctx, &bvh, &g, &cam, settings)?;
    let seconds = start.elapsed().as_secs_f64();
    Ok((
        TruthRun {
            rays: g.coverage_count() as u64 * settings.spp as u64,
            estimate,
            bvh_ms: tracer.build_time.as_secs_f64() * 1e3,
            seconds,
        },
        ctx.description.to_string(),
    ))
}

pub fn truth_ao(scene: &Scene, settings: &AoTruthSettings) -> Result<TruthRun> {
    let cam = scene.matrices()?;
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let bar = progress::bar(g.height as u64, "truth ao");
    let start = Instant::now();
    let estimate = ao_truth(&tracer, &g, &cam, settings, &|rows| bar.inc(rows))?;
    let seconds = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    Ok(TruthRun {
        rays: g.coverage_count() as u64 * settings.spp as u64,
        estimate,
        bvh_ms: tracer.build_time.as_secs_f64() * 1e3,
        seconds,
    })
}
