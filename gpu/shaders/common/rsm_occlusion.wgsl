// Occlusion for RSM indirect light by ray marching in the camera's depth buffer (twin of
// ssgi_reference::rsm::occlusion, see it for the rule): the M interior points of the segment
// from x to the pixel light p, q_m = x + (m / (M + 1)) (p − x), projected by view_proj into
// an image of `size` pixels; blocked where one lies behind the surface stored there by more
// than 2 % of its depth. A module using it declares the G-buffer texture gbuffer_position
// (view-space position, linear depth in w) and the screen helper load_f32x4.

const RSM_OCCLUSION_BIAS: f32 = 0.02;

fn rsm_blocked(x: vec3<f32>, p: vec3<f32>, view_proj: mat4x4<f32>, size: vec2<f32>, steps: u32) -> bool {
    let inv = 1.0 / f32(steps + 1u);
    for (var m = 1u; m <= steps; m++) {
        let q = x + (p - x) * (f32(m) * inv);
        let c = view_proj * vec4<f32>(q, 1.0);
        if c.w <= 0.0 {
            continue;
        }
        let f = floor(vec2<f32>((c.x / c.w * 0.5 + 0.5) * size.x, (0.5 - c.y / c.w * 0.5) * size.y));
        if f.x < 0.0 || f.y < 0.0 || f.x >= size.x || f.y >= size.y {
            continue;
        }
        let stored = load_f32x4(gbuffer_position, vec2<i32>(f)).w;
        if stored > 0.0 && stored < c.w * (1.0 - RSM_OCCLUSION_BIAS) {
            return true;
        }
    }
    return false;
}

// Whether a pixel light at p sending `light` to the receiver x counts (twin of
// rsm::occlusion::counts): always without a test (steps = 0); with one, when it sends
// something and its segment is not blocked.
fn rsm_counts(light: vec3<f32>, x: vec3<f32>, p: vec3<f32>, view_proj: mat4x4<f32>, size: vec2<f32>, steps: u32) -> bool {
    return steps == 0u || (any(light != vec3<f32>(0.0)) && !rsm_blocked(x, p, view_proj, size, steps));
}
