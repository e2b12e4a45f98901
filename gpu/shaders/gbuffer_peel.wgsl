// Depth peeling (twin of ssgi_reference::raster::rasterize_behind): the G-buffer pass again,
// keeping only fragments whose linear depth exceeds the first layer's by more than the
// relative peel_epsilon (set from Rust: ssgi_reference::gbuffer::PEEL_EPSILON). The first
// layer is read from its position target (linear depth in w), since GL cannot textureLoad a
// depth texture. Prepended to shaders/gbuffer.wgsl.

override peel_epsilon: f32;
@group(0) @binding(2) var front_position: texture_2d<u32>;

@fragment
fn fs_peel(in: VertexOut) -> GBufferOut {
    let front = bitcast<vec4<f32>>(textureLoad(front_position, vec2<i32>(in.clip.xy), 0)).w;
    if front > 0.0 && -in.view_position.z <= front * (1.0 + peel_epsilon) {
        discard;
    }
    return shade(in);
}
