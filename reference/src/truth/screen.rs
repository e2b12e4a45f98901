//! Screen-space truths (issue 32, first part): the AO integral of [`super::ao`] with the same
//! rays (the same hash, so the two truths are correlated sample by sample), but with visibility
//! decided only by what the G-buffer holds — what a perfect screen-space method could compute
//! from it.
//!
//! A ray from the pixel's ray origin (the physical truth's, in view space) is followed across
//! the screen pixel by pixel: the pixels its projection crosses, in order (a DDA over the
//! pixel grid in the ray's own parameter t, each pixel boundary crossing solved exactly:
//! screen x is P₀₀ q_x / (−q_z) of q = o + t w, so x = c is one linear equation in t). Each
//! covered pixel is a slab behind its surface: the surface is the pixel's own plane (its
//! view-space position and geometric normal), and the ray is blocked where, inside the pixel,
//! it lies behind that plane by at most the thickness T:
//!
//!   behind(t) = n_g · (q(t) − p) < 0,   depth(q) − plane depth at q's screen point ≤ T,
//!
//! with T = ∞ (a height field, [`ScreenVisibility::HeightField`]), T finite
//! ([`ScreenVisibility::Thick`], VB-AO's thickness rule), or the slab closed by the
//! depth-peeled back layer's plane ([`ScreenVisibility::TwoLayer`]). behind(t) is linear in t,
//! so its sign over a pixel's interval is read at the interval's ends. Departure, stated: the
//! issue's "a slab from its depth" is taken at the ray's screen point by the pixel's plane,
//! not at the pixel centre: a centre depth makes every tilted surface a staircase that
//! occludes its own grazing rays, an error of the slab model rather than information the
//! screen lacks.
//!
//! The information lost, stated: a ray that leaves the image, passes behind the near plane, or
//! crosses only uncovered pixels escapes (counts as open); what is behind the first layer (or
//! the second) does not exist.

use crate::bvh::offset_origin;
use crate::camera::CameraMatrices;
use crate::error::Result;
use crate::gbuffer::GBuffer;
use crate::sampling::orthonormal_basis;
use crate::truth::ao::{AoFalloff, AoTruthSettings, per_pixel, sample_direction};
use crate::truth::{Estimate, mean_and_variance};
use glam::Vec3;

/// What a pixel of the G-buffer blocks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScreenVisibility {
    /// Everything behind the visible surface: a height field.
    HeightField,
    /// A slab of this thickness (metres, along the view ray) behind the visible surface.
    Thick(f32),
    /// The slab from the visible surface to the depth-peeled back layer's (a pixel without a
    /// back layer blocks everything behind its front one).
    TwoLayer,
}

/// The G-buffer as the march reads it: view-space planes of the front (and back) layer.
pub struct ScreenScene<'a> {
    pub g: &'a GBuffer,
    pub back: Option<&'a GBuffer>,
    pub cam: &'a CameraMatrices,
    pub visibility: ScreenVisibility,
}

/// The depth along the view ray through screen point q at which the plane (p, n) lies:
/// the view ray through q is q / (−q_z) · d, on the plane n · (x − p) = 0 at
/// d = (n · p) (−q_z) / (n · q).
fn plane_depth(p: Vec3, n: Vec3, q: Vec3) -> f32 {
    let nq = n.dot(q);
    if nq.abs() < 1e-20 {
        return f32::INFINITY;
    }
    n.dot(p) * (-q.z) / nq
}

