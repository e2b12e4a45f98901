//! The slices of the horizon-based estimators, GTAO ([`crate::ao::gtao`]) and the visibility
//! bitmask ([`crate::ao::vbao`]); `gpu/shaders/common/ao_slice.wgsl` is the twin.
//!
//! A slice is the plane through the view vector v = normalize(−p) and the view-space direction
//! (cos φ, sin φ, 0), at the screen angle φ = π (k + o)/N_slices of slice k, o the pixel's tile
//! pattern offset. In it the normal projects to n_p, of length |n_p| at the signed angle γ
//! from v (positive towards the slice's direction). Samples march the screen both ways from
//! the pixel centre, side 0 along the direction (towards positive angles), side 1 against it,
//! at 1 + (t + o') step pixels, t = 0..steps, o' the pattern's second offset, step =
//! (R_px − 1)/steps; a sample counts when its pixel is covered and its surface lies within R
//! (|D| < R, D ≠ 0, D the sample's position minus p).
//!
//! A sample's elevation α on its side is the angle from that side's end of the tangent line
//! (the line at γ ± π/2, the surface's trace in the slice) towards n_p and on, over n_p, to v:
//! α ∈ [0, π] above the surface, negative below it, and a sample on side 0 lies at
//! h = γ + π/2 − α, on side 1 at h = γ − π/2 + α. Its sine is read as
//! sin α = n·D / (|D| |n_p|), exact for samples on the pixel's plane, which have n·D = 0
//! wherever the pixel centre puts them off the slice (the cosine from v, XeGTAO's form, sees
//! such a plane above itself at grazing angles). A sine cannot tell α from π − α, though: a
//! sample between n_p and v (under an overhang seen at a grazing angle, on the side the
//! normal tilts towards) would be mirrored about n_p, and a horizon could never pass the
//! normal. The sign of cos α tells them apart: it is the sign of D's component along the
//! side's tangent direction (t₀ = n_p × axis on side 0, −t₀ on side 1). So a sample's
//! elevation is carried as the key
//!
//!   κ(α) = sin α (|α| ≤ π/2),   2 − sin α (α > π/2),   −2 − sin α (α < −π/2),
//!
//! which rises with α over (−π, π) ([`Slice::elevation_key`]): comparing keys orders elevations
//! without an arcsine, and near the tangent line, where the sectors of the visibility bitmask
//! must be decided exactly, a key is the sine itself. Where the sign of cos α is uncertain
//! (α near ±π/2) both branches give κ near ±1, so the key is continuous there. A sample lies
//! on its own side of v (h ≥ 0 on side 0, h ≤ 0 on side 1), so it can lie past n_p only with
//! |sin α| ≥ cos γ; where the sign says "past n_p" with a smaller sine the sample is one read
//! far off the slice (at a grazing angle a pixel's neighbour is a large step sideways, and a
//! point of the pixel's own plane then has D·t < 0 and sin α ≈ 0), and it keeps its sine.

use glam::{Vec2, Vec3};

use crate::ao::{Projection, rotation_pattern};
use crate::gbuffer::GBuffer;

/// (sin φ, cos φ) of every slice of every one of the 16 tile patterns: `slices` per pattern.
pub fn slice_directions(slices: u32) -> Vec<(f32, f32)> {
    let pattern = rotation_pattern();
    (0..16)
        .flat_map(|r| {
            let offset = pattern[r][0];
            (0..slices).map(move |k| {
                (std::f32::consts::PI * (k as f32 + offset) / slices as f32).sin_cos()
            })
        })
        .collect()
}

/// κ of an elevation whose sine is `sin`, past π/2 (or below −π/2) when `beyond` (cos α < 0).
#[inline]
pub fn elevation_key(sin: f32, beyond: bool) -> f32 {
    if !beyond {
        sin
    } else if sin >= 0.0 {
        2.0 - sin
    } else {
        -2.0 - sin
    }
}

/// The elevation α ∈ [−π, π] of a key κ (the inverse of [`elevation_key`]).
#[inline]
pub fn elevation_angle(key: f32) -> f32 {
    use std::f32::consts::PI;
    if key > 1.0 {
        PI - (2.0 - key).asin()
    } else if key < -1.0 {
        -PI - (-2.0 - key).asin()
    } else {
        key.asin()
    }
}

/// The marching of one pixel: its point, normal, view vector, centre and step, and its
/// pattern's step offset.
pub struct March {
    pub p: Vec3,
    pub n: Vec3,
    pub v: Vec3,
    pub centre: Vec2,
    /// R in pixels at the pixel's depth.
    pub r_px: f32,
    pub step: f32,
    pub jitter: f32,
    pub r2_max: f32,
    pub steps: u32,
    /// The pixel's tile (the index of its slices in [`slice_directions`]).
    pub tile: usize,
}

impl March {
    /// The marching of pixel (i, j) (index k) for radius R and `steps` steps per side.
    pub fn new(
        g: &GBuffer,
        proj: &Projection,
        radius: f32,
        steps: u32,
        (i, j, k): (u32, u32, usize),
    ) -> March {
        let tile = proj.tile(i, j);
        let r_px = radius * proj.pixels_per_metre(g.depth[k]);
        let p = g.position[k];
        March {
            p,
            n: g.normal[k],
            v: (-p).normalize(),
            centre: Vec2::new(i as f32 + 0.5, j as f32 + 0.5),
            r_px,
            step: (r_px - 1.0).max(0.0) / steps as f32,
            jitter: rotation_pattern()[tile][1],
            r2_max: radius * radius,
            steps,
            tile,
        }
    }

