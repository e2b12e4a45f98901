//! Crytek's screen-space ambient occlusion (Mittring, "Finding Next Gen — CryEngine 2",
//! SIGGRAPH 2007 course; Kajalin, "Screen Space Ambient Occlusion", ShaderX7, 2009), and the
//! common normal-oriented hemisphere variant.
//!
//! Around the view-space point p, N kernel points s_k fill the unit ball, denser near the
//! centre (their density is the distance attenuation). Each is reflected about a per-pixel
//! random plane (16 orientations on a 4×4 tile, so banding becomes noise the blur removes),
//! scaled by the radius R and projected into the depth buffer. A sample q is occluded when the
//! stored surface is in front of it by more than a bias b, and — with the range check — when
//! that surface is within R of p's depth (distant occluders cause no halo):
//!
//!   occluded(q) = z_stored(q) < z_q − b − β  ∧  |z_stored(q) − z_p| < R.
//!
//! β is a slope-scaled bias ([`Projection::depth_slope`]): the depth buffer is read at the
//! centre of q's pixel, up to half a pixel from q, and on a surface seen at a grazing angle
//! that half pixel is a large change of depth; without β a plane occludes itself there.
//!
//! The sphere variant's kernel is symmetric (s and −s), so on an open plane exactly half its
//! samples lie below the surface; accessibility is A = min(1, 2 · unoccluded / N), 1 on a plane.
//! The hemisphere variant flips samples into the hemisphere of the normal: A = unoccluded / N.
//!
//! What it approximates: the fraction of a ball around p that is empty, a volumetric
//! obscurance; its kernel density makes near occluders weigh more. The report compares it with
//! the physical truth and with the uniform-weight, quadratic-falloff truth, the closest
//! hemisphere integral to what it measures.

use glam::Vec3;

use crate::ao::blur::{BlurSettings, blur};
use crate::ao::{AoImage, Projection, count, positive, tile_index};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::hash::{pcg4d, unit_float};
use crate::params::SsaoParams;

/// Largest accepted sample count.
pub const MAX_SAMPLES: u32 = 256;

/// Settings of SSAO.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SsaoSettings {
    /// Radius R of the sampling sphere, metres (default 0.5).
    pub radius: f32,
    /// Samples per pixel, even (default 16).
    pub samples: u32,
    /// Ignore occluders more than R in front of the point (default true).
    pub range_check: bool,
    /// Depth bias b, metres: how far in front of a sample the stored surface must be to
    /// occlude it (default 0.02).
    pub bias: f32,
    /// Sample the normal-oriented hemisphere instead of the sphere (default false).
    pub hemisphere: bool,
    /// Apply the geometry-aware 4×4 blur (default true).
    pub blur: bool,
    pub blur_settings: BlurSettings,
}

impl Default for SsaoSettings {
    fn default() -> Self {
        SsaoSettings {
            radius: 0.5,
            samples: 16,
            range_check: true,
            bias: 0.02,
            hemisphere: false,
            blur: true,
            blur_settings: BlurSettings::default(),
        }
    }
}

impl SsaoSettings {
    pub fn validate(&self) -> crate::Result<()> {
        positive("ssao.radius", self.radius)?;
        count("ssao.samples", self.samples, MAX_SAMPLES)?;
        if !self.samples.is_multiple_of(2) {
            return Err(crate::Error::Setting {
                name: "ssao.samples".into(),
                message: format!(
                    "must be even (the kernel is symmetric), got {}",
                    self.samples
                ),
            });
        }
        if !(self.bias >= 0.0 && self.bias.is_finite()) {
            return Err(crate::Error::Setting {
                name: "ssao.bias".into(),
                message: format!("must be non-negative, got {}", self.bias),
            });
        }
        Ok(())
    }

    /// The GPU parameter block.
    pub fn params(&self, cam: &CameraMatrices) -> SsaoParams {
        SsaoParams {
            projection: Projection::new(cam).to_array(),
            radius: self.radius,
            bias: self.bias,
            samples: self.samples,
            flags: (self.hemisphere as u32) | ((self.range_check as u32) << 1),
        }
    }
}

/// The kernel: N/2 points in the unit ball with length 0.1 + 0.9 (k / (N/2))² (denser near
/// the centre), and their negations.
pub fn kernel(samples: u32) -> Vec<[f32; 4]> {
    let half = samples / 2;
    let mut k: Vec<[f32; 4]> = (0..half)
        .map(|i| {
            let h = pcg4d([i, 0, 0, 0x55a0]);
            // A uniform direction: z = 2u − 1, φ = 2π v.
            let z = 2.0 * unit_float(h[0]) - 1.0;
            let phi = std::f32::consts::TAU * unit_float(h[1]);
            let r = (1.0 - z * z).max(0.0).sqrt();
            let t = i as f32 / half as f32;
            let len = 0.1 + 0.9 * t * t;
            [r * phi.cos() * len, r * phi.sin() * len, z * len, 0.0]
        })
        .collect();
    let negated: Vec<[f32; 4]> = k.iter().map(|s| [-s[0], -s[1], -s[2], 0.0]).collect();
    k.extend(negated);
    k
}

/// The 16 reflection planes' unit normals, one per tile pattern.
pub fn rotations() -> Vec<[f32; 4]> {
    (0..16u32)
        .map(|i| {
            let h = pcg4d([i, 1, 0, 0x55a0]);
            let z = 2.0 * unit_float(h[0]) - 1.0;
            let phi = std::f32::consts::TAU * unit_float(h[1]);
            let r = (1.0 - z * z).max(0.0).sqrt();
            [r * phi.cos(), r * phi.sin(), z, 0.0]
        })
        .collect()
}

/// SSAO before the blur.
pub fn ssao_raw(g: &GBuffer, cam: &CameraMatrices, s: &SsaoSettings) -> AoImage {
    let proj = Projection::new(cam);
    let kernel: Vec<Vec3> = kernel(s.samples)
        .iter()
        .map(|v| Vec3::new(v[0], v[1], v[2]))
        .collect();
    let rotations: Vec<Vec3> = rotations()
        .iter()
        .map(|v| Vec3::new(v[0], v[1], v[2]))
        .collect();
    AoImage::from_fn(g, |i, j, k| {
        let (p, n, zp) = (g.position[k], g.normal[k], g.depth[k]);
        let r = rotations[tile_index(i, j)];
        let bias = s.bias + proj.depth_slope(p, n);
        let mut open = 0u32;
        for &s0 in &kernel {
            // Reflect about the plane with normal r: s − 2 (s·r) r.
            let mut v = s0 - r * (2.0 * s0.dot(r));
            if s.hemisphere && v.dot(n) < 0.0 {
                v = -v;
            }
            let q = p + v * s.radius;
            let occluded = q.z < 0.0
                && match proj.pixel_index(proj.to_pixel(q)) {
                    Some(idx) if g.covered(idx) => {
                        let zs = g.depth[idx];
                        zs < -q.z - bias && (!s.range_check || (zs - zp).abs() < s.radius)
                    }
                    _ => false,
                };
            if !occluded {
                open += 1;
            }
        }
        let fraction = open as f32 / s.samples as f32;
        if s.hemisphere {
            fraction
        } else {
            (2.0 * fraction).min(1.0)
        }
    })
}

/// SSAO, blurred when the settings ask for it.
pub fn ssao(g: &GBuffer, cam: &CameraMatrices, s: &SsaoSettings) -> crate::Result<AoImage> {
    s.validate()?;
    let raw = ssao_raw(g, cam, s);
    Ok(if s.blur {
        blur(g, &raw, &s.blur_settings)
    } else {
        raw
    })
}
