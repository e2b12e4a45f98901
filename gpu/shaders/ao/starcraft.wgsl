// StarCraft II's SSAO (Filion and McNaughton 2008): twin of ssgi_reference::ao::starcraft (same
// operations in the same order; see that module for the equations). Written against the pass
// interface v1: its parameter block and SSAO's reflection planes (`rotations`) are
// starcraft.toml beside it. In probe mode each sample is recorded (PROBE_SAMPLE: where it
// landed, whether it counts for nothing, its depth; b.x its count f).
//
//   f(delta) = 0 for delta <= eps, clamp(1 - (delta - eps) / F, 0, 1) beyond,
//   A = 1 - (1/N) sum_k f(z(q_k) - z_stored(q_k)).

const STARCRAFT_SEED: u32 = 0x7363326bu;

// Kernel point k: a uniform direction at length sqrt(w), from the hash of k.
fn starcraft_kernel(k: u32) -> vec3<f32> {
    let h = pcg4d(vec4<u32>(k, 0u, 0u, STARCRAFT_SEED));
    let z = 2.0 * unit_float(h.x) - 1.0;
    let phi = 6.283185307179586 * unit_float(h.y);
    let r = sqrt(max(1.0 - z * z, 0.0));
    let len = sqrt(unit_float(h.z));
    return vec3<f32>(r * cos(phi) * len, r * sin(phi) * len, z * len);
}

fn starcraft_occlusion(delta: f32, bias: f32) -> f32 {
    if delta <= bias {
        return 0.0;
    }
    return clamp(1.0 - (delta - bias) / params.fade, 0.0, 1.0);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let projection = screen();
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    let p = pd.xyz;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let r = rotations[frame_tile(id.xy)].xyz;
    let bias = params.bias + depth_slope(projection, p, n);
    var occluded = 0.0;
    for (var k = 0u; k < params.samples; k++) {
        let v0 = starcraft_kernel(k);
        // Reflect about the plane with normal r, then into the normal's hemisphere.
        var v = v0 - r * (2.0 * dot(v0, r));
        if dot(v, n) < 0.0 {
            v = -v;
        }
        let q = p + v * params.radius;
        if q.z >= 0.0 {
            continue;
        }
        let at = to_pixel(projection, q);
        let pix = pixel_of(projection, at);
        var f = 0.0;
        if pix.x >= 0 {
            let zs = load_f32x4(gbuffer_position, pix).w;
            if zs > 0.0 {
                f = starcraft_occlusion(-q.z - zs, bias);
            }
        }
        occluded += f;
        probe(id.xy, PROBE_SAMPLE, vec4<f32>(at, select(0.0, 1.0, f == 0.0), -q.z), vec4<f32>(f, 0.0, 0.0, 0.0));
    }
    output[output_index(id.xy)] = 1.0 - occluded / f32(params.samples);
}
