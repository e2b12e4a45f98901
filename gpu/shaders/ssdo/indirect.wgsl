// SSDO's one indirect bounce: twin of ssgi_reference::ssdo::ssdo_indirect_raw (see it for the
// equation). Composed after ssdo.wgsl (the interface's prelude, SSDO's parameter block and
// patterns, and its blocking test `blocker`): blocked samples' pixels are small diffuse
// senders lit by `direct`, the direct-lit buffer (not an interface input: the bounce is a
// built-in pass, run by SsdoPass alone).

const MIN_DISTANCE: f32 = 0.1;

// The direct light leaving each pixel (xyz), row-major.
@group(0) @binding(40) var<storage, read> direct: array<vec4<f32>>;

// Twin of ssdo::sender_factor: cos_s cos_r / max(d^2, d_min^2) with unit-vector cosines
// (the true distance d); 0 for d = 0.
fn sender_factor(x: vec3<f32>, n: vec3<f32>, ps: vec3<f32>, ns: vec3<f32>, d2_min: f32) -> f32 {
    let dv = x - ps;
    let d2 = dot(dv, dv);
    if d2 == 0.0 {
        return 0.0;
    }
    let d = sqrt(d2);
    let cos_s = max(dot(ns, dv) / d, 0.0);
    let cos_r = max(dot(n, -dv) / d, 0.0);
    return cos_s * cos_r / max(d2, d2_min);
}

@compute @workgroup_size(8, 8)
fn indirect(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let k = output_index(id.xy);
    let p = load_f32x4(gbuffer_position, vec2<i32>(id.xy)).xyz;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    let bias = params.bias + depth_slope(screen(), p, n);
    // The kernel turned about n by the tile pattern's angle.
    let frame = turned_basis(n, TAU * pattern[frame_tile(id.xy)].x);
    let area = PI * params.radius * params.radius / f32(params.samples);
    let d2_min = (MIN_DISTANCE * params.radius) * (MIN_DISTANCE * params.radius);
    var sum = vec3<f32>(0.0);
    for (var s = 0u; s < params.samples; s++) {
        let kv = kernel[s];
        let w = turned_apply(frame, kv);
        // The direct pass's blocking test (ssdo.wgsl): the blocker is the sender.
        let pix = blocker(p, w, kv.w, bias);
        if pix.x < 0 {
            continue;
        }
        let f = sender_factor(p, n, load_f32x4(gbuffer_position, pix).xyz, load_f32x4(gbuffer_normal, pix).xyz, d2_min);
        let idx = output_index(vec2<u32>(pix));
        sum += direct[idx].xyz * (area * f);
    }
    output[k] = vec4<f32>(albedo * (1.0 / PI) * sum, 0.0);
}
