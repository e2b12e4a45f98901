//! The frames of a sequence measured: per frame the scene at its time, its motion vectors,
//! every row's image (CPU or GPU) and the truths traced for that frame; over the frames the
//! error-over-time figures and the preview. What `ssgi sequence` and the report's sequence
//! study share.

use std::time::Instant;

use anyhow::{Context, Result};
use ssgi_gpu::GpuContext;
use ssgi_gpu::gpu_gbuffer::GpuGBuffer;
use ssgi_gpu::temporal::accumulate::AccumulatePass;
use ssgi_gpu::temporal::reprojection::{ReprojectionPass, upload_reprojection};
use ssgi_reference::image::Image;
use ssgi_reference::metrics::quantity;
use ssgi_reference::scene::Scene;
use ssgi_reference::temporal::accumulate::TemporalSettings;
use ssgi_reference::temporal::figures::{FrameInput, SequenceFigures, TemporalFigures};
use ssgi_reference::temporal::reprojection::Reprojected;
use ssgi_reference::temporal::sequence::Frame;
use ssgi_reference::truth::ao::AoTruthSettings;

use super::report_rows::Truths;
use super::sequence_output::Preview;
use super::sequence_rows::{GpuShared, Row};
use crate::progress;
use crate::techniques::{GpuPasses, Output, TruthKind};

/// What to measure.
pub struct Plan {
    pub frames: u32,
    pub fps: f32,
    pub spp: u32,
    pub radius: f32,
    /// K of the lag figure.
    pub recent: u32,
    /// The pairing's tolerances come from here (the accumulation's).
    pub temporal: TemporalSettings,
    /// Show a progress bar.
    pub progress: bool,
}

/// The GPU and its passes, where it runs the rows.
pub struct Gpu {
    pub ctx: GpuContext,
    pub passes: GpuPasses,
    pub reproject: ReprojectionPass,
    pub accumulate: AccumulatePass,
}

/// What the frames measured.
pub struct Measured {
    /// Per row, in the rows' order.
    pub figures: Vec<SequenceFigures>,
    pub truth_names: Vec<String>,
    pub preview: Preview,
    /// Seconds on G-buffers and motion, truths, techniques.
    pub seconds: (f64, f64, f64),
}

/// A truth's image reduced to the compared quantity and its variance.
fn truth_quantity(image: &Image) -> Result<(Vec<f32>, Vec<f32>)> {
    let (_, value, variance) = quantity(image).context("the truth has no Y or R, G, B")?;
    let variance = variance.unwrap_or_else(|| vec![0.0; value.len()]);
    Ok((value, variance))
}

/// Called after each frame with the frame, its reprojection, the rows, their images and the
/// frame's truths (name, image).
pub type OnFrame<'a> = dyn FnMut(&Frame, Option<&[Reprojected]>, &[Row], &[Output], &[(String, Image)]) -> Result<()>
    + 'a;

pub fn measure(
    scene: &Scene,
    rows: &mut [Row],
    plan: &Plan,
    gpu: Option<&Gpu>,
    on_frame: &mut OnFrame,
) -> Result<Measured> {
    let temporal = plan.temporal;
    let mut figures: Vec<TemporalFigures> = rows
        .iter()
        .map(|_| {
            TemporalFigures::new(
                plan.recent,
                temporal.depth_tolerance,
                temporal.normal_threshold,
            )
        })
        .collect();
    let mut preview = Preview::new(plan.fps);
    let mut seconds = (0.0f64, 0.0f64, 0.0f64); // G-buffer and motion, truths, techniques
    let mut truth_names = vec![String::new(); rows.len()];
    let mut prev: Option<Frame> = None;
    let bar = progress::bar(plan.frames as u64, "frames");
    if !plan.progress {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    for k in 0..plan.frames {
        let start = Instant::now();
        let f = Frame::new(scene, k, plan.fps)?;
        let r: Option<Vec<Reprojected>> = prev.as_ref().map(|p| f.reproject_to(p));
        seconds.0 += start.elapsed().as_secs_f64();

        // The truths this frame's rows are measured against, traced with the frame's seed.
        let start = Instant::now();
        let base = AoTruthSettings {
            spp: plan.spp,
            seed: k,
            radius: plan.radius,
            ..Default::default()
        };
        let mut truths = Truths::empty(&f.scene, base);
        let mut kinds: Vec<(TruthKind, f32)> = Vec::new();
        for row in rows.iter() {
            kinds.push((
                row.technique.physical_truth(),
                row.technique.truth_radius()?,
            ));
        }
        for (kind, radius) in &kinds {
            truths.get_at(*kind, *radius)?;
        }
        seconds.1 += start.elapsed().as_secs_f64();

        let start = Instant::now();
        let mut images = Vec::with_capacity(rows.len());
        match &gpu {
            None => {
                for row in rows.iter_mut() {
                    images.push(row.step_cpu(&f, r.as_deref())?);
                }
            }
            Some(Gpu {
                ctx,
                passes,
                reproject,
                accumulate: acc,
            }) => {
                let gb = GpuGBuffer::upload(ctx, &f.g);
                let reprojection = match &prev {
                    Some(p) => {
                        let motion = f.motion_to(p);
                        reproject.run(ctx, &gb, &f.g.prim, &f.cam, &motion.previous(&p.cam))?
                    }
                    None => upload_reprojection(ctx, &vec![Reprojected::default(); f.g.len()]),
                };
                let shared = GpuShared {
                    ctx,
                    passes,
                    gb: &gb,
                    reprojection: &reprojection,
                    accumulate: acc,
                };
                for row in rows.iter_mut() {
                    images.push(row.step_gpu(&f, &shared, prev.is_none())?);
                }
            }
        }
        seconds.2 += start.elapsed().as_secs_f64();

        let coverage = f.g.coverage();
        let none = vec![Reprojected::default(); f.g.len()];
        let mut truth_images: Vec<(String, Image)> = Vec::new();
        for (i, image) in images.iter().enumerate() {
            let (kind, radius) = kinds[i];
            let name = super::report_rows::truth_name(kind, radius, plan.radius);
            let truth = truths.get_at(kind, radius)?.clone();
            let (t, tv) = truth_quantity(&truth)?;
            let (_, e, _) = quantity(&image.to_image()).context("the technique's image")?;
            figures[i].push(&FrameInput::on(
                &f.g,
                &coverage,
                (&e, &t, &tv),
                r.as_deref().unwrap_or(&none),
            ));
            if !truth_images.iter().any(|(n, _)| *n == name) {
                truth_images.push((name.clone(), truth));
            }
            truth_names[i] = name;
        }
        on_frame(&f, r.as_deref(), rows, &images, &truth_images)?;
        let row_truths: Vec<&Image> = truth_names
            .iter()
            .map(|n| {
                &truth_images
                    .iter()
                    .find(|(t, _)| t == n)
                    .expect("every row's truth was kept")
                    .1
            })
            .collect();
        preview.push(&row_truths, &images)?;
        prev = Some(f);
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(Measured {
        figures: figures.into_iter().map(TemporalFigures::finish).collect(),
        truth_names,
        preview,
        seconds,
    })
}
