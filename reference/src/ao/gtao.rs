//! Ground-truth ambient occlusion (Jimenez, Wu, Pesce and Jarabo, "Practical Realtime
//! Strategies for Accurate Indirect Occlusion", SIGGRAPH 2016 course; the formulation of
//! Intel's XeGTAO).
//!
//! The hemisphere around the view vector v = normalize(−p) is cut into slices, planes through
//! v at screen angles φ (N_slices, rotated per pixel by the 4×4 tile pattern). In a slice, the
//! normal projects to n_p of length |n_p| at angle γ from v. Marching the depth buffer both
//! ways finds the horizons: on each side the largest elevation α of a sample within R, the
//! angle from that side's end of the tangent line (γ ± π/2 from v) towards n_p and on to v
//! ([`crate::ao::slice`]: its sine n·D / (|D| |n_p|), unfolded past n_p by the sign of D's
//! component along the tangent), lowering that side's horizon to h = γ ± (π/2 − α). A horizon
//! can pass n_p (α > π/2: a sample between n_p and v, under an overhang seen at a grazing
//! angle) but not v: h₂ ≥ 0 ≥ h₁, since the pixel is seen. XeGTAO keeps the largest cosine of
//! a sample's angle from v instead, h = ±acos(D̂·v): the same horizon for a sample in the
//! slice plane, but the samples are read at pixel centres, up to half a pixel off the slice,
//! and on a grazing plane the cosine form then sees the plane above itself, where the
//! elevation's sine, n·D = 0, is exact on planes. With h₁ ≤ h₂ the horizon angles, the
//! cosine-weighted visibility of the slice is integrated exactly:
//!
//!   â = |n_p| · ¼ Σ_{h ∈ {h₁, h₂}} (cos γ + 2 h sin γ − cos(2h − γ)),
//!
//! Averaged over φ, (1/π) ∫ â dφ is the cosine-weighted accessibility A_R (DESIGN's physical
//! truth, `--weight cosine --falloff none`) wherever the depth buffer holds the occluders. One
//! slice alone is not: with nothing above the tangent it gives |n_p|(cos γ + γ sin γ), which
//! averages to 1 over φ but ranges over [0.5, 1.4] on a tilted plane. XeGTAO divides the sum
//! of the slices by their number and relies on the denoiser to finish the average over φ;
//! here the sum is divided by the same slices' open value instead,
//!
//!   A = Σ_k â(φ_k) / Σ_k |n_p|(cos γ + γ sin γ)(φ_k),
//!
//! a ratio of two quadratures of the same φ integrals — consistent, exactly 1 on any open
//! surface with any number of slices, and no longer dependent on the blur accepting all 16
//! rotations of its window (it rejects neighbours across depth changes).
//!
//! With `per_slice = true` each slice is normalised by its own open value and the slices are
//! averaged,
//!
//!   A = (1/N) Σ_k â(φ_k) / (|n_p|(cos γ + γ sin γ))(φ_k),
//!
//! also exactly 1 on an open surface, and linear in the slices: the mean of N frames of one
//! slice each (the frame index turning the slice, [`crate::ao::frame_tile`]) is an N-slice
//! image, which the ratio of sums above is not (a mean of ratios is not a ratio of means;
//! docs/temporal.md measures the difference). Its per-slice ratio weighs a slice seen nearly
//! edge-on (|n_p| small) as much as any other.

use std::f32::consts::FRAC_PI_2;

