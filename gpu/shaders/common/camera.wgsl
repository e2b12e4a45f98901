// Twin of ssgi_reference::params::CameraParams (layout checked by a test).
struct CameraParams {
    view: mat4x4<f32>,      // world -> view
    view_proj: mat4x4<f32>, // world -> wgpu clip space
    viewport: vec4<f32>,    // (width, height, near, far)
}
