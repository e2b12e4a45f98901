//! Leaf triangles four at a time: Möller–Trumbore ("Fast, Minimum Storage Ray/Triangle
//! Intersection", JGT 1997) on four triangles stored side by side (Embree's "triangle4"
//! layout), computed lane by lane with exactly the operations of obvhs' scalar
//! `RtTriangle::intersect`, so that each lane's t has the same bits as the scalar test's —
//! the plain traversal ([`crate::bvh::plain`]) uses the scalar one, and the traversal tests
//! compare the two to the bit. With v₀, e₁ = v₀ − v₁, e₂ = v₂ − v₀, n = e₁ × e₂ (obvhs'
//! layout), origin o and direction d:
//!
//!   c = v₀ − o,  r = d × c,  1/det = 1/(n · d),  u = (r · e₂)/det,  v = (r · e₁)/det,
//!   w = 1 − u − v,  hit iff u, v, w are not negative (their sign bits clear) and det ≠ 0,
//!   t = (n · c)/det, kept if tmin ≤ t ≤ tmax.
//!
//! glam computes a · b as (a.x b.x + a.y b.y) + a.z b.z, and a × b with the subtraction fused
//! into the second product where the build has FMA; [`dot`] and [`cross`] do the same.

use obvhs::rt_triangle::RtTriangle;

/// Triangles per group.
pub const LANES: usize = 4;

/// Four triangles, structure of arrays: `v0[axis][lane]`, and so on. Unused lanes (a leaf of
/// fewer than four) are zero and never reported (the caller bounds lanes by the leaf's count).
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(16))]
pub struct Tri4 {
    pub v0: [[f32; LANES]; 3],
    pub e1: [[f32; LANES]; 3],
    pub e2: [[f32; LANES]; 3],
    pub ng: [[f32; LANES]; 3],
}

impl Tri4 {
    /// Groups of four of `tris`, in order (the last one padded).
    pub fn pack(tris: &[RtTriangle]) -> Vec<Tri4> {
        tris.chunks(LANES)
            .map(|chunk| {
                let mut g = Tri4::default();
                for (lane, t) in chunk.iter().enumerate() {
                    for a in 0..3 {
                        g.v0[a][lane] = t.v0[a];
                        g.e1[a][lane] = t.e1[a];
                        g.e2[a][lane] = t.e2[a];
                        g.ng[a][lane] = t.ng[a];
                    }
                }
                g
            })
            .collect()
    }

    /// Each lane's t (∞ for a miss), for the ray (o, d) and [tmin, tmax]: four SSE lanes on
    /// x86-64, the lane loop elsewhere.
    #[inline(always)]
    pub fn intersect(&self, o: [f32; 3], d: [f32; 3], tmin: f32, tmax: f32) -> [f32; LANES] {
        #[cfg(target_arch = "x86_64")]
        {
            self.intersect_sse(o, d, tmin, tmax)
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            self.intersect_lanes(o, d, tmin, tmax)
        }
    }

    /// The same four lanes in SSE registers (SSE2 is part of x86-64; FMA where the build
    /// targets it, as glam's cross product).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub fn intersect_sse(&self, o: [f32; 3], d: [f32; 3], tmin: f32, tmax: f32) -> [f32; LANES] {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is always present on x86-64, FMA only under its cfg; the loads read
        // 16-byte aligned rows of a 16-byte aligned struct.
        unsafe {
            let ld = |a: &[f32; LANES]| _mm_load_ps(a.as_ptr());
            let [dx, dy, dz] = d.map(|x| _mm_set1_ps(x));
            let [ox, oy, oz] = o.map(|x| _mm_set1_ps(x));
            let (v0, e1, e2, ng) = (
                self.v0.each_ref().map(ld),
                self.e1.each_ref().map(ld),
                self.e2.each_ref().map(ld),
                self.ng.each_ref().map(ld),
            );
            let (cx, cy, cz) = (
                _mm_sub_ps(v0[0], ox),
                _mm_sub_ps(v0[1], oy),
                _mm_sub_ps(v0[2], oz),
            );
            // f(p, q, r, s) = p s − q r, as `cross` below.
            let f = |p: __m128, q: __m128, r: __m128, s: __m128| {
                #[cfg(target_feature = "fma")]
                {
                    _mm_fnmadd_ps(q, r, _mm_mul_ps(p, s))
                }
                #[cfg(not(target_feature = "fma"))]
                {
                    _mm_sub_ps(_mm_mul_ps(p, s), _mm_mul_ps(q, r))
                }
            };
            // r = d × c.
            let (rx, ry, rz) = (f(dy, cy, dz, cz), f(dz, cz, dx, cx), f(dx, cx, dy, cy));
            let dot = |ax: __m128, ay: __m128, az: __m128, b: &[__m128; 3]| {
                _mm_add_ps(
                    _mm_add_ps(_mm_mul_ps(ax, b[0]), _mm_mul_ps(ay, b[1])),
                    _mm_mul_ps(az, b[2]),
                )
            };
            let inv_det = _mm_div_ps(_mm_set1_ps(1.0), dot(dx, dy, dz, &ng));
            let u = _mm_mul_ps(dot(rx, ry, rz, &e2), inv_det);
            let v = _mm_mul_ps(dot(rx, ry, rz, &e1), inv_det);
            let w = _mm_sub_ps(_mm_sub_ps(_mm_set1_ps(1.0), u), v);
            let t = _mm_mul_ps(dot(cx, cy, cz, &ng), inv_det);
            // Valid: det ≠ 0, no sign bit among u, v, w, tmin ≤ t ≤ tmax.
            let signs = _mm_or_ps(_mm_or_ps(u, v), w);
            let inside =
                _mm_castsi128_ps(_mm_cmpgt_epi32(_mm_castps_si128(signs), _mm_set1_epi32(-1)));
            let ok = _mm_and_ps(
                _mm_and_ps(inside, _mm_cmpneq_ps(inv_det, _mm_setzero_ps())),
                _mm_and_ps(
                    _mm_cmpge_ps(t, _mm_set1_ps(tmin)),
                    _mm_cmple_ps(t, _mm_set1_ps(tmax)),
                ),
            );
            let t = _mm_or_ps(
                _mm_and_ps(ok, t),
                _mm_andnot_ps(ok, _mm_set1_ps(f32::INFINITY)),
            );
            let mut out = [0.0f32; LANES];
            _mm_storeu_ps(out.as_mut_ptr(), t);
            out
        }
    }

    /// The lanes one by one (every architecture; the reference for the SSE lanes).
    #[inline(always)]
    pub fn intersect_lanes(&self, o: [f32; 3], d: [f32; 3], tmin: f32, tmax: f32) -> [f32; LANES] {
        let mut out = [f32::INFINITY; LANES];
        for (lane, t_out) in out.iter_mut().enumerate() {
            let v0 = [0, 1, 2].map(|a| self.v0[a][lane]);
            let e1 = [0, 1, 2].map(|a| self.e1[a][lane]);
            let e2 = [0, 1, 2].map(|a| self.e2[a][lane]);
            let ng = [0, 1, 2].map(|a| self.ng[a][lane]);
            let c = [v0[0] - o[0], v0[1] - o[1], v0[2] - o[2]];
            let r = cross(d, c);
            let inv_det = 1.0 / dot(ng, d);
            let u = dot(r, e2) * inv_det;
            let v = dot(r, e1) * inv_det;
            let w = 1.0 - u - v;
            // As obvhs: a −0 coordinate counts as outside.
            let signs = u.to_bits() | v.to_bits() | w.to_bits();
            if inv_det != 0.0 && signs & 0x8000_0000 == 0 {
                let t = dot(ng, c) * inv_det;
                if t >= tmin && t <= tmax {
                    *t_out = t;
                }
            }
        }
        out
    }
}

