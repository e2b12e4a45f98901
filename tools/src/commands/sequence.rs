//! `ssgi sequence`: a scene's frames in time. Per frame: the G-buffer with its motion
//! vectors, each technique's image (with and without the temporal accumulation stage) and the
//! truth traced for that frame (its BVH built from the frame's mesh, its seed the frame's
//! index); over the sequence, the error-over-time figures of
//! `ssgi_reference::temporal::figures`. Writes per-frame EXRs, an animated preview
//! (`preview.gif`) and `sequence.json`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use ssgi_gpu::GpuContext;
use ssgi_gpu::temporal::accumulate::AccumulatePass;
use ssgi_gpu::temporal::reprojection::ReprojectionPass;
use ssgi_reference::scene::Scene;
use ssgi_reference::scene::motion::{DEFAULT_FPS, MAX_FPS};
use ssgi_reference::settings::{Settings, set as set_key};
use ssgi_reference::temporal::accumulate::TemporalSettings;
use ssgi_reference::truth::ao::MAX_SPP;

use super::sequence_output::{Preview, RowSummary, Summary, write_frame};
use super::sequence_rows::Row;
use crate::cli::{Backend, SceneArgs};
use crate::scenes;
use crate::techniques::lookup;

/// Most frames one sequence may have.
pub const MAX_FRAMES: u32 = 2000;
/// Frames of a still scene when `--frames` is not given.
pub const STILL_FRAMES: u32 = 16;

/// What `ssgi sequence` was asked for.
pub struct SequenceArgs<'a> {
    pub scene: &'a SceneArgs,
    pub frames: Option<u32>,
    pub fps: Option<f32>,
    pub techniques: &'a [String],
    /// `T:key=value,…` rows.
    pub variants: &'a [String],
    pub accumulate: bool,
    pub still: bool,
    pub backend: Backend,
    pub spp: u32,
    pub radius: f32,
    pub recent: u32,
    pub settings: Option<&'a Path>,
    pub sets: &'a [String],
    pub out: &'a Path,
}

/// The stage's settings: defaults, the scene file's `[temporal]`, then `--set temporal.…`;
/// the other `--set`s are returned for the techniques.
pub fn temporal_settings(
    scene: &Scene,
    sets: &[String],
) -> Result<(TemporalSettings, Vec<String>)> {
    let mut s = TemporalSettings::default();
    if let Some(toml::Value::Table(table)) = scene.settings.get(TemporalSettings::TABLE) {
        for (key, value) in table {
            let text = ssgi_reference::scene::settings::value_text(value);
            set_key(&mut s, key, &text).with_context(|| format!("scene file [temporal] {key}"))?;
        }
    }
    let mut rest = Vec::new();
    for given in sets {
        match given.strip_prefix("temporal.") {
            Some(kv) => {
                let (key, text) = kv
                    .split_once('=')
                    .with_context(|| format!("--set {given}: expected temporal.key=value"))?;
                set_key(&mut s, key.trim(), text.trim())
                    .with_context(|| format!("--set {given}"))?;
            }
            None => rest.push(given.clone()),
        }
    }
    s.validate().context("[temporal]")?;
    Ok((s, rest))
}

fn check(a: &SequenceArgs) -> Result<()> {
    if let Some(n) = a.frames
        && !(1..=MAX_FRAMES).contains(&n)
    {
        bail!("--frames must be in 1..={MAX_FRAMES}, got {n}");
    }
    if let Some(fps) = a.fps
        && !(fps > 0.0 && fps <= MAX_FPS)
    {
        bail!("--fps must be in (0, {}], got {fps}", MAX_FPS);
    }
    if !(1..=MAX_SPP).contains(&a.spp) {
        bail!("--spp must be in 1..={MAX_SPP}, got {}", a.spp);
    }
    if !(a.radius > 0.0) {
        bail!("--radius must be positive (or inf), got {}", a.radius);
    }
    if a.recent == 0 {
        bail!("--recent must be at least 1 frame");
    }
    if a.out.is_file() {
        bail!("--out {}: is a file; give a directory", a.out.display());
    }
    Ok(())
}

