//! `ssgi report`: everything known about a scene in one folder — the G-buffer views, the
//! ray-traced truths, one row per screen-space technique (its image, its errors against the
//! physical truth and against the truth of its own definition, CPU and GPU time, a signed-error
//! heatmap), an index.html to look at and a report.json to read.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use serde::Serialize;
use ssgi_gpu::gbuffer::{GBufferPass, GpuMesh};
use ssgi_gpu::{AdapterDescription, GpuContext};
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::gbuffer::{GBuffer, GBufferDifference};
use ssgi_reference::image::png::Rgb8;
use ssgi_reference::scene::Mesh;
use ssgi_reference::truth::ao::AoTruthSettings;

use crate::cli::SceneArgs;
use crate::commands::report_rows::{TechniqueRow, Truths, technique_rows};
use crate::commands::report_rsm::{self, RsmStudy};
use crate::commands::truth::truth_ao;
use crate::machine::{Machine, describe};
use crate::output::write_with_preview;
use crate::{scenes, views};

#[derive(Serialize)]
struct Report {
    ssgi_version: &'static str,
    scene: SceneFacts,
    machine: Machine,
    gbuffer: GBufferFacts,
    /// The GPU G-buffer against the CPU one.
    gpu: Option<GpuFacts>,
    /// Why there are no GPU figures, when there are none.
    gpu_unavailable: Option<String>,
    truth: TruthFacts,
    /// One row per screen-space technique.
    techniques: Vec<TechniqueRow>,
    /// The reflective-shadow-map study (error split, cut-off sweep, multi-resolution
    /// splatting at equal error); `None` for a scene without lights.
    rsm: Option<RsmStudy>,
}

#[derive(Serialize)]
struct SceneFacts {
    name: String,
    path: String,
    width: u32,
    height: u32,
    triangles: usize,
    degenerate_skipped: usize,
    covered_pixels: usize,
}

#[derive(Serialize)]
struct GBufferFacts {
    backend: &'static str,
    cpu_ms: f64,
    file: &'static str,
    views: Vec<String>,
}

#[derive(Serialize)]
struct GpuFacts {
    /// Wall time of the pass including upload of the camera and readback.
    gbuffer_ms: f64,
    difference: GBufferDifference,
}

#[derive(Serialize)]
struct TruthFacts {
    ao: AoFacts,
}

#[derive(Serialize)]
struct AoFacts {
    file: &'static str,
    definition: &'static str,
    spp: u32,
    seed: u32,
    radius: Option<f32>,
    mean: f64,
    mean_std_error: f64,
    bvh_build_ms: f64,
    seconds: f64,
    rays_per_second: f64,
}

