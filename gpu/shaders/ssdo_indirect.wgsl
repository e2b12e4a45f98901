// SSDO's one indirect bounce: twin of ssgi_reference::ssdo::ssdo_indirect_raw (see it for the
// equation). Blocked samples' pixels (the direct pass's test, common/ssdo_blocker.wgsl) are
// small diffuse senders lit by the direct buffer.

const PI: f32 = 3.141592653589793;
const TAU: f32 = 6.283185307179586;
const MIN_DISTANCE: f32 = 0.1;

@group(0) @binding(0) var<uniform> params: SsdoParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
@group(0) @binding(3) var gbuffer_albedo: texture_2d<u32>;
@group(0) @binding(4) var<storage, read> kernel: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> pattern: array<vec4<f32>, 16>;
@group(0) @binding(6) var<storage, read> direct: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> radiance: array<vec4<f32>>;

// Twin of ssdo::sender_factor: cos_s cos_r / max(d^2, d_min^2) with unit-vector cosines
// (the true distance d); 0 for d = 0.
fn sender_factor(x: vec3<f32>, n: vec3<f32>, ps: vec3<f32>, ns: vec3<f32>, d2_min: f32) -> f32 {
    let dv = x - ps;
    let d2 = dot(dv, dv);
    if d2 == 0.0 {
        return 0.0;
    }
    let d = sqrt(d2);
    let cos_s = max(dot(ns, dv) / d, 0.0);
    let cos_r = max(dot(n, -dv) / d, 0.0);
    return cos_s * cos_r / max(d2, d2_min);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(params.projection.zw);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let k = id.y * size.x + id.x;
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    if pd.w <= 0.0 {
        radiance[k] = vec4<f32>(0.0);
        return;
    }
    let p = pd.xyz;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    let bias = params.bias + depth_slope(params.projection, p, n);
    // The kernel turned about n by the tile pattern's angle.
    let frame = turned_basis(n, TAU * pattern[tile_index(id.xy)].x);
    let area = PI * params.radius * params.radius / f32(params.samples);
    let d2_min = (MIN_DISTANCE * params.radius) * (MIN_DISTANCE * params.radius);
    var sum = vec3<f32>(0.0);
    for (var s = 0u; s < params.samples; s++) {
        let kv = kernel[s];
        let w = turned_apply(frame, kv);
        // The direct pass's blocking test (common/ssdo_blocker.wgsl): the blocker is the sender.
        let pix = blocker(p, w, kv.w, bias, gbuffer_position);
        if pix.x < 0 {
            continue;
        }
        let f = sender_factor(p, n, load_f32x4(gbuffer_position, pix).xyz, load_f32x4(gbuffer_normal, pix).xyz, d2_min);
        let idx = u32(pix.y) * size.x + u32(pix.x);
        sum += direct[idx].xyz * (area * f);
    }
    radiance[k] = vec4<f32>(albedo * (1.0 / PI) * sum, 0.0);
}
