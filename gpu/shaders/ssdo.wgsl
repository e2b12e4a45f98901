// Screen-space directional occlusion, direct light: twin of ssgi_reference::ssdo (see it for
// the equations). The environment is a lat-long map read at the nearest texel (1x1 for a
// constant), with the convention of ssgi_reference::scene::environment.

const PI: f32 = 3.141592653589793;
const TAU: f32 = 6.283185307179586;

@group(0) @binding(0) var<uniform> params: SsdoParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
@group(0) @binding(3) var gbuffer_albedo: texture_2d<u32>;
@group(0) @binding(4) var<storage, read> kernel: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> pattern: array<vec4<f32>, 16>;
@group(0) @binding(6) var<storage, read> environment: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> radiance: array<vec4<f32>>;
// The depth-peeled back layer (read only when params.layers == 2).
@group(0) @binding(8) var gbuffer_back_position: texture_2d<u32>;

fn environment_radiance(d: vec3<f32>) -> vec3<f32> {
    let phi = atan2(d.x, -d.z);
    let theta = acos(clamp(d.y, -1.0, 1.0));
    let u = phi * (0.5 / PI) + 0.5;
    let v = theta * (1.0 / PI);
    let w = i32(params.env_width);
    let x = ((i32(floor(u * f32(params.env_width))) % w) + w) % w;
    let y = min(u32(floor(v * f32(params.env_height))), params.env_height - 1u);
    return environment[y * params.env_width + u32(x)].xyz;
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
    let to_world = mat3x3<f32>(params.view_to_world_x.xyz, params.view_to_world_y.xyz, params.view_to_world_z.xyz);
    var sum = vec3<f32>(0.0);
    for (var s = 0u; s < params.samples; s++) {
        let kv = kernel[s];
        let w = turned_apply(frame, kv);
        let blocked = blocker(p, w, kv.w, bias, gbuffer_back_position).x >= 0;
        if !blocked {
            sum += environment_radiance(to_world * w);
        }
    }
    radiance[k] = vec4<f32>(albedo * sum / f32(params.samples), 0.0);
}
