//! Near-field ambient occlusion from per-pixel spheres (Shanmugam and Arikan, "Hardware
//! Accelerated Ambient Occlusion Techniques on GPUs", I3D 2007; their near-field pass).
//!
//! Every pixel q of the depth buffer stands for a sphere at its surface point P_q whose cross
//! section is the pixel's footprint there: a pixel at depth z is s(z) = 1 / pixels_per_metre(z)
//! metres wide, so the sphere's radius is r_q = s(z_q) / √π. A sphere of radius r whose centre
//! lies at distance d above the receiver's tangent plane blocks the cosine-weighted fraction
//!
//!   (1/π) ∫_cap cos θ dω = (r/d)² cos θ_c        (exact for a sphere wholly above the plane)
//!
//! of its hemisphere, θ_c the angle between the normal and the direction to the centre. The
//! receiver p sums that over the pixels whose points lie within R, and its accessibility is
//!
//!   A = clamp(1 − Σ_q min(r_q²/d_q², 1) · cos θ_q, 0, 1),   d_q = |P_q − P_p| < R, n · (P_q − P_p) > b.
//!
//! The sum runs over every pixel of the screen-space square that R spans at p's depth
//! (m = ⌊R · pixels_per_metre(z_p)⌋ pixels each way); it is estimated from N pixels of that
//! square drawn by the pixel hash, each standing for (2m + 1)² / N of them. Integer offsets
//! keep the CPU and the GPU on the same pixels.
//!
//! What it approximates: the physical accessibility within R, with two of the paper's own
//! simplifications: spheres do not shadow each other (where several lie along one direction
//! their blocked fractions add up, so creases come out too dark), and a sphere's cross section
//! faces the receiver whatever the surface's orientation (a wall seen edge-on from the camera
//! blocks as much as one seen face-on). A sphere counts only where its centre lies more than a
//! bias b above the receiver's tangent plane: on an open plane every centre lies in that plane,
//! where the G-buffer's rounding leaves n · v a few ulps from 0, and the window's weight of
//! thousands of pixels per sample would turn those into visible noise. Then A = 1 exactly.
//!
//! Departures from the paper: its far field (occluders approximated by spheres on the CPU,
//! outside the depth buffer) is not built; it sums every pixel of a screen-space window where
//! this samples the window; the geometry-aware 4×4 blur follows, as for SSAO.

use crate::ao::blur::{BLUR_KEYS, BlurSettings, blur};
use crate::ao::{AoImage, Projection};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::hash::pcg4d;
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Largest accepted sample count.
pub const MAX_SAMPLES: u32 = 256;

/// The hash's seed for the samples' pixels ("sph1").
pub const SEED: u32 = 0x7370_6831;

/// Settings of the sphere occluders (table `[spheres]`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SpheresSettings {
    /// Occlusion radius R, metres: spheres whose centres lie further away do not count
    /// (default 0.5).
    pub radius: f32,
    /// Pixels of the window sampled per pixel (default 16).
    pub samples: u32,
    /// Bias b, metres: how far above the receiver's tangent plane a sphere's centre must lie
    /// to count (default 0.005).
    pub bias: f32,
    /// Apply the geometry-aware 4×4 blur (default true).
    pub blur: bool,
    #[serde(flatten)]
    pub blur_settings: BlurSettings,
}

impl Default for SpheresSettings {
    fn default() -> Self {
        SpheresSettings {
            radius: 0.5,
            samples: 16,
            bias: 0.005,
            blur: true,
            blur_settings: BlurSettings::default(),
        }
    }
}

impl Settings for SpheresSettings {
    const TABLE: &'static str = "spheres";
    const KEYS: &'static [&'static [Key]] = &[
        &[
            Key::new(
                "radius",
                "m",
                Range::Positive,
                "occlusion radius R: spheres further away do not count",
            ),
            Key::new(
                "samples",
                "",
                Range::Count {
                    min: 1,
                    max: MAX_SAMPLES,
                },
                "pixels of the screen-space window sampled per pixel",
            ),
            Key::new(
                "bias",
                "m",
                Range::NonNegative,
                "how far above the tangent plane a sphere's centre must lie to count",
            )
            .tuned(0.0, 0.05),
            Key::new("blur", "", Range::Flag, "apply the geometry-aware 4×4 blur"),
        ],
        &BLUR_KEYS,
    ];
}

/// The window's half side at depth `z`, whole pixels: m = ⌊K / z⌋, K = R · p11 · H / 2 (so that
/// R · pixels_per_metre(z) = K / z). The quotient is then corrected to the largest m with
/// m z ≤ K, a product, which every adapter rounds as the CPU does (WGSL allows its division
/// 2.5 ulp): a pixel at an integer boundary gets the same window on both.
#[inline]
pub fn half_side(proj: &Projection, radius: f32, z: f32) -> i32 {
    let k = radius * proj.p11 * proj.height * 0.5;
    let mut m = (k / z).floor() as i32;
    if (m + 1) as f32 * z <= k {
        m += 1;
    } else if m as f32 * z > k {
        m -= 1;
    }
    m.max(0)
}

