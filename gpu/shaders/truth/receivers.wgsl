// The truths' receivers: per pixel, four vec4 as gpu/src/truth.rs uploads them from the
// G-buffer, as the CPU truths compute them (ssgi_reference::truth::Receiver): world point
// (w: 1 covered, 0 not), shading normal (w: the mesh primitive id's bits), geometric normal,
// albedo.
@group(0) @binding(1) var<storage, read> receivers: array<vec4<f32>>;

struct TruthReceiver {
    covered: bool,
    x: vec3<f32>,
    n: vec3<f32>,
    ng: vec3<f32>,
    albedo: vec3<f32>,
    prim: u32,
}

fn truth_receiver(k: u32) -> TruthReceiver {
    let x = receivers[4u * k];
    let n = receivers[4u * k + 1u];
    return TruthReceiver(
        x.w != 0.0,
        x.xyz,
        n.xyz,
        receivers[4u * k + 2u].xyz,
        receivers[4u * k + 3u].xyz,
        bitcast<u32>(n.w),
    );
}
