//! Clipping of a triangle in homogeneous clip space (Sutherland–Hodgman).
//!
//! Vulkan clips primitives to the view volume 0 ≤ z ≤ w. Against x and y a GPU only clips far
//! outside the viewport (its guard band), so that on-screen coverage does not depend on where
//! the clipper cut; we do the same with a guard band of [`GUARD_BAND`] viewports, which also
//! keeps the fixed-point screen coordinates small enough for exact 64-bit edge functions.

use glam::{Vec3, Vec4};

/// Half-extent of the guard band in NDC units (|x|, |y| ≤ GUARD_BAND · w).
pub const GUARD_BAND: f32 = 64.0;

/// A clip-space vertex carrying its barycentric coordinates in the original triangle.
#[derive(Clone, Copy, Debug)]
pub struct ClipVertex {
    pub clip: Vec4,
    pub bary: Vec3,
}

/// Largest polygon after clipping a triangle against six planes.
pub const MAX_CLIPPED: usize = 9;

/// A small fixed-capacity polygon (no allocation per triangle).
#[derive(Clone, Copy)]
pub struct Polygon {
    pub len: usize,
    pub v: [ClipVertex; MAX_CLIPPED],
}

/// Signed distances to the six clip planes; inside is ≥ 0.
#[inline]
fn plane_distance(k: usize, c: Vec4) -> f32 {
    match k {
        0 => c.z,                    // near: z ≥ 0
        1 => c.w - c.z,              // far: z ≤ w
        2 => GUARD_BAND * c.w + c.x, // guard band left
        3 => GUARD_BAND * c.w - c.x, // guard band right
        4 => GUARD_BAND * c.w + c.y, // guard band bottom
        _ => GUARD_BAND * c.w - c.y, // guard band top
    }
}

/// Clip the triangle `tri`; returns `None` when nothing is left. A triangle entirely inside
/// (the common case) is returned unchanged, bit for bit.
pub fn clip_triangle(tri: [ClipVertex; 3]) -> Option<Polygon> {
    let mut outcode_all_in = true;
    for k in 0..6 {
        let d = tri.map(|v| plane_distance(k, v.clip));
        if d.iter().all(|&x| x < 0.0) {
            return None;
        }
        outcode_all_in &= d.iter().all(|&x| x >= 0.0);
    }
    let mut poly = Polygon {
        len: 3,
        v: [tri[0]; MAX_CLIPPED],
    };
    poly.v[..3].copy_from_slice(&tri);
    if outcode_all_in {
        return Some(poly);
    }
    for k in 0..6 {
        let mut out = Polygon { len: 0, v: poly.v };
        for i in 0..poly.len {
            let a = poly.v[i];
            let b = poly.v[(i + 1) % poly.len];
            let (da, db) = (plane_distance(k, a.clip), plane_distance(k, b.clip));
            if da >= 0.0 {
                out.v[out.len] = a;
                out.len += 1;
            }
            if (da >= 0.0) != (db >= 0.0) {
                // The point where the edge crosses the plane: a + t (b − a), t = da / (da − db).
                let t = da / (da - db);
                out.v[out.len] = ClipVertex {
                    clip: a.clip + (b.clip - a.clip) * t,
                    bary: a.bary + (b.bary - a.bary) * t,
                };
                out.len += 1;
            }
        }
        if out.len < 3 {
            return None;
        }
        poly = out;
    }
    Some(poly)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32, z: f32, w: f32, b: Vec3) -> ClipVertex {
        ClipVertex {
            clip: Vec4::new(x, y, z, w),
            bary: b,
        }
    }

    #[test]
    fn inside_triangle_is_unchanged() {
        let t = [
            v(0.0, 0.0, 0.5, 1.0, Vec3::X),
            v(0.5, 0.0, 0.5, 1.0, Vec3::Y),
            v(0.0, 0.5, 0.5, 1.0, Vec3::Z),
        ];
        let p = clip_triangle(t).unwrap();
        assert_eq!(p.len, 3);
        assert_eq!(p.v[1].clip, t[1].clip);
    }

    #[test]
    fn near_plane_cut_gives_a_quad_with_consistent_barycentrics() {
        // One vertex behind the near plane (z < 0): the result is a quadrilateral whose new
        // vertices lie on z = 0 and whose barycentrics still sum to one.
        let t = [
            v(0.0, 0.0, -0.5, 1.0, Vec3::X),
            v(0.5, 0.0, 0.5, 1.0, Vec3::Y),
            v(0.0, 0.5, 0.5, 1.0, Vec3::Z),
        ];
        let p = clip_triangle(t).unwrap();
        assert_eq!(p.len, 4);
        for vert in &p.v[..p.len] {
            assert!(vert.clip.z >= -1e-6);
            assert!((vert.bary.x + vert.bary.y + vert.bary.z - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn triangle_behind_the_camera_is_dropped() {
        let t = [
            v(0.0, 0.0, -0.5, 1.0, Vec3::X),
            v(0.5, 0.0, -0.5, 1.0, Vec3::Y),
            v(0.0, 0.5, -0.1, 1.0, Vec3::Z),
        ];
        assert!(clip_triangle(t).is_none());
    }
}
