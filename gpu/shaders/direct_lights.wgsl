// Shadow-mapped direct light: twin of ssgi_reference::shadow::direct_lights (see it and
// ssgi_reference::light::incident for the equations).

const PI: f32 = 3.141592653589793;

struct ShadowParams {
    inv_view_x: vec4<f32>,
    inv_view_y: vec4<f32>,
    inv_view_z: vec4<f32>,
    inv_view_w: vec4<f32>,
    image: vec4<f32>,
    normal_offset: f32,
    depth_bias: f32,
    map_size: u32,
    light_count: u32,
}

@group(0) @binding(0) var<uniform> params: ShadowParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
@group(0) @binding(3) var gbuffer_albedo: texture_2d<u32>;
@group(0) @binding(4) var<storage, read> lights: array<LightParams>;
@group(0) @binding(5) var<storage, read> map_view_proj: array<mat4x4<f32>>;
@group(0) @binding(6) var<storage, read> map_depth: array<f32>;
@group(0) @binding(7) var<storage, read_write> radiance: array<vec4<f32>>;

fn visibility(map: u32, x: vec3<f32>, n: vec3<f32>) -> f32 {
    let c = map_view_proj[map] * vec4<f32>(x + n * params.normal_offset, 1.0);
    if c.w <= 0.0 {
        return 1.0;
    }
    let ndc = c.xyz / c.w;
    if abs(ndc.x) > 1.0 || abs(ndc.y) > 1.0 || ndc.z < 0.0 || ndc.z > 1.0 {
        return 1.0;
    }
    let size = f32(params.map_size);
    let tx = u32(clamp(floor((ndc.x * 0.5 + 0.5) * size), 0.0, size - 1.0));
    let ty = u32(clamp(floor((0.5 - ndc.y * 0.5) * size), 0.0, size - 1.0));
    let depth = map_depth[map * params.map_size * params.map_size + ty * params.map_size + tx];
    return select(0.0, 1.0, ndc.z - params.depth_bias <= depth);
}

fn point_face(d: vec3<f32>) -> u32 {
    let a = abs(d);
    if a.x >= a.y && a.x >= a.z {
        return select(1u, 0u, d.x >= 0.0);
    }
    if a.y >= a.z {
        return select(3u, 2u, d.y >= 0.0);
    }
    return select(5u, 4u, d.z >= 0.0);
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
    var e = vec3<f32>(0.0);
    for (var i = 0u; i < params.light_count; i++) {
        let light = lights[i];
        var l: vec3<f32>;
        var incident: vec3<f32>;
        var map = light.first_map;
        if light.kind == 2u {
            l = -light.direction.xyz;
            incident = light.intensity.xyz;
        } else {
            let d = light.position.xyz - x;
            let dist = length(d);
            l = d / dist;
            incident = light.intensity.xyz / (dist * dist);
            if light.kind == 1u && dot(-l, light.direction.xyz) < light.direction.w {
                continue;
            }
            if light.kind == 0u {
                map = light.first_map + point_face(x - light.position.xyz);
            }
        }
        let cos = dot(n, l);
        if cos <= 0.0 {
            continue;
        }
        e += incident * cos * visibility(map, x, n);
    }
    radiance[k] = vec4<f32>(albedo * (1.0 / PI) * e, 0.0);
}