pub fn run(args: &SceneArgs, out: Option<PathBuf>, spp: u32, radius: f32) -> Result<()> {
    let settings = AoTruthSettings {
        spp,
        seed: 0,
        radius,
        ..Default::default()
    };
    settings.validate().context("ground-truth settings")?;
    let scene = scenes::load(args)?;
    let dir = out.unwrap_or_else(|| Path::new("report").join(&scene.name));
    if dir.exists() && !dir.is_dir() {
        anyhow::bail!("--out {}: exists and is not a directory", dir.display());
    }

    // Compute everything before writing anything.
    let cam = scene.matrices()?;
    let start = Instant::now();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let gbuffer_ms = start.elapsed().as_secs_f64() * 1e3;
    let ctx = GpuContext::new();
    let (gpu, adapter) = match ctx
        .as_ref()
        .map_err(|e| e.to_string())
        .and_then(|ctx| gpu_gbuffer(ctx, &scene.mesh, &cam).map_err(|e| e.to_string()))
    {
        Ok((gpu_g, ms, adapter)) => (
            Ok(GpuFacts {
                gbuffer_ms: ms,
                difference: g.difference(&gpu_g),
            }),
            Some(adapter),
        ),
        Err(e) => (Err(e), None),
    };
    let ao = truth_ao(&scene, &settings)?;
    let mut truths = Truths::new(&scene, settings, &ao.estimate);
    let rows = technique_rows(&scene, &g, &cam, &mut truths, ctx.as_ref().ok())?;
    let rsm = report_rsm::study(&scene, &g, &cam, &mut truths, ctx.as_ref().ok())?;
    let gviews = views::gbuffer_views(&g);
    let e = &ao.estimate;
    let ao_view = Rgb8::scalar(e.width, e.height, &e.coverage, &e.mean);

    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let normal = &gviews[1].1;
    write_with_preview(&dir.join("gbuffer.exr"), &g.to_image(), normal)?;
    for (name, view) in &gviews {
        let p = dir.join(format!("{name}.png"));
        view.write_png(&p)
            .with_context(|| format!("writing {}", p.display()))?;
    }
    write_with_preview(&dir.join("ao-truth.exr"), &e.to_image(), &ao_view)?;
    for (key, truth) in &truths.images {
        let p = dir.join(format!("truth-{key}.png"));
        Rgb8::preview(truth)
            .ok_or_else(|| anyhow::anyhow!("truth {key} has neither Y nor RGB"))?
            .write_png(&p)
            .with_context(|| format!("writing {}", p.display()))?;
    }
    for (row, images) in &rows {
        images
            .ao
            .write_png(&dir.join(&row.image))
            .with_context(|| format!("writing {}", row.image))?;
        images
            .heatmap
            .write_png(&dir.join(&row.heatmap))
            .with_context(|| format!("writing {}", row.heatmap))?;
    }
    // The techniques beside the physical truth: truth, then each technique's image.
    let mut strip = vec![&ao_view];
    strip.extend(rows.iter().map(|(_, images)| &images.ao));
    Rgb8::side_by_side(&strip, 4)
        .write_png(&dir.join("techniques.png"))
        .context("writing techniques.png")?;
    let heat: Vec<&Rgb8> = rows.iter().map(|(_, images)| &images.heatmap).collect();
    Rgb8::side_by_side(&heat, 4)
        .write_png(&dir.join("techniques-error.png"))
        .context("writing techniques-error.png")?;
    // The SSDO figure of the course notes: the truth, SSDO, and AO times the unoccluded light.
    if let Some(strip) = ssdo_figure(&scene, &g, &cam, &ao.estimate, &truths, &rows)? {
        strip
            .write_png(&dir.join("ssdo-vs-ao.png"))
            .context("writing ssdo-vs-ao.png")?;
    }
    if let Some(study) = &rsm {
        std::fs::write(
            dir.join("rsm-error-split.svg"),
            report_rsm::stacked_bars(study),
        )
        .context("writing rsm-error-split.svg")?;
        for (file, picture) in study.images.iter().zip(&study.previews) {
            picture
                .write_png(&dir.join(file))
                .with_context(|| format!("writing {file}"))?;
        }
    }
    let overview = Rgb8::side_by_side(&[&gviews[3].1, &gviews[1].1, &gviews[0].1, &ao_view], 4);
    overview
        .write_png(&dir.join("overview.png"))
        .context("writing overview.png")?;

    let report = Report {
        ssgi_version: env!("CARGO_PKG_VERSION"),
        scene: SceneFacts {
            name: scene.name.clone(),
            path: scene.path.display().to_string(),
            width: g.width,
            height: g.height,
            triangles: scene.mesh.triangle_count(),
            degenerate_skipped: scene.mesh.degenerate_skipped,
            covered_pixels: g.coverage_count(),
        },
        machine: describe(adapter),
        gbuffer: GBufferFacts {
            backend: "cpu",
            cpu_ms: gbuffer_ms,
            file: "gbuffer.exr",
            views: gviews.iter().map(|(n, _)| format!("{n}.png")).collect(),
        },
        gpu_unavailable: gpu.as_ref().err().cloned(),
        gpu: gpu.ok(),
        truth: TruthFacts {
            ao: AoFacts {
                file: "ao-truth.exr",
                definition: "accessibility (1/pi) ∫ V_R cos θ dω over the shading hemisphere",
                spp,
                seed: settings.seed,
                radius: settings.radius.is_finite().then_some(settings.radius),
                mean: ao.mean(),
                mean_std_error: ao.mean_std_error(),
                bvh_build_ms: ao.bvh_ms,
                seconds: ao.seconds,
                rays_per_second: ao.rays as f64 / ao.seconds,
            },
        },
        techniques: rows.into_iter().map(|(row, _)| row).collect(),
        rsm,
    };
    let json = serde_json::to_string_pretty(&report)?;
    std::fs::write(dir.join("report.json"), json).context("writing report.json")?;
    std::fs::write(dir.join("index.html"), html(&report)).context("writing index.html")?;
    eprintln!(
        "report: {} {}×{}: G-buffer {:.1} ms, AO truth {} spp in {:.2} s ({:.1} Mrays/s) → {}",
        scene.name,
        g.width,
        g.height,
        gbuffer_ms,
        spp,
        ao.seconds,
        ao.rays as f64 / ao.seconds / 1e6,
        dir.join("index.html").display()
    );
    Ok(())
}

