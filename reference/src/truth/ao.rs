//! Ground-truth ambient occlusion by ray tracing (the physical quantity every screen-space AO
//! technique approximates).
//!
//! Accessibility within radius R at a surface point x with shading normal n:
//!
//!   A_R(x) = (1/π) ∫_{Ω⁺(n)} V_R(x, ω) cos θ dω,
//!
//! with V_R(x, ω) = 1 when the ray from x along ω hits nothing within distance R (R = ∞
//! allowed). Sampling ω with the cosine density p(ω) = cos θ / π makes the estimator simply the
//! fraction of unoccluded rays: Â = (1/N) Σ V_R(x, ω_k).
//!
//! Screen-space techniques estimate variants of it, so the truth has them too:
//! - weight `Uniform`: A = (1/2π) ∫ V_R dω (solid angle, no cosine), sampled uniformly;
//! - a falloff W(t): an occluder at distance t occludes only W(t), so each sample contributes
//!   1 − W(t) when it hits, 1 when not: A = 1 − E[(1 − V_R) W(t)]. `Quadratic`: W = 1 − t²/R²
//!   within R (the attenuation of HBAO); `Linear`: W = 1 − t/R within R (N8AO's); and
//!   `InverseSquare`: W = 1/(1 + t²/R²) at any distance, R its scale rather than a cut-off
//!   (SAO's, as three.js's SAOShader divides each sample's obscurance by 1 + (scale · d/far)²,
//!   R = far/scale).
//!
//! Directions of the shading hemisphere that point below the geometric surface (possible with
//! interpolated vertex normals) would enter the surface itself, so they count as occluded.
//! Rays start at the G-buffer's point moved towards the eye by the depth test's resolution
//! ([`crate::truth::ray_start`]: off every plane the point lies in, on the side the camera
//! sees, and in front of every surface the depth test could not order), offset along the
//! geometric normal (see [`offset_origin`]), and ignore the primitive they leave.
//!
//! Random numbers: pcg4d(pixel x, pixel y, sample index, seed), so every pixel is independent
//! of the thread that computes it and images are bit-identical for any thread count.

use glam::Vec3;
use rayon::prelude::*;

use crate::bvh::{STREAM, Tracer, offset_origin};
use crate::camera::CameraMatrices;
use crate::error::{Error, Result};
use crate::gbuffer::GBuffer;
use crate::hash::{pcg4d, unit_float};
use crate::sampling::{cosine_hemisphere, orthonormal_basis, uniform_hemisphere};
use crate::truth::{Estimate, mean_and_variance};

/// Largest accepted sample count per pixel.
pub const MAX_SPP: u32 = 1 << 20;

/// How directions are weighted in the accessibility integral.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AoWeight {
    /// (1/π) ∫ V cos θ dω: the physical (irradiance) accessibility.
    #[default]
    Cosine,
    /// (1/2π) ∫ V dω: solid angle only.
    Uniform,
}

/// How much an occluder at distance t occludes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AoFalloff {
    /// Fully, whatever its distance within R.
    #[default]
    None,
    /// W(t) = 1 − t²/R² within R (needs a finite R).
    Quadratic,
    /// W(t) = 1 − t/R within R (needs a finite R).
    Linear,
    /// W(t) = 1/(1 + t²/R²) at any distance: R is the scale, not a cut-off (needs a finite R).
    InverseSquare,
}

impl AoFalloff {
    /// Every falloff, in the order the command line lists them.
    pub const ALL: [AoFalloff; 4] = [
        AoFalloff::None,
        AoFalloff::Quadratic,
        AoFalloff::Linear,
        AoFalloff::InverseSquare,
    ];

