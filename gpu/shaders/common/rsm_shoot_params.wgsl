// Twin of ssgi_reference::params::RsmShootParams: the block of rsm/shoot.wgsl (the gather is
// an interface shader and takes the interface's camera instead).

struct RsmShootParams {
    inv_view_x: vec4<f32>,
    inv_view_y: vec4<f32>,
    inv_view_z: vec4<f32>,
    inv_view_w: vec4<f32>,
    image: vec4<f32>,
    view_proj: mat4x4<f32>,
    splat: vec4<f32>,
    counts: vec4<u32>,
}