    /// Every sample of the slice along `screen` that counts (see the module docs), in marching
    /// order (step by step, side 0 before side 1): `f(side, pixel, D, |D|²)`, `pixel` the
    /// index of the sample's pixel.
    #[inline]
    pub fn for_each_sample(
        &self,
        g: &GBuffer,
        proj: &Projection,
        screen: Vec2,
        mut f: impl FnMut(usize, usize, Vec3, f32),
    ) {
        if self.r_px <= 1.0 {
            return;
        }
        for t in 0..self.steps {
            let offset = screen * (1.0 + (t as f32 + self.jitter) * self.step);
            let sides = [self.centre + offset, self.centre - offset];
            for (side, q) in sides.into_iter().enumerate() {
                let Some(idx) = proj.pixel_index(q) else {
                    continue;
                };
                if !g.covered(idx) {
                    continue;
                }
                let dv = g.position[idx] - self.p;
                let r2 = dv.length_squared();
                if r2 >= self.r2_max || r2 == 0.0 {
                    continue;
                }
                f(side, idx, dv, r2);
            }
        }
    }
}

/// One slice's geometry: its screen step direction (pixels, y down), |n_p|, cos γ, γ, and
/// side 0's tangent direction t₀ = n_p × axis (length |n_p|; side 1's is −t₀).
#[derive(Clone, Copy, Debug)]
pub struct Slice {
    pub screen: Vec2,
    pub len: f32,
    pub cos_n: f32,
    pub gamma: f32,
    pub tangent: Vec3,
}

impl Slice {
    /// The slice at (sin φ, cos φ) for view vector v and normal n; `None` where the normal is
    /// perpendicular to the slice (|n_p| < 1e-6: the slice sees no hemisphere).
    #[inline]
    pub fn new(v: Vec3, n: Vec3, (sin, cos): (f32, f32)) -> Option<Slice> {
        let dir = Vec3::new(cos, sin, 0.0);
        let ortho = dir - v * dir.dot(v);
        let axis = ortho.cross(v).normalize();
        let n_proj = n - axis * n.dot(axis);
        let len = n_proj.length();
        if len < 1e-6 {
            return None;
        }
        let sign = if ortho.dot(n_proj) < 0.0 { -1.0 } else { 1.0 };
        let cos_n = (n_proj.dot(v) / len).clamp(-1.0, 1.0);
        Some(Slice {
            screen: Vec2::new(cos, -sin),
            len,
            cos_n,
            gamma: sign * cos_n.acos(),
            tangent: n_proj.cross(axis),
        })
    }

    /// sin α of a sample D (|D|² = r2) above the tangent line: n·D / (|D| |n_p|), in [−1, 1]
    /// (the same for α and π − α: [`Slice::elevation_key`] tells them apart).
    #[inline]
    pub fn elevation(&self, n: Vec3, dv: Vec3, r2: f32) -> f32 {
        (n.dot(dv) / (r2.sqrt() * self.len)).clamp(-1.0, 1.0)
    }

    /// The key κ(α) of a sample D (|D|² = r2) on `side` (see the module docs): its
    /// [`Slice::elevation`] sine, unfolded past n_p where D·t < 0 for the side's tangent t and
    /// |sin α| ≥ cos γ (a sample on its own side of v).
    #[inline]
    pub fn elevation_key(&self, n: Vec3, side: usize, dv: Vec3, r2: f32) -> f32 {
        let sin = self.elevation(n, dv, r2);
        let along = dv.dot(self.tangent);
        let reversed = if side == 0 { along < 0.0 } else { along > 0.0 };
        elevation_key(sin, reversed && sin.abs() >= self.cos_n)
    }

    /// The cosine-weighted measure of the slice's hemisphere from v's side h = 0 to the angle h
    /// (signed, from v), ∫₀^h cos(h' − γ) |sin h'| dh', which is
    ///
    ///   W(h) = sign(h) · ¼ (cos γ + 2h sin γ − cos(2h − γ)):
    ///
    /// GTAO's arc integral of each side. The open slice weighs W(γ + π/2) − W(γ − π/2) =
    /// cos γ + γ sin γ.
    #[inline]
    pub fn measure(&self, h: f32, sin_g: f32) -> f32 {
        let w = self.arc(h, sin_g);
        if h < 0.0 { -w } else { w }
    }

    /// GTAO's arc integral ¼ (cos γ + 2h sin γ − cos(2h − γ)): the measure between v and a
    /// horizon h on either side (`sin_g` = sin γ).
    #[inline]
    pub fn arc(&self, h: f32, sin_g: f32) -> f32 {
        (self.cos_n + 2.0 * h * sin_g - (2.0 * h - self.gamma).cos()) * 0.25
    }

    /// The open slice's weight |n_p| (cos γ + γ sin γ).
    #[inline]
    pub fn open(&self, sin_g: f32) -> f32 {
        self.len * (self.cos_n + self.gamma * sin_g)
    }
}
