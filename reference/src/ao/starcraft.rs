//! StarCraft II's screen-space ambient occlusion (Filion and McNaughton, "StarCraft II: Effects
//! & Techniques", SIGGRAPH 2008 course "Advances in Real-Time Rendering"; the course notes
//! spell it Fillion).
//!
//! Around the view-space point p, N offsets v_k in the unit ball are reflected about a per-pixel
//! random plane (16 planes on a 4×4 tile, as SSAO's) and flipped into the normal's hemisphere
//! (v ↦ −v where v · n < 0), so that a flat surface never occludes itself. Each sample point
//! q_k = p + R v_k is projected into the depth buffer; its depth difference to the surface
//! stored there, Δ = z(q_k) − z_stored, says how far behind that surface it lies. The occlusion
//! function counts a sample that lies just behind a surface fully and lets the count fade as
//! the surface lies further in front of it, so that a distant foreground object casts no halo:
//!
//!   f(Δ) = 0                                 for Δ ≤ ε (in front, or within the bias),
//!   f(Δ) = clamp(1 − (Δ − ε) / F, 0, 1)      beyond,
//!
//!   A = 1 − (1/N) Σ_k f(Δ_k),
//!
//! ε the bias (plus a slope-scaled term, [`Projection::depth_slope`], as SSAO's) and F the fade
//! distance. The offsets' lengths are √u (u uniform): then the fraction of the samples along a
//! direction that lie beyond a first occluder at distance t is 1 − (t/R)², so that, before the
//! fade, A is the uniform-weight, quadratic-falloff accessibility, the truth the report matches
//! it with (as SSAO's).
//!
//! Departures from the chapter: it computes the AO at a quarter of the screen and upsamples;
//! this runs at full resolution. Its kernel radius and fade are artists' settings; here they
//! are metres. Its own blur is a two-pass bilateral filter; here the geometry-aware 4×4 blur
//! every AO technique shares.

use glam::Vec3;

use crate::ao::blur::{BLUR_KEYS, BlurSettings, blur};
use crate::ao::ssao::{rotations, sample_offset};
use crate::ao::{AoImage, Projection};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::hash::{pcg4d, unit_float};
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Largest accepted sample count.
pub const MAX_SAMPLES: u32 = 256;

/// The hash's seed for the kernel ("sc2k").
pub const SEED: u32 = 0x7363_326b;

/// Settings of StarCraft II's SSAO (table `[starcraft]`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct StarcraftSettings {
    /// Radius R of the sampling hemisphere, metres (default 0.5).
    pub radius: f32,
    /// Samples per pixel (default 16).
    pub samples: u32,
    /// Bias ε, metres: how far behind a surface a sample must lie to count (default 0.02).
    pub bias: f32,
    /// Fade distance F, metres: over how much further behind the count falls from 1 to 0
    /// (default 0.5).
    pub fade: f32,
    /// Apply the geometry-aware 4×4 blur (default true).
    pub blur: bool,
    #[serde(flatten)]
    pub blur_settings: BlurSettings,
}

impl Default for StarcraftSettings {
    fn default() -> Self {
        StarcraftSettings {
            radius: 0.5,
            samples: 16,
            bias: 0.02,
            fade: 0.5,
            blur: true,
            blur_settings: BlurSettings::default(),
        }
    }
}

impl Settings for StarcraftSettings {
    const TABLE: &'static str = "starcraft";
    const KEYS: &'static [&'static [Key]] = &[
        &[
            Key::new(
                "radius",
                "m",
                Range::Positive,
                "radius R of the sampling hemisphere",
            ),
            Key::new(
                "samples",
                "",
                Range::Count {
                    min: 1,
                    max: MAX_SAMPLES,
                },
                "samples per pixel",
            ),
            Key::new(
                "bias",
                "m",
                Range::NonNegative,
                "how far behind a surface a sample must lie to count",
            )
            .tuned(0.0, 0.1),
            Key::new(
                "fade",
                "m",
                Range::Positive,
                "depth difference over which a sample's count fades from 1 to 0",
            )
            .tuned(0.05, 2.0),
            Key::new("blur", "", Range::Flag, "apply the geometry-aware 4×4 blur"),
        ],
        &BLUR_KEYS,
    ];
}

