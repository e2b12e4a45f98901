//! What `ssgi sequence` writes: per frame `frames/NNNN/` (`gbuffer.exr` with the motion
//! vectors, each row's image, each truth), `preview.gif` (truth and rows side by side, one
//! frame per frame at the sequence's rate), and `sequence.json` (docs/formats.md).

use std::path::Path;

use anyhow::{Context, Result};
use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame as GifFrame, RgbaImage};
use serde::Serialize;
use ssgi_reference::image::exr::write_exr;
use ssgi_reference::image::png::Rgb8;
use ssgi_reference::image::{Channel, Image, write_atomically};
use ssgi_reference::temporal::accumulate::TemporalSettings;
use ssgi_reference::temporal::figures::SequenceFigures;
use ssgi_reference::temporal::reprojection::Reprojected;
use ssgi_reference::temporal::sequence::Frame;

use super::sequence::frame_dir;
use super::sequence_rows::Row;
use crate::techniques::Output;

/// One row of `sequence.json`.
#[derive(Serialize)]
pub struct RowSummary {
    pub name: String,
    pub technique: String,
    pub accumulated: bool,
    pub settings: String,
    /// The truth it is measured against (its name in the frames' files).
    pub truth: String,
    pub figures: SequenceFigures,
}

/// `sequence.json`.
#[derive(Serialize)]
pub struct Summary {
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub frames: u32,
    pub fps: f32,
    /// Whether nothing moved (a still scene, or `--still`).
    pub still: bool,
    pub backend: String,
    pub adapter: Option<String>,
    /// The machine it ran on (the seconds below are its).
    pub machine: crate::machine::Machine,
    pub spp: u32,
    pub radius: f32,
    /// The accumulation stage's settings (used by the `+accumulate` rows).
    pub temporal: TemporalSettings,
    pub preview: String,
    /// The pictures of each preview frame, left to right.
    pub preview_order: Vec<String>,
    pub seconds_gbuffer: f64,
    pub seconds_truths: f64,
    pub seconds_techniques: f64,
    pub rows: Vec<RowSummary>,
}

/// The G-buffer's EXR layout (`ssgi gbuffer`) with the reprojection into the frame before:
/// `M.X`, `M.Y` (motion, pixels; the offset to the pixel's position in the frame before),
/// `D.prev` (its depth there; 0: no history) and `N.prev.{X,Y,Z}`.
pub fn gbuffer_image(f: &Frame, r: Option<&[Reprojected]>) -> Image {
    let mut img = f.g.to_image();
    let none = vec![Reprojected::default(); f.g.len()];
    let r = r.unwrap_or(&none);
    img.push(Channel::f32("M.X", r.iter().map(|r| r.motion.x).collect()));
    img.push(Channel::f32("M.Y", r.iter().map(|r| r.motion.y).collect()));
    img.push(Channel::f32("D.prev", r.iter().map(|r| r.depth).collect()));
    img.push_vec3(
        "N.prev",
        ["X", "Y", "Z"],
        &r.iter().map(|r| r.normal).collect::<Vec<_>>(),
    );
    img
}

/// Frame `f`'s files.
pub fn write_frame(
    out: &Path,
    f: &Frame,
    r: Option<&[Reprojected]>,
    rows: &[Row],
    images: &[Output],
    truths: &[(String, Image)],
) -> Result<()> {
    let dir = frame_dir(out, f.index);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    write_exr(&dir.join("gbuffer.exr"), &gbuffer_image(f, r))?;
    for (row, image) in rows.iter().zip(images) {
        write_exr(&dir.join(format!("{}.exr", row.name())), &image.to_image())?;
    }
    for (name, image) in truths {
        write_exr(&dir.join(format!("truth-{name}.exr")), image)?;
    }
    Ok(())
}

/// The animated preview: each frame the truth then every row, side by side.
pub struct Preview {
    fps: f32,
    frames: Vec<Rgb8>,
}

impl Preview {
    pub fn new(fps: f32) -> Preview {
        Preview {
            fps,
            frames: Vec::new(),
        }
    }

