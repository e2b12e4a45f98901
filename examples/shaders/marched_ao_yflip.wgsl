// The same estimator with a classic mistake: the projection to pixels forgets that pixel rows
// grow downwards while view-space y grows upwards (y = (ndc.y · 0.5 + 0.5) · height instead of
// (0.5 − ndc.y · 0.5) · height), so every sample reads the depth of the mirrored row.
// Ray-marched ambient occlusion, written against ssgi's pass interface v1 as a user would
// (docs/pass-interface-v1.md). It estimates the accessibility
//
//   A_R(x) = (1/π) ∫ V_R(x, ω) cos θ dω
//
// by N cosine-distributed directions ω (so each counts 1/N), each marched in M steps out to R
// through the depth buffer: ω is blocked when a step lands behind the stored surface (by more
// than `bias` plus half a pixel's depth change, and by less than R, so that a far background
// does not occlude).
// Check it:  ssgi check --shader examples/shaders/marched_ao_yflip.wgsl --scene corner \
//              --quantity ao --radius 0.5

// A right-handed orthonormal basis around n (Duff et al. 2017).
fn basis(n: vec3<f32>) -> mat3x3<f32> {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    let t = vec3<f32>(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
    let u = vec3<f32>(b, s + n.y * n.y * a, -n.y);
    return mat3x3<f32>(t, u, n);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let pixel = vec2<i32>(id.xy);
    if !covered(pixel) {
        return;
    }
    let p = gbuffer(gbuffer_position, pixel).xyz;
    let n = gbuffer(gbuffer_normal, pixel).xyz;
    let frame = basis(n);
    // Start a little off the surface so that it does not occlude itself.
    let origin = p + n * params.bias;
    var blocked = 0u;
    for (var i = 0u; i < params.directions; i++) {
        let h = pcg4d(vec4<u32>(id.x, id.y, i, 7u));
        let u1 = unit_float(h.x);
        let phi = 6.2831853 * unit_float(h.y);
        let r = sqrt(u1);
        let w = frame * vec3<f32>(r * cos(phi), r * sin(phi), sqrt(max(0.0, 1.0 - u1)));
        for (var s = 1u; s <= params.steps; s++) {
            let q = origin + w * (params.radius * f32(s) / f32(params.steps));
            let ndc = vec2<f32>(camera.clip.z * q.x, camera.clip.w * q.y) / -q.z;
            let flipped = vec2<f32>((ndc.x * 0.5 + 0.5), (ndc.y * 0.5 + 0.5)) * camera.resolution.xy;
            let at = pixel_of(screen(), flipped);
            if at.x < 0 || !covered(at) {
                continue;
            }
            let stored = gbuffer(gbuffer_position, at).w;
            // A stored depth is the pixel centre's: on a slanted surface a point inside the
            // same pixel lies up to half a pixel's depth change away (the slope-scaled bias).
            let behind = -q.z - stored;
            if behind > params.bias + depth_slope(screen(), q, n) && behind < params.radius {
                blocked += 1u;
                break;
            }
        }
    }
    output[output_index(id.xy)] = 1.0 - f32(blocked) / f32(params.directions);
}