/// The kernel: N points in the unit ball, a uniform direction (z = 2u − 1, φ = 2π v) at length
/// √w, each from the hash of its index.
pub fn kernel(s: &StarcraftSettings) -> Vec<Vec3> {
    (0..s.samples)
        .map(|k| {
            let h = pcg4d([k, 0, 0, SEED]);
            let z = 2.0 * unit_float(h[0]) - 1.0;
            let phi = std::f32::consts::TAU * unit_float(h[1]);
            let r = (1.0 - z * z).max(0.0).sqrt();
            let len = unit_float(h[2]).sqrt();
            Vec3::new(r * phi.cos() * len, r * phi.sin() * len, z * len)
        })
        .collect()
}

/// The occlusion function f(Δ).
#[inline]
pub fn occlusion(delta: f32, bias: f32, fade: f32) -> f32 {
    if delta <= bias {
        0.0
    } else {
        (1.0 - (delta - bias) / fade).clamp(0.0, 1.0)
    }
}

/// StarCraft II's SSAO before the blur.
pub fn starcraft_raw(g: &GBuffer, cam: &CameraMatrices, s: &StarcraftSettings) -> AoImage {
    let proj = Projection::new(cam);
    let kernel = kernel(s);
    let planes: Vec<Vec3> = rotations()
        .iter()
        .map(|v| Vec3::new(v[0], v[1], v[2]))
        .collect();
    AoImage::from_fn(g, |i, j, k| {
        let (p, n) = (g.position[k], g.normal[k]);
        let r = planes[proj.tile(i, j)];
        let bias = s.bias + proj.depth_slope(p, n);
        let mut occluded = 0.0f32;
        for &v0 in &kernel {
            let q = p + sample_offset(v0, r, n, true) * s.radius;
            if q.z >= 0.0 {
                continue;
            }
            if let Some(idx) = proj.pixel_index(proj.to_pixel(q))
                && g.covered(idx)
            {
                occluded += occlusion(-q.z - g.depth[idx], bias, s.fade);
            }
        }
        1.0 - occluded / s.samples as f32
    })
}

/// StarCraft II's SSAO, blurred when the settings ask for it.
pub fn starcraft(
    g: &GBuffer,
    cam: &CameraMatrices,
    s: &StarcraftSettings,
) -> crate::Result<AoImage> {
    s.validate()?;
    let raw = starcraft_raw(g, cam, s);
    Ok(if s.blur {
        blur(g, &raw, &s.blur_settings)
    } else {
        raw
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_occlusion_function_counts_near_occluders_and_fades_far_ones() {
        assert_eq!(occlusion(-0.3, 0.02, 0.5), 0.0, "in front of the surface");
        assert_eq!(occlusion(0.02, 0.02, 0.5), 0.0, "within the bias");
        assert!(
            (occlusion(0.0201, 0.02, 0.5) - 1.0).abs() < 1e-3,
            "just behind"
        );
        assert!(
            (occlusion(0.27, 0.02, 0.5) - 0.5).abs() < 1e-6,
            "half faded"
        );
        assert_eq!(
            occlusion(3.0, 0.02, 0.5),
            0.0,
            "far behind a foreground object"
        );
    }

    /// Lengths √u: the share of points beyond t is 1 − t², the quadratic falloff.
    #[test]
    fn the_kernel_fills_the_ball_with_a_quadratic_falloff() {
        let s = StarcraftSettings {
            samples: 256,
            ..Default::default()
        };
        let k = kernel(&s);
        assert!(k.iter().all(|v| v.length() <= 1.0 + 1e-6));
        for t in [0.25f32, 0.5, 0.75] {
            let beyond = k.iter().filter(|v| v.length() > t).count() as f32 / 256.0;
            assert!((beyond - (1.0 - t * t)).abs() < 0.07, "{t}: {beyond}");
        }
    }
}
