// Indirect light from reflective shadow maps: twin of ssgi_reference::rsm::{exhaustive,
// gather} (see it for E_p and the pattern). mode 0 sums every texel of every view, mode 1
// gathers the pattern around the receiver's (clamped) projection into each view.

const PI: f32 = 3.141592653589793;

struct RsmGatherParams {
    inv_view_x: vec4<f32>,
    inv_view_y: vec4<f32>,
    inv_view_z: vec4<f32>,
    inv_view_w: vec4<f32>,
    image: vec4<f32>,
    view_count: u32,
    size: u32,
    samples: u32,
    mode: u32,
}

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

fn pixel_light(t: u32, x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let d = x - texel_position[t].xyz;
    let d2 = dot(d, d);
    if d2 <= 0.0 {
        return vec3<f32>(0.0);
    }
    let cos_p = max(dot(texel_normal[t].xyz, d), 0.0);
    let cos_x = max(dot(n, -d), 0.0);
    return texel_flux[t].xyz * ((1.0 / PI) * cos_p * cos_x / (d2 * d2));
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(params.image.zw);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let k = id.y * size.x + id.x;
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    if pd.w <= 0.0 {
        radiance[k] = vec4<f32>(0.0);
        return;
    }
    let inv_view = mat4x4<f32>(params.inv_view_x, params.inv_view_y, params.inv_view_z, params.inv_view_w);
    let x = (inv_view * vec4<f32>(pd.xyz, 1.0)).xyz;
    let n = normalize((inv_view * vec4<f32>(load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz, 0.0)).xyz);
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    let texels = params.size * params.size;
    let side = f32(params.size);
    var e = vec3<f32>(0.0);
    for (var v = 0u; v < params.view_count; v++) {
        if params.mode == 0u {
            for (var t = 0u; t < texels; t++) {
                e += pixel_light(v * texels + t, x, n);
            }
        } else {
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
    }
    radiance[k] = vec4<f32>(albedo * (1.0 / PI) * e, 0.0);
}
