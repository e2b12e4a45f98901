//! `ssgi check --shader F --frames N`: a temporal shader (pass interface v2) over N frames of
//! each scene, its own output of each frame fed back as the next frame's `history`, measured
//! against a truth traced per frame with the error-over-time figures of
//! `ssgi_reference::temporal::figures` (docs/pass-interface-v2.md).

use anyhow::{Context, Result, bail};
use serde::Serialize;
use ssgi_gpu::interface::Temporal;
use ssgi_reference::metrics::quantity;
use ssgi_reference::scene::motion::DEFAULT_FPS;
use ssgi_reference::temporal::accumulate::TemporalSettings;
use ssgi_reference::temporal::figures::{
    DEFAULT_RECENT, FrameInput, SequenceFigures, TemporalFigures,
};
use ssgi_reference::temporal::sequence::Frame;
use ssgi_reference::truth::ao::AoTruthSettings;

use super::check::{CheckArgs, Tested, truth_radius};
use crate::check::{Checker, Definition, load_shader, output_of};
use crate::cli::SceneArgs;
use crate::scenes;

/// Most frames one check runs.
pub const MAX_FRAMES: u32 = 1000;

#[derive(Serialize)]
struct SceneFrames {
    scene: String,
    width: u32,
    height: u32,
    frames: u32,
    fps: f32,
    /// Whether the scene moves (else only the frame index changes).
    moving: bool,
    /// Covered pixels never written, and not finite, over every frame.
    unwritten: usize,
    non_finite: usize,
    figures: SequenceFigures,
}

/// `--json`'s object.
#[derive(Serialize)]
struct CheckFrames {
    format: &'static str,
    version: u32,
    interface_version: u32,
    shader: String,
    truth: String,
    spp: u32,
    adapter: String,
    /// `--max-rmse`'s verdict on each scene's mean RMSE over its frames.
    gate: Option<(f64, bool)>,
    scenes: Vec<SceneFrames>,
}

pub fn run(a: &CheckArgs, frames: u32) -> Result<()> {
    let Tested::Shader(path) = a.tested else {
        bail!("--frames runs a shader over a sequence; an --image is one frame");
    };
    if !(1..=MAX_FRAMES).contains(&frames) {
        bail!("--frames must be in 1..={MAX_FRAMES}, got {frames}");
    }
    if a.like.is_some() || a.probe.is_some() || a.out.is_some() {
        bail!("--like, --probe and --out apply to one frame; leave them out with --frames");
    }
    if a.views.is_some_and(|v| v != 1) {
        bail!("--frames follows each scene's own camera path: leave --views out");
    }
    let shader = load_shader(path, output_of(a.quantity), a.sets)?;
    let (radius, _) = truth_radius(a.truth.radius, shader.params.value("radius"), a.quantity);
    let base = Definition {
        quantity: a.quantity,
        truth: AoTruthSettings {
            spp: a.truth.spp,
            seed: a.truth.seed,
            radius,
            weight: a.truth.weight.into(),
            falloff: a.truth.falloff.into(),
        },
        sources: a.truth.sources(),
        screen: match a.truth.visibility {
            crate::cli::TruthVisibility::Physical => None,
            crate::cli::TruthVisibility::Screen(v) => Some(v),
        },
    };
    base.truth.validate().context("ground-truth settings")?;
    let checker = Checker::new(shader)?;
    // The pairing's tolerances are the accumulation stage's defaults (docs/truth.md).
    let pairing = TemporalSettings::default();
    let mut results = Vec::new();
    for name in a.scenes {
        let scene = scenes::load(&SceneArgs {
            scene: name.clone(),
            width: a.width,
            height: a.height,
        })?;
        let fps = scene.motion.as_ref().map_or(DEFAULT_FPS, |m| m.fps);
        let mut figures = TemporalFigures::new(
            DEFAULT_RECENT,
            pairing.depth_tolerance,
            pairing.normal_threshold,
        );
        let (mut unwritten, mut non_finite) = (0, 0);
        let mut prev: Option<(Frame, Vec<[f32; 3]>)> = None;
        for k in 0..frames {
            let f = Frame::new(&scene, k, fps)?;
            let r = prev.as_ref().map(|(p, _)| f.reproject_to(p));
            let temporal = match (&prev, &r) {
                (Some((p, history)), Some(r)) => Some(Temporal {
                    history,
                    reprojection: r,
                    previous: &p.g,
                }),
                _ => None,
            };
            let (tested, run) = checker
                .frame(&f, temporal)
                .with_context(|| format!("{} frame {k}", scene.name))?;
            unwritten += run.unwritten;
            non_finite += run.non_finite;
            let definition = Definition {
                truth: AoTruthSettings {
                    seed: base.truth.seed.wrapping_add(k),
                    ..base.truth
                },
                ..base
            };
            let truth = definition.truth(&f.scene, &f.g)?;
            let (_, t, tv) = quantity(&truth).context("the truth")?;
            let tv = tv.unwrap_or_else(|| vec![0.0; t.len()]);
            let (_, e, _) = quantity(&tested).context("the shader's image")?;
            let coverage = f.g.coverage();
            let none = vec![Default::default(); f.g.len()];
            figures.push(&FrameInput::on(
                &f.g,
                &coverage,
                (&e, &t, &tv),
                r.as_deref().unwrap_or(&none),
            ));
            prev = Some((f, run.values));
        }
        results.push(SceneFrames {
            scene: scene.name.clone(),
            width: scene.width,
            height: scene.height,
            frames,
            fps,
            moving: scene.motion.as_ref().is_some_and(|m| !m.is_static()),
            unwritten,
            non_finite,
            figures: figures.finish(),
        });
    }
    let gate = a.max_rmse.map(|max| {
        let passed = results
            .iter()
            .all(|r| r.figures.rmse <= max && r.non_finite == 0 && r.unwritten == 0);
        (max, passed)
    });
    let out = CheckFrames {
        format: "ssgi-check-frames",
        version: 1,
        interface_version: ssgi_gpu::interface::VERSION,
        shader: path.display().to_string(),
        truth: base.name(),
        spp: base.truth.spp,
        adapter: checker.adapter(),
        gate,
        scenes: results,
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "{} over frames against {} ({} rays per pixel, a truth per frame; pass interface v{}) on {}",
            out.shader, out.truth, out.spp, out.interface_version, out.adapter
        );
        println!(
            "{}",
            super::sequence_output::figures_head("scene (frames)", 20)
        );
        for r in &out.scenes {
            let name = format!("{} ({})", r.scene, r.frames);
            println!(
                "{}",
                super::sequence_output::figures_row(&name, 20, &r.figures)
            );
            if r.unwritten + r.non_finite > 0 {
                println!(
                    "  {}: {} covered pixels never written and {} not finite over the frames",
                    r.scene, r.unwritten, r.non_finite
                );
            }
        }
    }
    if let Some((max, false)) = out.gate {
        bail!(
            "--max-rmse {max}: a scene's mean RMSE over its frames is above it (or pixels were unwritten or not finite)"
        );
    }
    Ok(())
}
