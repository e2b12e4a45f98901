// Twin of ssgi_reference::params::SsdoParams (layout checked by a test), shared by
// shaders/ssdo.wgsl and shaders/ssdo_indirect.wgsl.
struct SsdoParams {
    projection: vec4<f32>,
    view_to_world_x: vec4<f32>,
    view_to_world_y: vec4<f32>,
    view_to_world_z: vec4<f32>,
    radius: f32,
    bias: f32,
    samples: u32,
    env_width: u32,
    env_height: u32,
    march_steps: u32,
    layers: u32,
    pad2: u32,
}
