//! The ray–box test of one wide node: all eight children at once (the slab test of Kay and
//! Kajiya, SIGGRAPH 1986, in the form of Williams et al., "An Efficient and Robust Ray–Box
//! Intersection Algorithm", JGT 2005, that picks each axis's near and far plane by the sign of
//! the ray's direction).
//!
//! For child c and axis a, with origin o, reciprocal direction 1/d (IEEE: ±∞ for ±0):
//!
//!   t_near = max(0, max_a (near_a[c] − o_a) / d_a),   t_far = min(t_max, min_a (far_a[c] − o_a) / d_a),
//!
//! and the ray meets the box iff t_near ≤ t_far. A slab distance that is NaN (0 · ∞: the
//! origin exactly on a plane of a slab the ray runs parallel to) is ignored, which can only
//! widen the interval. Two implementations compute the same bits: eight AVX lanes (chosen at
//! run time where the CPU has AVX2) and a portable loop. `max`/`min` are ordered so that both
//! ignore NaN the same way (`_mm256_max_ps(a, b)` returns b when either is NaN; `f32::max`
//! returns the number).

use crate::bvh::wide::{Node, WIDTH};

/// A ray prepared for node tests.
#[derive(Clone, Copy, Debug)]
pub struct RayBoxes {
    pub origin: [f32; 3],
    pub inv: [f32; 3],
    /// −origin · inv, per axis: a slab distance is then one fused multiply-add.
    pub shift: [f32; 3],
    /// Per axis: where the near and the far planes start among a node's planes taken as one
    /// array ([`Node::planes`]: `lo` then `hi`, eight per axis). The near plane is the box's
    /// `hi` where the direction is negative. Chosen once per ray (as Embree's `nearX`,
    /// `farX`), so a node test selects nothing.
    pub near: [usize; 3],
    pub far: [usize; 3],
}

impl RayBoxes {
    #[inline(always)]
    pub fn new(origin: [f32; 3], dir: [f32; 3]) -> RayBoxes {
        let inv = dir.map(|d| 1.0 / d);
        let hi = 3 * WIDTH;
        let negative = inv.map(|i| i < 0.0);
        RayBoxes {
            origin,
            inv,
            shift: [0, 1, 2].map(|a| -origin[a] * inv[a]),
            near: [0, 1, 2].map(|a| a * WIDTH + if negative[a] { hi } else { 0 }),
            far: [0, 1, 2].map(|a| a * WIDTH + if negative[a] { 0 } else { hi }),
        }
    }

    /// The near and far planes of axis `a` in `node`.
    #[inline(always)]
    fn planes<'n>(&self, node: &'n Node, a: usize) -> (&'n [f32], &'n [f32]) {
        let p = node.planes();
        (
            &p[self.near[a]..self.near[a] + WIDTH],
            &p[self.far[a]..self.far[a] + WIDTH],
        )
    }
}

/// Which implementation of the node test runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeTest {
    /// Eight lanes of AVX (x86-64 with AVX2, detected at run time).
    Avx2,
    /// A loop over the eight children, for every CPU.
    Portable,
}

impl NodeTest {
    /// The fastest this CPU runs.
    pub fn best() -> NodeTest {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            return NodeTest::Avx2;
        }
        NodeTest::Portable
    }

    /// Does this CPU run it?
    pub fn available(self) -> bool {
        self == NodeTest::Portable || NodeTest::best() == NodeTest::Avx2
    }
}

/// The children of `node` the ray meets within [0, t_max]: a bit mask, and each child's t_near.
#[inline(always)]
pub fn portable(node: &Node, r: &RayBoxes, tmax: f32) -> (u32, [f32; WIDTH]) {
    let mut mask = 0u32;
    let mut near = [0.0f32; WIDTH];
    let p = [0, 1, 2].map(|a| r.planes(node, a));
    for c in 0..WIDTH {
        let (mut tn, mut tf) = (0.0f32, tmax);
        for (a, (n, f)) in p.iter().enumerate() {
            tn = n[c].mul_add(r.inv[a], r.shift[a]).max(tn);
            tf = f[c].mul_add(r.inv[a], r.shift[a]).min(tf);
        }
        near[c] = tn;
        mask |= ((tn <= tf) as u32) << c;
    }
    (mask, near)
}

/// The same as [`portable`], eight lanes at once.
///
/// # Safety
/// The CPU must support AVX (true wherever [`NodeTest::best`] chose `Avx2`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
pub unsafe fn avx2(node: &Node, r: &RayBoxes, tmax: f32) -> (u32, [f32; WIDTH]) {
    // SAFETY: the caller's CPU has AVX2 and FMA.
    unsafe { Avx2Ray::new(r).test(node, tmax) }
}

/// A ray's node-test constants in AVX registers, each lane the same: 1/d and −o/d per
/// axis, broadcast once per ray rather than once per node (what a single ray's walk holds
/// for all its nodes).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
pub struct Avx2Ray {
    inv: [std::arch::x86_64::__m256; 3],
    shift: [std::arch::x86_64::__m256; 3],
    near: [usize; 3],
    far: [usize; 3],
}

#[cfg(target_arch = "x86_64")]
impl Avx2Ray {
    /// # Safety
    /// The CPU must support AVX.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub unsafe fn new(r: &RayBoxes) -> Avx2Ray {
        use std::arch::x86_64::*;
        Avx2Ray {
            inv: r.inv.map(|i| _mm256_set1_ps(i)),
            shift: r.shift.map(|s| _mm256_set1_ps(s)),
            near: r.near,
            far: r.far,
        }
    }

    /// [`avx2`]'s test: the children met within [0, t_max], and their t_near.
    ///
    /// # Safety
    /// The CPU must support AVX and FMA.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub unsafe fn test(&self, node: &Node, tmax: f32) -> (u32, [f32; WIDTH]) {
        use std::arch::x86_64::*;
        let mut tn = _mm256_setzero_ps();
        let mut tf = _mm256_set1_ps(tmax);
        let planes = node.planes().as_ptr();
        for a in 0..3 {
            // SAFETY: `near` and `far` are below 48 − 8 and multiples of 8 (RayBoxes::new),
            // and `Node` is 32-byte aligned: each load reads 32 aligned bytes of its planes.
            let (n, f) = unsafe {
                (
                    _mm256_load_ps(planes.add(self.near[a])),
                    _mm256_load_ps(planes.add(self.far[a])),
                )
            };
            tn = _mm256_max_ps(_mm256_fmadd_ps(n, self.inv[a], self.shift[a]), tn);
            tf = _mm256_min_ps(_mm256_fmadd_ps(f, self.inv[a], self.shift[a]), tf);
        }
        let mask = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(tn, tf)) as u32;
        let mut near = [0.0f32; WIDTH];
        // SAFETY: `near` holds eight f32; an unaligned store.
        unsafe { _mm256_storeu_ps(near.as_mut_ptr(), tn) };
        (mask, near)
    }
}
