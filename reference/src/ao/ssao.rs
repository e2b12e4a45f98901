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
//! Its kernel has no ± pairs: reflection is linear, so a pair {s, −s} reflects to {v, −v},
//! and flipping −v into the hemisphere lands it on v — N/2 distinct points, each tested twice.
//! The hemisphere kernel is N independent points instead ([`kernel`], [`sample_offset`]).
//!
//! What it approximates: the fraction of a ball around p that is empty, a volumetric
//! obscurance; its kernel density makes near occluders weigh more. The report compares it with
//! the physical truth and with the uniform-weight, quadratic-falloff truth, the closest
//! hemisphere integral to what it measures.

use glam::Vec3;

use crate::ao::blur::{BLUR_KEYS, BlurSettings, blur};
use crate::ao::{AoImage, Projection};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::hash::{pcg4d, unit_float};
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Largest accepted sample count.
pub const MAX_SAMPLES: u32 = 256;

/// Settings of SSAO (table `[ssao]`; the keys are [`SsaoSettings::KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SsaoSettings {
    /// Radius R of the sampling sphere, metres (default 0.5).
    pub radius: f32,
    /// Samples per pixel (default 16); even for the sphere variant, whose kernel is symmetric.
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
    #[serde(flatten)]
    pub blur_settings: BlurSettings,
}

impl Settings for SsaoSettings {
    const TABLE: &'static str = "ssao";
    const KEYS: &'static [&'static [Key]] = &[
        &[
            Key::new(
                "radius",
                "m",
                Range::Positive,
                "radius R of the sampling sphere",
            ),
            Key::new(
                "samples",
                "",
                Range::Count {
                    min: 1,
                    max: MAX_SAMPLES,
                },
                "samples per pixel (even for the sphere)",
            ),
            Key::new(
                "range_check",
                "",
                Range::Flag,
                "ignore occluders more than R in front of the point",
            ),
            Key::new(
                "bias",
                "m",
                Range::NonNegative,
                "how far in front of a sample the stored surface must be to occlude it",
            )
            .tuned(0.0, 0.1),
            Key::new(
                "hemisphere",
                "",
                Range::Flag,
                "sample the normal-oriented hemisphere instead of the sphere",
            ),
            Key::new("blur", "", Range::Flag, "apply the geometry-aware 4×4 blur"),
        ],
        &BLUR_KEYS,
    ];

    /// The sphere kernel is symmetric: its N points are N/2 and their negations.
    fn rules(&self) -> crate::Result<()> {
        if !self.hemisphere && !self.samples.is_multiple_of(2) {
            return Err(crate::Error::Setting {
                name: "ssao.samples".into(),
                message: format!(
                    "must be even (the sphere kernel is symmetric), got {}",
                    self.samples
                ),
            });
        }
        Ok(())
    }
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

/// The kernel of the settings' variant. Sphere: M = N/2 points in the unit ball, then their
/// negations (so that an open plane has exactly half its samples below it). Hemisphere: M = N
/// points and no negations, since a ± pair would fold onto one point (see the module docs).
/// Point k has a uniform direction and length 0.1 + 0.9 (k / M)² (denser near the centre).
pub fn kernel(s: &SsaoSettings) -> Vec<[f32; 4]> {
    let m = if s.hemisphere {
        s.samples
    } else {
        s.samples / 2
    };
    let mut k: Vec<[f32; 4]> = (0..m)
        .map(|i| {
            let h = pcg4d([i, 0, 0, 0x55a0]);
            // A uniform direction: z = 2u − 1, φ = 2π v.
            let z = 2.0 * unit_float(h[0]) - 1.0;
            let phi = std::f32::consts::TAU * unit_float(h[1]);
            let r = (1.0 - z * z).max(0.0).sqrt();
            let t = i as f32 / m as f32;
            let len = 0.1 + 0.9 * t * t;
            [r * phi.cos() * len, r * phi.sin() * len, z * len, 0.0]
        })
        .collect();
    if !s.hemisphere {
        let negated: Vec<[f32; 4]> = k.iter().map(|s| [-s[0], -s[1], -s[2], 0.0]).collect();
        k.extend(negated);
    }
    k
}

/// The offset of kernel point s₀ (unit-ball units) at a pixel whose reflection plane has
/// normal r and whose surface normal is n: v = s₀ − 2 (s₀·r) r, flipped to −v when the
/// hemisphere variant finds it below the surface.
#[inline(always)]
pub fn sample_offset(s0: Vec3, r: Vec3, n: Vec3, hemisphere: bool) -> Vec3 {
    let v = s0 - r * (2.0 * s0.dot(r));
    if hemisphere && v.dot(n) < 0.0 { -v } else { v }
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
    let kernel: Vec<Vec3> = kernel(s)
        .iter()
        .map(|v| Vec3::new(v[0], v[1], v[2]))
        .collect();
    let rotations: Vec<Vec3> = rotations()
        .iter()
        .map(|v| Vec3::new(v[0], v[1], v[2]))
        .collect();
    AoImage::from_fn(g, |i, j, k| {
        let (p, n, zp) = (g.position[k], g.normal[k], g.depth[k]);
        let r = rotations[proj.tile(i, j)];
        let bias = s.bias + proj.depth_slope(p, n);
        let mut open = 0u32;
        for &s0 in &kernel {
            let q = p + sample_offset(s0, r, n, s.hemisphere) * s.radius;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The sample points of one pixel, for every reflection plane and a few normals.
    fn distinct_points(s: &SsaoSettings) -> Vec<usize> {
        let kernel = kernel(s);
        let mut counts = Vec::new();
        for r in rotations() {
            let r = Vec3::new(r[0], r[1], r[2]);
            for n in [Vec3::Z, Vec3::new(0.3, -0.5, 0.81).normalize(), -Vec3::X] {
                let mut pts: Vec<Vec3> = kernel
                    .iter()
                    .map(|k| sample_offset(Vec3::new(k[0], k[1], k[2]), r, n, s.hemisphere))
                    .collect();
                pts.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
                pts.dedup_by(|a, b| (*a - *b).length() < 1e-5);
                counts.push(pts.len());
            }
        }
        counts
    }

    #[test]
    fn hemisphere_variant_tests_n_distinct_points() {
        for samples in [8, 16, 17, 32] {
            let s = SsaoSettings {
                samples,
                hemisphere: true,
                ..SsaoSettings::default()
            };
            assert!(
                distinct_points(&s).iter().all(|&c| c == samples as usize),
                "{samples}: {:?}",
                distinct_points(&s)
            );
        }
    }

    #[test]
    fn sphere_variant_keeps_its_symmetric_kernel() {
        let s = SsaoSettings::default();
        let k = kernel(&s);
        let half = k.len() / 2;
        assert_eq!(k.len(), s.samples as usize);
        for i in 0..half {
            assert_eq!(k[i + half], [-k[i][0], -k[i][1], -k[i][2], 0.0]);
        }
        assert!(distinct_points(&s).iter().all(|&c| c == s.samples as usize));
    }
}
