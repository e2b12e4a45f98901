// Horizon-based AO: twin of ssgi_reference::ao::hbao (see it for the equations). Written
// against the pass interface v1 (docs/pass-interface-v1.md): its parameter block is hbao.toml
// beside it, and `ssgi check --shader gpu/shaders/ao/hbao.wgsl --like hbao` runs it as a
// user's shader. In probe mode each direction's horizon is recorded (PROBE_HORIZON, weight =
// that direction's occlusion a before the 1/directions).

const TAU: f32 = 6.283185307179586;
const HALF_PI: f32 = 1.5707963267948966;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let projection = screen();
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let k = output_index(id.xy);
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    let p = pd.xyz;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let rp = rotation(frame_tile(id.xy));
    let r_px = params.radius * pixels_per_metre(projection, pd.w);
    if r_px <= 1.0 {
        output[k] = 1.0;
        return;
    }
    let steps = params.steps;
    let attenuation = params.attenuation != 0u;
    let r2_max = params.radius * params.radius;
    let centre = vec2<f32>(id.xy) + 0.5;
    let step = (r_px - 1.0) / f32(steps);
    var occlusion = 0.0;
    for (var d = 0u; d < params.directions; d++) {
        let theta = TAU * (f32(d) + rp.x) / f32(params.directions);
        let s = sin(theta);
        let c = cos(theta);
        let screen = vec2<f32>(c, -s);
        var sin_horizon = sin(params.angle_bias);
        var a = 0.0;
        for (var t = 0u; t < steps; t++) {
            let q = centre + screen * (1.0 + (f32(t) + rp.y) * step);
            let pix = pixel_of(projection, q);
            if pix.x < 0 {
                break;
            }
            let sd = load_f32x4(gbuffer_position, pix);
            if sd.w <= 0.0 {
                continue;
            }
            let dv = sd.xyz - p;
            let r2 = dot(dv, dv);
            if r2 >= r2_max || r2 == 0.0 {
                continue;
            }
            let sin_h = dot(n, dv) / sqrt(r2);
            if sin_h > sin_horizon {
                var w = 1.0;
                if attenuation {
                    w = 1.0 - r2 / r2_max;
                }
                a += w * (sin_h - sin_horizon);
                sin_horizon = sin_h;
            }
        }
        occlusion += a;
        // The direction's horizon: its elevation above the tangent plane, and a, its share.
        probe(id.xy, PROBE_HORIZON, vec4<f32>(theta, asin(sin_horizon), a, 0.0), vec4<f32>(0.0));
    }
    output[k] = max(1.0 - occlusion / f32(params.directions), 0.0);
}
