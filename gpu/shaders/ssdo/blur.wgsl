// The geometry-aware 4x4 blur on colour: twin of ssgi_reference::ssdo::blur_color (the same
// window and weights as shaders/ao/blur.wgsl, on vec4 values; not clamped).

struct BlurParams {
    depth_threshold: f32,
    normal_threshold: f32,
    width: u32,
    height: u32,
}

@group(0) @binding(0) var<uniform> params: BlurParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
@group(0) @binding(3) var<storage, read> color_in: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> color_out: array<vec4<f32>>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let k = id.y * params.width + id.x;
    let z = load_f32x4(gbuffer_position, vec2<i32>(id.xy)).w;
    if z <= 0.0 {
        color_out[k] = vec4<f32>(0.0);
        return;
    }
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    var sum = vec4<f32>(0.0);
    var weight = 0.0;
    for (var dy = -2; dy <= 1; dy++) {
        for (var dx = -2; dx <= 1; dx++) {
            let x = i32(id.x) + dx;
            let y = i32(id.y) + dy;
            if x < 0 || y < 0 || x >= i32(params.width) || y >= i32(params.height) {
                continue;
            }
            let q = u32(y) * params.width + u32(x);
            let zq = load_f32x4(gbuffer_position, vec2<i32>(x, y)).w;
            let nq = load_f32x4(gbuffer_normal, vec2<i32>(x, y)).xyz;
            let similar = zq > 0.0 && abs(zq - z) <= params.depth_threshold * z
                && dot(nq, n) >= params.normal_threshold;
            if q == k || similar {
                sum += color_in[q];
                weight += 1.0;
            }
        }
    }
    color_out[k] = sum / weight;
}
