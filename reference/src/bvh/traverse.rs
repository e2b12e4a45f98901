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

/// What a query does at a leaf. (A trait with an always-inlined method rather than a closure:
/// a closure defined outside the AVX2 function would be compiled without AVX2 and called, not
/// inlined, once per leaf.)
pub trait Leaves {
    /// The leaf's triangles, given the current t_max.
    fn visit(&mut self, leaf: Leaf, tmax: f32) -> Visit;
}

/// Walk `bvh` from the node or leaf `start` (0: the root; see [`WideBvh::entry_for`]) along
/// the ray from t = 0 to `tmax`, calling `leaves` for each leaf whose box the ray meets, with
/// the current t_max.
/// `SORTED`: visit children nearest first (what a closest-hit ray wants); an any-hit ray
/// takes them in slot order and saves the sort.
#[inline]
pub fn traverse<const SORTED: bool>(
    bvh: &WideBvh,
    test: NodeTest,
    start: u32,
    ray: &RayBoxes,
    tmax: f32,
    leaf: &mut impl Leaves,
) {
    match test {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `Avx2` is chosen only where the CPU reports AVX2 (NodeTest::best).
        NodeTest::Avx2 => unsafe { traverse_avx2::<SORTED>(bvh, start, ray, tmax, leaf) },
        _ => walk::<SORTED>(bvh, start, ray, tmax, leaf, node_test::portable),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn traverse_avx2<const SORTED: bool>(
    bvh: &WideBvh,
    start: u32,
    ray: &RayBoxes,
    tmax: f32,
    leaf: &mut impl Leaves,
) {
    // SAFETY: this function runs only with AVX2 enabled. The ray's constants are broadcast
    // once, for every node of the walk.
    let prepared = unsafe { node_test::Avx2Ray::new(ray) };
    walk::<SORTED>(bvh, start, ray, tmax, leaf, |n, _, t| unsafe {
        prepared.test(n, t)
    })
}

/// The walk itself, with the node test given (also the ray streams' walk for a ray that goes
/// on alone: [`crate::bvh::stream`]).
#[inline(always)]
pub(crate) fn walk<const SORTED: bool>(
    bvh: &WideBvh,
    start: u32,
    ray: &RayBoxes,
    mut tmax: f32,
    leaf: &mut impl Leaves,
    test: impl Fn(&crate::bvh::wide::Node, &RayBoxes, f32) -> (u32, [f32; WIDTH]),
) {
    if bvh.nodes.is_empty() || start == EMPTY {
        return;
    }
    // (child code, entry distance); a node is at most MAX_DEPTH deep and each level leaves
    // at most seven siblings behind, so STACK entries suffice.
    let mut stack = [const { MaybeUninit::<(u32, f32)>::uninit() }; STACK];
    let mut top = 0usize;
    let mut next = Some((start, 0.0f32));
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
            match leaf.visit(bvh.leaf_of(code), tmax) {
                Visit::Continue(t) => tmax = t,
                Visit::Stop => return,
            }
            continue;
        }
        let node = &bvh.nodes[code as usize];
        let (mut mask, dist) = test(node, ray, tmax);
        // The children met, in the order they are to be visited. An any-hit ray takes its
        // leaves first (it may stop there), then its inner children, each in slot order: both
        // sets are bit masks (a leaf's code has the top bit), pushed highest slot first, inner
        // children below the leaves, so that the pops give that order without a sort. (One
        // call site of `leaf` keeps it inlined: leaves are visited as they are popped.)
        if !SORTED {
            let leaf_bits = node
                .child
                .iter()
                .enumerate()
                .fold(0u32, |m, (c, &code)| m | (code >> 31) << c);
            for mut set in [mask & !leaf_bits, mask & leaf_bits] {
                while set != 0 {
                    let c = 31 - set.leading_zeros() as usize;
                    set &= !(1 << c);
                    debug_assert_ne!(node.child[c], EMPTY);
                    // Its entry distance is not kept: an any-hit walk never shrinks t_max,
                    // and every child in the mask is entered within it (t_near ≤ t_far ≤
                    // t_max), so the pop's cut-off could never apply.
                    stack[top].write((node.child[c], 0.0));
                    top += 1;
                }
            }
            continue;
        }
        // A closest-hit ray takes them nearest first (insertion sort of at most eight), so
        // that the nearest leaf shrinks t_max before the farther ones are reached.
        let mut hits = [(0u32, 0.0f32); WIDTH];
        let mut count = 0;
        while mask != 0 {
            let c = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let entry = (node.child[c], dist[c]);
            debug_assert_ne!(entry.0, EMPTY);
            let mut k = count;
            while k > 0 && hits[k - 1].1 > entry.1 {
                hits[k] = hits[k - 1];
                k -= 1;
            }
            hits[k] = entry;
            count += 1;
        }
        if count == 0 {
            continue;
        }
        // The first next; the others pushed last first.
        for &entry in hits[1..count].iter().rev() {
            stack[top].write(entry);
            top += 1;
        }
        next = Some(hits[0]);
    }
}
