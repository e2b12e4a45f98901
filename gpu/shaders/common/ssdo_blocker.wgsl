// SSDO's blocking test, shared by the direct pass and the indirect bounce: twin of
// ssgi_reference::ssdo::Blocking::blocker (see it for the test). The module that prepends this declares
// `params: SsdoParams` and `gbuffer_position`; `back` is the depth-peeled back layer, read only
// when params.layers == 2 (the bounce passes its front layer and layers = 1).

// The pixel whose stored surface blocks the kernel direction w (distance fraction lambda) at
// p, or (-1, -1) when the direction is open: the sample point at lambda R alone
// (march_steps = 0), or the first blocked of march_steps points along w out to R.
fn blocker(p: vec3<f32>, w: vec3<f32>, lambda: f32, bias: f32, back: texture_2d<u32>) -> vec2<i32> {
    var steps = params.march_steps;
    var length = params.radius;
    if steps == 0u {
        steps = 1u;
        length = lambda * params.radius;
    }
    for (var m = 1u; m <= steps; m++) {
        let q = p + w * (length * f32(m) / f32(steps));
        if q.z < 0.0 {
            let pix = pixel_of(params.projection, to_pixel(params.projection, q));
            if pix.x >= 0 {
                let zs = load_f32x4(gbuffer_position, pix).w;
                var blocked = zs > 0.0 && zs < -q.z - bias;
                if blocked && params.layers == 2u {
                    // Behind the object's back surface the sample is in the open again.
                    let zb = load_f32x4(back, pix).w;
                    blocked = zb <= 0.0 || -q.z < zb + bias;
                }
                if blocked {
                    return pix;
                }
            }
        }
    }
    return vec2<i32>(-1, -1);
}
