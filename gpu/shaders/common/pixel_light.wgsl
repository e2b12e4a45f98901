// The pixel light of an RSM texel or VPL t, E_p(x, n) = Φ_p/π · max(0, n_p·(x − x_p))
// · max(0, n·(x_p − x)) / ‖x − x_p‖⁴ (twin of ssgi_reference::rsm::pixel_light). A module using
// it declares the storage buffers rsm_position, rsm_normal and rsm_flux (vec4 per light, xyz
// used); the pass interface v1 declares them as its optional `rsm` inputs. (1/π is written as
// f32 division, the same bits as before the split.)

fn pixel_light(t: u32, x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return pixel_light_of(rsm_position[t].xyz, rsm_normal[t].xyz, rsm_flux[t].xyz, x, n);
}

// The same, of a pixel light given by its position x_p, normal n_p and flux Φ_p.
fn pixel_light_of(xp: vec3<f32>, np: vec3<f32>, flux: vec3<f32>, x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let d = x - xp;
    let d2 = dot(d, d);
    if d2 <= 0.0 {
        return vec3<f32>(0.0);
    }
    let cos_p = max(dot(np, d), 0.0);
    let cos_x = max(dot(n, -d), 0.0);
    return flux * ((1.0 / f32(3.141592653589793)) * cos_p * cos_x / (d2 * d2));
}
