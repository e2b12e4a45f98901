// The camera's view → world transforms of the RSM passes that are not interface shaders
// (shoot, multires), which composes it after common/pixel_light.wgsl: a module using it
// declares a uniform `params` with the view → world columns inv_view_x … inv_view_w.

const PI: f32 = 3.141592653589793;

fn inv_view() -> mat4x4<f32> {
    return mat4x4<f32>(params.inv_view_x, params.inv_view_y, params.inv_view_z, params.inv_view_w);
}

fn world_point(p: vec3<f32>) -> vec3<f32> {
    return (inv_view() * vec4<f32>(p, 1.0)).xyz;
}

fn world_normal(n: vec3<f32>) -> vec3<f32> {
    return normalize((inv_view() * vec4<f32>(n, 0.0)).xyz);
}