/// Sample k's offset, pixels, in a window of half side m, in frame f of a sequence: two hash
/// words of (i, j, k, SEED + f) reduced modulo the side 2m + 1, then centred.
#[inline]
pub fn offset(i: u32, j: u32, k: u32, m: i32, frame: u32) -> (i32, i32) {
    let h = pcg4d([i, j, k, SEED.wrapping_add(frame)]);
    let side = (2 * m + 1) as u32;
    ((h[0] % side) as i32 - m, (h[1] % side) as i32 - m)
}

/// The occlusion sphere q (centre `c`, at depth `zq`) casts on the receiver at `p` with normal
/// `n`: min(r²/d², 1) · cos θ for d < R and a centre more than `bias` above the tangent plane,
/// else 0.
#[inline]
pub fn blocked(
    proj: &Projection,
    (p, n): (glam::Vec3, glam::Vec3),
    c: glam::Vec3,
    zq: f32,
    s: &SpheresSettings,
) -> f32 {
    let v = c - p;
    let d2 = v.dot(v);
    let height = n.dot(v);
    if d2 >= s.radius * s.radius || height <= s.bias {
        return 0.0;
    }
    // r² = s² / π, s the pixel's footprint at zq.
    let foot = 1.0 / proj.pixels_per_metre(zq);
    let r2 = foot * foot / std::f32::consts::PI;
    (r2 / d2).min(1.0) * (height / d2.sqrt())
}

/// The spheres' accessibility before the blur.
pub fn spheres_raw(g: &GBuffer, cam: &CameraMatrices, s: &SpheresSettings) -> AoImage {
    let proj = Projection::new(cam);
    let (w, h) = (g.width as i32, g.height as i32);
    AoImage::from_fn(g, |i, j, k| {
        let (p, n, zp) = (g.position[k], g.normal[k], g.depth[k]);
        let m = half_side(&proj, s.radius, zp);
        let mut sum = 0.0f32;
        for sample in 0..s.samples {
            let (dx, dy) = offset(i, j, sample, m, proj.frame);
            let (x, y) = (i as i32 + dx, j as i32 + dy);
            if x < 0 || y < 0 || x >= w || y >= h {
                continue;
            }
            let q = (y * w + x) as usize;
            if q == k || !g.covered(q) {
                continue;
            }
            sum += blocked(&proj, (p, n), g.position[q], g.depth[q], s);
        }
        // Each sample stands for (2m + 1)² / N pixels of the window.
        let side = (2 * m + 1) as f32;
        (1.0 - sum * (side * side / s.samples as f32)).clamp(0.0, 1.0)
    })
}

/// The spheres' accessibility, blurred when the settings ask for it.
pub fn spheres(g: &GBuffer, cam: &CameraMatrices, s: &SpheresSettings) -> crate::Result<AoImage> {
    s.validate()?;
    let raw = spheres_raw(g, cam, s);
    Ok(if s.blur {
        blur(g, &raw, &s.blur_settings)
    } else {
        raw
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// The exact cosine-weighted fraction of a sphere above the plane: a sphere of radius r at
    /// distance d straight above blocks (r/d)², one on the horizon nothing, and one at 60°
    /// from the normal half as much as straight above.
    #[test]
    fn a_sphere_blocks_its_projected_cap() {
        let cam = crate::scene::Scene::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/plane.toml"),
        )
        .unwrap()
        .matrices()
        .unwrap();
        let proj = Projection::new(&cam);
        let (p, n) = (Vec3::new(0.0, 0.0, -2.0), Vec3::Y);
        let zq = 2.0;
        let foot = 1.0 / proj.pixels_per_metre(zq);
        let r2 = foot * foot / std::f32::consts::PI;
        let s = SpheresSettings::default();
        let above = blocked(&proj, (p, n), p + Vec3::Y * 0.1, zq, &s);
        assert!((above - r2 / 0.01).abs() < 1e-6 * above, "{above}");
        assert_eq!(blocked(&proj, (p, n), p + Vec3::X * 0.1, zq, &s), 0.0);
        let tilted = blocked(&proj, (p, n), p + Vec3::new(0.0866, 0.05, 0.0), zq, &s);
        assert!((tilted / above - 0.5).abs() < 1e-3, "{tilted} vs {above}");
        assert_eq!(
            blocked(&proj, (p, n), p + Vec3::Y * 0.6, zq, &s),
            0.0,
            "beyond R"
        );
        // Within the bias above the plane: not counted.
        assert_eq!(
            blocked(&proj, (p, n), p + Vec3::new(0.1, 0.004, 0.0), zq, &s),
            0.0
        );
    }

    #[test]
    fn offsets_stay_in_the_window() {
        for m in [0, 1, 7, 40] {
            for k in 0..64 {
                let (dx, dy) = offset(3, 5, k, m, 0);
                assert!(dx.abs() <= m && dy.abs() <= m, "{m}: {dx} {dy}");
            }
        }
    }
}