pub fn run(a: &SequenceArgs) -> Result<()> {
    check(a)?;
    let mut scene = scenes::load_with_settings(a.scene, a.settings)?;
    if a.still {
        scene.motion = None;
    }
    let fps = a
        .fps
        .or(scene.motion.as_ref().map(|m| m.fps))
        .unwrap_or(DEFAULT_FPS);
    let frames = a
        .frames
        .or(scene.motion.as_ref().map(|m| m.frame_count(fps)))
        .unwrap_or(STILL_FRAMES)
        .min(MAX_FRAMES);
    let (temporal, technique_sets) = temporal_settings(&scene, a.sets)?;
    let accumulate = a.accumulate || temporal.accumulate;

    // (technique, its own sets, the row's label) for every --technique and --variant.
    let mut wanted: Vec<(String, Vec<String>, Option<String>)> = a
        .techniques
        .iter()
        .map(|t| (t.clone(), vec![], None))
        .collect();
    for v in a.variants {
        let (name, sets) = v
            .split_once(':')
            .with_context(|| format!("--variant {v}: expected T:key=value[,key=value…]"))?;
        let sets: Vec<String> = sets.split(',').map(|s| s.trim().to_string()).collect();
        if sets.iter().any(|s| !s.contains('=')) {
            bail!("--variant {v}: expected T:key=value[,key=value…]");
        }
        wanted.push((
            name.to_string(),
            sets.clone(),
            Some(format!("{name}[{}]", sets.join(","))),
        ));
    }
    let mut rows = Vec::new();
    for (name, own, label) in &wanted {
        let entry = lookup(name).ok_or_else(|| {
            anyhow::anyhow!(
                "unknown technique `{name}` (known: {})",
                crate::techniques::names().collect::<Vec<_>>().join(", ")
            )
        })?;
        if let Some(why) = entry.skipped_on(&scene) {
            bail!("--technique {name}: {why}");
        }
        let measured = entry.measured_at(a.radius);
        let sets = [measured.sets, technique_sets.clone(), own.clone()].concat();
        let configured = || {
            entry
                .configure(&scene, &sets)
                .with_context(|| label.clone().unwrap_or_else(|| name.clone()))
        };
        rows.push(Row::new(configured()?, None, label.clone()));
        if accumulate {
            rows.push(Row::new(configured()?, Some(temporal), label.clone()));
        }
    }
    std::fs::create_dir_all(a.out)
        .with_context(|| format!("creating --out {}", a.out.display()))?;

    // The GPU's passes, where it runs the rows.
    let gpu = match a.backend {
        Backend::Gpu => {
            let ctx = GpuContext::new()?;
            eprintln!("adapter: {}", ctx.description);
            let reproject = ReprojectionPass::new(&ctx)?;
            let acc = AccumulatePass::new(&ctx)?;
            Some(super::sequence_measure::Gpu {
                passes: crate::techniques::GpuPasses::new(),
                reproject,
                accumulate: acc,
                ctx,
            })
        }
        Backend::Cpu => None,
    };

    let out = a.out;
    let measured = super::sequence_measure::measure(
        &scene,
        &mut rows,
        &super::sequence_measure::Plan {
            frames,
            fps,
            spp: a.spp,
            radius: a.radius,
            recent: a.recent,
            temporal,
            progress: true,
        },
        gpu.as_ref(),
        &mut |f, r, rows, images, truths| write_frame(out, f, r, rows, images, truths),
    )?;
    let (figures, truth_names, preview, seconds) = (
        measured.figures,
        measured.truth_names,
        measured.preview,
        measured.seconds,
    );
    let summary = Summary {
        scene: scene.name.clone(),
        width: scene.width,
        height: scene.height,
        frames,
        fps,
        still: scene.motion.is_none(),
        backend: match a.backend {
            Backend::Cpu => "cpu".into(),
            Backend::Gpu => "gpu".into(),
        },
        adapter: gpu.as_ref().map(|g| g.ctx.description.to_string()),
        machine: crate::machine::describe(gpu.as_ref().map(|g| g.ctx.description.clone())),
        spp: a.spp,
        radius: a.radius,
        temporal,
        preview: "preview.gif".into(),
        preview_order: Preview::order(
            &truth_names,
            &rows.iter().map(|r| r.name()).collect::<Vec<_>>(),
        ),
        seconds_gbuffer: seconds.0,
        seconds_truths: seconds.1,
        seconds_techniques: seconds.2,
        rows: rows
            .iter()
            .zip(figures)
            .zip(&truth_names)
            .map(|((row, figures), truth)| RowSummary {
                name: row.name(),
                technique: row.technique.entry().name().to_string(),
                accumulated: row.temporal.is_some(),
                settings: row.technique.settings_text(),
                truth: truth.clone(),
                figures,
            })
            .collect(),
    };
    preview.write(&a.out.join("preview.gif"))?;
    super::sequence_output::write_summary(a.out, &summary)?;
    super::sequence_output::print_table(&summary);
    eprintln!(
        "sequence: {} frames of {} {}×{} → {} (G-buffers and motion {:.1} s, truths {:.1} s, techniques {:.1} s)",
        frames,
        scene.name,
        scene.width,
        scene.height,
        a.out.display(),
        seconds.0,
        seconds.1,
        seconds.2
    );
    Ok(())
}

/// The directory of frame `k`'s files.
pub fn frame_dir(out: &Path, k: u32) -> PathBuf {
    out.join("frames").join(format!("{k:04}"))
}
