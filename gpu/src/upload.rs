//! Uploading what the reference computed once in Rust: parameter blocks and sample patterns
//! (kernels, rotations). Shaders never re-derive them (DESIGN.md, "Determinism").

use wgpu::util::DeviceExt;

use crate::context::GpuContext;

/// A uniform buffer holding one parameter block, uploaded as is.
pub fn uniform<T: bytemuck::Pod>(ctx: &GpuContext, label: &str, value: &T) -> wgpu::Buffer {
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::bytes_of(value),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        })
}

/// A uniform buffer holding raw bytes (a parameter block packed at run time, as the pass
/// interface's `Params`).
pub fn bytes(ctx: &GpuContext, label: &str, contents: &[u8]) -> wgpu::Buffer {
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        })
}

/// A pass interface pattern (`crate::interface::pattern_capacity`) as its uniform array: the
/// data, then zeros to the array's length.
pub fn pattern(ctx: &GpuContext, label: &str, pattern: &str, data: &[[f32; 4]]) -> wgpu::Buffer {
    let mut padded = vec![[0.0f32; 4]; crate::interface::pattern_capacity(pattern).max(data.len())];
    padded[..data.len()].copy_from_slice(data);
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&padded),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        })
}

/// A read-only storage buffer holding a slice (a sample pattern, per-triangle data, …).
/// Empty slices get one zeroed element, since wgpu refuses zero-sized bindings.
pub fn storage<T: bytemuck::Pod>(ctx: &GpuContext, label: &str, data: &[T]) -> wgpu::Buffer {
    let zero = [T::zeroed()];
    let data = if data.is_empty() { &zero[..] } else { data };
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(data),
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_SRC
                | wgpu::BufferUsages::COPY_DST,
        })
}

/// A vertex buffer.
pub fn vertices<T: bytemuck::Pod>(ctx: &GpuContext, label: &str, data: &[T]) -> wgpu::Buffer {
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(data),
            usage: wgpu::BufferUsages::VERTEX,
        })
}

/// A colour image as a storage buffer of one `vec4<f32>` per pixel (xyz, w = 0), row-major: the
/// layout the passes' colour buffers have.
pub fn colors(
    ctx: &GpuContext,
    label: &str,
    image: &ssgi_reference::image::ColorImage,
) -> wgpu::Buffer {
    let texels: Vec<[f32; 4]> = image
        .value
        .iter()
        .map(|v| v.extend(0.0).to_array())
        .collect();
    storage(ctx, label, &texels)
}
