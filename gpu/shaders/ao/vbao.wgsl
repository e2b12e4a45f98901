// Visibility-bitmask AO (Therrien, Levesque and Gilet 2023): twin of ssgi_reference::ao::vbao
// (see it for the equations). The raw value is not clamped; the blur clamps. Written against
// the pass interface v1 (docs/pass-interface-v1.md): its parameter block is vbao.toml beside
// it, and `ssgi check --shader gpu/shaders/ao/vbao.wgsl --like vbao` runs it as a user's
// shader. In probe mode each slice's mask is recorded (PROBE_SECTORS).

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let k = output_index(id.xy);
    let m = ao_march(id.xy, params.radius, params.steps);
    let n = m.n;
    let back = m.v * params.thickness;
    var visibility = 0.0;
    var open = 0.0;
    for (var s = 0u; s < params.slices; s++) {
        let phi = ao_march_phi(m, s, params.slices);
        let slice = ao_slice(m.v, n, phi);
        if slice.len < 1e-6 {
            continue;
        }
        // Each sample occludes the sectors between its front and back surfaces.
        var mask = 0u;
        if m.r_px > 1.0 {
            for (var t = 0u; t < params.steps; t++) {
                for (var side = 0u; side < 2u; side++) {
                    let d = ao_march_sample(m, slice, t, side);
                    if d.r2 == 0.0 {
                        continue;
                    }
                    mask |= ao_slice_slab(slice, n, side, d, back);
                }
            }
        }
        let sin_g = sin(slice.gamma);
        let seen = slice.len * ao_slice_sectors_measure(slice, ~mask, sin_g);
        // The slice's mask (a: φ, |n_p|, γ, the mask's bits as f32) and its share (b: the open
        // sectors' measure, the whole slice's, cos γ).
        probe(id.xy, PROBE_SECTORS, vec4<f32>(phi, slice.len, slice.gamma, bitcast<f32>(mask)), vec4<f32>(seen, ao_slice_open(slice, sin_g), slice.cos_n, 0.0));
        visibility += seen;
        open += ao_slice_open(slice, sin_g);
    }
    if open > 0.0 {
        output[k] = visibility / open;
    } else {
        output[k] = 1.0;
    }
}
