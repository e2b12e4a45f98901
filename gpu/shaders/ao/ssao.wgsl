// Crytek SSAO and its hemisphere variant: twin of ssgi_reference::ao::ssao (same operations
// in the same order; see that module for the equations).

struct SsaoParams {
    projection: vec4<f32>,
    radius: f32,
    bias: f32,
    samples: u32,
    flags: u32, // bit 0 hemisphere, bit 1 range check
}

@group(0) @binding(0) var<uniform> params: SsaoParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
@group(0) @binding(3) var<storage, read> kernel: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> rotations: array<vec4<f32>, 16>;
@group(0) @binding(5) var<storage, read_write> ao: array<f32>;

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
    let zp = pd.w;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let r = rotations[tile_index(id.xy)].xyz;
    let bias = params.bias + depth_slope(params.projection, p, n);
    let hemisphere = (params.flags & 1u) != 0u;
    let range_check = (params.flags & 2u) != 0u;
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
        if q.z < 0.0 {
            let pix = pixel_of(params.projection, to_pixel(params.projection, q));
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
    }
    let fraction = f32(open) / f32(params.samples);
    if hemisphere {
        ao[k] = fraction;
    } else {
        ao[k] = min(2.0 * fraction, 1.0);
    }
}
