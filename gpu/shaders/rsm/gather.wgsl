// Indirect light from reflective shadow maps: twin of ssgi_reference::rsm::{exhaustive,
// gather} (see it for E_p and the pattern). Entry points: `exhaustive` sums every texel of
// every view, `gather` gathers the pattern around the receiver's (clamped) projection into
// each view; `grid_samples` gathers the irradiance of the low-resolution sample grid and
// `interpolate` interpolates it (or gathers where the samples are unsuitable): twin of
// ssgi_reference::rsm::lowres. (Shooting is rsm/shoot.wgsl.) The parameter block is in
// common/rsm_gather_params.wgsl, E_p and the world transforms in common/rsm_light.wgsl.

@group(0) @binding(0) var<uniform> params: RsmGatherParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
@group(0) @binding(3) var gbuffer_albedo: texture_2d<u32>;
@group(0) @binding(4) var<storage, read> texel_position: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> texel_normal: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> texel_flux: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> view_proj: array<mat4x4<f32>>;
@group(0) @binding(8) var<storage, read> pattern: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read_write> radiance: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read> grid: array<vec4<f32>>;

fn sum_all(x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let texels = params.size * params.size;
    var e = vec3<f32>(0.0);
    for (var v = 0u; v < params.view_count; v++) {
        for (var t = 0u; t < texels; t++) {
            e += pixel_light(v * texels + t, x, n);
        }
    }
    return e;
}

// Σ_i w_i E_{p_i}(x, n) over the pattern in every view (rsm::gather_at).
fn gather_at(x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let texels = params.size * params.size;
    let side = f32(params.size);
    var e = vec3<f32>(0.0);
    for (var v = 0u; v < params.view_count; v++) {
        let c = view_proj[v] * vec4<f32>(x, 1.0);
        var centre = vec2<f32>(0.5 * side);
        if c.w > 0.0 {
            centre = clamp(vec2<f32>((c.x / c.w * 0.5 + 0.5) * side, (0.5 - c.y / c.w * 0.5) * side), vec2<f32>(0.0), vec2<f32>(side));
        }
        for (var i = 0u; i < params.samples; i++) {
            let p = pattern[i];
            let q = floor(centre + p.xy);
            if q.x < 0.0 || q.y < 0.0 || q.x >= side || q.y >= side {
                continue;
            }
            e += pixel_light(v * texels + u32(q.y) * params.size + u32(q.x), x, n) * p.z;
        }
    }
    return e;
}

// The pixel column (or row) of grid sample i along a side (rsm::lowres::sample_coord).
fn sample_coord(i: u32, side: u32) -> u32 {
    let f = params.factor;
    return min(i * f + f / 2u, side - 1u);
}

// The pixel the grid sample (i, j) stands for (rsm::lowres::sample_pixel).
fn sample_pixel(i: u32, j: u32, size: vec2<u32>) -> vec2<i32> {
    return vec2<i32>(vec2<u32>(sample_coord(i, size.x), sample_coord(j, size.y)));
}

// (first sample, second sample, weight of the second) around pixel column or row x, the
// weight measured between the samples' clamped pixels (rsm::lowres::bracket).
fn bracket(x: u32, count: u32, side: u32) -> vec3<f32> {
    let f = params.factor;
    if x < f / 2u {
        return vec3<f32>(0.0, 0.0, 0.0);
    }
    let i0 = (x - f / 2u) / f;
    if i0 + 1u >= count {
        return vec3<f32>(f32(count - 1u), f32(count - 1u), 0.0);
    }
    let c0 = sample_coord(i0, side);
    let c1 = sample_coord(i0 + 1u, side);
    return vec3<f32>(f32(i0), f32(i0 + 1u), f32(x - c0) / f32(c1 - c0));
}

// One entry point per estimate (gpu/src/rsm/mod.rs compiles a pipeline for each).

