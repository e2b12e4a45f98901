//! The report's sequence study, on a scene that moves: GTAO, VB-AO and SSDO over the scene's
//! motion with and without the accumulation stage, and GTAO's budget (1, 2, 4 slices per frame
//! accumulated against 8, 16, 32 in one frame), each against a truth traced per frame
//! (docs/temporal.md). At most 96 pixels a side and 25 frames, so that it adds seconds to a
//! report, not minutes.

use anyhow::Result;
use serde::Serialize;
use ssgi_reference::image::png::Rgb8;
use ssgi_reference::scene::Scene;
use ssgi_reference::temporal::accumulate::TemporalSettings;
use ssgi_reference::temporal::figures::{DEFAULT_RECENT, SequenceFigures};

use super::sequence_measure::{Plan, measure};
use super::sequence_output::Preview;
use super::sequence_rows::Row;
use crate::techniques::lookup;

/// The study's longest side, pixels, and most frames.
pub const SIDE: u32 = 96;
pub const MAX_FRAMES: u32 = 25;
/// The study's truths' rays per pixel, at most (the report's `--spp` when lower).
pub const MAX_SPP: u32 = 256;

#[derive(Serialize)]
pub struct StudyRow {
    pub name: String,
    pub accumulated: bool,
    pub settings: String,
    pub truth: String,
    pub figures: SequenceFigures,
}

#[derive(Serialize)]
pub struct SequenceStudy {
    pub width: u32,
    pub height: u32,
    pub frames: u32,
    pub fps: f32,
    pub spp: u32,
    pub radius: f32,
    pub temporal: TemporalSettings,
    pub rows: Vec<StudyRow>,
    /// Frames of the first six rows with their truths, one above the other.
    pub image: String,
    pub image_frames: Vec<u32>,
    pub image_order: Vec<String>,
    /// Every row, animated.
    pub preview: String,
    pub seconds: f64,
}

/// Pictures one above the other, `gap` pixels apart.
fn stack(pictures: &[&Rgb8], gap: u32) -> Rgb8 {
    let width = pictures.iter().map(|p| p.width).max().unwrap_or(0);
    let height = pictures.iter().map(|p| p.height).sum::<u32>()
        + gap * pictures.len().saturating_sub(1) as u32;
    let mut data = vec![0u8; (width * height * 3) as usize];
    let mut y0 = 0;
    for p in pictures {
        for y in 0..p.height {
            let src = &p.data[(y * p.width * 3) as usize..((y + 1) * p.width * 3) as usize];
            let at = (((y0 + y) * width) * 3) as usize;
            data[at..at + src.len()].copy_from_slice(src);
        }
        y0 += p.height + gap;
    }
    Rgb8 {
        width,
        height,
        data,
    }
}

/// The study, its strip and its animation; `None` for a scene that does not move.
pub fn study(
    scene: &Scene,
    spp: u32,
    radius: f32,
) -> Result<Option<(SequenceStudy, Rgb8, Preview)>> {
    let Some(motion) = scene.motion.as_ref().filter(|m| !m.is_static()) else {
        return Ok(None);
    };
    let side = scene.width.max(scene.height);
    let (w, h) = (
        (SIDE * scene.width / side).clamp(1, scene.width),
        (SIDE * scene.height / side).clamp(1, scene.height),
    );
    let small = scene.clone().with_resolution(w, h)?;
    let fps = motion.fps;
    let frames = motion.frame_count(fps).min(MAX_FRAMES);
    let spp = spp.min(MAX_SPP);
    let temporal = TemporalSettings {
        accumulate: true,
        ..Default::default()
    };
    // (technique, its own sets, label, accumulated)
    let mut wanted: Vec<(&str, Vec<String>, Option<String>, bool)> = Vec::new();
    for t in ["gtao", "vbao", "ssdo"] {
        wanted.push((t, vec![], None, false));
        wanted.push((t, vec![], None, true));
    }
    for (slices, accumulated) in [
        (1, true),
        (2, true),
        (4, true),
        (8, false),
        (16, false),
        (32, false),
    ] {
        wanted.push((
            "gtao",
            vec![format!("slices={slices}")],
            Some(format!("gtao[slices={slices}]")),
            accumulated,
        ));
    }
    let mut rows = Vec::new();
    for (name, own, label, accumulated) in wanted {
        let entry = lookup(name).ok_or_else(|| anyhow::anyhow!("{name} is not registered"))?;
        let sets = [entry.measured_at(radius).sets, own].concat();
        rows.push(Row::new(
            entry.configure(&small, &sets)?,
            accumulated.then_some(temporal),
            label,
        ));
    }
    let image_frames: Vec<u32> = [0, frames / 3, 2 * frames / 3, frames - 1].into();
    let mut strip = Preview::new(fps);
    let start = std::time::Instant::now();
    let measured = measure(
        &small,
        &mut rows,
        &Plan {
            frames,
            fps,
            spp,
            radius,
            recent: DEFAULT_RECENT,
            temporal,
            progress: false,
        },
        None,
        &mut |f, _, _, images, truths| {
            if image_frames.contains(&f.index) {
                // The first six rows (GTAO, VB-AO, SSDO, each without and with the stage),
                // the AO truth before the first four and SSDO's before the last two.
                let ao = &truths[0].1;
                let light = &truths.get(1).unwrap_or(&truths[0]).1;
                strip.push(&[ao, ao, ao, ao, light, light], &images[..6])?;
            }
            Ok(())
        },
    )?;
    let pictures: Vec<&Rgb8> = (0..image_frames.len())
        .filter_map(|k| strip.frame(k))
        .collect();
    let image = stack(&pictures, 4);
    let names: Vec<String> = rows.iter().map(|r| r.name()).collect();
    let study = SequenceStudy {
        width: w,
        height: h,
        frames,
        fps,
        spp,
        radius,
        temporal,
        image_order: Preview::order(&measured.truth_names[..6], &names[..6]),
        rows: rows
            .iter()
            .zip(measured.figures)
            .zip(&measured.truth_names)
            .map(|((row, figures), truth)| StudyRow {
                name: row.name(),
                accumulated: row.temporal.is_some(),
                settings: row.technique.settings_text(),
                truth: truth.clone(),
                figures,
            })
            .collect(),
        image: "sequence-frames.png".into(),
        image_frames,
        preview: "sequence.gif".into(),
        seconds: start.elapsed().as_secs_f64(),
    };
    Ok(Some((study, image, measured.preview)))
}