impl ScreenScene<'_> {
    /// Whether the ray q(t) = o + t w, t in [t0, t1], inside pixel k, is blocked there; the
    /// t where it is first blocked.
    fn blocked_in(&self, k: usize, o: Vec3, w: Vec3, t0: f32, t1: f32) -> Option<f32> {
        let g = self.g;
        if !g.covered(k) {
            return None;
        }
        let (p, n) = (g.position[k], g.geo_normal[k]);
        let side = |t: f32| n.dot(o + w * t - p);
        let (s0, s1) = (side(t0), side(t1));
        if s0 >= 0.0 && s1 >= 0.0 {
            return None;
        }
        // The first t inside the interval behind the plane.
        let t_in = if s0 < 0.0 {
            t0
        } else {
            // s0 ≥ 0 > s1: the crossing, where side(t) = 0 (linear).
            t0 + (t1 - t0) * s0 / (s0 - s1)
        };
        let behind_by = |t: f32| {
            let q = o + w * t;
            -q.z - plane_depth(p, n, q)
        };
        // How far behind may the ray be: the slab's depth, the least over the interval's
        // behind part (the ray's depth difference from the plane moves monotonically).
        let limit = match self.visibility {
            ScreenVisibility::HeightField => return Some(t_in),
            ScreenVisibility::Thick(t) => t,
            ScreenVisibility::TwoLayer => match self.back {
                Some(b) if b.covered(k) => {
                    // Blocked while in front of the back layer's plane too.
                    let (pb, nb) = (b.position[k], b.geo_normal[k]);
                    let front_of_back = |t: f32| nb.dot(o + w * t - pb) > 0.0;
                    return (front_of_back(t_in) || front_of_back(t1)).then_some(t_in);
                }
                _ => return Some(t_in),
            },
        };
        let least = behind_by(t_in).max(0.0).min(behind_by(t1).max(0.0));
        (least <= limit).then_some(t_in)
    }

    /// The first t in (0, t_max] at which the ray from o (view space) along unit w is blocked
    /// by the G-buffer, or `None`: it escapes (off the image, behind the near plane, or past
    /// t_max).
    pub fn march(&self, o: Vec3, w: Vec3, t_max: f32) -> Option<f32> {
        let cam = self.cam;
        let (wpx, hpx) = (cam.width as f32, cam.height as f32);
        let (p00, p11) = (cam.proj.x_axis.x, cam.proj.y_axis.y);
        // Clip to the near plane: q_z ≤ −near.
        let near = cam.near;
        let mut t_end = t_max;
        if w.z > 0.0 {
            let t_near = (-near - o.z) / w.z;
            if t_near <= 0.0 {
                return None;
            }
            t_end = t_end.min(t_near * 0.999_999);
        }
        if !t_end.is_finite() {
            t_end = 1e6;
        }
        let screen = |q: Vec3| {
            let d = -q.z;
            (
                (1.0 + p00 * q.x / d) * 0.5 * wpx,
                (1.0 - p11 * q.y / d) * 0.5 * hpx,
            )
        };
        let (x0, y0) = screen(o);
        let (x1, y1) = screen(o + w * t_end);
        let (sx, sy) = ((x1 - x0).signum(), (y1 - y0).signum());
        let mut px = x0.floor() as i64;
        let mut py = y0.floor() as i64;
        // t at which the screen x reaches column boundary c (NDC 2c/W − 1): linear in t.
        let t_at_column = |c: f32| {
            let a = 2.0 * c / wpx - 1.0;
            let den = p00 * w.x + a * w.z;
            if den.abs() < 1e-20 {
                f32::INFINITY
            } else {
                (-a * o.z - p00 * o.x) / den
            }
        };
        // Rows: NDC y = 1 − 2r/H, screen y down.
        let t_at_row = |r: f32| {
            let a = 1.0 - 2.0 * r / hpx;
            let den = p11 * w.y + a * w.z;
            if den.abs() < 1e-20 {
                f32::INFINITY
            } else {
                (-a * o.z - p11 * o.y) / den
            }
        };
        let mut t = 0.0f32;
        let steps = (cam.width + cam.height) as usize * 2 + 4;
        for _ in 0..steps {
            if px < 0 || py < 0 || px >= cam.width as i64 || py >= cam.height as i64 {
                return None;
            }
            let next_x = if sx > 0.0 {
                t_at_column((px + 1) as f32)
            } else if sx < 0.0 {
                t_at_column(px as f32)
            } else {
                f32::INFINITY
            };
            let next_y = if sy > 0.0 {
                t_at_row((py + 1) as f32)
            } else if sy < 0.0 {
                t_at_row(py as f32)
            } else {
                f32::INFINITY
            };
            let nx = if next_x > t { next_x } else { f32::INFINITY };
            let ny = if next_y > t { next_y } else { f32::INFINITY };
            let t_out = nx.min(ny).min(t_end);
            let k = py as usize * cam.width as usize + px as usize;
            if let Some(hit) = self.blocked_in(k, o, w, t, t_out.max(t)) {
                return Some(hit);
            }
            if t_out >= t_end {
                return None;
            }
            t = t_out;
            if nx <= ny {
                px += sx as i64;
            }
            if ny <= nx {
                py += sy as i64;
            }
        }
        None
    }
}

/// The screen-space AO truth of every covered pixel: [`super::ao::ao_truth`]'s integral and
/// samples, its visibility [`ScreenScene::march`]'s.
pub fn screen_ao_truth(scene: &ScreenScene, s: &AoTruthSettings) -> Result<Estimate> {
    s.validate()?;
    Ok(per_pixel(scene.g, &|_| {}, |i, j| {
        screen_ao_pixel(scene, s, i, j)
    }))
}

/// One pixel's screen-space AO (mean, variance of the mean), as `ao_truth_pixel` draws its
/// directions.
pub fn screen_ao_pixel(
    scene: &ScreenScene,
    s: &AoTruthSettings,
    i: u32,
    j: u32,
) -> Option<(f32, f32)> {
    let (g, cam) = (scene.g, scene.cam);
    let k = (j * g.width + i) as usize;
    if !g.covered(k) {
        return None;
    }
    let n = cam.to_world_dir(g.normal[k]).normalize();
    let ng = cam.to_world_dir(g.geo_normal[k]).normalize();
    let origin_world = offset_origin(crate::truth::ray_start(g, cam, k), ng);
    let origin = cam.view.transform_point3(origin_world);
    let (t, b) = orthonormal_basis(n);
    let (reach, scale) = (s.falloff.reach(s.radius), s.falloff.scale(s.radius));
    let (mut sum, mut sum_sq) = (0.0f64, 0.0f64);
    for sample in 0..s.spp {
        let dir = sample_direction(s, (i, j, sample), (t, b, n));
        let value = if dir.dot(ng) <= 0.0 {
            0.0
        } else {
            let wv = cam.view.transform_vector3(dir);
            let hit = scene.march(origin, wv, reach);
            match s.falloff {
                AoFalloff::None => hit.is_none() as u32 as f32,
                f => hit.map_or(1.0, |t| f.open_share(t, scale)),
            }
        };
        sum += value as f64;
        sum_sq += (value * value) as f64;
    }
    Some(mean_and_variance(sum, sum_sq, s.spp))
}