// The low-resolution grid, one thread per grid sample: its irradiance, before ρ/π.
@compute @workgroup_size(8, 8)
fn grid_samples(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(params.image.zw);
    if id.x >= params.grid_width || id.y >= params.grid_height {
        return;
    }
    let q = sample_pixel(id.x, id.y, size);
    let pd = load_f32x4(gbuffer_position, q);
    var e = vec3<f32>(0.0);
    if pd.w > 0.0 {
        e = gather_at(world_point(pd.xyz), world_normal(load_f32x4(gbuffer_normal, q).xyz));
    }
    radiance[id.y * params.grid_width + id.x] = vec4<f32>(e, 0.0);
}

// The receiver at pixel id: its index, view position + depth, view normal, and whether it is
// inside the image and covered.
struct Receiver {
    k: u32,
    pd: vec4<f32>,
    n_view: vec3<f32>,
    shaded: bool,
}

fn receiver(id: vec3<u32>) -> Receiver {
    let size = vec2<u32>(params.image.zw);
    var r: Receiver;
    if id.x >= size.x || id.y >= size.y {
        r.shaded = false;
        r.k = 0xffffffffu;
        return r;
    }
    r.k = id.y * size.x + id.x;
    r.pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    r.n_view = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    r.shaded = r.pd.w > 0.0;
    if !r.shaded {
        radiance[r.k] = vec4<f32>(0.0);
    }
    return r;
}

// L = ρ/π E at the receiver.
fn write_radiance(id: vec3<u32>, r: Receiver, e: vec3<f32>) {
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    radiance[r.k] = vec4<f32>(albedo * (1.0 / PI) * e, 0.0);
}

// Every texel of every view a pixel light.
@compute @workgroup_size(8, 8)
fn exhaustive(@builtin(global_invocation_id) id: vec3<u32>) {
    let r = receiver(id);
    if r.shaded {
        write_radiance(id, r, sum_all(world_point(r.pd.xyz), world_normal(r.n_view)));
    }
}

// The gathering pattern around the receiver's projection into each view.
@compute @workgroup_size(8, 8)
fn gather(@builtin(global_invocation_id) id: vec3<u32>) {
    let r = receiver(id);
    if r.shaded {
        write_radiance(id, r, gather_at(world_point(r.pd.xyz), world_normal(r.n_view)));
    }
}

// The grid's irradiance interpolated where all four bracketing samples lie on the receiver's
// surface, else gathered at the pixel.
@compute @workgroup_size(8, 8)
fn interpolate(@builtin(global_invocation_id) id: vec3<u32>) {
    let r = receiver(id);
    if !r.shaded {
        return;
    }
    let size = vec2<u32>(params.image.zw);
    let pd = r.pd;
    let n_view = r.n_view;
    var e = vec3<f32>(0.0);
    let bx = bracket(id.x, params.grid_width, size.x);
    let by = bracket(id.y, params.grid_height, size.y);
    let reach = params.thresholds.x * pd.w;
    var all = true;
    for (var c = 0u; c < 4u; c++) {
        let sx = select(bx.x, bx.y, (c & 1u) == 1u);
        let sy = select(by.x, by.y, c >= 2u);
        let wx = select(1.0 - bx.z, bx.z, (c & 1u) == 1u);
        let wy = select(1.0 - by.z, by.z, c >= 2u);
        let q = sample_pixel(u32(sx), u32(sy), size);
        let qd = load_f32x4(gbuffer_position, q);
        let off_plane = abs(dot(n_view, qd.xyz - pd.xyz));
        if qd.w <= 0.0 || off_plane > reach || dot(load_f32x4(gbuffer_normal, q).xyz, n_view) < params.thresholds.y {
            all = false;
            break;
        }
        e += grid[u32(sy) * params.grid_width + u32(sx)].xyz * (wx * wy);
    }
    if !all {
        e = gather_at(world_point(pd.xyz), world_normal(n_view));
    }
    write_radiance(id, r, e);
}
