// Horizon-based AO: twin of ssgi_reference::ao::hbao (see it for the equations).

const TAU: f32 = 6.283185307179586;
const HALF_PI: f32 = 1.5707963267948966;

struct HbaoParams {
    projection: vec4<f32>,
    radius: f32,
    angle_bias: f32,
    directions: u32,
    steps: u32, // low 16 bits: steps; bit 16: attenuation
}

@group(0) @binding(0) var<uniform> params: HbaoParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
@group(0) @binding(3) var<storage, read> pattern: array<vec4<f32>, 16>;
@group(0) @binding(4) var<storage, read_write> ao: array<f32>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(params.projection.zw);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let k = id.y * size.x + id.x;
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    if pd.w <= 0.0 {
        ao[k] = 0.0;
        return;
    }
    let p = pd.xyz;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let rp = pattern[tile_index(id.xy)];
    let r_px = params.radius * pixels_per_metre(params.projection, pd.w);
    if r_px <= 1.0 {
        ao[k] = 1.0;
        return;
    }
    let steps = params.steps & 0xffffu;
    let attenuation = (params.steps >> 16u) != 0u;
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
            let pix = pixel_of(params.projection, q);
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
    }
    ao[k] = max(1.0 - occlusion / f32(params.directions), 0.0);
}
