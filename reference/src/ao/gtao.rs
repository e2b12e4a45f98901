//! Ground-truth ambient occlusion (Jimenez, Wu, Pesce and Jarabo, "Practical Realtime
//! Strategies for Accurate Indirect Occlusion", SIGGRAPH 2016 course; the formulation of
//! Intel's XeGTAO).
//!
//! The hemisphere around the view vector v = normalize(−p) is cut into slices, planes through
//! v at screen angles φ (N_slices, rotated per pixel by the 4×4 tile pattern). In a slice, the
//! normal projects to n_p of length |n_p| at angle γ from v. Marching the depth buffer both
//! ways finds the horizons: on each side the largest elevation α of a sample within R above
//! the tangent line (γ ± π/2 from v), sin α = n·D / (|D| |n_p|), lowering that side's horizon
//! to h = γ ± (π/2 − α). (XeGTAO keeps the largest cos(angle to v) instead; the two agree for
//! samples in the slice plane, but the samples are read at pixel centres, up to half a pixel
//! off the slice, and on a grazing plane the cosine form then sees the plane above itself —
//! the elevation form is exact on planes.) With h₁ ≤ γ ≤ h₂ the horizon angles, the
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

use std::f32::consts::{FRAC_PI_2, PI};

use glam::{Vec2, Vec3};

use crate::ao::blur::{BLUR_KEYS, BlurSettings, blur};
use crate::ao::{AoImage, Projection, rotation_pattern, tile_index};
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
            blur_settings: BlurSettings::default(),
        }
    }
}

/// GTAO before the blur (not clamped).
pub fn gtao_raw(g: &GBuffer, cam: &CameraMatrices, s: &GtaoSettings) -> AoImage {
    let proj = Projection::new(cam);
    let pattern = rotation_pattern();
    // (sin φ, cos φ) of every slice of every tile pattern, once per frame.
    let dirs: Vec<(f32, f32)> = (0..16)
        .flat_map(|r| {
            let offset = pattern[r][0];
            (0..s.slices).map(move |k| (PI * (k as f32 + offset) / s.slices as f32).sin_cos())
        })
        .collect();
    let r2_max = s.radius * s.radius;
    AoImage::from_fn(g, |i, j, k| {
        let (p, n) = (g.position[k], g.normal[k]);
        let rp = pattern[tile_index(i, j)];
        let r_px = s.radius * proj.pixels_per_metre(g.depth[k]);
        let v = (-p).normalize();
        let centre = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
        let step = (r_px - 1.0).max(0.0) / s.steps as f32;
        let (mut visibility, mut open) = (0.0f32, 0.0f32);
        let tile = tile_index(i, j);
        for &(sin, cos) in &dirs[tile * s.slices as usize..(tile + 1) * s.slices as usize] {
            let screen = Vec2::new(cos, -sin);
            // The slice plane through v and the view-space direction (cos φ, sin φ, 0).
            let dir = Vec3::new(cos, sin, 0.0);
            let ortho = dir - v * dir.dot(v);
            let axis = ortho.cross(v).normalize();
            let n_proj = n - axis * n.dot(axis);
            let len = n_proj.length();
            if len < 1e-6 {
                continue;
            }
            let sign = if ortho.dot(n_proj) < 0.0 { -1.0 } else { 1.0 };
            let cos_n = (n_proj.dot(v) / len).clamp(-1.0, 1.0);
            let gamma = sign * cos_n.acos();
            // Horizons, as the largest elevation α of a sample above the tangent line in the
            // slice (sin α = n·D / (|D| |n_p|) for D in the slice), per side; 0 when open.
            let mut elevation = [0.0f32; 2];
            if r_px > 1.0 {
                for t in 0..s.steps {
                    let offset = screen * (1.0 + (t as f32 + rp[1]) * step);
                    for (side, q) in [centre + offset, centre - offset].into_iter().enumerate() {
                        let Some(idx) = proj.pixel_index(q) else {
                            continue;
                        };
                        if !g.covered(idx) {
                            continue;
                        }
                        let dv = g.position[idx] - p;
                        let r2 = dv.length_squared();
                        if r2 >= r2_max || r2 == 0.0 {
                            continue;
                        }
                        // asin is monotonic: keep the largest sine, take asin once per side.
                        let e = (n.dot(dv) / (r2.sqrt() * len)).clamp(-1.0, 1.0);
                        elevation[side] = elevation[side].max(e);
                    }
                }
            }
            // Horizon angles from v: the tangent line at γ ± π/2, lowered towards n by α.
            let h0 = gamma - FRAC_PI_2 + elevation[1].asin();
            let h1 = gamma + FRAC_PI_2 - elevation[0].asin();
            let sin_g = gamma.sin();
            let arc0 = (cos_n + 2.0 * h0 * sin_g - (2.0 * h0 - gamma).cos()) * 0.25;
            let arc1 = (cos_n + 2.0 * h1 * sin_g - (2.0 * h1 - gamma).cos()) * 0.25;
            visibility += len * (arc0 + arc1);
            // The same slice with nothing above the tangent (h = γ ± π/2): |n_p|(cos γ + γ sin γ).
            open += len * (cos_n + gamma * sin_g);
        }
        if open > 0.0 { visibility / open } else { 1.0 }
    })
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
