// Shadow-map depth: the mesh rasterized from a light's view (twin of the CPU rasterizer run
// by ssgi_reference::shadow::render_shadow_maps). The depth test runs on a Depth32Float
// attachment; the nearest fragment's depth is also written, as f32 bits, to an R32Uint target
// that is copied out (GL cannot copy depth textures to buffers).

struct ShadowViewParams {
    view_proj: mat4x4<f32>,
}

@group(0) @binding(0) var<uniform> view: ShadowViewParams;

@vertex
fn vs_main(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return view.view_proj * vec4<f32>(position, 1.0);
}

@fragment
fn fs_main(@builtin(position) frag: vec4<f32>) -> @location(0) u32 {
    return bitcast<u32>(frag.z);
}
