// Screen-space indirect lighting with a visibility bitmask (Therrien et al. 2023): twin of
// ssgi_reference::ssilvb (see it for the equation). VB-AO's slices and sectors (the prelude's
// ao_slice helpers) and its parameter block (vbao.toml), RGB output, and one input of its own:
// `direct`, the direct-lit buffer the senders' radiance is read from (not an interface input:
// the bounce is a built-in pass, run by SsilvbPass alone).

// The direct light leaving each pixel (xyz), row-major.
@group(0) @binding(40) var<storage, read> direct: array<vec4<f32>>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let k = output_index(id.xy);
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    let m = ao_march(id.xy, params.radius, params.steps);
    let n = m.n;
    let back = m.v * params.thickness;
    var light = vec3<f32>(0.0);
    var open = 0.0;
    for (var s = 0u; s < params.slices; s++) {
        let phi = ao_march_phi(m, s, params.slices);
        let slice = ao_slice(m.v, n, phi);
        if slice.len < 1e-6 {
            continue;
        }
        let sin_g = sin(slice.gamma);
        var mask = 0u;
        if m.r_px > 1.0 {
            for (var t = 0u; t < params.steps; t++) {
                for (var side = 0u; side < 2u; side++) {
                    let d = ao_march_sample(m, slice, t, side);
                    if d.r2 == 0.0 {
                        continue;
                    }
                    let bits = ao_slice_slab(slice, n, side, d, back);
                    let fresh = bits & ~mask;
                    mask |= bits;
                    // A sender facing the receiver: n_s·(x − p_s) = −n_s·D > 0.
                    let ns = load_f32x4(gbuffer_normal, d.pixel).xyz;
                    if fresh != 0u && dot(ns, d.dv) < 0.0 {
                        let at = output_index(vec2<u32>(d.pixel));
                        light += direct[at].xyz * (slice.len * ao_slice_sectors_measure(slice, fresh, sin_g));
                    }
                }
            }
        }
        open += ao_slice_open(slice, sin_g);
    }
    if open > 0.0 {
        output[k] = vec4<f32>(albedo * light / open, 0.0);
    } else {
        output[k] = vec4<f32>(0.0);
    }
}
