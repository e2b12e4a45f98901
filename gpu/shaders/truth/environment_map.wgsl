// The truths' lat-long environment map, bound as the pass interface v1 binds it
// (ssgi_gpu::interface::environment_words); common/environment.wgsl reads it.
struct InterfaceEnvironment {
    size: vec4<u32>,
    texels: array<vec4<f32>>,
}
@group(0) @binding(7) var<storage, read> environment: InterfaceEnvironment;
