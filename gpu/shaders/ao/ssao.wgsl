// Crytek SSAO and its hemisphere variant: twin of ssgi_reference::ao::ssao (same operations
// in the same order; see that module for the equations). Written against the pass interface
// v1 (docs/pass-interface-v1.md): its parameter block and its two sample patterns (`kernel`,
// `rotations`, computed by the reference) are ssao.toml beside it. In probe mode each kernel
// sample is recorded (PROBE_SAMPLE: where it landed, open or occluded).

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let projection = screen();
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let k = output_index(id.xy);
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    let p = pd.xyz;
    let zp = pd.w;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let r = rotations[frame_tile(id.xy)].xyz;
    let bias = params.bias + depth_slope(projection, p, n);
    let hemisphere = params.hemisphere != 0u;
    let range_check = params.range_check != 0u;
    var open = 0u;
    for (var s = 0u; s < params.samples; s++) {
        let s0 = kernel[s].xyz;
        // Reflect about the plane with normal r: s - 2 (s.r) r.
        var v = s0 - r * (2.0 * dot(s0, r));
        if hemisphere && dot(v, n) < 0.0 {
            v = -v;
        }
        let q = p + v * params.radius;
        var occluded = false;
        var at = vec2<f32>(-1.0);
        if q.z < 0.0 {
            at = to_pixel(projection, q);
            let pix = pixel_of(projection, at);
            if pix.x >= 0 {
                let zs = load_f32x4(gbuffer_position, pix).w;
                if zs > 0.0 {
                    occluded = zs < -q.z - bias && (!range_check || abs(zs - zp) < params.radius);
                }
            }
        }
        if !occluded {
            open += 1u;
        }
        probe(id.xy, PROBE_SAMPLE, vec4<f32>(at, select(0.0, 1.0, !occluded), -q.z), vec4<f32>(0.0));
    }
    let fraction = f32(open) / f32(params.samples);
    if hemisphere {
        output[k] = fraction;
    } else {
        output[k] = min(2.0 * fraction, 1.0);
    }
}
