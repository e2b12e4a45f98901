// Traversal of the CPU's eight-wide BVH (twin of ssgi_reference::bvh: the same nodes, the
// same leaves, the same Möller–Trumbore formula), one invocation per ray, a fixed stack.
//
// Layout (gpu/src/truth.rs): per node, per child c, two vec4: (lo.xyz, code as f32 bits) and
// (hi.xyz, 0); a leaf code is LEAF | count << 28 | first slot, or LEAF | index into
// `bvh_leaves` (count 0); an empty slot is 0xffffffff. Per triangle slot, four vec4: (v0, the
// slot's mesh primitive id as f32 bits), e1 = v0 − v1, e2 = v2 − v0, n = e1 × e2 (obvhs'
// layout). WGSL leaves the fusing of a·b + c to the compiler, so a t may differ from the
// CPU's in its last bits: a ray's hit decision can differ where it passes within about 1e-6
// (relative) of a triangle's edge or of its range's end — the parity tests allow for exactly
// that.
//
// A traversal is a walk (`BvhWalk`) that yields the ray's hits one at a time in traversal
// order (`bvh_next_hit`), as the CPU's `Tracer::for_each_hit` visits them; the closest and
// any hit (`bvh_trace`) are walks that shorten the ray at each hit.

// Twin of ssgi_reference::params::TruthParams, the truths' block.
struct TruthParams {
    image: vec4<u32>,     // (width, height, rays per pixel, seed)
    settings: vec4<f32>,  // AO: (R, 1/R², uniform weight, quadratic falloff); others: (R, …)
}

const BVH_LEAF: u32 = 0x80000000u;
const BVH_EMPTY: u32 = 0xffffffffu;
const BVH_STACK: u32 = 192u;
// The nearest hit that counts (ssgi_reference::bvh::AFTER_ORIGIN, the smallest positive f32).
const AFTER_ORIGIN: f32 = 1.4e-45;
// The largest f32: an unbounded ray's range.
const UNBOUNDED: f32 = 3.40282347e38;

@group(0) @binding(10) var<storage, read> bvh_nodes: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> bvh_leaves: array<vec2<u32>>;
@group(0) @binding(12) var<storage, read> bvh_tris: array<vec4<f32>>;

// Möller–Trumbore: t of triangle slot s along (o, d) within [tmin, tmax], or -1.
fn bvh_triangle(s: u32, o: vec3<f32>, d: vec3<f32>, tmin: f32, tmax: f32) -> f32 {
    let v0 = bvh_tris[4u * s].xyz;
    let e1 = bvh_tris[4u * s + 1u].xyz;
    let e2 = bvh_tris[4u * s + 2u].xyz;
    let ng = bvh_tris[4u * s + 3u].xyz;
    let c = v0 - o;
    let r = cross(d, c);
    let inv_det = 1.0 / dot(ng, d);
    let u = dot(r, e2) * inv_det;
    let v = dot(r, e1) * inv_det;
    let w = 1.0 - u - v;
    // As obvhs: a −0 coordinate counts as outside.
    let signs = bitcast<u32>(u) | bitcast<u32>(v) | bitcast<u32>(w);
    if inv_det != 0.0 && (signs & 0x80000000u) == 0u {
        let t = dot(ng, c) * inv_det;
        if t >= tmin && t <= tmax {
            return t;
        }
    }
    return -1.0;
}

// The first slot and count of leaf `code`.
fn bvh_leaf(code: u32) -> vec2<u32> {
    let count = (code >> 28u) & 7u;
    if count != 0u {
        return vec2<u32>(code & 0x0fffffffu, count);
    }
    return bvh_leaves[code & 0x0fffffffu];
}

struct BvhHit {
    // t of the hit (−1: none) and its mesh primitive id.
    t: f32,
    prim: u32,
}

// A ray's traversal in progress: the ray, its range (0, tmax] (a caller may shorten it
// between hits), the primitive it ignores, the nodes still to visit and the rest of the
// leaf being tested (next slot, slots left).
struct BvhWalk {
    o: vec3<f32>,
    d: vec3<f32>,
    inv: vec3<f32>,
    tmax: f32,
    skip: u32,
    top: u32,
    slot: u32,
    left: u32,
    stack: array<u32, 192>,
}

