// Screen-space directional occlusion, direct light (Ritschel, Grosch and Seidel 2009): twin of
// ssgi_reference::ssdo (see it for the equations). Written against the pass interface v1
// (docs/pass-interface-v1.md), with its optional inputs `environment` and
// `gbuffer_back_position`: its parameter block is ssdo.toml beside it, and
// `ssgi check --shader gpu/shaders/ssdo/ssdo.wgsl --quantity direct --like ssdo` runs it as a
// user's shader. The indirect bounce (indirect.wgsl) is composed after this file and shares
// its blocking test. In probe mode each kernel direction is recorded (PROBE_LIGHT: its kernel
// point, open or blocked, and the sky radiance along it).

const PI: f32 = 3.141592653589793;
const TAU: f32 = 6.283185307179586;

// SSDO's blocking test (twin of ssgi_reference::ssdo::Blocking::blocker): the pixel whose
// stored surface blocks the kernel direction w (distance fraction lambda) at p, or (-1, -1)
// when the direction is open. The paper's test (march_steps = 0) tests q = p + λR w alone;
// ray-marched, the points q_m = p + (m/M) R w, m = 1..M, and the first blocked names the
// pixel. q is blocked when the stored surface is in front of it, z_s < z_q − b, and, with the
// back layer (params.layers = 2), not behind that surface's back, z_q < z_back + b.
fn blocker(p: vec3<f32>, w: vec3<f32>, lambda: f32, bias: f32) -> vec2<i32> {
    var steps = params.march_steps;
    var length = params.radius;
    if steps == 0u {
        steps = 1u;
        length = lambda * params.radius;
    }
    for (var m = 1u; m <= steps; m++) {
        let q = p + w * (length * f32(m) / f32(steps));
        if q.z < 0.0 {
            let pix = pixel_of(screen(), to_pixel(screen(), q));
            if pix.x >= 0 {
                let zs = load_f32x4(gbuffer_position, pix).w;
                var blocked = zs > 0.0 && zs < -q.z - bias;
                if blocked && params.layers == 2u {
                    // Behind the object's back surface the sample is in the open again.
                    let zb = load_f32x4(gbuffer_back_position, pix).w;
                    blocked = zb <= 0.0 || -q.z < zb + bias;
                }
                if blocked {
                    return pix;
                }
            }
        }
    }
    return vec2<i32>(-1, -1);
}

// L(p) = ρ/N Σ_k L_env(ω_k) [ω_k not blocked]: the cosine-distributed kernel turned about n
// by the tile pattern's angle, each open direction letting the sky through. With
// `params.prefilter` the sky is read at the prefiltered level matching the sample's solid
// angle Ω_k = 1/(N p(ω_k)) = π/(N cos θ_k), cos θ_k the kernel vector's z, capped by the
// sample's elevation above the tangent plane (whose sine is that z).
fn sky_radiance(w: vec3<f32>, kv: vec4<f32>) -> vec3<f32> {
    if params.prefilter == 0u {
        return environment_radiance(to_world(w));
    }
    let lod = environment_lod_above(PI / (f32(params.samples) * kv.z), kv.z);
    return environment_radiance_lod(to_world(w), lod);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let k = output_index(id.xy);
    let p = load_f32x4(gbuffer_position, vec2<i32>(id.xy)).xyz;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    let bias = params.bias + depth_slope(screen(), p, n);
    let frame = turned_basis(n, TAU * pattern[frame_tile(id.xy)].x);
    var sum = vec3<f32>(0.0);
    for (var s = 0u; s < params.samples; s++) {
        let kv = kernel[s];
        let w = turned_apply(frame, kv);
        let sky = sky_radiance(w, kv);
        let open = blocker(p, w, kv.w, bias).x < 0;
        if open {
            sum += sky;
        }
        // The sample: where its kernel point q = p + λR w lands, and the sky it lets through.
        let q = p + w * (kv.w * params.radius);
        var at = vec2<f32>(-1.0);
        if q.z < 0.0 {
            at = to_pixel(screen(), q);
        }
        probe(id.xy, PROBE_LIGHT, vec4<f32>(at, select(0.0, 1.0, open), kv.w), vec4<f32>(sky, 0.0));
    }
    output[k] = vec4<f32>(albedo * sum / f32(params.samples), 0.0);
}