/// [environment direct light (truth, R = ∞) | SSDO | AO truth × unoccluded environment light],
/// when the report has the first two.
fn ssdo_figure(
    scene: &ssgi_reference::scene::Scene,
    g: &GBuffer,
    cam: &CameraMatrices,
    ao: &ssgi_reference::truth::Estimate,
    truths: &Truths,
    rows: &[(TechniqueRow, crate::commands::report_rows::RowImages)],
) -> Result<Option<Rgb8>> {
    let (Some(truth), Some(ssdo_row)) = (
        truths.images.get("direct-environment"),
        rows.iter().find(|(r, _)| r.technique == "ssdo"),
    ) else {
        return Ok(None);
    };
    // ρ/π ∫ L_env cos θ dω without occlusion: the direct truth with a vanishing radius.
    let open = ssgi_reference::truth::ao::AoTruthSettings {
        spp: 64,
        radius: 1e-6,
        ..Default::default()
    };
    let tracer = ssgi_reference::bvh::Tracer::build(&scene.mesh);
    let lit = ssgi_reference::truth::direct::direct_truth(
        scene,
        &tracer,
        g,
        cam,
        &open,
        ssgi_reference::truth::direct::DirectSources::EnvironmentOnly,
        &|_| {},
    )?;
    let ao_lit: Vec<glam::Vec3> = (0..g.len()).map(|k| lit.mean[k] * ao.mean[k]).collect();
    let cov: Vec<bool> = g.coverage();
    let Some(truth_view) = Rgb8::preview(truth) else {
        return Ok(None);
    };
    let ao_view = Rgb8::color(g.width, g.height, &cov, &ao_lit);
    Ok(Some(Rgb8::side_by_side(
        &[&truth_view, &ssdo_row.1.ao, &ao_view],
        4,
    )))
}

/// The G-buffer on the GPU, its wall time and the adapter, or why not.
fn gpu_gbuffer(
    ctx: &GpuContext,
    mesh: &Mesh,
    cam: &CameraMatrices,
) -> ssgi_gpu::Result<(GBuffer, f64, AdapterDescription)> {
    let pass = GBufferPass::new(ctx)?;
    let gpu_mesh = GpuMesh::upload(ctx, mesh);
    pass.render(ctx, &gpu_mesh, cam)?; // warm-up: pipeline compilation
    let start = Instant::now();
    let g = pass.render(ctx, &gpu_mesh, cam)?;
    Ok((
        g,
        start.elapsed().as_secs_f64() * 1e3,
        ctx.description.clone(),
    ))
}

