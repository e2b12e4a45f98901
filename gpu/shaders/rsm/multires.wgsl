// Multi-resolution splatting: twin of ssgi_reference::rsm::multires (see it for the pyramid,
// the uniformity tests and the per-texel patch rule). One module, five entry points, dispatched
// in this order by gpu/src/rsm/multires.rs:
//   base           one thread per pixel: the level-0 node of the pyramid;
//   reduce         one thread per level-ℓ texel (ℓ = 1..L): merge the four nodes below;
//   list           one thread per level-ℓ texel (every ℓ): append the patches to a list;
//   shade_args     one thread: the shading's workgroup counts from the list's length, for
//                an indirect dispatch (the whole technique is one submission, no readback);
//   shade          one thread per listed patch: E_patch = Σ_v E_v(x̄, n̄), VPLs in index order;
//   merge_patches  one thread per pixel: L = ρ/π · E, E of the patch above it or interpolated
//                between the patches of its level around it (rsm::multires::merge_bilinear).
// The list's order depends on the atomics, but every patch writes its own texel's slot, so
// the image does not.

// Threads per row of the `shade` dispatch.
const SHADE_ROW: u32 = 1024u;

const F32_MAX: f32 = 3.40282347e38;

struct RsmMultiresParams {
    inv_view_x: vec4<f32>,
    inv_view_y: vec4<f32>,
    inv_view_z: vec4<f32>,
    inv_view_w: vec4<f32>,
    width: u32,
    height: u32,
    top: u32,
    pad: u32,
    level: u32,
    vpl_count: u32,
    /// Ray-march steps of the occlusion test (common/rsm_occlusion.wgsl; 0: none).
    occlusion_steps: u32,
    /// 1: merge bilinearly, 0: nearest.
    bilinear: u32,
    /// (τ_z, τ_n, 0, 0).
    thresholds: vec4<f32>,
    /// Per level: (width, height, index of its first node, 0).
    levels: array<vec4<u32>, 11>,
    /// World → clip space, for the occlusion test.
    view_proj: mat4x4<f32>,
}

@group(0) @binding(0) var<uniform> params: RsmMultiresParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
@group(0) @binding(3) var gbuffer_albedo: texture_2d<u32>;
@group(0) @binding(4) var<storage, read> rsm_position: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> rsm_normal: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> rsm_flux: array<vec4<f32>>;
// Five vec4 per node: (z_min, z_max, count, all covered), n_min, n_max, Σ position, Σ normal.
@group(0) @binding(7) var<storage, read_write> pyramid: array<vec4<f32>>;
// E of each node that is a patch.
@group(0) @binding(8) var<storage, read_write> irradiance: array<vec4<f32>>;
// The patches: (level, node index).
@group(0) @binding(9) var<storage, read_write> patches: array<vec2<u32>>;
@group(0) @binding(10) var<storage, read_write> patch_counter: array<atomic<u32>>;
@group(0) @binding(11) var<storage, read_write> radiance: array<vec4<f32>>;

struct Node {
    z: vec4<f32>,
    n_min: vec3<f32>,
    n_max: vec3<f32>,
    position_sum: vec3<f32>,
    normal_sum: vec3<f32>,
}

// Node::EMPTY: no pixel.
fn empty_node() -> Node {
    return Node(vec4<f32>(F32_MAX, 0.0, 0.0, 1.0), vec3<f32>(F32_MAX), vec3<f32>(-F32_MAX), vec3<f32>(0.0), vec3<f32>(0.0));
}

fn node_index(level: u32, x: u32, y: u32) -> u32 {
    let l = params.levels[level];
    return l.z + y * l.x + x;
}

fn load_node(i: u32) -> Node {
    let b = 5u * i;
    return Node(pyramid[b], pyramid[b + 1u].xyz, pyramid[b + 2u].xyz, pyramid[b + 3u].xyz, pyramid[b + 4u].xyz);
}

fn store_node(i: u32, n: Node) {
    let b = 5u * i;
    pyramid[b] = n.z;
    pyramid[b + 1u] = vec4<f32>(n.n_min, 0.0);
    pyramid[b + 2u] = vec4<f32>(n.n_max, 0.0);
    pyramid[b + 3u] = vec4<f32>(n.position_sum, 0.0);
    pyramid[b + 4u] = vec4<f32>(n.normal_sum, 0.0);
}