// Start the walk of unit d from o within (0, tmax], ignoring primitive `skip`.
fn bvh_walk_start(walk: ptr<function, BvhWalk>, o: vec3<f32>, d: vec3<f32>, tmax: f32, skip: u32) {
    // 1/d with IEEE's ±∞ for ±0 is not guaranteed by WGSL: a component below 1e-30 becomes
    // ±1e-30, whose slab distances (≥ 1e24 times a box's margin) are as unbounded.
    let tiny = abs(d) < vec3<f32>(1e-30);
    let plus = select(vec3<f32>(-1e-30), vec3<f32>(1e-30), d >= vec3<f32>(0.0));
    (*walk).o = o;
    (*walk).d = d;
    (*walk).inv = 1.0 / select(d, plus, tiny);
    (*walk).tmax = tmax;
    (*walk).skip = skip;
    (*walk).stack[0] = 0u;
    (*walk).top = 1u;
    (*walk).left = 0u;
}

// The walk's next hit within its range (t < 0: no more).
fn bvh_next_hit(walk: ptr<function, BvhWalk>) -> BvhHit {
    let o = (*walk).o;
    let d = (*walk).d;
    let inv = (*walk).inv;
    loop {
        // The rest of the current leaf.
        while (*walk).left > 0u {
            let s = (*walk).slot;
            (*walk).slot = s + 1u;
            (*walk).left -= 1u;
            let first = bvh_tris[4u * s];
            let prim = bitcast<u32>(first.w);
            if prim == (*walk).skip {
                continue;
            }
            let t = bvh_triangle(s, o, d, AFTER_ORIGIN, (*walk).tmax);
            if t >= 0.0 {
                return BvhHit(t, prim);
            }
        }
        if (*walk).top == 0u {
            return BvhHit(-1.0, 0u);
        }
        (*walk).top -= 1u;
        let code = (*walk).stack[(*walk).top];
        if (code & BVH_LEAF) != 0u {
            let leaf = bvh_leaf(code);
            (*walk).slot = leaf.x;
            (*walk).left = leaf.y;
            continue;
        }
        let tmax = (*walk).tmax;
        for (var c = 0u; c < 8u; c++) {
            let a = bvh_nodes[16u * code + 2u * c];
            let b = bvh_nodes[16u * code + 2u * c + 1u];
            let child = bitcast<u32>(a.w);
            if child == BVH_EMPTY {
                continue;
            }
            let t0 = (a.xyz - o) * inv;
            let t1 = (b.xyz - o) * inv;
            let near = min(t0, t1);
            let far = max(t0, t1);
            let tn = max(max(near.x, near.y), max(near.z, 0.0));
            // 1 + 2γ₃ (Ize 2013) on the exit distance keeps the test conservative.
            let tf = min(min(far.x, far.y), min(far.z, tmax)) * 1.0000004;
            if tn <= tf && (*walk).top < BVH_STACK {
                (*walk).stack[(*walk).top] = child;
                (*walk).top += 1u;
            }
        }
    }
    return BvhHit(-1.0, 0u);
}

// The closest hit (smallest t, then primitive id, as the CPU) along unit d within
// (0, tmax], ignoring primitive `skip`; with `any`, the first hit found.
fn bvh_trace(o: vec3<f32>, d: vec3<f32>, tmax: f32, skip: u32, any: bool) -> BvhHit {
    var walk: BvhWalk;
    bvh_walk_start(&walk, o, d, tmax, skip);
    var best = BvhHit(-1.0, 0u);
    loop {
        let hit = bvh_next_hit(&walk);
        if hit.t < 0.0 {
            break;
        }
        if best.t < 0.0 || hit.t < best.t || (hit.t == best.t && hit.prim < best.prim) {
            best = hit;
            if any {
                break;
            }
            // Later hits must be as near (a tie goes to the smaller primitive id).
            walk.tmax = hit.t;
        }
    }
    return best;
}

// Twin of ssgi_reference::bvh::offset_origin (Wächter and Binder, Ray Tracing Gems ch. 6).
fn offset_component(p: f32, n: f32) -> f32 {
    if abs(p) < 1.0 / 32.0 {
        return p + (1.0 / 65536.0) * n;
    }
    var step = i32(256.0 * n);
    if p < 0.0 {
        step = -step;
    }
    return bitcast<f32>(bitcast<i32>(p) + step);
}

fn offset_origin(p: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(offset_component(p.x, n.x), offset_component(p.y, n.y), offset_component(p.z, n.z));
}