pub(super) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn html(r: &Report) -> String {
    let s = &r.scene;
    let ao = &r.truth.ao;
    let radius = ao.radius.map_or("∞".to_string(), |r| format!("{r} m"));
    let figures: String = ["albedo", "normal", "geonormal", "depth", "primid"]
        .iter()
        .map(|v| format!("<figure><img src=\"{v}.png\"><figcaption>{v}</figcaption></figure>\n"))
        .collect();
    format!(
        r#"<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>ssgi report: {name}</title>
<style>
body {{ font-family: system-ui, sans-serif; margin: 2em; max-width: 75em; }}
figure {{ display: inline-block; margin: 0 1em 1em 0; }}
img {{ width: 256px; image-rendering: pixelated; }}
table {{ border-collapse: collapse; }} td, th {{ padding: 0.2em 0.8em; border-bottom: 1px solid #ccc; text-align: left; }}
</style></head><body>
<h1>ssgi report: {name}</h1>
<table>
<tr><th>scene</th><td>{path}</td></tr>
<tr><th>image</th><td>{w}×{h}, {cov} pixels covered</td></tr>
<tr><th>triangles</th><td>{tris} ({degen} degenerate skipped)</td></tr>
<tr><th>machine</th><td>{cpu}, {threads} threads</td></tr>
<tr><th>G-buffer</th><td>CPU rasterizer, {gms:.1} ms</td></tr>
<tr><th>GPU</th><td>{gpu}</td></tr>
</table>
<h2>G-buffer</h2>
{figures}
<h2>Ground truth: ambient occlusion</h2>
<p>Accessibility A<sub>R</sub>(x) = (1/π) ∫ V<sub>R</sub>(x, ω) cos θ dω, ray traced with {spp} cosine-distributed rays per pixel, R = {radius}.
Mean A = {mean:.4}, mean standard error {se:.2e}; {secs:.2} s, {mrays:.1} million rays/s (BVH build {bvh:.1} ms).</p>
<figure><img src="ao-truth.png"><figcaption>ao-truth.exr</figcaption></figure>
<h2>Directional occlusion</h2>
<p><img src="ssdo-vs-ao.png" style="width: 75%"><br>Environment light with exact visibility (truth), SSDO, and ambient occlusion times the unoccluded environment light: where occlusion depends on direction, AO greys out what SSDO keeps coloured.</p>
<h2>Techniques</h2>
<p><img src="techniques.png" style="width: 100%"><br>Physical truth, then {names}.<br>
<img src="techniques-error.png" style="width: 80%"><br>Signed error of each against the physical truth.</p>
<p>Each technique on the CPU G-buffer with R = {radius}, against the physical truth (cosine-weighted, no falloff) and against the truth of its own definition.
Times: CPU reference median of 3 (blur included); GPU passes on {adapter}, median of 3. The heatmap is the signed error against the physical truth (blue: darker than the truth, red: brighter; full scale ±0.5).</p>
<table>
<tr><th>technique</th><th>CPU ms</th><th>GPU ms</th><th>|GPU − CPU|</th><th>RMSE</th><th>bias</th><th>SSIM</th><th>FLIP</th><th>matched truth</th><th>RMSE</th><th>bias</th><th>SSIM</th><th>FLIP</th></tr>
{rows}
</table>
{row_images}
{rsm}
</body></html>
"#,
        name = escape(&s.name),
        path = escape(&s.path),
        w = s.width,
        h = s.height,
        cov = s.covered_pixels,
        tris = s.triangles,
        degen = s.degenerate_skipped,
        cpu = escape(&r.machine.cpu),
        threads = r.machine.threads,
        gms = r.gbuffer.cpu_ms,
        gpu = escape(&match (&r.gpu, &r.machine.adapter, &r.gpu_unavailable) {
            (Some(g), Some(a), _) => format!(
                "{a}: G-buffer {:.1} ms with readback; against the CPU: {} coverage and {} primitive mismatches, \
                 max position error {:.2e} m, max normal error {:.2e}",
                g.gbuffer_ms,
                g.difference.coverage_mismatch,
                g.difference.primitive_mismatch,
                g.difference.max_position_error,
                g.difference.max_normal_error
            ),
            (_, _, Some(e)) => format!("not available: {e}"),
            _ => String::new(),
        }),
        spp = ao.spp,
        mean = ao.mean,
        se = ao.mean_std_error,
        secs = ao.seconds,
        mrays = ao.rays_per_second / 1e6,
        bvh = ao.bvh_build_ms,
        names = r.techniques.iter().map(|t| t.technique.as_str()).collect::<Vec<_>>().join(", "),
        adapter = escape(&r.machine.adapter.as_ref().map_or("no adapter".to_string(), |a| a.to_string())),
        rows = r
            .techniques
            .iter()
            .map(|t| {
                let opt = |v: Option<f64>, p: usize| v.map_or("–".to_string(), |v| format!("{v:.p$}"));
                format!(
                    "<tr><td>{}</td><td>{:.1}</td><td>{}</td><td>{}</td><td>{:.4}</td><td>{:+.4}</td><td>{:.3}</td><td>{:.3}</td><td>{}</td><td>{:.4}</td><td>{:+.4}</td><td>{:.3}</td><td>{:.3}</td></tr>\n",
                    t.technique, t.cpu_ms, opt(t.gpu_ms, 2), t.gpu_vs_cpu_max_abs.map_or("–".into(), |v| format!("{v:.1e}")),
                    t.physical.rmse, t.physical.bias, t.physical.ssim, t.physical.flip,
                    t.matched.truth, t.matched.rmse, t.matched.bias, t.matched.ssim, t.matched.flip
                )
            })
            .collect::<String>(),
        rsm = r.rsm.as_ref().map_or(String::new(), report_rsm::html),
        row_images = r
            .techniques
            .iter()
            .map(|t| format!(
                "<h3>{name}</h3><figure><img src=\"{img}\"><figcaption>{name}</figcaption></figure><figure><img src=\"{truth}\"><figcaption>{mt} truth</figcaption></figure><figure><img src=\"{heat}\"><figcaption>error vs physical truth</figcaption></figure>\n",
                name = t.technique, img = t.image, truth = t.matched_truth_image, mt = t.matched.truth, heat = t.heatmap
            ))
            .collect::<String>(),
    )
}
