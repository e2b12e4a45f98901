// The G-buffer render pass: twin of ssgi_reference::gbuffer (rasterized by the GPU under the
// Vulkan rules the CPU rasterizer reproduces). The mesh is a triangle soup, so the primitive
// id is vertex_index / 3. View-space attributes are interpolated perspective-correctly by the
// hardware; normals are oriented towards the camera exactly as in the reference.

struct TriangleData {
    face_normal: vec4<f32>, // world space, unit (xyz); w: its map + 1 as u32 bits (0: none)
    albedo: vec4<f32>,      // linear RGB factor (xyz)
}

@group(0) @binding(0) var<uniform> camera: CameraParams;
@group(0) @binding(1) var<storage, read> triangles: array<TriangleData>;
@group(0) @binding(3) var<storage, read> albedo_maps: array<u32>;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) view_position: vec3<f32>,
    @location(1) view_normal: vec3<f32>,
    @location(2) @interpolate(flat) prim: u32,
    @location(3) uv: vec2<f32>,
}

@vertex
fn vs_main(
    @builtin(vertex_index) vertex: u32,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
) -> VertexOut {
    var out: VertexOut;
    out.clip = camera.view_proj * vec4<f32>(position, 1.0);
    out.view_position = (camera.view * vec4<f32>(position, 1.0)).xyz;
    out.view_normal = (camera.view * vec4<f32>(normal, 0.0)).xyz;
    out.prim = vertex / 3u;
    out.uv = uv;
    return out;
}

// Float targets hold f32 bit patterns in Rgba32Uint textures (exact; renderable everywhere).
struct GBufferOut {
    @location(0) position_depth: vec4<u32>, // view position, linear depth -z
    @location(1) normal: vec4<u32>,         // shading normal facing the camera's side
    @location(2) geo_normal: vec4<u32>,     // face normal facing the camera
    @location(3) albedo: vec4<u32>,
    @location(4) prim: u32,
}

@fragment
fn fs_main(in: VertexOut) -> GBufferOut {
    return shade(in);
}

fn shade(in: VertexOut) -> GBufferOut {
    let tri = triangles[in.prim];
    let p = in.view_position;
    // Face the camera (at the view-space origin): n_g . (0 - x) >= 0.
    var geo = normalize((camera.view * vec4<f32>(tri.face_normal.xyz, 0.0)).xyz);
    if dot(geo, -p) < 0.0 {
        geo = -geo;
    }
    // The shading normal goes into the geometric normal's hemisphere.
    var n = normalize(in.view_normal);
    if dot(n, geo) < 0.0 {
        n = -n;
    }
    var out: GBufferOut;
    out.position_depth = bitcast<vec4<u32>>(vec4<f32>(p, -p.z));
    out.normal = bitcast<vec4<u32>>(vec4<f32>(n, 0.0));
    out.geo_normal = bitcast<vec4<u32>>(vec4<f32>(geo, 0.0));
    // The albedo at the pixel centre's texture coordinates (interpolated perspective-correctly).
    let albedo = albedo_at(tri.albedo.xyz, bitcast<u32>(tri.face_normal.w), in.uv);
    out.albedo = bitcast<vec4<u32>>(vec4<f32>(albedo, 1.0));
    out.prim = in.prim;
    return out;
}
