// Twin of ssgi_reference::params::RsmGatherParams: the block of
// rsm/shoot.wgsl.

struct RsmGatherParams {
    inv_view_x: vec4<f32>,
    inv_view_y: vec4<f32>,
    inv_view_z: vec4<f32>,
    inv_view_w: vec4<f32>,
    image: vec4<f32>,
    view_count: u32,
    size: u32,
    samples: u32,
    factor: u32,
    grid_width: u32,
    grid_height: u32,
    pad0: u32,
    pad1: u32,
    /// (τ_p, τ_n, 0, 0).
    thresholds: vec4<f32>,
}