    /// The name the command line and the files use.
    pub fn name(self) -> &'static str {
        match self {
            AoFalloff::None => "none",
            AoFalloff::Quadratic => "quadratic",
            AoFalloff::Linear => "linear",
            AoFalloff::InverseSquare => "inverse-square",
        }
    }

    /// The code the GPU truth reads (`TruthParams::settings.w`).
    pub fn code(self) -> u32 {
        self as u32
    }

    /// How far a ray looks for its occluder: R, or every distance for the inverse square.
    pub fn reach(self, radius: f32) -> f32 {
        match self {
            AoFalloff::InverseSquare => f32::INFINITY,
            _ => radius,
        }
    }

    /// The factor `value` scales by: 1/R² (quadratic, inverse square), 1/R (linear), 0.
    pub fn scale(self, radius: f32) -> f32 {
        match self {
            AoFalloff::None => 0.0,
            AoFalloff::Quadratic | AoFalloff::InverseSquare => 1.0 / (radius * radius),
            AoFalloff::Linear => 1.0 / radius,
        }
    }

    /// A ray's contribution 1 − W(t) when it hits at distance t (`scale` from
    /// [`AoFalloff::scale`]), the same operations as the GPU truth's.
    #[inline]
    pub fn open_share(self, t: f32, scale: f32) -> f32 {
        match self {
            AoFalloff::None => 0.0,
            // 1 − (1 − t²/R²) = t²/R².
            AoFalloff::Quadratic => t * t * scale,
            // 1 − (1 − t/R) = t/R.
            AoFalloff::Linear => t * scale,
            // 1 − 1/(1 + q) = q/(1 + q), q = t²/R².
            AoFalloff::InverseSquare => {
                let q = t * t * scale;
                q / (1.0 + q)
            }
        }
    }
}

/// Settings of the ground-truth AO estimator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoTruthSettings {
    /// Rays per pixel (default 256).
    pub spp: u32,
    /// Seed of the hash (default 0); different seeds give independent estimates.
    pub seed: u32,
    /// Occlusion radius R, metres; `f32::INFINITY` for unbounded (the default).
    pub radius: f32,
    /// Direction weighting (default cosine).
    pub weight: AoWeight,
    /// Distance falloff (default none).
    pub falloff: AoFalloff,
}

impl Default for AoTruthSettings {
    fn default() -> Self {
        AoTruthSettings {
            spp: 256,
            seed: 0,
            radius: f32::INFINITY,
            weight: AoWeight::Cosine,
            falloff: AoFalloff::None,
        }
    }
}

impl AoTruthSettings {
    pub fn validate(&self) -> Result<()> {
        if self.spp == 0 || self.spp > MAX_SPP {
            return Err(Error::setting(
                "spp",
                format!("must be in 1..={MAX_SPP}, got {}", self.spp),
            ));
        }
        // NaN compares as nothing: refused with the non-positive radii.
        if self.radius.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(Error::setting(
                "radius",
                format!("must be positive (or inf), got {}", self.radius),
            ));
        }
        if self.falloff != AoFalloff::None && !self.radius.is_finite() {
            return Err(Error::setting(
                "falloff",
                format!(
                    "{} falloff needs a finite radius (its scale)",
                    self.falloff.name()
                ),
            ));
        }
        Ok(())
    }
}

