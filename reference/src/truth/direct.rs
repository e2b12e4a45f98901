//! Ground-truth direct light: the radiance a Lambertian surface sends to the camera,
//!
//!   L_d(x) = ρ(x)/π · ( Σ_lights E_l(x) + ∫_{Ω⁺} L_env(ω) V_R(x, ω) cos θ dω ),
//!
//! the lights exact (one shadow ray each, see [`crate::light`]), the environment by cosine-
//! weighted Monte Carlo: with p(ω) = cos θ/π each sample contributes π L_env V, so
//! L_d = ρ/π Σ E_l + ρ · mean(L_env V). V_R counts only occluders within R (R = ∞: all), the
//! visibility SSDO approximates. A white open plane under a constant environment L therefore
//! reflects ρ L exactly.

use glam::Vec3;

use crate::bvh::{STREAM, Tracer};
use crate::camera::CameraMatrices;
use crate::error::Result;
use crate::gbuffer::GBuffer;
use crate::hash::{pcg4d, unit_float};
use crate::light::irradiance;
use crate::sampling::cosine_hemisphere;
use crate::scene::{Environment, Scene};
use crate::truth::ao::AoTruthSettings;
use crate::truth::{ColorEstimate, Receiver, mean_and_variance3};

/// The environment's radiance arriving from direction `w` (world space).
#[inline]
pub fn environment_radiance(env: &Environment, w: Vec3) -> Vec3 {
    env.radiance(w)
}

/// Which light a direct-light truth includes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DirectSources {
    /// The scene's lights and its environment.
    All,
    /// The environment alone (what SSDO's direct pass computes).
    EnvironmentOnly,
    /// The lights alone (what shadow-mapped direct light computes).
    LightsOnly,
}

/// Direct radiance toward the camera at one pixel: (mean, variance of the mean) per channel.
#[allow(clippy::too_many_arguments)]
pub fn direct_pixel(
    scene: &Scene,
    tracer: &Tracer,
    g: &GBuffer,
    cam: &CameraMatrices,
    s: &AoTruthSettings,
    sources: DirectSources,
    i: u32,
    j: u32,
) -> Option<(Vec3, Vec3)> {
    let k = (j * g.width + i) as usize;
    if !g.covered(k) {
        return None;
    }
    let r = Receiver::at(g, cam, k);
    // Lights: exact, no variance.
    let from_lights = || {
        r.albedo / std::f32::consts::PI * irradiance(tracer, &scene.lights, r.x, r.n, r.ng, r.prim)
    };
    let lights = match sources {
        DirectSources::All => from_lights(),
        DirectSources::EnvironmentOnly => Vec3::ZERO,
        DirectSources::LightsOnly => return Some((from_lights(), Vec3::ZERO)),
    };
    // Environment: ρ · L_env V per cosine-distributed sample.
    let (mut sum, mut sum_sq) = (glam::DVec3::ZERO, glam::DVec3::ZERO);
    // The pixel's rays leave one point and end within R: they walk the BVH STREAM at a time
    // from their region's node (the same answers as one at a time), summed in sample order.
    let region = tracer.region(r.origin, s.radius);
    let mut ws = [Vec3::ZERO; STREAM];
    for first in (0..s.spp).step_by(STREAM) {
        let count = (s.spp - first).min(STREAM as u32) as usize;
        let mut above = 0u32;
        for (k, w) in ws[..count].iter_mut().enumerate() {
            let h = pcg4d([i, j, first + k as u32, s.seed]);
            *w = r.world(cosine_hemisphere(unit_float(h[0]), unit_float(h[1])));
            above |= ((w.dot(r.ng) > 0.0) as u32) << k;
        }
        let ws = &ws[..count];
        let occluded = tracer.occluded_stream_in(&region, ws, above, s.radius, r.prim);
        for (k, &w) in ws.iter().enumerate() {
            let open = (above & !occluded) & (1 << k) != 0;
            let v = if open {
                r.albedo * environment_radiance(&scene.environment, w)
            } else {
                Vec3::ZERO
            };
            sum += v.as_dvec3();
            sum_sq += (v * v).as_dvec3();
        }
    }
    let (mean, var) = mean_and_variance3(sum, sum_sq, s.spp);
    Some((lights + mean, var))
}

/// The environment's direct light with occluders within R and with every occluder,
/// `[R, ∞]`, from one closest-hit ray per sample: V_R = no hit with t ≤ R, V_∞ = no hit.
/// Each equals [`direct_truth`]'s `EnvironmentOnly` image (radius R, then ∞) to the bit: a
/// hit within R exists exactly when the closest hit is within R.
pub fn environment_truths_shared(
    scene: &Scene,
    tracer: &Tracer,
    g: &GBuffer,
    cam: &CameraMatrices,
    s: &AoTruthSettings,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<[ColorEstimate; 2]> {
    s.validate()?;
    Ok(ColorEstimate::cosine_samples(
        g,
        cam,
        s,
        progress,
        |r, w, _| {
            let hit = tracer.closest_skipping(r.origin, w, f32::INFINITY, r.prim);
            let l = r.albedo * environment_radiance(&scene.environment, w);
            [
                if hit.is_none_or(|h| h.t > s.radius) {
                    l
                } else {
                    Vec3::ZERO
                },
                if hit.is_none() { l } else { Vec3::ZERO },
            ]
        },
    ))
}

/// Direct radiance for every covered pixel.
pub fn direct_truth(
    scene: &Scene,
    tracer: &Tracer,
    g: &GBuffer,
    cam: &CameraMatrices,
    s: &AoTruthSettings,
    sources: DirectSources,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<ColorEstimate> {
    s.validate()?;
    Ok(ColorEstimate::per_pixel(g, progress, |i, j| {
        direct_pixel(scene, tracer, g, cam, s, sources, i, j)
    }))
}
