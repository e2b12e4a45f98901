// Twin of ssgi_reference::params::LightParams (ssgi_reference::shadow::light_params): one
// light, an element of a storage array. kind 0 point, 1 spot, 2 directional; direction.w is a
// spot's cos(half cone angle).
struct LightParams {
    position: vec4<f32>,
    direction: vec4<f32>,
    intensity: vec4<f32>,
    kind: u32,
    first_map: u32,
    pad0: u32,
    pad1: u32,
}
