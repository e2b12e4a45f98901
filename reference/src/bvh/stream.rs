//! Up to 32 any-hit rays of one region (one origin, one reach: a pixel's AO rays) walked
//! through the wide BVH together, a "ray stream" in the sense of Wald, Gribble, Boulos and
//! Kensler ("SIMD Ray Stream Tracing", 2007) with the stream held as a bit mask per stack
//! entry: each node is fetched once for all the rays still active in it, and each of those
//! rays gets exactly the eight-wide node test it gets alone (`node_test`), so every ray meets
//! the same boxes and leaves, and finds the same answer, as [`Tracer::occluded_in`] — only
//! the walking (stack, node fetches, branches) is shared. A ray leaves the stream at its first
//! hit.

use std::mem::MaybeUninit;

use glam::Vec3;

use crate::bvh::node_test::{self, NodeTest, RayBoxes};
use crate::bvh::wide::{EMPTY, LEAF, Node, STACK, WIDTH};
use crate::bvh::{AFTER_ORIGIN, Region, Tracer, boxes};

/// The most rays one stream walks (the bits of its masks).
pub const STREAM: usize = 32;

impl Tracer {
    /// For each of `dirs` (unit, at most [`STREAM`]) from `region`'s centre: does the segment
    /// to t_max (at most the region's radius) hit anything but primitive `skip`? Bit k of the
    /// answer is ray k's; the same as [`Tracer::occluded_in`] ray by ray.
    pub fn occluded_stream_in(&self, region: &Region, dirs: &[Vec3], tmax: f32, skip: u32) -> u32 {
        assert!(dirs.len() <= STREAM, "{} rays in one stream", dirs.len());
        debug_assert!(
            tmax <= region.radius,
            "t_max {tmax} beyond the region's {}",
            region.radius
        );
        match self.test {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Avx2` is chosen only where the CPU reports AVX2 (NodeTest::best).
            NodeTest::Avx2 => unsafe { stream_avx2(self, region, dirs, tmax, skip) },
            _ => walk(self, region, dirs, tmax, skip, node_test::portable),
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn stream_avx2(tracer: &Tracer, region: &Region, dirs: &[Vec3], tmax: f32, skip: u32) -> u32 {
    // SAFETY: this function runs only with AVX2 enabled.
    walk(tracer, region, dirs, tmax, skip, |n, r, t| unsafe {
        node_test::avx2(n, r, t)
    })
}

#[inline(always)]
fn walk(
    tracer: &Tracer,
    region: &Region,
    dirs: &[Vec3],
    tmax: f32,
    skip: u32,
    test: impl Fn(&Node, &RayBoxes, f32) -> (u32, [f32; WIDTH]),
) -> u32 {
    let n = dirs.len();
    let bvh = &tracer.bvh;
    if n == 0 || bvh.nodes.is_empty() || region.entry == EMPTY {
        return 0;
    }
    let all = if n == STREAM {
        u32::MAX
    } else {
        (1u32 << n) - 1
    };
    let origin = region.center;
    let mut rays = [const { MaybeUninit::<RayBoxes>::uninit() }; STREAM];
    for (r, d) in rays.iter_mut().zip(dirs) {
        r.write(boxes(origin, *d));
    }
    let skip = tracer.slot(skip);
    let mut occluded = 0u32;
    // (child code, the rays that meet its box); a level leaves at most seven siblings behind.
    let mut stack = [const { MaybeUninit::<(u32, u32)>::uninit() }; STACK];
    stack[0].write((region.entry, all));
    let mut top = 1usize;
    while top > 0 {
        top -= 1;
        // SAFETY: entries below `top` were written by the pushes.
        let (code, mask) = unsafe { stack[top].assume_init() };
        let mut live = mask & !occluded;
        if live == 0 {
            continue;
        }
        if code & LEAF != 0 {
            let leaf = bvh.leaf_of(code);
            while live != 0 {
                let r = live.trailing_zeros() as usize;
                live &= live - 1;
                let mut hit = false;
                tracer.leaf_hits(leaf, origin, dirs[r], AFTER_ORIGIN, tmax, |s, _| {
                    hit = s != skip;
                    hit
                });
                occluded |= (hit as u32) << r;
            }
            if occluded == all {
                return occluded;
            }
            continue;
        }
        let node = &bvh.nodes[code as usize];
        // Each live ray's own node test, its hits scattered into per-child masks.
        let mut meets = [0u32; WIDTH];
        while live != 0 {
            let r = live.trailing_zeros() as usize;
            live &= live - 1;
            // SAFETY: rays 0..n were written above, and masks hold no bit at or above n.
            let ray = unsafe { rays[r].assume_init_ref() };
            let (mut m, _) = test(node, ray, tmax);
            while m != 0 {
                let c = m.trailing_zeros() as usize;
                m &= m - 1;
                meets[c] |= 1 << r;
            }
        }
        // Inner children pushed first, leaves last, so that leaves (where rays may stop) are
        // taken first.
        for leaves in [false, true] {
            for c in 0..WIDTH {
                let child = node.child[c];
                if meets[c] != 0 && ((child & LEAF != 0) == leaves) {
                    stack[top].write((child, meets[c]));
                    top += 1;
                }
            }
        }
    }
    occluded
}
