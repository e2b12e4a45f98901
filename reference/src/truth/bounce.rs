//! Ground-truth one-bounce indirect light:
//!
//!   L_ind(x) = ρ(x)/π ∫_{Ω⁺} L₁(y(x, ω) → x) cos θ dω,   L₁(y → x) = ρ(y)/π · E(y),
//!
//! where y is the first surface hit from x along ω and E(y) the direct irradiance on the side
//! of y that faces x (lights exact, environment by one cosine sample; see [`crate::light`]).
//! Cosine sampling, p(ω) = cos θ/π, makes each sample ρ(x) L₁(y). Each sample uses one
//! environment direction at y, so the estimate stays unbiased with one ray per bounce.
//!
//! [`Visibility::None`] drops the visibility between x and the bounce surface: every surface
//! along ω contributes, not only the first — what reflective-shadow-map methods converge to
//! (DESIGN, "Ground truth"), so that their error splits into sampling error and missing
//! visibility. It can only be larger: L_novis ≥ L_ind.

use glam::Vec3;

use crate::bvh::{Tracer, offset_origin};
use crate::camera::CameraMatrices;
use crate::error::Result;
use crate::gbuffer::GBuffer;
use crate::hash::{pcg4d, unit_float};
use crate::light::irradiance;
use crate::sampling::{cosine_hemisphere, orthonormal_basis};
use crate::scene::Scene;
use crate::truth::ao::AoTruthSettings;
use crate::truth::direct::environment_radiance;
use crate::truth::primary::barycentrics;
use crate::truth::{ColorEstimate, Receiver, mean_and_variance3};

/// Whether the receiver must see the bounce surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Visibility {
    /// The first surface along each direction (the physical one-bounce light).
    Full,
    /// Every surface along each direction (no visibility between bounce surface and x).
    None,
}

/// L₁(y → x): direct radiance leaving the bounce point y (on `prim`, reached along `w` from
/// x) back toward x, with (u, v) choosing its environment sample.
fn bounce_radiance(
    scene: &Scene,
    tracer: &Tracer,
    y: Vec3,
    prim: u32,
    w: Vec3,
    u: f32,
    v: f32,
) -> Vec3 {
    let mesh = &scene.mesh;
    let t = prim as usize;
    // The side of y that faces x: against the incoming direction.
    let face = mesh.face_normal(t);
    let ng = if face.dot(w) < 0.0 { face } else { -face };
    let b = barycentrics(mesh.triangle(t), y);
    let ns =
        mesh.normals[3 * t] * b.x + mesh.normals[3 * t + 1] * b.y + mesh.normals[3 * t + 2] * b.z;
    let ns = ns.try_normalize().unwrap_or(ng);
    let n = if ns.dot(ng) < 0.0 { -ns } else { ns };
    let mut e = irradiance(tracer, &scene.lights, y, n, ng, prim);
    // The environment at y, one cosine sample: E_env ≈ π L_env V.
    let (tb, bb) = orthonormal_basis(n);
    let l = cosine_hemisphere(u, v);
    let we = tb * l.x + bb * l.y + n * l.z;
    if we.dot(ng) > 0.0 && !tracer.occluded(offset_origin(y, ng), we, f32::INFINITY, prim) {
        e += std::f32::consts::PI * environment_radiance(&scene.environment, we);
    }
    mesh.albedo[t] / std::f32::consts::PI * e
}

/// One-bounce indirect radiance at one pixel: (mean, variance of the mean) per channel.
#[allow(clippy::too_many_arguments)]
pub fn bounce_pixel(
    scene: &Scene,
    tracer: &Tracer,
    g: &GBuffer,
    cam: &CameraMatrices,
    s: &AoTruthSettings,
    visibility: Visibility,
    i: u32,
    j: u32,
) -> Option<(Vec3, Vec3)> {
    let k = (j * g.width + i) as usize;
    if !g.covered(k) {
        return None;
    }
    let r = Receiver::at(g, cam, k);
    let (mut sum, mut sum_sq) = (glam::DVec3::ZERO, glam::DVec3::ZERO);
    for sample in 0..s.spp {
        let h = pcg4d([i, j, sample, s.seed]);
        let w = r.world(cosine_hemisphere(unit_float(h[0]), unit_float(h[1])));
        let (u, v) = (unit_float(h[2]), unit_float(h[3]));
        let mut value = Vec3::ZERO;
        if w.dot(r.ng) > 0.0 {
            match visibility {
                Visibility::Full => {
                    if let Some(hit) = tracer.closest_skipping(r.origin, w, f32::INFINITY, r.prim) {
                        value = r.albedo
                            * bounce_radiance(
                                scene,
                                tracer,
                                r.origin + w * hit.t,
                                hit.prim,
                                w,
                                u,
                                v,
                            );
                    }
                }
                Visibility::None => {
                    tracer.for_each_hit(r.origin, w, f32::INFINITY, r.prim, |t, p| {
                        value +=
                            r.albedo * bounce_radiance(scene, tracer, r.origin + w * t, p, w, u, v);
                    })
                }
            }
        }
        sum += value.as_dvec3();
        sum_sq += (value * value).as_dvec3();
    }
    let (mean, var) = mean_and_variance3(sum, sum_sq, s.spp);
    Some((mean, var))
}

/// One-bounce indirect radiance for every covered pixel.
pub fn bounce_truth(
    scene: &Scene,
    tracer: &Tracer,
    g: &GBuffer,
    cam: &CameraMatrices,
    s: &AoTruthSettings,
    visibility: Visibility,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<ColorEstimate> {
    s.validate()?;
    Ok(ColorEstimate::per_pixel(g, progress, |i, j| {
        bounce_pixel(scene, tracer, g, cam, s, visibility, i, j)
    }))
}
