//! Ground-truth ambient occlusion (Jimenez, Wu, Pesce and Jarabo, "Practical Realtime
//! Strategies for Accurate Indirect Occlusion", SIGGRAPH 2016 course; the formulation of
//! Intel's XeGTAO).
//!
//! The hemisphere around the view vector v = normalize(−p) is cut into slices, planes through
//! v at screen angles φ (N_slices, rotated per pixel by the 4×4 tile pattern). In a slice, the
//! normal projects to n_p of length |n_p| at angle γ from v. Marching the depth buffer both
//! ways finds the horizons: the largest cos(angle to v) of any sample within R, starting from
//! the tangent plane (cos(γ ± π/2)). With h₁ ≤ 0 ≤ h₂ the horizon angles, clamped to the
//! hemisphere of n_p, the cosine-weighted visibility of the slice is integrated exactly:
//!
//!   â = |n_p| · ¼ Σ_{h ∈ {h₁, h₂}} (cos γ + 2 h sin γ − cos(2h − γ)),
//!
//! and A = mean over slices. Averaged over φ this is the cosine-weighted accessibility A_R
//! (DESIGN's physical truth, `--weight cosine --falloff none`) wherever the depth buffer holds
//! the occluders; one slice alone is not (a tilted open plane gives |n_p|(cos γ + γ sin γ)),
//! which is why the raw value is not clamped before the 4×4 blur averages the 16 rotations.

use std::f32::consts::{FRAC_PI_2, PI};

use glam::{Vec2, Vec3};

use crate::ao::blur::{BlurSettings, blur};
use crate::ao::{AoImage, Projection, count, positive, rotation_pattern, tile_index};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::params::GtaoParams;

/// Settings of GTAO.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GtaoSettings {
    /// Radius R, metres (default 0.5).
    pub radius: f32,
    /// Slices per pixel (default 2).
    pub slices: u32,
    /// Steps per side of a slice (default 8).
    pub steps: u32,
    /// Apply the geometry-aware 4×4 blur (default true).
    pub blur: bool,
    pub blur_settings: BlurSettings,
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

impl GtaoSettings {
    pub fn validate(&self) -> crate::Result<()> {
        positive("gtao.radius", self.radius)?;
        count("gtao.slices", self.slices, 64)?;
        count("gtao.steps", self.steps, 64)
    }

    pub fn params(&self, cam: &CameraMatrices) -> GtaoParams {
        GtaoParams {
            projection: Projection::new(cam).to_array(),
            radius: self.radius,
            slices: self.slices,
            steps: self.steps,
            pad0: 0,
        }
    }
}

/// GTAO before the blur (not clamped: a single slice may exceed 1).
pub fn gtao_raw(g: &GBuffer, cam: &CameraMatrices, s: &GtaoSettings) -> AoImage {
    let proj = Projection::new(cam);
    let pattern = rotation_pattern();
    let r2_max = s.radius * s.radius;
    AoImage::from_fn(g, |i, j, k| {
        let (p, n) = (g.position[k], g.normal[k]);
        let rp = pattern[tile_index(i, j)];
        let r_px = s.radius * proj.pixels_per_metre(g.depth[k]);
        let v = (-p).normalize();
        let centre = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
        let step = (r_px - 1.0).max(0.0) / s.steps as f32;
        let mut visibility = 0.0f32;
        for slice in 0..s.slices {
            let phi = PI * (slice as f32 + rp[0]) / s.slices as f32;
            let (sin, cos) = phi.sin_cos();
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
            // Horizons start at the tangent plane: cos(γ + π/2) on side 0, cos(γ − π/2) on 1.
            let mut horizon = [(gamma + FRAC_PI_2).cos(), (gamma - FRAC_PI_2).cos()];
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
                        horizon[side] = horizon[side].max(dv.dot(v) / r2.sqrt());
                    }
                }
            }
            let h0 = -horizon[1].clamp(-1.0, 1.0).acos();
            let h1 = horizon[0].clamp(-1.0, 1.0).acos();
            let h0 = gamma + (h0 - gamma).clamp(-FRAC_PI_2, FRAC_PI_2);
            let h1 = gamma + (h1 - gamma).clamp(-FRAC_PI_2, FRAC_PI_2);
            let sin_g = gamma.sin();
            let arc0 = (cos_n + 2.0 * h0 * sin_g - (2.0 * h0 - gamma).cos()) * 0.25;
            let arc1 = (cos_n + 2.0 * h1 * sin_g - (2.0 * h1 - gamma).cos()) * 0.25;
            visibility += len * (arc0 + arc1);
        }
        visibility / s.slices as f32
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