fn merge(a: Node, o: Node) -> Node {
    return Node(
        vec4<f32>(min(a.z.x, o.z.x), max(a.z.y, o.z.y), a.z.z + o.z.z, min(a.z.w, o.z.w)),
        min(a.n_min, o.n_min),
        max(a.n_max, o.n_max),
        a.position_sum + o.position_sum,
        a.normal_sum + o.normal_sum,
    );
}

// Node::uniform: every pixel covered and, above level 0,
// z_max − z_min ≤ τ_z z_min and ‖n_max − n_min‖² ≤ 2 (1 − τ_n).
fn is_uniform(level: u32, x: u32, y: u32) -> bool {
    let n = load_node(node_index(level, x, y));
    if n.z.w == 0.0 || n.z.z == 0.0 {
        return false;
    }
    if level == 0u {
        return true;
    }
    let d = n.n_max - n.n_min;
    return n.z.y - n.z.x <= params.thresholds.x * n.z.x
        && d.x * d.x + d.y * d.y + d.z * d.z <= 2.0 * (1.0 - params.thresholds.y);
}

fn is_patch(level: u32, x: u32, y: u32) -> bool {
    return is_uniform(level, x, y) && (level == params.top || !is_uniform(level + 1u, x / 2u, y / 2u));
}

// Twin of Pyramid::patch_level for a covered pixel: the highest level whose texel above it
// is uniform.
fn patch_level(pixel: vec2<u32>) -> u32 {
    var level = 0u;
    while level < params.top && is_uniform(level + 1u, pixel.x >> (level + 1u), pixel.y >> (level + 1u)) {
        level += 1u;
    }
    return level;
}

// Twin of Node::agrees: the node's mean depth and normal within the refinement's thresholds
// of the pixel's depth z and normal n, written without divisions.
fn agrees(node: Node, z: f32, n: vec3<f32>) -> bool {
    let c = node.z.z;
    return abs(-node.position_sum.z - c * z) <= params.thresholds.x * z * c
        && dot(node.normal_sum, n) >= params.thresholds.y * length(node.normal_sum);
}

// Twin of rsm::multires::merge_bilinear: bilinear between the four level texels around the
// pixel centre that are patches at that level and agree with the pixel's depth z and normal
// n (the pixel's own texel always counts), weights renormalised.
fn merge_bilinear(level: u32, pixel: vec2<u32>, z: f32, n: vec3<f32>) -> vec3<f32> {
    let size = params.levels[level].xy;
    let side = f32(1u << level);
    let u = (f32(pixel.x) + 0.5) / side - 0.5;
    let v = (f32(pixel.y) + 0.5) / side - 0.5;
    let x0 = floor(u);
    let y0 = floor(v);
    let fx = u - x0;
    let fy = v - y0;
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    for (var c = 0u; c < 4u; c++) {
        let dx = c & 1u;
        let dy = c >> 1u;
        let x = x0 + f32(dx);
        let y = y0 + f32(dy);
        if x < 0.0 || y < 0.0 || x >= f32(size.x) || y >= f32(size.y) {
            continue;
        }
        if !is_patch(level, u32(x), u32(y)) {
            continue;
        }
        let own = all(vec2<u32>(u32(x), u32(y)) == (pixel >> vec2<u32>(level)));
        if !own && !agrees(load_node(node_index(level, u32(x), u32(y))), z, n) {
            continue;
        }
        let wt = select(fx, 1.0 - fx, dx == 0u) * select(fy, 1.0 - fy, dy == 0u);
        sum += irradiance[node_index(level, u32(x), u32(y))].xyz * wt;
        weight += wt;
    }
    return sum / weight;
}

// One entry point per step, each its own pipeline (gpu/src/rsm/multires.rs).

// The threads of a per-texel step of level `params.level` that lie inside it.
fn inside_level(id: vec3<u32>) -> bool {
    let size = params.levels[params.level].xy;
    return id.x < size.x && id.y < size.y;
}

// One thread per pixel: the level-0 node of the pyramid.
@compute @workgroup_size(8, 8)
fn base(@builtin(global_invocation_id) id: vec3<u32>) {
    if !inside_level(id) {
        return;
    }
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    var n = empty_node();
    n.z.w = 0.0;
    if pd.w > 0.0 {
        let normal = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
        n = Node(vec4<f32>(pd.w, pd.w, 1.0, 1.0), normal, normal, pd.xyz, normal);
    }
    store_node(node_index(0u, id.x, id.y), n);
}

