//! The parity harness every GPU pass is tested with.
//!
//! A pass's output (as a reference-crate `Image`) is compared with its CPU twin channel by
//! channel over the pixels covered in both (`A` > ½): coverage mismatches, then for each float
//! channel the largest, the mean and the 99.9th percentile of |actual − expected|, and for
//! each integer channel the number of differing pixels. The bounds live in one table
//! ([`tolerances`]), each with what sets it. On failure the expected, actual and difference
//! images are written to `target/tmp/parity/<test>-<adapter>/` and the message says where.
//! Every parity test also runs a mutation check: a deliberately wrong input must fail the same
//! tolerance ([`assert_mutation_caught`]).
#![allow(dead_code)]

pub mod tolerances;

use std::path::PathBuf;

use ssgi::gpu::{AdapterDescription, GpuContext};
use ssgi::reference::image::exr::write_exr;
use ssgi::reference::image::{Channel, Image, Samples};

pub use tolerances::Tolerance;

/// The GPU context, or a test failure saying how to get an adapter (never a silent skip).
pub fn gpu() -> GpuContext {
    match GpuContext::new() {
        Ok(ctx) => {
            eprintln!("adapter: {}", ctx.description);
            ctx
        }
        Err(e) => panic!("GPU parity tests need an adapter: {e}"),
    }
}

/// Errors of one float channel.
#[derive(Clone, Debug)]
pub struct ChannelError {
    pub name: String,
    pub max_abs: f64,
    pub mean_abs: f64,
    pub p999: f64,
    /// Largest |error| / (1 + |expected|): for bounds relative to the value's size.
    pub max_scaled: f64,
    /// Every compared pixel's scaled error, ascending (for counts above a threshold).
    pub scaled: Vec<f64>,
}

impl ChannelError {
    /// Pixels whose scaled error exceeds `threshold`.
    pub fn count_above(&self, threshold: f64) -> usize {
        self.scaled.len() - self.scaled.partition_point(|&e| e <= threshold)
    }
}

/// The scaled error above which the report counts a pixel as an outlier.
pub const OUTLIER: f64 = 1e-3;

/// The comparison of two images.
#[derive(Clone, Debug)]
pub struct Diff {
    pub pixels: usize,
    pub compared: usize,
    pub coverage_mismatch: usize,
    pub channels: Vec<ChannelError>,
    /// Integer channels: (name, pixels that differ among those compared).
    pub id_mismatch: Vec<(String, usize)>,
}

impl std::fmt::Display for Diff {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{} pixels, {} compared, {} coverage mismatches ({:.4} %)",
            self.pixels,
            self.compared,
            self.coverage_mismatch,
            100.0 * self.coverage_mismatch as f64 / self.pixels.max(1) as f64
        )?;
        for c in &self.channels {
            writeln!(
                f,
                "  {:<10} max {:.3e}  mean {:.3e}  p99.9 {:.3e}  max scaled {:.3e}  > {OUTLIER:.0e}: {}",
                c.name,
                c.max_abs,
                c.mean_abs,
                c.p999,
                c.max_scaled,
                c.count_above(OUTLIER)
            )?;
        }
        for (name, n) in &self.id_mismatch {
            writeln!(f, "  {name:<10} {n} pixels differ")?;
        }
        Ok(())
    }
}

fn coverage(img: &Image) -> Vec<bool> {
    img.coverage()
        .unwrap_or_else(|| panic!("parity images need a coverage channel `A`"))
}

