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
use crate::commands::report_cost::{self, CostStudy};
use crate::commands::report_rows::{
    GpuTimingPolicy, Skipped, TechniqueRow, Truths, reported_on, technique_rows,
};
use crate::commands::report_rsm::{self, RsmStudy};
use crate::commands::report_ssdo::{self, SsdoPrefilterStudy};
use crate::commands::truth::truth_ao;
use crate::commands::{report_chart, report_page};
use crate::machine::{Machine, describe};
use crate::output::write_with_preview;
use crate::{scenes, views};

#[derive(Serialize)]
pub(super) struct Report {
    pub(super) ssgi_version: &'static str,
    pub(super) scene: SceneFacts,
    pub(super) machine: Machine,
    pub(super) gbuffer: GBufferFacts,
    /// The GPU G-buffer against the CPU one.
    pub(super) gpu: Option<GpuFacts>,
    /// Why there are no GPU figures, when there are none.
    pub(super) gpu_unavailable: Option<String>,
    /// How GPU passes were timed.
    pub(super) gpu_timing: GpuTimingPolicy,
    pub(super) truth: TruthFacts,
    /// One row per screen-space technique the scene has something for.
    pub(super) techniques: Vec<TechniqueRow>,
    /// The techniques not run on this scene, and why (the RSM family and the shadow-mapped
    /// lights on a scene without lights).
    pub(super) skipped: Vec<Skipped>,
    /// The AO techniques' error against their time across sample counts.
    pub(super) cost: CostStudy,
    /// The reflective-shadow-map study (error split, cut-off sweep, multi-resolution
    /// splatting at equal error); `None` for a scene without lights.
    pub(super) rsm: Option<RsmStudy>,
    /// SSDO's prefiltered sky at N = 8, 16, 32 against the truth; `None` for a scene whose
    /// sky is not a lat-long map.
    pub(super) ssdo_prefilter: Option<SsdoPrefilterStudy>,
    /// The error over time on a scene that moves (`None` for a still one).
    pub(super) sequence: Option<crate::commands::report_sequence::SequenceStudy>,
    /// Where the report's own time went, in order (the files' writing not included).
    pub(super) phases: Vec<Phase>,
    /// The report's own time, seconds, from its start to this file (the phases sum to it,
    /// less the moment the figures take to gather).
    pub(super) seconds: f64,
}

/// One part of the report's time.
#[derive(Serialize)]
pub(super) struct Phase {
    pub(super) name: String,
    pub(super) seconds: f64,
}

/// The report's phases, timed lap by lap.
struct Phases {
    done: Vec<Phase>,
    lap: Instant,
}

impl Default for Phases {
    fn default() -> Phases {
        Phases {
            done: Vec::new(),
            lap: Instant::now(),
        }
    }
}

impl Phases {
    /// The time since the last lap, less `apart` seconds counted elsewhere.
    fn lap(&mut self, name: &str, apart: f64) {
        self.add(name, self.lap.elapsed().as_secs_f64() - apart);
        self.lap = Instant::now();
    }

    fn add(&mut self, name: &str, seconds: f64) {
        self.done.push(Phase {
            name: name.to_string(),
            seconds,
        });
    }
}

#[derive(Serialize)]
pub(super) struct SceneFacts {
    pub(super) name: String,
    /// The scene as the user gave it (`--scene cornell-box` or a path).
    pub(super) given: String,
    /// Its file: the path given, or a built-in scene's file relative to the working directory
    /// where it lies under it.
    pub(super) file: String,
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) triangles: usize,
    pub(super) degenerate_skipped: usize,
    pub(super) covered_pixels: usize,
}

#[derive(Serialize)]
pub(super) struct GBufferFacts {
    pub(super) backend: &'static str,
    pub(super) cpu_ms: f64,
    pub(super) file: &'static str,
    pub(super) views: Vec<String>,
}

#[derive(Serialize)]
pub(super) struct GpuFacts {
    /// Wall time of the pass including upload of the camera and readback.
    pub(super) gbuffer_ms: f64,
    pub(super) difference: GBufferDifference,
}

#[derive(Serialize)]
pub(super) struct TruthFacts {
    pub(super) ao: AoFacts,
}

#[derive(Serialize)]
pub(super) struct AoFacts {
    pub(super) file: &'static str,
    pub(super) definition: &'static str,
    pub(super) spp: u32,
    pub(super) seed: u32,
    pub(super) radius: Option<f32>,
    pub(super) mean: f64,
    pub(super) mean_std_error: f64,
    pub(super) bvh_build_ms: f64,
    pub(super) seconds: f64,
    pub(super) rays_per_second: f64,
}