// One thread per level-ℓ texel (ℓ ≥ 1): merge the four nodes below.
@compute @workgroup_size(8, 8)
fn reduce(@builtin(global_invocation_id) id: vec3<u32>) {
    if !inside_level(id) {
        return;
    }
    let below = params.levels[params.level - 1u].xy;
    var n = empty_node();
    for (var c = 0u; c < 4u; c++) {
        let child = 2u * id.xy + vec2<u32>(c & 1u, c >> 1u);
        if child.x < below.x && child.y < below.y {
            n = merge(n, load_node(node_index(params.level - 1u, child.x, child.y)));
        }
    }
    store_node(node_index(params.level, id.x, id.y), n);
}

// One thread per level-ℓ texel: append it to the patch list if it is a patch.
@compute @workgroup_size(8, 8)
fn list(@builtin(global_invocation_id) id: vec3<u32>) {
    if !inside_level(id) {
        return;
    }
    if is_patch(params.level, id.x, id.y) {
        let slot = atomicAdd(&patch_counter[0], 1u);
        patches[slot] = vec2<u32>(params.level, node_index(params.level, id.x, id.y));
    }
}

// The shading's 8×8 workgroups: SHADE_ROW threads per row, as many rows as the patches fill.
@group(0) @binding(12) var<storage, read_write> shade_args: array<u32>;

@compute @workgroup_size(1)
fn shade_args_from_list() {
    let rows = (atomicLoad(&patch_counter[0]) + SHADE_ROW - 1u) / SHADE_ROW;
    shade_args[0] = SHADE_ROW / 8u;
    shade_args[1] = (rows + 7u) / 8u;
    shade_args[2] = 1u;
}

// The shading's chunk of VPLs (common/vpl_chunk.wgsl), one per dispatch of `shade`.
@group(0) @binding(13) var<uniform> chunk: VplChunk;
// (the chunk's index, 1 where it is the last, 0, 0).
@group(0) @binding(14) var<uniform> part: vec4<u32>;

// One thread per listed patch: E_patch = Σ_v E_v(x̄, n̄), VPLs in index order, a dispatch per
// chunk of VPLs, each adding to what the chunks before it left in `irradiance`. Every thread
// reads the same VPL at each step: the reads are uniform.
@compute @workgroup_size(8, 8)
fn shade(@builtin(global_invocation_id) id: vec3<u32>) {
    let t = id.y * SHADE_ROW + id.x;
    if id.x >= SHADE_ROW || t >= atomicLoad(&patch_counter[0]) {
        return;
    }
    let i = patches[t].y;
    let n = load_node(i);
    let x = world_point(n.position_sum / n.z.z);
    let normal = world_normal(normalize(n.normal_sum));
    var e = vec3<f32>(0.0);
    if part.x > 0u {
        e = irradiance[i].xyz;
    }
    let size = vec2<f32>(f32(params.width), f32(params.height));
    let first = part.x * VPL_CHUNK;
    let count = min(VPL_CHUNK, params.vpl_count - first);
    for (var v = 0u; v < count; v++) {
        // A selection slot that reflects nothing (the reference has no such VPL).
        let flux = chunk.flux[v].xyz;
        if all(flux == vec3<f32>(0.0)) {
            continue;
        }
        let p = chunk.position[v].xyz;
        let light = pixel_light_of(p, chunk.normal[v].xyz, flux, x, normal);
        if rsm_counts(light, x, p, params.view_proj, size, params.occlusion_steps) {
            e += light;
        }
    }
    irradiance[i] = vec4<f32>(e, 0.0);
}

// One thread per pixel: L = ρ/π · E, E of the patch above it or interpolated between the
// patches of its level around it.
@compute @workgroup_size(8, 8)
fn merge_patches(@builtin(global_invocation_id) id: vec3<u32>) {
    if !inside_level(id) {
        return;
    }
    let k = id.y * params.width + id.x;
    if !is_uniform(0u, id.x, id.y) {
        radiance[k] = vec4<f32>(0.0);
        return;
    }
    let level = patch_level(id.xy);
    var e: vec3<f32>;
    if params.bilinear == 1u {
        let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
        let normal = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
        e = merge_bilinear(level, id.xy, pd.w, normal);
    } else {
        e = irradiance[node_index(level, id.x >> level, id.y >> level)].xyz;
    }
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    radiance[k] = vec4<f32>(albedo * (1.0 / PI) * e, 0.0);
}
