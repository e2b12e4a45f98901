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
//! Directions of the shading hemisphere that point below the geometric surface (possible with
//! interpolated vertex normals) would enter the surface itself, so they count as occluded.
//! Rays start at the G-buffer's point, offset along the geometric normal (see
//! [`offset_origin`]), and ignore the primitive they leave.
//!
//! Random numbers: pcg4d(pixel x, pixel y, sample index, seed), so every pixel is independent
//! of the thread that computes it and images are bit-identical for any thread count.

use glam::Vec3;
use rayon::prelude::*;

use crate::bvh::{Tracer, offset_origin};
use crate::camera::CameraMatrices;
use crate::error::{Error, Result};
use crate::gbuffer::GBuffer;
use crate::hash::{pcg4d, unit_float};
use crate::sampling::{cosine_hemisphere, orthonormal_basis};
use crate::truth::{Estimate, mean_and_variance};

/// Largest accepted sample count per pixel.
pub const MAX_SPP: u32 = 1 << 20;

/// Settings of the ground-truth AO estimator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoTruthSettings {
    /// Rays per pixel (default 256).
    pub spp: u32,
    /// Seed of the hash (default 0); different seeds give independent estimates.
    pub seed: u32,
    /// Occlusion radius R, metres; `f32::INFINITY` for unbounded (the default).
    pub radius: f32,
}

impl Default for AoTruthSettings {
    fn default() -> Self {
        AoTruthSettings {
            spp: 256,
            seed: 0,
            radius: f32::INFINITY,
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
        if !(self.radius > 0.0) {
            return Err(Error::setting(
                "radius",
                format!("must be positive (or inf), got {}", self.radius),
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
    let x = cam.to_world_point(g.position[k]);
    let n = cam.to_world_dir(g.normal[k]).normalize();
    let ng = cam.to_world_dir(g.geo_normal[k]).normalize();
    let origin = offset_origin(x, ng);
    let (t, b) = orthonormal_basis(n);
    let prim = g.prim[k];
    let mut unoccluded = 0u32;
    for sample in 0..s.spp {
        let h = pcg4d([i, j, sample, s.seed]);
        let l = cosine_hemisphere(unit_float(h[0]), unit_float(h[1]));
        let dir: Vec3 = t * l.x + b * l.y + n * l.z;
        // V_R = 1 when the direction leaves the surface and nothing is hit within R.
        if dir.dot(ng) > 0.0 && !tracer.occluded(origin, dir, s.radius, prim) {
            unoccluded += 1;
        }
    }
    // V is 0 or 1, so Σx² = Σx.
    let sum = unoccluded as f64;
    Some(mean_and_variance(sum, sum, s.spp))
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
    let (w, h) = (g.width as usize, g.height as usize);
    let mut mean = vec![0.0f32; w * h];
    let mut variance = vec![0.0f32; w * h];
    mean.par_chunks_mut(w)
        .zip(variance.par_chunks_mut(w))
        .enumerate()
        .for_each(|(j, (mean_row, var_row))| {
            for i in 0..w {
                if let Some((m, v)) = ao_truth_pixel(tracer, g, cam, s, i as u32, j as u32) {
                    mean_row[i] = m;
                    var_row[i] = v;
                }
            }
            progress(1);
        });
    Ok(Estimate {
        width: g.width,
        height: g.height,
        mean,
        variance,
        coverage: (0..w * h).map(|k| g.covered(k)).collect(),
    })
}
