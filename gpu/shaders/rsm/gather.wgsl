// Indirect light gathered from reflective shadow maps (Dachsbacher and Stamminger 2005): twin
// of ssgi_reference::rsm::{gather, gather_at} (see it for E_p and the pattern). Written against
// the pass interface v1 (docs/pass-interface-v1.md) with its optional `rsm` inputs: its
// parameter block is gather.toml beside it, and `ssgi check --shader
// gpu/shaders/rsm/gather.wgsl --quantity onebounce-novis --like rsm-gather` runs it as a
// user's shader. The exhaustive sum and the low-resolution gather (gather_passes.wgsl) are
// composed after this file and share `gather_at`. In probe mode each gathered pixel light is
// recorded (PROBE_VPL: its texel, view, weight and contribution).

// Σ_i w_i E_{p_i}(x, n) over the pattern in every view (rsm::gather_at): the irradiance at a
// receiver (world position x, unit normal n), before ρ/π. The pattern is centred on the
// receiver's projection into the map, clamped to the map; a receiver behind the light has no
// projection and gathers around the map's centre; with occlusion steps, a pixel light whose
// segment to the receiver passes behind the depth buffer is left out (rsm_counts, in the
// interface prelude). `pixel` names the receiver for probes.
fn gather_at(pixel: vec2<u32>, x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let size = rsm.size.x;
    let texels = size * size;
    let side = f32(size);
    // The occlusion test's projection (rsm_occlusion.wgsl), where params.occlusion_steps > 0.
    let view_proj = camera.proj * camera.view;
    let image = camera.resolution.xy;
    var e = vec3<f32>(0.0);
    for (var v = 0u; v < rsm.size.y; v++) {
        let c = rsm.view_proj[v] * vec4<f32>(x, 1.0);
        var centre = vec2<f32>(0.5 * side);
        if c.w > 0.0 {
            centre = clamp(vec2<f32>((c.x / c.w * 0.5 + 0.5) * side, (0.5 - c.y / c.w * 0.5) * side), vec2<f32>(0.0), vec2<f32>(side));
        }
        for (var i = 0u; i < params.samples; i++) {
            let p = pattern[i];
            let q = floor(centre + p.xy);
            if q.x < 0.0 || q.y < 0.0 || q.x >= side || q.y >= side {
                continue;
            }
            let texel = vec2<u32>(q);
            let t = v * texels + texel.y * size + texel.x;
            let p_light = rsm_texel(texel, v);
            let sent = pixel_light_of(p_light.position, p_light.normal, p_light.flux, x, n);
            if !rsm_counts(sent, x, p_light.position, view_proj, image, params.occlusion_steps) {
                continue;
            }
            let light = sent * p.z;
            e += light;
            probe(pixel, PROBE_VPL, vec4<f32>(q, f32(v), p.z), vec4<f32>(light, f32(t)));
        }
    }
    return e;
}

// L = ρ/π E at the receiver: the world-space point and normal of the G-buffer's pixel.
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    let p = load_f32x4(gbuffer_position, vec2<i32>(id.xy)).xyz;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    let e = gather_at(id.xy, to_world_point(p), normalize(to_world(n)));
    output[output_index(id.xy)] = vec4<f32>(albedo * (1.0 / f32(3.141592653589793)) * e, 0.0);
}
