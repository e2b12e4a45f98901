// Screen-space indirect lighting with a visibility bitmask (Therrien et al. 2023): twin of
// ssgi_reference::ssilvb (see it for the equation). VB-AO's slices and sectors (the prelude's
// ao_slice helpers) and its parameter block (vbao.toml), RGB output, and one input of its own:
// `direct`, the direct-lit buffer the senders' radiance is read from (not an interface input:
// the bounce is a built-in pass, run by SsilvbPass alone).

const PI: f32 = 3.141592653589793;

// The direct light leaving each pixel (xyz), row-major.
@group(0) @binding(40) var<storage, read> direct: array<vec4<f32>>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let k = output_index(id.xy);
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    let p = pd.xyz;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    let rp = rotation(tile_index(id.xy));
    let r_px = params.radius * pixels_per_metre(screen(), pd.w);
    let v = normalize(-p);
    let back = v * params.thickness;
    let centre = vec2<f32>(id.xy) + 0.5;
    let step = max(r_px - 1.0, 0.0) / f32(params.steps);
    let r2_max = params.radius * params.radius;
    var light = vec3<f32>(0.0);
    var open = 0.0;
    for (var s = 0u; s < params.slices; s++) {
        let phi = PI * (f32(s) + rp.x) / f32(params.slices);
        let slice = ao_slice(v, n, phi);
        if slice.len < 1e-6 {
            continue;
        }
        let sin_g = sin(slice.gamma);
        var mask = 0u;
        if r_px > 1.0 {
            for (var t = 0u; t < params.steps; t++) {
                for (var side = 0u; side < 2u; side++) {
                    let d = ao_slice_sample(slice, p, centre, t, side, rp.y, step, r2_max);
                    if d.r2 == 0.0 {
                        continue;
                    }
                    let front = ao_slice_elevation(slice, n, d.dv, d.r2);
                    let db = d.dv - back;
                    let behind = ao_slice_elevation(slice, n, db, dot(db, db));
                    let bits = ao_slice_sectors(side, front, behind);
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
