//! Horizon-based ambient occlusion (Bavoil, Sainz and Dimitrov, "Image-Space Horizon-Based
//! Ambient Occlusion", SIGGRAPH 2008 talk; Bavoil and Sainz, ShaderX7, 2009).
//!
//! The depth buffer is a height field seen from the camera. Around p, N_d screen-space
//! directions θ (rotated per pixel by the 4×4 tile pattern) are marched in N_s steps out to
//! the radius R projected to pixels. Each sample S, D = S − p with |D| < R, has an elevation α
//! above p's tangent plane, sin α = n·D / |D|. Walking outwards, whenever a sample rises above
//! the running horizon (which starts at the angle bias) it adds the attenuated rise:
//!
//!   AO(θ) = Σ W(r_i) (sin α_i − sin α_{i−1}),   W(r) = 1 − r²/R²,   α_0 = bias,
//!
//! and A = 1 − (1/N_d) Σ_θ AO(θ), the discrete form of A = 1 − (1/2π) ∫_θ ∫_0^α W cos α' dα' dθ:
//! an integral over solid angle with quadratic falloff, so the matched truth is
//! `--weight uniform --falloff quadratic`.
//!
//! The paper measures both the horizon h and the tangent t from the view plane and integrates
//! from t to h (sin h − sin t); here elevations are measured from the tangent plane instead
//! (as NVIDIA's later HBAO+ does), which keeps an open plane exact where the paper's form is
//! not: the samples are read at pixel centres, up to half a pixel off the marched line, so on
//! a surface seen at a grazing angle their view-plane elevation differs from the tangent's
//! along θ and a plane would occlude itself. Here a plane gives n·D = 0: A = 1.
//!
//! It is not the hemisphere integral in a rotated frame, though. The directions θ are evenly
//! spaced on the screen, and the slices they cut through the hemisphere are the planes
//! through the view vector, not planes through n; the sum over θ is the integral over solid
//! angle only where n faces the camera; on a tilted surface the estimate depends on the
//! view. Measured
//! (`tests/ao_sanity.rs`, `hbao_bias_on_a_tilted_floor_depends_on_the_view`; corner scene,
//! floor 0.1–0.2 m from the wall, R = 0.5 m, 16 directions × 12 steps, no angle bias, no
//! blur): against the matched truth the bias is +0.016, +0.042 and +0.046 with the floor
//! tilted 76°, 63° and 44° from the view — a view-dependent error of up to 0.03 in
//! accessibility, on top of what the angle bias and the missed horizons add.

use std::f32::consts::{FRAC_PI_2, TAU};

use glam::Vec2;

use crate::ao::blur::{BLUR_KEYS, BlurSettings, blur};
use crate::ao::{AoImage, Projection, rotation_pattern};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Settings of HBAO (table `[hbao]`; the keys are [`HbaoSettings::KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HbaoSettings {
    /// Radius R, metres (default 0.5).
    pub radius: f32,
    /// Directions N_d per pixel (default 8).
    pub directions: u32,
    /// Steps N_s per direction (default 6).
    pub steps: u32,
    /// Angle bias: the elevation above the tangent plane below which nothing occludes,
    /// radians (default 0.2).
    pub angle_bias: f32,
    /// Use the attenuation W(r) = 1 − r²/R² (default true; false: W = 1).
    pub attenuation: bool,
    /// Apply the geometry-aware 4×4 blur (default true).
    pub blur: bool,
    #[serde(flatten)]
    pub blur_settings: BlurSettings,
}

impl Settings for HbaoSettings {
    const TABLE: &'static str = "hbao";
    const KEYS: &'static [&'static [Key]] = &[
        &[
            Key::new("radius", "m", Range::Positive, "radius R"),
            Key::new(
                "directions",
                "",
                Range::Count { min: 1, max: 64 },
                "directions N_d per pixel",
            ),
            Key::new(
                "steps",
                "",
                Range::Count { min: 1, max: 64 },
                "steps N_s per direction",
            ),
            Key::new(
                "angle_bias",
                "rad",
                Range::Below {
                    hi: FRAC_PI_2,
                    text: "[0, π/2) radians",
                },
                "elevation above the tangent plane below which nothing occludes",
            )
            .tuned(0.0, 0.6),
            Key::new(
                "attenuation",
                "",
                Range::Flag,
                "weight by W(r) = 1 − r²/R² (false: W = 1)",
            ),
            Key::new("blur", "", Range::Flag, "apply the geometry-aware 4×4 blur"),
        ],
        &BLUR_KEYS,
    ];
}

impl Default for HbaoSettings {
    fn default() -> Self {
        HbaoSettings {
            radius: 0.5,
            directions: 8,
            steps: 6,
            angle_bias: 0.2,
            attenuation: true,
            blur: true,
            blur_settings: BlurSettings::default(),
        }
    }
}

/// HBAO before the blur.
pub fn hbao_raw(g: &GBuffer, cam: &CameraMatrices, s: &HbaoSettings) -> AoImage {
    let proj = Projection::new(cam);
    let pattern = rotation_pattern();
    // (sin θ, cos θ) of every direction of every tile pattern, once per frame (the shader
    // evaluates the same expression per pixel).
    let dirs: Vec<(f32, f32)> = (0..16)
        .flat_map(|r| {
            let offset = pattern[r][0];
            (0..s.directions)
                .map(move |d| (TAU * (d as f32 + offset) / s.directions as f32).sin_cos())
        })
        .collect();
    let r2_max = s.radius * s.radius;
    AoImage::from_fn(g, |i, j, k| {
        let (p, n) = (g.position[k], g.normal[k]);
        let rp = pattern[proj.tile(i, j)];
        // The radius in pixels; below one pixel there is nothing to march over.
        let r_px = s.radius * proj.pixels_per_metre(g.depth[k]);
        if r_px <= 1.0 {
            return 1.0;
        }
        let centre = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
        let step = (r_px - 1.0) / s.steps as f32;
        let mut occlusion = 0.0f32;
        let tile = proj.tile(i, j);
        for &(sin, cos) in &dirs[tile * s.directions as usize..(tile + 1) * s.directions as usize] {
            // Screen y points down, view y up.
            let screen = Vec2::new(cos, -sin);
            let mut sin_horizon = s.angle_bias.sin();
            let mut ao = 0.0f32;
            for t in 0..s.steps {
                let q = centre + screen * (1.0 + (t as f32 + rp[1]) * step);
                let Some(idx) = proj.pixel_index(q) else {
                    break;
                };
                if !g.covered(idx) {
                    continue;
                }
                let dv = g.position[idx] - p;
                let r2 = dv.length_squared();
                if r2 >= r2_max || r2 == 0.0 {
                    continue;
                }
                let sin_h = n.dot(dv) / r2.sqrt();
                if sin_h > sin_horizon {
                    let w = if s.attenuation {
                        1.0 - r2 / r2_max
                    } else {
                        1.0
                    };
                    ao += w * (sin_h - sin_horizon);
                    sin_horizon = sin_h;
                }
            }
            occlusion += ao;
        }
        (1.0 - occlusion / s.directions as f32).max(0.0)
    })
}

/// HBAO, blurred when the settings ask for it.
pub fn hbao(g: &GBuffer, cam: &CameraMatrices, s: &HbaoSettings) -> crate::Result<AoImage> {
    s.validate()?;
    let raw = hbao_raw(g, cam, s);
    Ok(if s.blur {
        blur(g, &raw, &s.blur_settings)
    } else {
        raw
    })
}
