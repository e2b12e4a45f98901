//! The scene's bounding volume hierarchy for ray tracing: an obvhs compressed wide BVH (CWBVH,
//! Ylitie et al., HPG 2017) over the mesh's triangles.
//!
//! The triangles are reordered once after the build into the BVH's primitive order, so that
//! traversal callbacks index them directly; `prim_of` maps back to the mesh's primitive ids.

use std::time::{Duration, Instant};

use glam::{Vec3, Vec3A};
use obvhs::BvhBuildParams;
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ray::{Ray, RayHit};
use obvhs::rt_triangle::RtTriangle;
use obvhs::triangle::Triangle;

use crate::scene::Mesh;

/// A ray-traceable copy of a mesh.
pub struct Tracer {
    bvh: CwBvh,
    /// Triangles in BVH order, laid out for Möller–Trumbore intersection.
    tris: Vec<RtTriangle>,
    /// BVH slot → mesh primitive id.
    prim_of: Vec<u32>,
    /// Wall time of the BVH build.
    pub build_time: Duration,
}

/// The closest intersection along a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the (unit) direction.
    pub t: f32,
    /// Mesh primitive id.
    pub prim: u32,
}

impl Tracer {
    /// Build the BVH (obvhs' medium-quality PLOC build, parallel over rayon's pool).
    pub fn build(mesh: &Mesh) -> Tracer {
        let start = Instant::now();
        let tris: Vec<Triangle> = (0..mesh.triangle_count())
            .map(|t| {
                let [v0, v1, v2] = mesh.triangle(t).map(Vec3A::from);
                Triangle { v0, v1, v2 }
            })
            .collect();
        let params = match std::env::var("SSGI_BVH").as_deref() {
            Ok("slow") => BvhBuildParams::slow_build(),
            Ok("vslow") => BvhBuildParams::very_slow_build(),
            Ok("fast") => BvhBuildParams::fast_build(),
            _ => BvhBuildParams::medium_build(),
        };
        let bvh = build_cwbvh_from_tris(&tris, params, &mut Duration::default());
        let prim_of = bvh.primitive_indices.clone();
        let ordered = prim_of
            .iter()
            .map(|&i| RtTriangle::from(&tris[i as usize]))
            .collect();
        Tracer {
            bvh,
            tris: ordered,
            prim_of,
            build_time: start.elapsed(),
        }
    }

    /// Number of triangles in the hierarchy.
    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// Does the segment from `origin` along unit `dir` hit anything with t ∈ (0, tmax]?
    /// Primitive `skip` (the surface the ray leaves) is ignored. Stops at the first hit.
    #[inline]
    pub fn occluded(&self, origin: Vec3, dir: Vec3, tmax: f32, skip: u32) -> bool {
        let ray = Ray::new(origin.into(), dir.into(), 0.0, tmax);
        !self.bvh.ray_traverse_miss(ray, |r, id| {
            if self.prim_of[id] == skip {
                f32::INFINITY
            } else {
                self.tris[id].intersect(r)
            }
        })
    }

    /// The closest hit along unit `dir` with t ∈ (0, tmax], ignoring primitive `skip`.
    pub fn closest_skipping(&self, origin: Vec3, dir: Vec3, tmax: f32, skip: u32) -> Option<Hit> {
        let ray = Ray::new(origin.into(), dir.into(), 0.0, tmax);
        let mut hit = RayHit::none();
        self.bvh
            .ray_traverse(ray, &mut hit, |r, id| {
                if self.prim_of[id] == skip {
                    f32::INFINITY
                } else {
                    self.tris[id].intersect(r)
                }
            })
            .then(|| Hit {
                t: hit.t,
                prim: self.prim_of[hit.primitive_id as usize],
            })
    }