/// Compare `actual` with `expected`, channel by channel. With `ids_agree` naming an integer
/// channel, float channels are compared only where that channel agrees too (a pixel where the
/// two sides saw different primitives has unrelated attributes; it is counted in
/// `id_mismatch` instead).
pub fn diff(expected: &Image, actual: &Image, ids_agree: Option<&str>) -> Diff {
    assert_eq!(
        (expected.width, expected.height),
        (actual.width, actual.height),
        "parity images differ in size"
    );
    let (ce, ca) = (coverage(expected), coverage(actual));
    let n = expected.pixel_count();
    let both: Vec<usize> = (0..n).filter(|&i| ce[i] && ca[i]).collect();
    let same_id = |i: usize| match ids_agree {
        None => true,
        Some(name) => match (
            expected.channel(name).map(|c| &c.samples),
            actual.channel(name).map(|c| &c.samples),
        ) {
            (Some(Samples::U32(e)), Some(Samples::U32(a))) => e[i] == a[i],
            _ => panic!("channel {name} must be a u32 channel of both images"),
        },
    };
    let attrs: Vec<usize> = both.iter().copied().filter(|&i| same_id(i)).collect();
    let mut d = Diff {
        pixels: n,
        compared: both.len(),
        coverage_mismatch: (0..n).filter(|&i| ce[i] != ca[i]).count(),
        channels: Vec::new(),
        id_mismatch: Vec::new(),
    };
    for ch in expected.channels.iter().filter(|c| c.name != "A") {
        let other = actual
            .channel(&ch.name)
            .unwrap_or_else(|| panic!("actual image lacks channel {}", ch.name));
        match (&ch.samples, &other.samples) {
            (Samples::F32(e), Samples::F32(a)) => {
                let mut errs: Vec<f64> = attrs
                    .iter()
                    .map(|&i| (a[i] as f64 - e[i] as f64).abs())
                    .collect();
                let mut scaled: Vec<f64> = attrs
                    .iter()
                    .map(|&i| (a[i] as f64 - e[i] as f64).abs() / (1.0 + (e[i] as f64).abs()))
                    .collect();
                scaled.sort_by(f64::total_cmp);
                let max_scaled = scaled.last().copied().unwrap_or(0.0);
                errs.sort_by(f64::total_cmp);
                let m = errs.len().max(1);
                d.channels.push(ChannelError {
                    name: ch.name.clone(),
                    max_abs: errs.last().copied().unwrap_or(0.0),
                    mean_abs: errs.iter().sum::<f64>() / m as f64,
                    p999: errs
                        .get(
                            ((errs.len() as f64 * 0.999) as usize)
                                .min(errs.len().saturating_sub(1)),
                        )
                        .copied()
                        .unwrap_or(0.0),
                    max_scaled,
                    scaled,
                });
            }
            (Samples::U32(e), Samples::U32(a)) => {
                d.id_mismatch.push((
                    ch.name.clone(),
                    both.iter().filter(|&&i| e[i] != a[i]).count(),
                ));
            }
            _ => panic!("channel {} has different sample types", ch.name),
        }
    }
    d
}

/// The difference image: |actual − expected| per float channel, mismatch flags for ids.
fn difference_image(expected: &Image, actual: &Image) -> Image {
    let mut img = Image::new(expected.width, expected.height);
    for ch in &expected.channels {
        let Some(other) = actual.channel(&ch.name) else {
            continue;
        };
        let data = match (&ch.samples, &other.samples) {
            (Samples::F32(e), Samples::F32(a)) => {
                e.iter().zip(a).map(|(e, a)| (a - e).abs()).collect()
            }
            (Samples::U32(e), Samples::U32(a)) => e
                .iter()
                .zip(a)
                .map(|(e, a)| if e == a { 0.0 } else { 1.0 })
                .collect(),
            _ => continue,
        };
        img.push(Channel::f32(&ch.name, data));
    }
    img
}

/// Where a failing test leaves its images.
fn failure_dir(test: &str, adapter: &AdapterDescription) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("parity")
        .join(format!("{test}-{}", adapter.slug()))
}

/// Assert that `actual` matches `expected` within `tol`; on failure write the images.
pub fn assert_parity(
    test: &str,
    adapter: &AdapterDescription,
    expected: &Image,
    actual: &Image,
    tol: &Tolerance,
) {
    let d = diff(expected, actual, tol.ids_agree);
    eprintln!("{test} on {adapter}:\n{d}");
    if let Err(why) = tol.check(&d) {
        let dir = failure_dir(test, adapter);
        let _ = std::fs::create_dir_all(&dir);
        let written = [
            ("expected.exr", expected.clone()),
            ("actual.exr", actual.clone()),
            ("difference.exr", difference_image(expected, actual)),
        ]
        .into_iter()
        .all(|(name, img)| write_exr(&dir.join(name), &img).is_ok());
        panic!(
            "{test}: parity with the CPU reference fails on {adapter} ({}): {why}\n{d}\n{} {}",
            tol.name,
            if written {
                "images written to"
            } else {
                "could not write images to"
            },
            dir.display()
        );
    }
}

/// Assert that a deliberately wrong `mutated` output fails `tol`: the test can fail.
pub fn assert_mutation_caught(what: &str, expected: &Image, mutated: &Image, tol: &Tolerance) {
    let d = diff(expected, mutated, tol.ids_agree);
    match tol.check(&d) {
        Ok(()) => panic!(
            "mutation `{what}` passes tolerance {}: the parity test cannot fail\n{d}",
            tol.name
        ),
        Err(why) => eprintln!("mutation `{what}` caught: {why}"),
    }
}
