// Reflective shadow map generation: twin of ssgi_reference::rsm::generate (see it for the
// flux of a texel). Targets hold f32 bits in Rgba32Uint: world position, normal facing the
// light, reflected flux.

struct RsmViewParams {
    view_proj: mat4x4<f32>,
    inv_view: mat4x4<f32>,
    light_position: vec4<f32>,
    light_direction: vec4<f32>,
    intensity: vec4<f32>,
    kind: u32,
    size: u32,
    tan_half: f32,
    texel_side: f32,
}

struct TriangleData {
    face_normal: vec4<f32>,
    albedo: vec4<f32>,
}

@group(0) @binding(0) var<uniform> params: RsmViewParams;
@group(0) @binding(1) var<storage, read> triangles: array<TriangleData>;
@group(0) @binding(2) var<storage, read> albedo_maps: array<u32>;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) @interpolate(flat) prim: u32,
    @location(2) uv: vec2<f32>,
}

@vertex
fn vs_main(
    @builtin(vertex_index) vertex: u32,
    @location(0) position: vec3<f32>,
    @location(2) uv: vec2<f32>,
) -> VertexOut {
    var out: VertexOut;
    out.clip = params.view_proj * vec4<f32>(position, 1.0);
    out.world = position;
    out.prim = vertex / 3u;
    out.uv = uv;
    return out;
}

struct RsmOut {
    @location(0) position: vec4<u32>,
    @location(1) normal: vec4<u32>,
    @location(2) flux: vec4<u32>,
}

// The light through texel (tx, ty), per unit reflectance (see ssgi_reference::rsm).
fn texel_power(tx: f32, ty: f32) -> vec3<f32> {
    let n = f32(params.size);
    if params.kind == 2u {
        return params.intensity.xyz * params.texel_side * params.texel_side;
    }
    let t = params.tan_half;
    let uv = vec2<f32>((2.0 * (tx + 0.5) / n - 1.0) * t, (1.0 - 2.0 * (ty + 0.5) / n) * t);
    let dw = pow(2.0 * t / n, 2.0) / pow(1.0 + dot(uv, uv), 1.5);
    if params.kind == 1u {
        let d = normalize((params.inv_view * vec4<f32>(uv.x, uv.y, -1.0, 0.0)).xyz);
        if dot(d, params.light_direction.xyz) < params.light_direction.w {
            return vec3<f32>(0.0);
        }
    }
    return params.intensity.xyz * dw;
}

@fragment
fn fs_main(in: VertexOut) -> RsmOut {
    let tri = triangles[in.prim];
    var towards = params.light_position.xyz - in.world;
    if params.kind == 2u {
        towards = -params.light_direction.xyz;
    }
    var normal = tri.face_normal.xyz;
    if dot(normal, towards) < 0.0 {
        normal = -normal;
    }
    let texel = floor(in.clip.xy);
    var out: RsmOut;
    out.position = bitcast<vec4<u32>>(vec4<f32>(in.world, 1.0));
    out.normal = bitcast<vec4<u32>>(vec4<f32>(normal, 0.0));
    // ρ at the texel's surface point: the factor times its base-colour map.
    let albedo = albedo_at(tri.albedo.xyz, bitcast<u32>(tri.face_normal.w), in.uv);
    out.flux = bitcast<vec4<u32>>(vec4<f32>(albedo * texel_power(texel.x, texel.y), 0.0));
    return out;
}