pub fn run(
    args: &SceneArgs,
    out: Option<PathBuf>,
    spp: u32,
    radius: f32,
    settings_file: Option<&Path>,
    full_gpu_timing: bool,
) -> Result<()> {
    let settings = AoTruthSettings {
        spp,
        seed: 0,
        radius,
        ..Default::default()
    };
    settings.validate().context("ground-truth settings")?;
    let total = Instant::now();
    let scene = scenes::load_with_settings(args, settings_file)?;
    let dir = out.unwrap_or_else(|| Path::new("report").join(&scene.name));
    if dir.exists() && !dir.is_dir() {
        anyhow::bail!("--out {}: exists and is not a directory", dir.display());
    }

    // Compute everything before writing anything.
    let cam = scene.matrices()?;
    let mut phases = Phases::default();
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
    phases.lap("G-buffers, CPU and GPU (adapter start included)", 0.0);
    let ao = truth_ao(&scene, &settings)?;
    phases.lap("AO truth", 0.0);
    let mut truths = Truths::new(&scene, settings, &ao.estimate);
    let software = adapter.as_ref().is_some_and(|a| a.is_software());
    let policy = GpuTimingPolicy::new(software, full_gpu_timing);
    let rows = technique_rows(&scene, &g, &cam, &mut truths, ctx.as_ref().ok(), policy)?;
    let row_truths = truths.seconds();
    phases.lap("technique rows (their truths apart)", row_truths);
    let before = truths.seconds();
    let cost = report_cost::study(&scene, &g, &cam, &mut truths, ctx.as_ref().ok(), policy)?;
    let mut cost_charts = vec![report_chart::error_cost(&cost, false)?];
    if cost.gpu_not_timed.is_none() {
        cost_charts.push(report_chart::error_cost(&cost, true)?);
    }
    phases.lap(
        "error against cost (its truths apart)",
        truths.seconds() - before,
    );
    let before = truths.seconds();
    let rsm = report_rsm::study(&scene, &g, &cam, &mut truths, ctx.as_ref().ok(), policy)?;
    let study_truths = truths.seconds() - before;
    phases.lap("RSM study (its truths apart)", study_truths);
    let before = truths.seconds();
    let ssdo_prefilter =
        report_ssdo::study(&scene, &g, &cam, &mut truths, ctx.as_ref().ok(), policy)?;
    if ssdo_prefilter.is_some() {
        phases.lap(
            "SSDO prefilter study (its truths apart)",
            truths.seconds() - before,
        );
    }
    let sequence = crate::commands::report_sequence::study(&scene, spp, radius)?;
    if sequence.is_some() {
        phases.lap("sequence study (its per-frame truths included)", 0.0);
    }
    let rsm_chart = rsm.as_ref().map(report_chart::error_split).transpose()?;
    let gviews = views::gbuffer_views(&g);
    for (kind, seconds) in &truths.times {
        phases.add(&format!("truth {kind}"), *seconds);
    }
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
    if let (Some(study), Some(chart)) = (&rsm, &rsm_chart) {
        std::fs::write(dir.join("rsm-error-split.svg"), chart)
            .context("writing rsm-error-split.svg")?;
        for (file, picture) in study.images.iter().zip(&study.previews) {
            picture
                .write_png(&dir.join(file))
                .with_context(|| format!("writing {file}"))?;
        }
    }
    if let Some(Some(strip)) = ssdo_prefilter.as_ref().map(|s| &s.preview) {
        strip
            .write_png(&dir.join("ssdo-prefilter.png"))
            .context("writing ssdo-prefilter.png")?;
    }
    if let Some((study, strip, preview)) = &sequence {
        strip
            .write_png(&dir.join(&study.image))
            .with_context(|| format!("writing {}", study.image))?;
        preview.write(&dir.join(&study.preview))?;
    }
    let overview = Rgb8::side_by_side(&[&gviews[3].1, &gviews[1].1, &gviews[0].1, &ao_view], 4);
    overview
        .write_png(&dir.join("overview.png"))
        .context("writing overview.png")?;

    phases.lap("images (the SSDO figure's unoccluded light included)", 0.0);
    let report = Report {
        ssgi_version: env!("CARGO_PKG_VERSION"),
        scene: SceneFacts {
            name: scene.name.clone(),
            given: args.scene.clone(),
            file: scenes::shown_path(&args.scene, &scene.path),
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
        gpu_timing: policy,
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
        skipped: reported_on(&scene).1,
        cost,
        rsm,
        ssdo_prefilter,
        sequence: sequence.map(|(study, ..)| study),
        phases: phases.done,
        seconds: total.elapsed().as_secs_f64(),
    };
    let json = serde_json::to_string_pretty(&report)?;
    std::fs::write(dir.join("report.json"), json).context("writing report.json")?;
    let page = report_page::page(&report, rsm_chart.as_deref(), &cost_charts);
    std::fs::write(dir.join("index.html"), page).context("writing index.html")?;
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
    let split: Vec<String> = report
        .phases
        .iter()
        .map(|p| format!("{} {:.1} s", p.name, p.seconds))
        .collect();
    eprintln!(
        "report: {:.1} s in all: {}",
        report.seconds,
        split.join(", ")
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