/// The estimate at one pixel: (mean, variance of the mean), or `None` if uncovered.
pub fn ao_truth_pixel(
    tracer: &Tracer,
    g: &GBuffer,
    cam: &CameraMatrices,
    s: &AoTruthSettings,
    i: u32,
    j: u32,
) -> Option<(f32, f32)> {
    let k = (j * g.width + i) as usize;
    if !g.covered(k) {
        return None;
    }
    let n = cam.to_world_dir(g.normal[k]).normalize();
    let ng = cam.to_world_dir(g.geo_normal[k]).normalize();
    let origin = offset_origin(crate::truth::ray_start(g, cam, k), ng);
    let (t, b) = orthonormal_basis(n);
    let prim = g.prim[k];
    let (reach, scale) = (s.falloff.reach(s.radius), s.falloff.scale(s.radius));
    // Every ray of the pixel leaves `origin` and ends within its reach: their walks share a
    // start.
    let region = tracer.region(origin, reach);
    let (mut sum, mut sum_sq) = (0.0f64, 0.0f64);
    let direction = |sample: u32| sample_direction(s, (i, j, sample), (t, b, n));
    // The samples STREAM at a time, walked together (the same answer per ray as one at a
    // time: Tracer::occluded_stream_in, closest_stream_in), summed in sample order. A
    // direction into the surface itself is occluded at distance 0 and not traced.
    let mut dirs = [Vec3::ZERO; STREAM];
    let mut hits = [None; STREAM];
    for first in (0..s.spp).step_by(STREAM) {
        let count = (s.spp - first).min(STREAM as u32) as usize;
        let mut open = 0u32;
        for (k, dir) in dirs[..count].iter_mut().enumerate() {
            *dir = direction(first + k as u32);
            open |= ((dir.dot(ng) > 0.0) as u32) << k;
        }
        let (dirs, hits) = (&dirs[..count], &mut hits[..count]);
        let occluded = match s.falloff {
            AoFalloff::None => tracer.occluded_stream_in(&region, dirs, open, reach, prim),
            _ => {
                tracer.closest_stream_in(&region, dirs, open, reach, prim, hits);
                0
            }
        };
        for (k, hit) in hits.iter().enumerate() {
            let value = if open & (1 << k) == 0 {
                0.0
            } else {
                match s.falloff {
                    // V_R = 1 when nothing is hit within R.
                    AoFalloff::None => (occluded & (1 << k) == 0) as u32 as f32,
                    // 1 − W(t) for the nearest hit within reach, 1 for none.
                    f => hit.map_or(1.0, |h| f.open_share(h.t, scale)),
                }
            };
            sum += value as f64;
            sum_sq += (value * value) as f64;
        }
    }
    Some(mean_and_variance(sum, sum_sq, s.spp))
}

/// Ground-truth AO for every covered pixel. `progress` is called with the number of rows just
/// finished (from worker threads).
pub fn ao_truth(
    tracer: &Tracer,
    g: &GBuffer,
    cam: &CameraMatrices,
    s: &AoTruthSettings,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Estimate> {
    s.validate()?;
    Ok(per_pixel(g, progress, |i, j| {
        ao_truth_pixel(tracer, g, cam, s, i, j)
    }))
}

/// The estimate of `pixel(i, j)` (mean, variance of the mean) at every pixel of `g`, rows in
/// parallel (0 where it gives `None`); `progress` is told of each finished row.
pub(crate) fn per_pixel(
    g: &GBuffer,
    progress: &(dyn Fn(u64) + Sync),
    pixel: impl Fn(u32, u32) -> Option<(f32, f32)> + Sync,
) -> Estimate {
    let (w, h) = (g.width as usize, g.height as usize);
    let mut mean = vec![0.0f32; w * h];
    let mut variance = vec![0.0f32; w * h];
    mean.par_chunks_mut(w)
        .zip(variance.par_chunks_mut(w))
        .enumerate()
        .for_each(|(j, (mean_row, var_row))| {
            for i in 0..w {
                if let Some((m, v)) = pixel(i as u32, j as u32) {
                    mean_row[i] = m;
                    var_row[i] = v;
                }
            }
            progress(1);
        });
    Estimate {
        width: g.width,
        height: g.height,
        mean,
        variance,
        coverage: g.coverage(),
    }
}

/// Sample `sample`'s direction at pixel (i, j) in the basis (t, b, n) of its shading normal:
/// pcg4d(i, j, sample, seed)'s first two numbers through the weight's hemisphere sampler.
pub(crate) fn sample_direction(
    s: &AoTruthSettings,
    (i, j, sample): (u32, u32, u32),
    (t, b, n): (Vec3, Vec3, Vec3),
) -> Vec3 {
    let h = pcg4d([i, j, sample, s.seed]);
    let (u1, u2) = (unit_float(h[0]), unit_float(h[1]));
    let l = match s.weight {
        AoWeight::Cosine => cosine_hemisphere(u1, u2),
        AoWeight::Uniform => uniform_hemisphere(u1, u2),
    };
    t * l.x + b * l.y + n * l.z
}