/// glam's Vec3A dot product: (a.x b.x + a.y b.y) + a.z b.z.
#[inline(always)]
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2]
}

/// glam's Vec3A cross product: x = a.y b.z − b.y a.z (and cyclically), the second product
/// fused into the subtraction where the build targets FMA.
#[inline(always)]
fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    #[cfg(target_feature = "fma")]
    let f = |p: f32, q: f32, r: f32, s: f32| (-q).mul_add(r, p * s);
    #[cfg(not(target_feature = "fma"))]
    let f = |p: f32, q: f32, r: f32, s: f32| p * s - q * r;
    // f(p, q, r, s) = p s − q r.
    [
        f(a[1], b[1], a[2], b[2]),
        f(a[2], b[2], a[0], b[0]),
        f(a[0], b[0], a[1], b[1]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hash::{pcg4d, unit_float};
    use glam::Vec3A;
    use obvhs::ray::Ray;

    /// The SSE lanes, the lane loop and obvhs' scalar test agree to the bit on random
    /// triangles and rays (hits and misses, both sides, tmin and tmax cutting).
    #[test]
    fn lanes_equal_the_scalar_test() {
        let mut hits = 0;
        for i in 0..20_000u32 {
            let r = |k: u32| pcg4d([i, k, 3, 5]).map(|h| unit_float(h) * 2.0 - 1.0);
            let tris: Vec<RtTriangle> = (0..LANES as u32)
                .map(|l| {
                    let [a, b, c, _] = r(10 + l);
                    let [d, e, f, _] = r(20 + l);
                    let [g, h, k, _] = r(30 + l);
                    RtTriangle::new(
                        Vec3A::new(a, b, c),
                        Vec3A::new(d, e, f),
                        Vec3A::new(g, h, k),
                    )
                })
                .collect();
            let group = Tri4::pack(&tris)[0];
            let [ox, oy, oz, tmin] = r(1);
            let [dx, dy, dz, tmax] = r(2);
            let d = Vec3A::new(dx, dy, dz).normalize();
            let (tmin, tmax) = (tmin.max(0.0) * 0.5, 0.5 + 2.0 * tmax.abs());
            let ray = Ray {
                origin: Vec3A::new(ox, oy, oz),
                direction: d,
                inv_direction: Vec3A::ZERO,
                tmin,
                tmax,
            };
            let scalar: Vec<u32> = tris.iter().map(|t| t.intersect(&ray).to_bits()).collect();
            let (o, d) = ([ox, oy, oz], d.to_array());
            let lanes = group.intersect_lanes(o, d, tmin, tmax).map(f32::to_bits);
            assert_eq!(lanes.to_vec(), scalar, "ray {i}");
            #[cfg(target_arch = "x86_64")]
            assert_eq!(
                group.intersect_sse(o, d, tmin, tmax).map(f32::to_bits),
                lanes,
                "ray {i}"
            );
            hits += scalar
                .iter()
                .filter(|&&t| f32::from_bits(t).is_finite())
                .count();
        }
        // Both outcomes are exercised.
        assert!(hits > 1_000 && hits < 79_000, "{hits} hits");
    }
}
