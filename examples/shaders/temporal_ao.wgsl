// Ray-marched ambient occlusion accumulated over frames, written against ssgi's pass interface
// v2 as a user would (docs/pass-interface-v2.md). Each frame marches a few cosine-distributed
// directions, new ones every frame (the hash is seeded with camera.frame.x), and blends them
// with the frame before's output read where this pixel's surface point was:
//
//   out = h + α (c − h),   α = max(1 / (n + 1), alpha),
//
// with h the history (nearest texel; no history where the frame before saw another surface
// there: a disocclusion) and n the frames it holds (kept in a counter derived from α: a pixel
// with history takes at least `alpha` of the new frame). A simpler stage than ssgi's own
// (no bilinear read, no clip), to show the inputs.
// Check it:  ssgi check --shader examples/shaders/temporal_ao.wgsl --scene passing \
//              --quantity ao --radius 0.5 --frames 8

fn basis(n: vec3<f32>) -> mat3x3<f32> {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    let t = vec3<f32>(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
    let u = vec3<f32>(b, s + n.y * n.y * a, -n.y);
    return mat3x3<f32>(t, u, n);
}

// This frame's estimate: `directions` marched directions, seeded by the frame index.
fn marched(id: vec2<u32>, pixel: vec2<i32>) -> f32 {
    let p = gbuffer(gbuffer_position, pixel).xyz;
    let n = gbuffer(gbuffer_normal, pixel).xyz;
    let frame = basis(n);
    let origin = p + n * params.bias;
    var blocked = 0u;
    for (var i = 0u; i < params.directions; i++) {
        let h = pcg4d(vec4<u32>(id.x, id.y, i, camera.frame.x));
        let u1 = unit_float(h.x);
        let phi = 6.2831853 * unit_float(h.y);
        let r = sqrt(u1);
        let w = frame * vec3<f32>(r * cos(phi), r * sin(phi), sqrt(max(0.0, 1.0 - u1)));
        for (var s = 1u; s <= params.steps; s++) {
            let q = origin + w * (params.radius * f32(s) / f32(params.steps));
            let at = pixel_of(screen(), to_pixel(screen(), q));
            if at.x < 0 || !covered(at) {
                continue;
            }
            let behind = -q.z - gbuffer(gbuffer_position, at).w;
            if behind > params.bias + depth_slope(screen(), q, n) && behind < params.radius {
                blocked += 1u;
                break;
            }
        }
    }
    return 1.0 - f32(blocked) / f32(params.directions);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let pixel = vec2<i32>(id.xy);
    if !covered(pixel) {
        return;
    }
    let c = marched(id.xy, pixel);
    // Where this pixel's surface point was in the frame before, and whether that texel saw it.
    let q = vec2<i32>(floor(previous_position(id.xy)));
    var out = c;
    if history_agrees(id.xy, q, 0.02, 0.9) {
        let h = history_at(q);
        // The running mean's weight for the frames so far (camera.frame.x + 1 of them, at
        // most), floored at alpha.
        let alpha = max(1.0 / (f32(camera.frame.x) + 1.0), params.alpha);
        out = h + alpha * (c - h);
    }
    output[output_index(id.xy)] = out;
}
