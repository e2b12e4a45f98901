//! Traversal of the wide BVH for one ray: a depth-first walk with a fixed stack (no allocation
//! per ray), children visited nearest first (by their boxes' entry distance, so that a
//! closest-hit search shrinks its t_max early), entries popped beyond the current t_max
//! skipped. The leaf callback decides what a hit means: any-hit rays stop at the first,
//! closest-hit rays shrink t_max, all-hit rays see every one.

use std::mem::MaybeUninit;

use crate::bvh::node_test::{self, NodeTest, RayBoxes};
use crate::bvh::wide::{EMPTY, LEAF, Leaf, STACK, WIDTH, WideBvh};

/// What the leaf callback tells the traversal.
pub enum Visit {
    /// Go on, with this t_max (unchanged or shrunk).
    Continue(f32),
    /// Stop: the answer is known.
    Stop,
}

/// Walk `bvh` along the ray from t = 0 to `tmax`, calling `leaf` for each leaf whose box the
/// ray meets (nearest box first), with the current t_max.
/// `SORTED`: visit children nearest first (what a closest-hit ray wants); an any-hit ray
/// takes them in slot order and saves the sort.
#[inline]
pub fn traverse<const SORTED: bool>(
    bvh: &WideBvh,
    test: NodeTest,
    ray: &RayBoxes,
    tmax: f32,
    leaf: impl FnMut(Leaf, f32) -> Visit,
) {
    match test {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `Avx2` is chosen only where the CPU reports AVX2 (NodeTest::best).
        NodeTest::Avx2 => unsafe { traverse_avx2::<SORTED>(bvh, ray, tmax, leaf) },
        _ => walk::<SORTED>(bvh, ray, tmax, leaf, node_test::portable),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn traverse_avx2<const SORTED: bool>(
    bvh: &WideBvh,
    ray: &RayBoxes,
    tmax: f32,
    leaf: impl FnMut(Leaf, f32) -> Visit,
) {
    // SAFETY: this function runs only with AVX2 enabled.
    walk::<SORTED>(bvh, ray, tmax, leaf, |n, r, t| unsafe {
        node_test::avx2(n, r, t)
    })
}

#[inline(always)]
fn walk<const SORTED: bool>(
    bvh: &WideBvh,
    ray: &RayBoxes,
    mut tmax: f32,
    mut leaf: impl FnMut(Leaf, f32) -> Visit,
    test: impl Fn(&crate::bvh::wide::Node, &RayBoxes, f32) -> (u32, [f32; WIDTH]),
) {
    if bvh.nodes.is_empty() {
        return;
    }
    // (child code, entry distance); a node is at most MAX_DEPTH deep and each level leaves
    // at most seven siblings behind, so STACK entries suffice.
    let mut stack = [const { MaybeUninit::<(u32, f32)>::uninit() }; STACK];
    let mut top = 0usize;
    let mut next = Some((0u32, 0.0f32));
    loop {
        let (code, near) = match next.take() {
            Some(entry) => entry,
            None => {
                if top == 0 {
                    return;
                }
                top -= 1;
                // SAFETY: entries below `top` were written by the pushes below.
                unsafe { stack[top].assume_init() }
            }
        };
        if near > tmax {
            continue;
        }
        if code & LEAF != 0 {
            match leaf(bvh.leaf_of(code), tmax) {
                Visit::Continue(t) => tmax = t,
                Visit::Stop => return,
            }
            continue;
        }
        let node = &bvh.nodes[code as usize];
        let (mut mask, dist) = test(node, ray, tmax);
        // Leaves met are intersected at once (an any-hit ray may stop there); the inner
        // children met are sorted nearest first (insertion sort of at most eight).
        let mut hits = [(0u32, 0.0f32); WIDTH];
        let mut count = 0;
        while mask != 0 {
            let c = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let entry = (node.child[c], dist[c]);
            debug_assert_ne!(entry.0, EMPTY);
            if entry.0 & LEAF != 0 {
                if entry.1 <= tmax {
                    match leaf(bvh.leaf_of(entry.0), tmax) {
                        Visit::Continue(t) => tmax = t,
                        Visit::Stop => return,
                    }
                }
                continue;
            }
            let mut k = count;
            while SORTED && k > 0 && hits[k - 1].1 > entry.1 {
                hits[k] = hits[k - 1];
                k -= 1;
            }
            hits[k] = entry;
            count += 1;
        }
        if count == 0 {
            continue;
        }
        // The nearest next; the others pushed farthest first.
        for &entry in hits[1..count].iter().rev() {
            stack[top].write(entry);
            top += 1;
        }
        next = Some(hits[0]);
    }
}