    /// One frame: each row's image, each preceded by its truth where the row before had
    /// another (`truths[i]`: row i's truth).
    pub fn push(&mut self, truths: &[&Image], images: &[Output]) -> Result<()> {
        let mut pictures: Vec<Rgb8> = Vec::new();
        for (i, image) in images.iter().enumerate() {
            if i == 0 || !std::ptr::eq(truths[i], truths[i - 1]) {
                pictures.push(Rgb8::preview(truths[i]).context("the truth has no picture")?);
            }
            pictures.push(image.preview());
        }
        let all: Vec<&Rgb8> = pictures.iter().collect();
        self.frames.push(Rgb8::side_by_side(&all, 4));
        Ok(())
    }

    /// Frame `k`'s picture.
    pub fn frame(&self, k: usize) -> Option<&Rgb8> {
        self.frames.get(k)
    }

    /// What each picture of a frame is, left to right (`truths[i]`: row i's truth's name).
    pub fn order(truths: &[String], rows: &[String]) -> Vec<String> {
        let mut out = Vec::new();
        for (i, row) in rows.iter().enumerate() {
            if i == 0 || truths[i] != truths[i - 1] {
                out.push(format!("truth {}", truths[i]));
            }
            out.push(row.clone());
        }
        out
    }

    /// Write the GIF (looping, one frame per sequence frame at its rate; GIF delays are in
    /// hundredths of a second, so 24 fps plays at 25).
    pub fn write(&self, path: &Path) -> Result<()> {
        let delay_ms = (1000.0 / self.fps).round().max(10.0) as u32;
        write_atomically(path, |tmp| {
            let io = |source: std::io::Error| ssgi_reference::Error::Io {
                path: tmp.to_path_buf(),
                source,
            };
            let file = std::fs::File::create(tmp).map_err(io)?;
            let mut encoder = GifEncoder::new_with_speed(std::io::BufWriter::new(file), 10);
            let fail = |e: image::ImageError| io(std::io::Error::other(e));
            encoder.set_repeat(Repeat::Infinite).map_err(fail)?;
            for f in &self.frames {
                let rgba: Vec<u8> = f
                    .data
                    .chunks_exact(3)
                    .flat_map(|p| [p[0], p[1], p[2], 255])
                    .collect();
                let image = RgbaImage::from_raw(f.width, f.height, rgba).ok_or_else(|| {
                    fail(image::ImageError::Limits(
                        image::error::LimitError::from_kind(
                            image::error::LimitErrorKind::DimensionError,
                        ),
                    ))
                })?;
                encoder
                    .encode_frame(GifFrame::from_parts(
                        image,
                        0,
                        0,
                        Delay::from_numer_denom_ms(delay_ms, 1),
                    ))
                    .map_err(fail)?;
            }
            Ok(())
        })
        .with_context(|| format!("writing {}", path.display()))
    }
}

pub fn write_summary(out: &Path, s: &Summary) -> Result<()> {
    let path = out.join("sequence.json");
    let text = serde_json::to_string_pretty(s)?;
    std::fs::write(&path, text + "\n").with_context(|| format!("writing {}", path.display()))
}

/// The columns of a sequence's figures in a table on stdout, after a first column `what`.
pub fn figures_head(what: &str, width: usize) -> String {
    format!(
        "{what:<width$} {:>7} {:>8} {:>11} {:>11} {:>8} {:>8} {:>9} {:>9}",
        "truth", "RMSE", "instability", "truth noise", "excess", "flicker", "lag RMSE", "settled"
    )
}

/// One row of [`figures_head`]'s table.
pub fn figures_row(name: &str, width: usize, f: &SequenceFigures) -> String {
    let opt = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.4}"));
    format!(
        "{name:<width$} {:>7.4} {:>8.4} {:>11.4} {:>11.4} {:>8.4} {:>8.4} {:>9} {:>9}",
        f.truth_mean,
        f.rmse,
        f.instability,
        f.truth_noise,
        f.excess_instability,
        f.flicker,
        opt(f.rmse_recent),
        opt(f.rmse_settled)
    )
}

/// The sequence's figures as a table on stdout.
pub fn print_table(s: &Summary) {
    println!(
        "{} frames of {} at {} fps, {}×{}{}; truths {} rays per pixel, R = {} m",
        s.frames,
        s.scene,
        s.fps,
        s.width,
        s.height,
        if s.still { " (still)" } else { "" },
        s.spp,
        s.radius
    );
    println!("{}", figures_head("row", 30));
    for r in &s.rows {
        println!("{}", figures_row(&r.name, 30, &r.figures));
    }
}
