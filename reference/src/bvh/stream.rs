//! Up to 32 rays of one region (one origin, one reach: a pixel's AO rays) walked through the
//! wide BVH together, a "ray stream" in the sense of Wald, Gribble, Boulos and
//! Kensler ("SIMD Ray Stream Tracing", 2007) with the stream held as a bit mask per stack
//! entry: each node is fetched once for all the rays still active in it, and each of those
//! rays gets exactly the eight-wide node test it gets alone (`node_test`), so every ray meets
//! the same boxes and leaves, and finds the same answer, as [`Tracer::occluded_in`] and
//! [`Tracer::closest_skipping_in`] — only the walking (stack, node fetches, branches) is
//! shared. An any-hit ray leaves the stream at its first hit; a closest-hit ray's t_max shrinks
//! to its best hit (the smallest t, then the smallest primitive id: the answer does not depend
//! on the order leaves are met in).

use std::mem::MaybeUninit;

use glam::Vec3;

use crate::bvh::node_test::{self, NodeTest, RayBoxes};
use crate::bvh::traverse::{Leaves, Visit, walk as walk_alone};
use crate::bvh::wide::{EMPTY, LEAF, Leaf, Node, STACK, WIDTH};
use crate::bvh::{AFTER_ORIGIN, Hit, Region, Tracer, boxes, closer};

/// The most rays one stream walks (the bits of its masks).
pub const STREAM: usize = 32;

impl Tracer {
    /// For each ray k of `dirs` (unit, at most [`STREAM`]) whose bit is set in `traced`, from
    /// `region`'s centre: does the segment to t_max hit anything but primitive `skip`? (The
    /// walk starts at the region's node where t_max is within its radius, else at the root.) Bit k of the answer is ray k's (0 for a ray not traced); the same
    /// as [`Tracer::occluded_in`] ray by ray.
    pub fn occluded_stream_in(
        &self,
        region: &Region,
        dirs: &[Vec3],
        traced: u32,
        tmax: f32,
        skip: u32,
    ) -> u32 {
        let mut q = AnyHit {
            skip: self.slot(skip),
            occluded: 0,
        };
        self.stream(region, dirs, traced, tmax, &mut q);
        q.occluded
    }

    /// For each ray k of `dirs` whose bit is set in `traced`, from `region`'s centre, the
    /// closest hit with t ∈ (0, t_max] but on primitive `skip`, into `hits[k]` (`None` for a
    /// ray not traced): the same as [`Tracer::closest_skipping_in`] ray by ray.
    pub fn closest_stream_in(
        &self,
        region: &Region,
        dirs: &[Vec3],
        traced: u32,
        tmax: f32,
        skip: u32,
        hits: &mut [Option<Hit>],
    ) {
        assert_eq!(hits.len(), dirs.len());
        let mut q = Closest {
            skip: self.slot(skip),
            best: [None; STREAM],
        };
        self.stream(region, dirs, traced, tmax, &mut q);
        hits.copy_from_slice(&q.best[..dirs.len()]);
    }

