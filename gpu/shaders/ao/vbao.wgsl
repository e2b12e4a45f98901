// Visibility-bitmask AO (Therrien, Levesque and Gilet 2023): twin of ssgi_reference::ao::vbao
// (see it for the equations). The raw value is not clamped; the blur clamps. Written against
// the pass interface v1 (docs/pass-interface-v1.md): its parameter block is vbao.toml beside
// it, and `ssgi check --shader gpu/shaders/ao/vbao.wgsl --like vbao` runs it as a user's
// shader. In probe mode each slice's mask is recorded (PROBE_SECTORS).

const PI: f32 = 3.141592653589793;
const HALF_PI: f32 = 1.5707963267948966;
const SECTORS: u32 = 32u;

// sin β_j of the sector centres' elevations above the tangent line, β_j = π (j + ½)/32 (the
// literals of ssgi_reference::ao::vbao::CENTRE_SINES).
const CENTRE_SINES = array<f32, 16>(
    0.049067676, 0.14673047, 0.24298018, 0.33688986, 0.42755508, 0.51410276, 0.5956993, 0.671559,
    0.7409511, 0.8032075, 0.8577286, 0.9039893, 0.94154406, 0.97003126, 0.9891765, 0.99879545,
);

// The mask one sample sets on `side` from its front and back elevation sines: the sectors j
// with min ≤ sin β_j ≤ max, bit j on side 1 and bit 31 − j on side 0.
fn sample_sectors(side: u32, front: f32, back: f32) -> u32 {
    let lo = min(front, back);
    let hi = max(front, back);
    var bits = 0u;
    for (var j = 0u; j < 16u; j++) {
        let centre = CENTRE_SINES[j];
        if lo <= centre && centre <= hi {
            if side == 0u {
                bits |= 1u << (31u - j);
            } else {
                bits |= 1u << j;
            }
        }
    }
    return bits;
}

// The open sectors' measure over |n_p|: Σ_{k open} W(h_{k+1}) − W(h_k), h_k = γ − π/2 + πk/32.
fn open_measure(slice: AoSlice, mask: u32, sin_g: f32) -> f32 {
    var sum = 0.0;
    var below = ao_slice_measure(slice, slice.gamma - HALF_PI + PI * 0.0, sin_g);
    for (var k = 0u; k < SECTORS; k++) {
        let h = slice.gamma - HALF_PI + PI * (f32(k + 1u) / f32(SECTORS));
        let above = ao_slice_measure(slice, h, sin_g);
        if (mask & (1u << k)) == 0u {
            sum += above - below;
        }
        below = above;
    }
    return sum;
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let k = output_index(id.xy);
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    let p = pd.xyz;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let rp = rotation(tile_index(id.xy));
    let r_px = params.radius * pixels_per_metre(screen(), pd.w);
    let v = normalize(-p);
    let back = v * params.thickness;
    let centre = vec2<f32>(id.xy) + 0.5;
    let step = max(r_px - 1.0, 0.0) / f32(params.steps);
    let r2_max = params.radius * params.radius;
    var visibility = 0.0;
    var open = 0.0;
    for (var s = 0u; s < params.slices; s++) {
        let phi = PI * (f32(s) + rp.x) / f32(params.slices);
        let slice = ao_slice(v, n, phi);
        if slice.len < 1e-6 {
            continue;
        }
        // Each sample occludes the sectors between its front and back surfaces.
        var mask = 0u;
        if r_px > 1.0 {
            for (var t = 0u; t < params.steps; t++) {
                for (var side = 0u; side < 2u; side++) {
                    let d = ao_slice_sample(slice, p, centre, t, side, rp.y, step, r2_max);
                    if d.w == 0.0 {
                        continue;
                    }
                    let front = ao_slice_elevation(slice, n, d.xyz, d.w);
                    let db = d.xyz - back;
                    let behind = ao_slice_elevation(slice, n, db, dot(db, db));
                    mask |= sample_sectors(side, front, behind);
                }
            }
        }
        let sin_g = sin(slice.gamma);
        let seen = slice.len * open_measure(slice, mask, sin_g);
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
