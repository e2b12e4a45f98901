// The pixel light of an RSM texel or VPL, E_p(x, n) = Φ_p/π · max(0, n_p·(x − x_p))
// · max(0, n·(x_p − x)) / ‖x − x_p‖⁴ (twin of ssgi_reference::rsm::pixel_light), and the
// camera's view → world transforms. A module using it declares the storage buffers
// texel_position, texel_normal and texel_flux (vec4 per texel, xyz used) and a uniform
// `params` with the view → world columns inv_view_x … inv_view_w.

const PI: f32 = 3.141592653589793;

fn pixel_light(t: u32, x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let d = x - texel_position[t].xyz;
    let d2 = dot(d, d);
    if d2 <= 0.0 {
        return vec3<f32>(0.0);
    }
    let cos_p = max(dot(texel_normal[t].xyz, d), 0.0);
    let cos_x = max(dot(n, -d), 0.0);
    return texel_flux[t].xyz * ((1.0 / PI) * cos_p * cos_x / (d2 * d2));
}

fn inv_view() -> mat4x4<f32> {
    return mat4x4<f32>(params.inv_view_x, params.inv_view_y, params.inv_view_z, params.inv_view_w);
}

fn world_point(p: vec3<f32>) -> vec3<f32> {
    return (inv_view() * vec4<f32>(p, 1.0)).xyz;
}

fn world_normal(n: vec3<f32>) -> vec3<f32> {
    return normalize((inv_view() * vec4<f32>(n, 0.0)).xyz);
}

