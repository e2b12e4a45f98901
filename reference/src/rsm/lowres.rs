//! RSM gathering at low resolution with interpolation: the speed-up of Dachsbacher and
//! Stamminger 2005 (section 4, "screen-space interpolation").
//!
//! Indirect irradiance varies slowly over smooth surfaces, so it is gathered
//! ([`crate::rsm::gather_at`]) only at a coarse grid of samples, one per `factor × factor`
//! block (the block's centre pixel, (i f + ⌊f/2⌋, j f + ⌊f/2⌋), clamped to the image). A
//! full-resolution pixel at x takes its four surrounding samples (index ⌊(x − ⌊f/2⌋) / f⌋,
//! clamped at the borders) with the weight of its distance from them, measured between the
//! samples' actual pixels ([`bracket`]), and checks each for suitability:
//!
//!   suitable(s) ⇔ s covered, |n · (p_s − p)| ≤ τ_p · z, n_s · n ≥ τ_n
//!
//! (view-space positions and normals, z the pixel's linear depth): the sample lies on the
//! pixel's plane, within a fraction of the depth, and faces the same way. If all four are suitable
//! the irradiance is their bilinear blend, E = Σ w_s E_s; otherwise, at a discontinuity, the
//! pixel is gathered at full resolution. The radiance is ρ/π E with the pixel's own albedo
//! (irradiance, not radiance, is interpolated, so texture detail survives). The paper keeps
//! the pixels that fail for a second pass; we follow it, and count them.

use glam::Vec3;

use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::image::ColorImage;
use crate::rsm::occlusion::Occlusion;
use crate::rsm::{RsmSettings, RsmView, gather_at, gather_pattern};
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Settings of the low-resolution gather (table `[rsm]`; the keys are
/// [`LowResSettings::KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LowResSettings {
    /// Side of the block one sample stands for, pixels (default 4; 1 gathers every pixel).
    pub factor: u32,
    /// τ_p: largest distance of the sample from the pixel's tangent plane, as a fraction of the
    /// pixel's depth (default 0.02).
    pub position_threshold: f32,
    /// τ_n: smallest cosine between the sample's and the pixel's normals (default 0.9).
    pub normal_threshold: f32,
}

impl Default for LowResSettings {
    fn default() -> Self {
        LowResSettings {
            factor: 4,
            position_threshold: 0.02,
            normal_threshold: 0.9,
        }
    }
}

impl Settings for LowResSettings {
    const TABLE: &'static str = "rsm";
    const KEYS: &'static [&'static [Key]] = &[&[
        Key::new(
            "factor",
            "px",
            Range::Count { min: 1, max: 64 },
            "side of the block one low-resolution sample stands for",
        ),
        Key::new(
            "position_threshold",
            "",
            Range::Positive,
            "τ_p: largest distance from the pixel's tangent plane, as a fraction of its depth",
        ),
        Key::new(
            "normal_threshold",
            "",
            Range::Cosine,
            "τ_n: smallest cosine between the sample's and the pixel's normals",
        ),
    ]];
}

impl LowResSettings {
    /// Side of the sample grid for an image of `width × height`.
    pub fn grid(&self, width: u32, height: u32) -> (u32, u32) {
        (width.div_ceil(self.factor), height.div_ceil(self.factor))
    }
}

/// The pixel column (or row) of grid sample i along a side of `side` pixels: the block's
/// centre i f + ⌊f/2⌋, clamped to the image (the last, partial block's sample lies at the
/// image's edge).
pub fn sample_coord(l: &LowResSettings, i: u32, side: u32) -> u32 {
    (i * l.factor + l.factor / 2).min(side - 1)
}

/// The pixel sample (i, j) of the grid stands for.
pub fn sample_pixel(l: &LowResSettings, g: &GBuffer, i: u32, j: u32) -> usize {
    let x = sample_coord(l, i, g.width);
    let y = sample_coord(l, j, g.height);
    (y * g.width + x) as usize
}

/// The two samples bracketing pixel column (or row) `x` of a side of `side` pixels, and the
/// weight of the second: t = (x − c₀)/(c₁ − c₀) between the samples' actual (clamped) pixels
/// c₀ and c₁ ([`sample_coord`]), so that in the last, partial block the weight follows the
/// clamped sample, not where it would lie unclamped. Inside the image's interior c₁ − c₀ = f.
pub fn bracket(l: &LowResSettings, x: u32, samples: u32, side: u32) -> (u32, u32, f32) {
    let half = l.factor / 2;
    if x < half {
        return (0, 0, 0.0);
    }
    let i0 = (x - half) / l.factor;
    if i0 + 1 >= samples {
        return (samples - 1, samples - 1, 0.0);
    }
    let (c0, c1) = (sample_coord(l, i0, side), sample_coord(l, i0 + 1, side));
    (i0, i0 + 1, (x - c0) as f32 / (c1 - c0) as f32)
}