use crate::ao::blur::{BLUR_KEYS, BlurSettings, blur};
use crate::ao::slice::{March, Slice, elevation_angle, slice_directions};
use crate::ao::{AoImage, Projection};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Settings of GTAO (table `[gtao]`; the keys are [`GtaoSettings::KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GtaoSettings {
    /// Radius R, metres (default 0.5).
    pub radius: f32,
    /// Slices per pixel (default 2).
    pub slices: u32,
    /// Steps per side of a slice (default 8).
    pub steps: u32,
    /// Apply the geometry-aware 4×4 blur (default true).
    pub blur: bool,
    /// Normalise each slice by its own open value and average them (default false: the
    /// slices' sum over their open sum).
    pub per_slice: bool,
    #[serde(flatten)]
    pub blur_settings: BlurSettings,
}

impl Settings for GtaoSettings {
    const TABLE: &'static str = "gtao";
    const KEYS: &'static [&'static [Key]] = &[
        &[
            Key::new("radius", "m", Range::Positive, "radius R"),
            Key::new(
                "slices",
                "",
                Range::Count { min: 1, max: 64 },
                "slices per pixel",
            ),
            Key::new(
                "steps",
                "",
                Range::Count { min: 1, max: 64 },
                "steps per side of a slice",
            ),
            Key::new("blur", "", Range::Flag, "apply the geometry-aware 4×4 blur"),
            Key::new(
                "per_slice",
                "",
                Range::Flag,
                "normalise each slice by its own open value and average them (linear in the \
                 slices, so that accumulated 1-slice frames make a many-slice image)",
            ),
        ],
        &BLUR_KEYS,
    ];
}

impl Default for GtaoSettings {
    fn default() -> Self {
        GtaoSettings {
            radius: 0.5,
            slices: 2,
            steps: 8,
            blur: true,
            per_slice: false,
            blur_settings: BlurSettings::default(),
        }
    }
}

/// GTAO before the blur (not clamped).
pub fn gtao_raw(g: &GBuffer, cam: &CameraMatrices, s: &GtaoSettings) -> AoImage {
    let proj = Projection::new(cam);
    let dirs = slice_directions(s.slices);
    AoImage::from_fn(g, |i, j, k| {
        let m = March::new(g, &proj, s.radius, s.steps, (i, j, k));
        let (mut visibility, mut open) = (0.0f32, 0.0f32);
        let (mut ratios, mut counted) = (0.0f32, 0u32);
        let slices = s.slices as usize;
        for &dir in &dirs[m.tile * slices..(m.tile + 1) * slices] {
            let Some(slice) = Slice::new(m.v, m.n, dir) else {
                continue;
            };
            // Horizons, as the largest elevation α of a sample above its side's end of the
            // tangent line; 0 (the tangent) when open. The key κ rises with α: keep the
            // largest key, take the angle once per side.
            let mut elevation = [0.0f32; 2];
            m.for_each_sample(g, &proj, slice.screen, |side, _, dv, r2| {
                elevation[side] = elevation[side].max(slice.elevation_key(m.n, side, dv, r2));
            });
            let (h0, h1) = horizons(&slice, elevation);
            let sin_g = slice.gamma.sin();
            let seen = slice.len * (slice.arc(h0, sin_g) + slice.arc(h1, sin_g));
            // The same slice with nothing above the tangent (h = γ ± π/2).
            let unoccluded = slice.open(sin_g);
            visibility += seen;
            open += unoccluded;
            ratios += if unoccluded > 0.0 {
                seen / unoccluded
            } else {
                1.0
            };
            counted += 1;
        }
        if s.per_slice {
            if counted > 0 {
                ratios / counted as f32
            } else {
                1.0
            }
        } else if open > 0.0 {
            visibility / open
        } else {
            1.0
        }
    })
}

/// The horizon angles (h₁ on side 1, h₂ on side 0, from v) of the sides' largest elevation
/// keys: the tangent line at γ ± π/2 lowered towards n_p, and past it, by α, never past v.
#[inline]
pub fn horizons(slice: &Slice, keys: [f32; 2]) -> (f32, f32) {
    let h0 = (slice.gamma - FRAC_PI_2 + elevation_angle(keys[1])).min(0.0);
    let h1 = (slice.gamma + FRAC_PI_2 - elevation_angle(keys[0])).max(0.0);
    (h0, h1)
}

/// GTAO, blurred (and clamped) when the settings ask for it, clamped to [0, 1] otherwise.
pub fn gtao(g: &GBuffer, cam: &CameraMatrices, s: &GtaoSettings) -> crate::Result<AoImage> {
    s.validate()?;
    let mut raw = gtao_raw(g, cam, s);
    Ok(if s.blur {
        blur(g, &raw, &s.blur_settings)
    } else {
        for v in &mut raw.value {
            *v = v.clamp(0.0, 1.0);
        }
        raw
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use std::f32::consts::PI;

    /// A horizon passes n_p, but not v: on the slice φ = 0 of a pixel on the view axis
    /// (v = +z, side 0 towards +x) with the normal at γ = π/3, a side-0 sample at h = π/6 (between
    /// v and n_p) lowers side 0's horizon to π/6; read from its sine alone it stopped at π/2,
    /// its mirror image about n_p. A sample on side 1's open half leaves h₁ at γ − π/2.
    #[test]
    fn a_horizon_passes_the_normal() {
        let n = Vec3::new((PI / 3.0).sin(), 0.0, (PI / 3.0).cos());
        let slice = Slice::new(Vec3::Z, n, (0.0, 1.0)).unwrap();
        let d = Vec3::new((PI / 6.0).sin(), 0.0, (PI / 6.0).cos()) * 0.3;
        let key = slice.elevation_key(n, 0, d, d.length_squared());
        let (h0, h1) = horizons(&slice, [key, 0.0]);
        assert!((h1 - PI / 6.0).abs() < 1e-5, "h₂ {h1}");
        assert!((h0 - (PI / 3.0 - PI / 2.0)).abs() < 1e-6, "h₁ {h0}");
        // Nothing seen: the whole hemisphere, h = γ ± π/2 (clamped at v on side 1: γ − π/2 < 0).
        let (h0, h1) = horizons(&slice, [0.0, 0.0]);
        assert!((h1 - (PI / 3.0 + PI / 2.0)).abs() < 1e-6 && h0 < 0.0);
        // A sample straight along v (α = γ + π/2 on side 0) closes side 0 at v, never beyond.
        let (_, h1) = horizons(&slice, [2.0, 0.0]);
        assert_eq!(h1, 0.0);
    }
}