    fn stream(
        &self,
        region: &Region,
        dirs: &[Vec3],
        traced: u32,
        tmax: f32,
        q: &mut impl StreamLeaves,
    ) {
        assert!(dirs.len() <= STREAM, "{} rays in one stream", dirs.len());
        match self.test {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Avx2` is chosen only where the CPU reports AVX2 (NodeTest::best).
            NodeTest::Avx2 => unsafe { stream_avx2(self, region, dirs, traced, tmax, q) },
            _ => walk(self, region, dirs, traced, tmax, q, node_test::portable),
        }
    }
}

/// What a stream's query does when one of its rays reaches a leaf.
trait StreamLeaves {
    /// Whether a ray that goes on alone visits children nearest first (closest hits).
    const SORTED: bool;

    /// Ray `r` (from `origin` along `dir`, its current t_max `tmax`) at `leaf`: its new t_max,
    /// or `None` when the ray is done.
    fn visit(
        &mut self,
        tracer: &Tracer,
        leaf: Leaf,
        r: usize,
        origin: Vec3,
        dir: Vec3,
        tmax: f32,
    ) -> Option<f32>;
}

/// Any-hit rays: done at the first hit that is not the skipped primitive.
struct AnyHit {
    skip: u32,
    occluded: u32,
}

impl StreamLeaves for AnyHit {
    const SORTED: bool = false;
    #[inline(always)]
    fn visit(
        &mut self,
        tracer: &Tracer,
        leaf: Leaf,
        r: usize,
        o: Vec3,
        d: Vec3,
        tmax: f32,
    ) -> Option<f32> {
        let (skip, mut hit) = (self.skip, false);
        tracer.leaf_hits(leaf, o, d, AFTER_ORIGIN, tmax, |s, _| {
            hit = s != skip;
            hit
        });
        self.occluded |= (hit as u32) << r;
        (!hit).then_some(tmax)
    }
}

/// Closest-hit rays: the smallest t, ties to the smaller primitive id (as `Tracer`'s own).
struct Closest {
    skip: u32,
    best: [Option<Hit>; STREAM],
}

impl StreamLeaves for Closest {
    const SORTED: bool = true;
    #[inline(always)]
    fn visit(
        &mut self,
        tracer: &Tracer,
        leaf: Leaf,
        r: usize,
        o: Vec3,
        d: Vec3,
        tmax: f32,
    ) -> Option<f32> {
        let (skip, best, prim_of) = (self.skip, &mut self.best[r], &tracer.prim_of);
        let mut shrunk = tmax;
        tracer.leaf_hits(leaf, o, d, AFTER_ORIGIN, tmax, |s, t| {
            let prim = prim_of[s as usize];
            if s != skip && closer(best, t, prim) {
                *best = Some(Hit { t, prim });
                shrunk = t;
            }
            false
        });
        Some(shrunk)
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn stream_avx2(
    tracer: &Tracer,
    region: &Region,
    dirs: &[Vec3],
    traced: u32,
    tmax: f32,
    q: &mut impl StreamLeaves,
) {
    // SAFETY: this function runs only with AVX2 enabled.
    walk(tracer, region, dirs, traced, tmax, q, |n, r, t| unsafe {
        node_test::avx2(n, r, t)
    })
}

/// A stream walks its rays together while more than this many meet a node's box. Measured
/// on 2026-12-20 (docs/truth.md): against no switch, 6 lifts the courtyard's unbounded AO
/// truth from 18.3–18.9 to 21.5–21.9 M rays/s and its truth at R = 0.5 m by 3–5 %, and leaves
/// the Cornell box's as they were; 2 gains less, 12 no more.
const ALONE: u32 = 6;

/// One ray of a stream walking a subtree alone, its leaves visited by the stream's query.
struct Alone<'a, Q> {
    tracer: &'a Tracer,
    q: &'a mut Q,
    r: usize,
    origin: Vec3,
    dir: Vec3,
    /// Its t_max so far, and whether it is done.
    reach: f32,
    done: bool,
}

impl<Q: StreamLeaves> Leaves for Alone<'_, Q> {
    #[inline(always)]
    fn visit(&mut self, leaf: Leaf, tmax: f32) -> Visit {
        match self
            .q
            .visit(self.tracer, leaf, self.r, self.origin, self.dir, tmax)
        {
            Some(t) => {
                self.reach = t;
                Visit::Continue(t)
            }
            None => {
                self.done = true;
                Visit::Stop
            }
        }
    }
}

#[inline(always)]
fn walk<Q: StreamLeaves>(
    tracer: &Tracer,
    region: &Region,
    dirs: &[Vec3],
    traced: u32,
    tmax: f32,
    q: &mut Q,
    test: impl Fn(&Node, &RayBoxes, f32) -> (u32, [f32; WIDTH]),
) {
    let n = dirs.len();
    // The traced rays among 0..n.
    let all = traced
        & if n == STREAM {
            u32::MAX
        } else {
            (1u32 << n) - 1
        };
    let bvh = &tracer.bvh;
    let start = region.start(tmax);
    if all == 0 || bvh.nodes.is_empty() || start == EMPTY {
        return;
    }
    let origin = region.center;
    let mut rays = [const { MaybeUninit::<RayBoxes>::uninit() }; STREAM];
    for (r, d) in rays.iter_mut().zip(dirs) {
        r.write(boxes(origin, *d));
    }
    let mut reach = [tmax; STREAM];
    // The rays that are done (an any-hit ray that hit).
    let mut done = 0u32;
    // (child code, the rays that meet its box); a level leaves at most seven siblings behind.
    let mut stack = [const { MaybeUninit::<(u32, u32)>::uninit() }; STACK];
    stack[0].write((start, all));
    let mut top = 1usize;
    while top > 0 {
        top -= 1;
        // SAFETY: entries below `top` were written by the pushes.
        let (code, mask) = unsafe { stack[top].assume_init() };
        let mut live = mask & !done;
        if live == 0 {
            continue;
        }
        if code & LEAF != 0 {
            let leaf = bvh.leaf_of(code);
            while live != 0 {
                let r = live.trailing_zeros() as usize;
                live &= live - 1;
                match q.visit(tracer, leaf, r, origin, dirs[r], reach[r]) {
                    Some(t) => reach[r] = t,
                    None => done |= 1 << r,
                }
            }
            if done == all {
                return;
            }
            continue;
        }
        // Few rays left in this subtree: each walks it alone, with its own stack, which
        // costs less than the stream's bookkeeping once its rays have parted (Embree's switch
        // from packets to single rays: Benthin, Wald, Woop, Ernst and Mark, "Combining Single
        // and Packet-Ray Tracing for Arbitrary Ray Distributions on the Intel MIC
        // Architecture", TVCG 2012). The same boxes and leaves: the same answer per ray.
        if live.count_ones() <= ALONE {
            while live != 0 {
                let r = live.trailing_zeros() as usize;
                live &= live - 1;
                // SAFETY: rays 0..n were written above, and masks hold no bit at or above n.
                let ray = unsafe { rays[r].assume_init_ref() };
                let mut alone = Alone {
                    tracer,
                    q: &mut *q,
                    r,
                    origin,
                    dir: dirs[r],
                    reach: reach[r],
                    done: false,
                };
                if Q::SORTED {
                    walk_alone::<true>(bvh, code, ray, reach[r], &mut alone, &test);
                } else {
                    walk_alone::<false>(bvh, code, ray, reach[r], &mut alone, &test);
                }
                reach[r] = alone.reach;
                done |= (alone.done as u32) << r;
            }
            if done == all {
                return;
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
            let (mut m, _) = test(node, ray, reach[r]);
            while m != 0 {
                let c = m.trailing_zeros() as usize;
                m &= m - 1;
                meets[c] |= 1 << r;
            }
        }
        // Inner children pushed first, leaves last, so that leaves (where rays may stop or
        // shrink their reach) are taken first.
        for leaves in [false, true] {
            for (&child, &rays) in node.child.iter().zip(&meets) {
                if rays != 0 && ((child & LEAF != 0) == leaves) {
                    stack[top].write((child, rays));
                    top += 1;
                }
            }
        }
    }
}