/// The sample grid's gathered irradiance (zero where the sample pixel is uncovered).
pub fn gather_samples(
    g: &GBuffer,
    cam: &CameraMatrices,
    views: &[RsmView],
    s: &RsmSettings,
    l: &LowResSettings,
) -> Vec<Vec3> {
    use rayon::prelude::*;
    let pattern = gather_pattern(s);
    let occlusion = Occlusion::new(g, cam, s.occlusion_steps);
    let (lw, lh) = l.grid(g.width, g.height);
    (0..lw * lh)
        .into_par_iter()
        .map(|k| {
            let p = sample_pixel(l, g, k % lw, k / lw);
            if !g.covered(p) {
                return Vec3::ZERO;
            }
            let x = cam.to_world_point(g.position[p]);
            let n = cam.to_world_dir(g.normal[p]).normalize();
            gather_at(x, n, views, &pattern, s, occlusion.as_ref())
        })
        .collect()
}

/// Indirect radiance gathered at low resolution and interpolated, refined at full resolution
/// at discontinuities; also returns how many pixels were refined.
pub fn gather_interpolated(
    g: &GBuffer,
    cam: &CameraMatrices,
    views: &[RsmView],
    s: &RsmSettings,
    l: &LowResSettings,
) -> (ColorImage, usize) {
    let samples = gather_samples(g, cam, views, s, l);
    let pattern = gather_pattern(s);
    let occlusion = Occlusion::new(g, cam, s.occlusion_steps);
    let (lw, lh) = l.grid(g.width, g.height);
    let refined = std::sync::atomic::AtomicUsize::new(0);
    let image = ColorImage::from_fn(g, |x, y, k| {
        let (i0, i1, tx) = bracket(l, x, lw, g.width);
        let (j0, j1, ty) = bracket(l, y, lh, g.height);
        let (p, n) = (g.position[k], g.normal[k]);
        let reach = l.position_threshold * g.depth[k];
        let mut e = Vec3::ZERO;
        let mut all = true;
        for (i, j, w) in [
            (i0, j0, (1.0 - tx) * (1.0 - ty)),
            (i1, j0, tx * (1.0 - ty)),
            (i0, j1, (1.0 - tx) * ty),
            (i1, j1, tx * ty),
        ] {
            let q = sample_pixel(l, g, i, j);
            let off_plane = n.dot(g.position[q] - p).abs();
            if !g.covered(q) || off_plane > reach || g.normal[q].dot(n) < l.normal_threshold {
                all = false;
                break;
            }
            e += samples[(j * lw + i) as usize] * w;
        }
        if !all {
            refined.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let xw = cam.to_world_point(p);
            let nw = cam.to_world_dir(n).normalize();
            e = gather_at(xw, nw, views, &pattern, s, occlusion.as_ref());
        }
        g.albedo[k] * std::f32::consts::FRAC_1_PI * e
    });
    (image, refined.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Interpolating f(x) = x from the samples' pixels gives x back at every pixel between the
    /// first and the last sample, also in the last, partial block of a side that is not a
    /// multiple of the factor (there the old weight, frac of the unclamped position, was off).
    #[test]
    fn bracket_weights_reproduce_a_linear_function() {
        for (side, factor) in [(30u32, 4u32), (250, 8), (33, 5), (64, 4), (7, 3)] {
            let l = LowResSettings {
                factor,
                ..Default::default()
            };
            let samples = side.div_ceil(factor);
            let first = sample_coord(&l, 0, side);
            let last = sample_coord(&l, samples - 1, side);
            for x in first..=last {
                let (i0, i1, t) = bracket(&l, x, samples, side);
                let (c0, c1) = (sample_coord(&l, i0, side), sample_coord(&l, i1, side));
                let f = c0 as f32 * (1.0 - t) + c1 as f32 * t;
                assert!(
                    (f - x as f32).abs() < 1e-4,
                    "side {side} f {factor} x {x}: {f}"
                );
                assert!((0.0..=1.0).contains(&t));
            }
        }
    }
}
