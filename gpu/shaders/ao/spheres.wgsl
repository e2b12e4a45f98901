// Near-field AO from per-pixel spheres (Shanmugam and Arikan 2007): twin of
// ssgi_reference::ao::spheres (same operations in the same order; see that module for the
// equations). Written against the pass interface v1: its parameter block is spheres.toml
// beside it. In probe mode each sampled pixel is recorded (PROBE_SAMPLE: where it is, whether
// its sphere blocks nothing, its depth; b.x the fraction it blocks).
//
//   A = clamp(1 - (2m + 1)^2 / N * sum_k min(r_k^2 / d_k^2, 1) cos theta_k, 0, 1),
// r_k^2 = s(z_k)^2 / pi, s(z) = 1 / pixels_per_metre(z), only spheres with d_k < R whose
// centres lie more than the bias above the tangent plane.

const SPHERES_SEED: u32 = 0x73706831u;

fn spheres_blocked(projection: vec4<f32>, p: vec3<f32>, n: vec3<f32>, c: vec3<f32>, zq: f32) -> f32 {
    let v = c - p;
    let d2 = dot(v, v);
    let height = dot(n, v);
    if d2 >= params.radius * params.radius || height <= params.bias {
        return 0.0;
    }
    let foot = 1.0 / pixels_per_metre(projection, zq);
    let r2 = foot * foot / 3.141592653589793;
    return min(r2 / d2, 1.0) * (height / sqrt(d2));
}

// The window's half side at depth z: the largest m with m z <= K, K = R p11 H / 2 (a
// product, rounded alike everywhere, corrects the quotient).
fn spheres_half_side(projection: vec4<f32>, z: f32) -> i32 {
    let k = params.radius * projection.y * projection.w * 0.5;
    var m = i32(floor(k / z));
    if f32(m + 1) * z <= k {
        m += 1;
    } else if f32(m) * z > k {
        m -= 1;
    }
    return max(m, 0);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let projection = screen();
    let pixel = vec2<i32>(id.xy);
    if !covered(pixel) {
        return;
    }
    let size = vec2<i32>(camera.resolution.xy);
    let pd = load_f32x4(gbuffer_position, pixel);
    let p = pd.xyz;
    let n = load_f32x4(gbuffer_normal, pixel).xyz;
    let m = spheres_half_side(projection, pd.w);
    let side = u32(2 * m + 1);
    var sum = 0.0;
    for (var sample = 0u; sample < params.samples; sample++) {
        let h = pcg4d(vec4<u32>(id.x, id.y, sample, SPHERES_SEED + camera.frame.x));
        let q = pixel + vec2<i32>(i32(h.x % side) - m, i32(h.y % side) - m);
        if any(q < vec2<i32>(0)) || any(q >= size) || all(q == pixel) {
            continue;
        }
        let qd = load_f32x4(gbuffer_position, q);
        if qd.w <= 0.0 {
            continue;
        }
        let b = spheres_blocked(projection, p, n, qd.xyz, qd.w);
        sum += b;
        probe(id.xy, PROBE_SAMPLE, vec4<f32>(vec2<f32>(q) + 0.5, select(0.0, 1.0, b == 0.0), qd.w), vec4<f32>(b, 0.0, 0.0, 0.0));
    }
    let fside = f32(side);
    output[output_index(id.xy)] = clamp(1.0 - sum * (fside * fside / f32(params.samples)), 0.0, 1.0);
}
