//! The one readback helper: copy a texture or buffer into a mappable staging buffer, wait,
//! and return tightly packed texels. Rows are padded to 256 bytes for the copy
//! (`COPY_BYTES_PER_ROW_ALIGNMENT`) and unpadded here.

use crate::context::GpuContext;
use crate::error::{GpuError, Result};

/// Bytes per texel of the formats we read back.
fn texel_size(format: wgpu::TextureFormat) -> Result<u32> {
    use wgpu::TextureFormat as F;
    match format {
        F::Rgba32Float | F::Rgba32Uint => Ok(16),
        F::R32Float | F::R32Uint | F::Depth32Float => Ok(4),
        F::Rg32Float | F::Rg32Uint => Ok(8),
        other => Err(GpuError::Readback {
            what: "texture".into(),
            message: format!("format {other:?} is not a readback format"),
        }),
    }
}

/// Read a whole 2D texture (usage must include COPY_SRC) as packed rows of texels.
pub fn read_texture_bytes(ctx: &GpuContext, texture: &wgpu::Texture) -> Result<Vec<u8>> {
    let size = texture.size();
    let texel = texel_size(texture.format())?;
    let row = size.width * texel;
    let padded =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let (staging, mut encoder) = staging(ctx, padded as u64 * size.height as u64);
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &staging,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(size.height),
            },
        },
        wgpu::Extent3d {
            width: size.width,
            height: size.height,
            depth_or_array_layers: 1,
        },
    );
    ctx.queue.submit([encoder.finish()]);
    let bytes = map_read(ctx, &staging, "texture")?;
    let mut out = Vec::with_capacity((row * size.height) as usize);
    for r in 0..size.height as usize {
        out.extend_from_slice(&bytes[r * padded as usize..r * padded as usize + row as usize]);
    }
    Ok(out)
}

/// Read a texture of 32-bit float channels.
pub fn read_texture_f32(ctx: &GpuContext, texture: &wgpu::Texture) -> Result<Vec<f32>> {
    Ok(bytemuck::pod_collect_to_vec(&read_texture_bytes(
        ctx, texture,
    )?))
}

/// Read a texture of 32-bit unsigned channels.
pub fn read_texture_u32(ctx: &GpuContext, texture: &wgpu::Texture) -> Result<Vec<u32>> {
    Ok(bytemuck::pod_collect_to_vec(&read_texture_bytes(
        ctx, texture,
    )?))
}

/// Read the first `len` elements of a buffer (usage must include COPY_SRC).
pub fn read_buffer<T: bytemuck::Pod>(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    len: usize,
) -> Result<Vec<T>> {
    let bytes = (len * std::mem::size_of::<T>()) as u64;
    let (staging, mut encoder) = staging(ctx, bytes.max(4).next_multiple_of(4));
    encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, bytes.next_multiple_of(4));
    ctx.queue.submit([encoder.finish()]);
    let data = map_read(ctx, &staging, "buffer")?;
    Ok(bytemuck::pod_collect_to_vec(&data[..bytes as usize]))
}

/// A mappable staging buffer of `size` bytes and an encoder to record the copy into it.
fn staging(ctx: &GpuContext, size: u64) -> (wgpu::Buffer, wgpu::CommandEncoder) {
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback_staging"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let encoder = ctx
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback_encoder"),
        });
    (buffer, encoder)
}

/// Map a staging buffer for reading, wait for it and copy its contents out.
fn map_read(ctx: &GpuContext, staging: &wgpu::Buffer, what: &str) -> Result<Vec<u8>> {
    let (tx, rx) = std::sync::mpsc::channel();
    staging.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    ctx.wait()?;
    let err = |message: String| GpuError::Readback {
        what: what.to_string(),
        message,
    };
    rx.recv()
        .map_err(|e| err(e.to_string()))?
        .map_err(|e| err(e.to_string()))?;
    let data = staging
        .get_mapped_range(..)
        .map_err(|e| err(e.to_string()))?
        .to_vec();
    staging.unmap();
    Ok(data)
}
