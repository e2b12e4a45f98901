//! Occlusion for RSM indirect light by ray marching in the camera's depth buffer: the course
//! notes' "we can either try to compute occlusion for indirect lighting by ray marching, or
//! simply ignore it" (Dachsbacher and Stamminger 2005 ignore it). Setting
//! `rsm.occlusion_steps` = M (0: none, the original).
//!
//! The segment from the receiver x to the pixel light (texel or VPL) p is sampled at the M
//! interior points
//!
//!   q_m = x + (m / (M + 1)) (p − x),  m = 1..M,
//!
//! each projected by the camera (c = view_proj · (q, 1); its view depth is c.w, its pixel
//! ((c.x/c.w · ½ + ½) W, (½ − c.y/c.w · ½) H)); the light is blocked where some q_m lies behind
//! the surface stored at its pixel by more than a fraction `OCCLUSION_BIAS` of its depth,
//! d_stored < c.w (1 − b). Points behind the eye, off screen or over uncovered pixels block
//! nothing: what the camera does not see is open, the method's known blind spot (off-screen
//! and hidden occluders), which the report's error split measures.

use glam::{Mat4, Vec3};

use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;

/// b: how far behind a stored surface (a fraction of the point's depth) a sample must lie
/// to count as blocked, so that the receiver's and the sender's own surfaces, sampled at
/// their neighbouring pixels, do not block.
pub const OCCLUSION_BIAS: f32 = 0.02;

/// The depth-buffer test of one image (see the module docs).
pub struct Occlusion<'a> {
    g: &'a GBuffer,
    view_proj: Mat4,
    width: f32,
    height: f32,
    steps: u32,
}

impl<'a> Occlusion<'a> {
    /// The test with `steps` samples per segment, or `None` for 0 (no occlusion).
    pub fn new(g: &'a GBuffer, cam: &CameraMatrices, steps: u32) -> Option<Occlusion<'a>> {
        (steps > 0).then_some(Occlusion {
            g,
            view_proj: cam.view_proj,
            width: g.width as f32,
            height: g.height as f32,
            steps,
        })
    }

    /// Whether the segment from x to p passes behind a stored surface.
    pub fn blocked(&self, x: Vec3, p: Vec3) -> bool {
        let inv = 1.0 / (self.steps + 1) as f32;
        (1..=self.steps).any(|m| {
            let q = x + (p - x) * (m as f32 * inv);
            let c = self.view_proj * q.extend(1.0);
            if c.w <= 0.0 {
                return false;
            }
            let (px, py) = (
                ((c.x / c.w * 0.5 + 0.5) * self.width).floor(),
                ((0.5 - c.y / c.w * 0.5) * self.height).floor(),
            );
            if px < 0.0 || py < 0.0 || px >= self.width || py >= self.height {
                return false;
            }
            let k = py as usize * self.g.width as usize + px as usize;
            self.g.covered(k) && self.g.depth[k] < c.w * (1.0 - OCCLUSION_BIAS)
        })
    }
}

/// Whether a pixel light at p sending `light` to the receiver x counts: always without a
/// test; with one, when it sends something (a light that sends nothing needs no march) and
/// its segment is not blocked. The WGSL twin is `rsm_counts`.
#[inline(always)]
pub fn counts(occlusion: Option<&Occlusion>, light: Vec3, x: Vec3, p: Vec3) -> bool {
    occlusion.is_none_or(|o| light != Vec3::ZERO && !o.blocked(x, p))
}
