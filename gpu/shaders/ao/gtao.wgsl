// Ground-truth AO: twin of ssgi_reference::ao::gtao (see it for the equations). The raw value
// is not clamped; the blur clamps. Written against the pass interface v1
// (docs/pass-interface-v1.md): its parameter block is gtao.toml beside it, and
// `ssgi check --shader gpu/shaders/ao/gtao.wgsl --like gtao` runs it as a user's shader. In
// probe mode both horizons of each slice are recorded (PROBE_HORIZON).

const PI: f32 = 3.141592653589793;
const HALF_PI: f32 = 1.5707963267948966;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let k = output_index(id.xy);
    let m = ao_march(id.xy, params.radius, params.steps);
    let n = m.n;
    var visibility = 0.0;
    var open = 0.0;
    var ratios = 0.0;
    var counted = 0u;
    for (var k = 0u; k < params.slices; k++) {
        let phi = ao_march_phi(m, k, params.slices);
        let slice = ao_slice(m.v, n, phi);
        if slice.len < 1e-6 {
            continue;
        }
        let len = slice.len;
        let cos_n = slice.cos_n;
        let gamma = slice.gamma;
        // Largest key κ of a sample's elevation above its side's end of the tangent line.
        var elevation = array<f32, 2>(0.0, 0.0);
        if m.r_px > 1.0 {
            for (var t = 0u; t < params.steps; t++) {
                for (var side = 0u; side < 2u; side++) {
                    let d = ao_march_sample(m, slice, t, side);
                    if d.r2 == 0.0 {
                        continue;
                    }
                    // κ rises with α: keep the largest key, take the angle once per side.
                    let e = ao_slice_elevation_key(slice, n, side, d.dv, d.r2);
                    elevation[side] = max(elevation[side], e);
                }
            }
        }
        // The horizons: the tangent line lowered towards n_p (and past it) by α, never past v
        // (twin of ssgi_reference::ao::gtao::horizons).
        let alpha0 = ao_elevation_angle(elevation[0]);
        let alpha1 = ao_elevation_angle(elevation[1]);
        let h0 = min(gamma - HALF_PI + alpha1, 0.0);
        let h1 = max(gamma + HALF_PI - alpha0, 0.0);
        let sin_g = sin(gamma);
        let arc0 = ao_slice_arc(slice, h0, sin_g);
        let arc1 = ao_slice_arc(slice, h1, sin_g);
        // Each side's horizon: its elevation above the slice's tangent line, weight = the
        // slice's projected-normal length; b = (the horizon angle from the view vector, γ, the
        // side's arc integral, cos γ).
        probe(id.xy, PROBE_HORIZON, vec4<f32>(phi, alpha0, len, 0.0), vec4<f32>(h1, gamma, arc1, cos_n));
        probe(id.xy, PROBE_HORIZON, vec4<f32>(phi + PI, alpha1, len, 0.0), vec4<f32>(h0, gamma, arc0, cos_n));
        let seen = len * (arc0 + arc1);
        let unoccluded = ao_slice_open(slice, sin_g);
        visibility += seen;
        open += unoccluded;
        ratios += select(1.0, seen / unoccluded, unoccluded > 0.0);
        counted += 1u;
    }
    // per_slice: each slice over its own open value, averaged (linear in the slices);
    // otherwise the slices' sum over their open sum (see ssgi_reference::ao::gtao).
    if params.per_slice != 0u {
        output[k] = select(1.0, ratios / f32(counted), counted > 0u);
    } else if open > 0.0 {
        output[k] = visibility / open;
    } else {
        output[k] = 1.0;
    }
}
