// The RSM estimates besides the gather, composed after gather.wgsl (they share its
// `gather_at`, the interface's camera, G-buffer and `rsm` inputs, and write `output`): the
// exhaustive sum over every texel (twin of ssgi_reference::rsm::exhaustive) and the
// low-resolution gather, a grid of gathered samples interpolated where they suit (twin of
// ssgi_reference::rsm::lowres). Not interface shaders themselves: the grid is a second pass's
// input.

// Twin of ssgi_reference::params::RsmLowresParams.
struct RsmLowresParams {
    factor: u32,
    grid_width: u32,
    grid_height: u32,
    pad0: u32,
    // (τ_p, τ_n, 0, 0).
    thresholds: vec4<f32>,
}

@group(0) @binding(40) var<uniform> lowres: RsmLowresParams;
// The grid's irradiance, before ρ/π: written by `grid_samples`, read by `interpolate`.
@group(0) @binding(41) var<storage, read_write> grid: array<vec4<f32>>;

// L = ρ/π E at pixel `id`.
fn write_light(id: vec3<u32>, e: vec3<f32>) {
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    output[output_index(id.xy)] = vec4<f32>(albedo * (1.0 / f32(3.141592653589793)) * e, 0.0);
}

fn world_normal_at(pixel: vec2<i32>) -> vec3<f32> {
    return normalize(to_world(load_f32x4(gbuffer_normal, pixel).xyz));
}

// Every texel of every view a pixel light.
@compute @workgroup_size(8, 8)
fn exhaustive(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let x = to_world_point(load_f32x4(gbuffer_position, vec2<i32>(id.xy)).xyz);
    let n = world_normal_at(vec2<i32>(id.xy));
    let count = rsm.size.x * rsm.size.x * rsm.size.y;
    var e = vec3<f32>(0.0);
    for (var t = 0u; t < count; t++) {
        e += pixel_light(t, x, n);
    }
    write_light(id, e);
}

// The pixel column (or row) of grid sample i along a side (rsm::lowres::sample_coord).
fn sample_coord(i: u32, side: u32) -> u32 {
    let f = lowres.factor;
    return min(i * f + f / 2u, side - 1u);
}

// The pixel the grid sample (i, j) stands for (rsm::lowres::sample_pixel).
fn sample_pixel(i: u32, j: u32, size: vec2<u32>) -> vec2<i32> {
    return vec2<i32>(vec2<u32>(sample_coord(i, size.x), sample_coord(j, size.y)));
}

// (first sample, second sample, weight of the second) around pixel column or row x, the
// weight measured between the samples' clamped pixels (rsm::lowres::bracket).
fn bracket(x: u32, count: u32, side: u32) -> vec3<f32> {
    let f = lowres.factor;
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

// The low-resolution grid, one thread per grid sample: its irradiance, before ρ/π.
@compute @workgroup_size(8, 8)
fn grid_samples(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(camera.resolution.xy);
    if id.x >= lowres.grid_width || id.y >= lowres.grid_height {
        return;
    }
    let q = sample_pixel(id.x, id.y, size);
    let pd = load_f32x4(gbuffer_position, q);
    var e = vec3<f32>(0.0);
    if pd.w > 0.0 {
        e = gather_at(vec2<u32>(q), to_world_point(pd.xyz), world_normal_at(q));
    }
    grid[id.y * lowres.grid_width + id.x] = vec4<f32>(e, 0.0);
}

// The grid's irradiance interpolated where all four bracketing samples lie on the receiver's
// surface, else gathered at the pixel.
@compute @workgroup_size(8, 8)
fn interpolate(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let size = vec2<u32>(camera.resolution.xy);
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    let n_view = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    var e = vec3<f32>(0.0);
    let bx = bracket(id.x, lowres.grid_width, size.x);
    let by = bracket(id.y, lowres.grid_height, size.y);
    let reach = lowres.thresholds.x * pd.w;
    var all = true;
    for (var c = 0u; c < 4u; c++) {
        let sx = select(bx.x, bx.y, (c & 1u) == 1u);
        let sy = select(by.x, by.y, c >= 2u);
        let wx = select(1.0 - bx.z, bx.z, (c & 1u) == 1u);
        let wy = select(1.0 - by.z, by.z, c >= 2u);
        let q = sample_pixel(u32(sx), u32(sy), size);
        let qd = load_f32x4(gbuffer_position, q);
        let off_plane = abs(dot(n_view, qd.xyz - pd.xyz));
        if qd.w <= 0.0 || off_plane > reach || dot(load_f32x4(gbuffer_normal, q).xyz, n_view) < lowres.thresholds.y {
            all = false;
            break;
        }
        e += grid[u32(sy) * lowres.grid_width + u32(sx)].xyz * (wx * wy);
    }
    if !all {
        e = gather_at(id.xy, to_world_point(pd.xyz), normalize(to_world(n_view)));
    }
    write_light(id, e);
}
