// Visibility-bitmask AO (Therrien, Levesque and Gilet 2023): twin of ssgi_reference::ao::vbao
// (see it for the equations). The raw value is not clamped; the blur clamps. Written against
// the pass interface v1 (docs/pass-interface-v1.md): its parameter block is vbao.toml beside
// it, and `ssgi check --shader gpu/shaders/ao/vbao.wgsl --like vbao` runs it as a user's
// shader. In probe mode each slice's mask is recorded (PROBE_SECTORS).

const PI: f32 = 3.141592653589793;
const HALF_PI: f32 = 1.5707963267948966;
const SECTORS: u32 = 32u;

// The sectors whose centre (k + ½)/32 lies in [lo, hi] (clamped to [0, 1]), as a mask.
fn sectors(lo_in: f32, hi_in: f32) -> u32 {
    let n = f32(SECTORS);
    let lo = clamp(lo_in, 0.0, 1.0);
    let hi = clamp(hi_in, 0.0, 1.0);
    let first = max(ceil(lo * n - 0.5), 0.0);
    let last = floor(hi * n - 0.5);
    if last < first {
        return 0u;
    }
    let count = u32(last) - u32(first) + 1u;
    var ones = 0xffffffffu;
    if count < SECTORS {
        ones = (1u << count) - 1u;
    }
    return ones << u32(first);
}

// The mask one sample sets from its front and back elevation sines on `side`.
fn sample_sectors(side: u32, front: f32, back: f32) -> u32 {
    let a = asin(front) / PI;
    let b = asin(back) / PI;
    let lo = min(a, b);
    let hi = max(a, b);
    if side == 0u {
        return sectors(1.0 - hi, 1.0 - lo);
    }
    return sectors(lo, hi);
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
        // sectors' measure, the whole slice's).
        probe(id.xy, PROBE_SECTORS, vec4<f32>(phi, slice.len, slice.gamma, bitcast<f32>(mask)), vec4<f32>(seen, ao_slice_open(slice, sin_g), 0.0, 0.0));
        visibility += seen;
        open += ao_slice_open(slice, sin_g);
    }
    if open > 0.0 {
        output[k] = visibility / open;
    } else {
        output[k] = 1.0;
    }
}
