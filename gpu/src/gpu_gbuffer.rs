//! The G-buffer as every screen-space pass on the GPU reads it: view position + linear depth,
//! shading normal and albedo, f32 bit patterns in `Rgba32Uint` textures (see
//! `docs/pass-interface.md`), rendered by [`crate::gbuffer`] or uploaded from the reference's.

use ssgi_reference::gbuffer::GBuffer;

use crate::context::GpuContext;

/// The G-buffer on the GPU: view position + linear depth and shading normal,
/// f32 bit patterns in `Rgba32Uint` textures (uncovered pixels have depth 0), plus the
/// coverage mask for the images read back.
pub struct GpuGBuffer {
    pub position: wgpu::Texture,
    pub normal: wgpu::Texture,
    /// Linear RGB albedo (f32 bits).
    pub albedo: wgpu::Texture,
    pub width: u32,
    pub height: u32,
    pub coverage: Vec<bool>,
}

impl GpuGBuffer {
    /// Upload a CPU G-buffer (for testing a pass on exactly the reference's input).
    pub fn upload(ctx: &GpuContext, g: &GBuffer) -> GpuGBuffer {
        let texels = |f: &dyn Fn(usize) -> [f32; 4]| -> Vec<u32> {
            (0..g.len()).flat_map(|i| f(i).map(f32::to_bits)).collect()
        };
        let position = texels(&|i| {
            let p = g.position[i];
            [p.x, p.y, p.z, if g.covered(i) { g.depth[i] } else { 0.0 }]
        });
        let normal = texels(&|i| {
            let n = g.normal[i];
            [n.x, n.y, n.z, 0.0]
        });
        let albedo = texels(&|i| {
            let a = g.albedo[i];
            [a.x, a.y, a.z, 1.0]
        });
        GpuGBuffer {
            position: texture_with(ctx, "ao_gbuffer_position", g.width, g.height, &position),
            normal: texture_with(ctx, "ao_gbuffer_normal", g.width, g.height, &normal),
            albedo: texture_with(ctx, "ao_gbuffer_albedo", g.width, g.height, &albedo),
            width: g.width,
            height: g.height,
            coverage: g.coverage(),
        }
    }

    pub fn pixel_count(&self) -> usize {
        self.width as usize * self.height as usize
    }
}

/// An `Rgba32Uint` texture holding `data` (4 u32 per texel).
pub(crate) fn texture_with(
    ctx: &GpuContext,
    label: &str,
    width: u32,
    height: u32,
    data: &[u32],
) -> wgpu::Texture {
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let texture = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Uint,
        usage: wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_DST
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    ctx.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        bytemuck::cast_slice(data),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(width * 16),
            rows_per_image: Some(height),
        },
        size,
    );
    texture
}