    /// Call `f(t, prim)` for every intersection along unit `dir` with t ∈ (0, tmax], in the
    /// traversal's (deterministic, unsorted) order, ignoring primitive `skip`.
    pub fn for_each_hit(
        &self,
        origin: Vec3,
        dir: Vec3,
        tmax: f32,
        skip: u32,
        mut f: impl FnMut(f32, u32),
    ) {
        let ray = Ray::new(origin.into(), dir.into(), 0.0, tmax);
        self.bvh.ray_traverse_anyhit(ray, |r, id| {
            let prim = self.prim_of[id];
            if prim != skip {
                let t = self.tris[id].intersect(r);
                if t.is_finite() {
                    f(t, prim);
                }
            }
        });
    }

    /// The closest hit along unit `dir` with t ∈ [tmin, tmax].
    pub fn closest(&self, origin: Vec3, dir: Vec3, tmin: f32, tmax: f32) -> Option<Hit> {
        let ray = Ray::new(origin.into(), dir.into(), tmin, tmax);
        let mut hit = RayHit::none();
        self.bvh
            .ray_traverse(ray, &mut hit, |r, id| self.tris[id].intersect(r))
            .then(|| Hit {
                t: hit.t,
                prim: self.prim_of[hit.primitive_id as usize],
            })
    }
}

/// Move a ray origin off the surface it lies on, along the geometric normal `n`, by an amount
/// that scales with the position's magnitude (Wächter and Binder, "A Fast and Robust Method for
/// Avoiding Self-Intersection", Ray Tracing Gems, ch. 6, 2019): 256 units in the last place per
/// unit of normal, or a fixed 1/65536 near the origin where ulps are tiny.
#[inline(always)]
pub fn offset_origin(p: Vec3, n: Vec3) -> Vec3 {
    const ORIGIN: f32 = 1.0 / 32.0;
    const FLOAT_SCALE: f32 = 1.0 / 65536.0;
    const INT_SCALE: f32 = 256.0;
    let component = |p: f32, n: f32| {
        if p.abs() < ORIGIN {
            p + FLOAT_SCALE * n
        } else {
            let of = (INT_SCALE * n) as i32;
            let of = if p < 0.0 { -of } else { of };
            f32::from_bits((p.to_bits() as i32).wrapping_add(of) as u32)
        }
    };
    Vec3::new(
        component(p.x, n.x),
        component(p.y, n.y),
        component(p.z, n.z),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad_mesh() -> Mesh {
        // The unit square in the z = 0 plane, and a second one at z = 1.
        let mut m = Mesh::default();
        for z in [0.0, 1.0] {
            let (a, b, c, d) = (
                Vec3::new(0.0, 0.0, z),
                Vec3::new(1.0, 0.0, z),
                Vec3::new(1.0, 1.0, z),
                Vec3::new(0.0, 1.0, z),
            );
            m.push([a, b, c], None, Vec3::ONE);
            m.push([a, c, d], None, Vec3::ONE);
        }
        m
    }

    #[test]
    fn closest_and_occlusion() {
        let t = Tracer::build(&quad_mesh());
        let hit = t
            .closest(Vec3::new(0.3, 0.6, -1.0), Vec3::Z, 0.0, 10.0)
            .unwrap();
        assert!((hit.t - 1.0).abs() < 1e-6);
        assert_eq!(hit.prim, 1);
        let o = offset_origin(Vec3::new(0.3, 0.6, 0.0), Vec3::Z);
        assert!(t.occluded(o, Vec3::Z, 2.0, 1));
        assert!(!t.occluded(o, Vec3::Z, 0.9, 1));
        assert!(!t.occluded(o, -Vec3::Z, 10.0, 1));
    }

    #[test]
    fn offset_moves_along_the_normal() {
        for p in [Vec3::new(0.0, 0.01, 0.0), Vec3::new(-3.0, 250.0, 1e-3)] {
            let q = offset_origin(p, Vec3::Y);
            assert!(q.y > p.y && q.x == p.x);
        }
    }
}
