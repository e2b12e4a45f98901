//! The AO passes on the GPU: twins of `ssgi_reference::ao`. Each is a compute pass over the
//! G-buffer textures writing one f32 per pixel into a storage buffer.

pub mod blur;
pub mod gtao;
pub mod hbao;
pub mod ssao;

use ssgi_reference::ao::AoImage;
use ssgi_reference::gbuffer::GBuffer;

use crate::context::GpuContext;
use crate::error::Result;
use crate::readback::read_buffer;
use crate::timing::GpuTimer;

/// The G-buffer as the AO passes read it: view position + linear depth and shading normal,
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
fn texture_with(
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
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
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

/// A compiled compute pass over the image in 8×8 workgroups, with its bindings in order.
pub struct ComputePass {
    pipeline: wgpu::ComputePipeline,
    label: &'static str,
}

/// One binding of a [`ComputePass`].
pub enum Binding<'a> {
    Buffer(&'a wgpu::Buffer),
    Texture(&'a wgpu::Texture),
}

impl ComputePass {
    pub fn new(ctx: &GpuContext, label: &'static str, source: String) -> Result<ComputePass> {
        let pipeline = ctx.scoped(label, || {
            let module = ctx
                .device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(label),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                });
            ctx.device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(label),
                    layout: None,
                    module: &module,
                    entry_point: Some("main"),
                    compilation_options: Default::default(),
                    cache: None,
                })
        })?;
        Ok(ComputePass { pipeline, label })
    }

    /// Bind `bindings` to @binding(0), (1), … and run over `width × height` pixels; returns
    /// the pass time in ms: from `timer`'s timestamps when given, else the wall time from
    /// submission to idle.
    pub fn run(
        &self,
        ctx: &GpuContext,
        bindings: &[Binding],
        width: u32,
        height: u32,
        timer: Option<&GpuTimer>,
    ) -> Result<f64> {
        let mut submitted = std::time::Instant::now();
        ctx.scoped(self.label, || {
            let views: Vec<Option<wgpu::TextureView>> = bindings
                .iter()
                .map(|b| match b {
                    Binding::Texture(t) => Some(t.create_view(&Default::default())),
                    Binding::Buffer(_) => None,
                })
                .collect();
            let entries: Vec<wgpu::BindGroupEntry> = bindings
                .iter()
                .zip(&views)
                .enumerate()
                .map(|(k, (b, view))| wgpu::BindGroupEntry {
                    binding: k as u32,
                    resource: match (b, view) {
                        (Binding::Buffer(buf), _) => buf.as_entire_binding(),
                        (Binding::Texture(_), Some(v)) => wgpu::BindingResource::TextureView(v),
                        (Binding::Texture(_), None) => unreachable!("texture bindings have views"),
                    },
                })
                .collect();
            let bind_group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(self.label),
                layout: &self.pipeline.get_bind_group_layout(0),
                entries: &entries,
            });
            let mut encoder = ctx
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some(self.label),
                });
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some(self.label),
                    timestamp_writes: timer.map(|t| t.compute_pass_writes()),
                });
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &bind_group, &[]);
                pass.dispatch_workgroups(width.div_ceil(8), height.div_ceil(8), 1);
            }
            if let Some(t) = timer {
                t.resolve(&mut encoder);
            }
            let commands = encoder.finish();
            submitted = std::time::Instant::now();
            ctx.queue.submit([commands]);
        })?;
        ctx.wait()?;
        let wall = submitted.elapsed().as_secs_f64() * 1e3;
        match timer {
            Some(t) => t.read_ms(ctx),
            None => Ok(wall),
        }
    }
}

/// A storage buffer of one f32 per pixel.
pub fn ao_buffer(ctx: &GpuContext, label: &str, pixels: usize) -> wgpu::Buffer {
    ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: (pixels.max(1) * 4) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

/// Read an AO buffer back as the reference's image type.
pub fn read_ao(ctx: &GpuContext, gb: &GpuGBuffer, buffer: &wgpu::Buffer) -> Result<AoImage> {
    Ok(AoImage {
        width: gb.width,
        height: gb.height,
        value: read_buffer(ctx, buffer, gb.pixel_count())?,
        coverage: gb.coverage.clone(),
    })
}

/// What an AO technique's GPU run returns: the image and the raw and blur pass times (ms;
/// timestamps when a timer was given, else wall time from submission to idle).
pub struct AoRun {
    pub image: AoImage,
    pub raw_ms: f64,
    /// `None` without the blur.
    pub blur_ms: Option<f64>,
}

impl AoRun {
    /// Raw and blur passes together, ms.
    pub fn total_ms(&self) -> f64 {
        self.raw_ms + self.blur_ms.unwrap_or(0.0)
    }
}

/// What SSAO, HBAO and GTAO each are on the GPU: a raw compute pass over the G-buffer and the
/// geometry-aware blur.
pub(crate) struct AoPass {
    raw: ComputePass,
    blur: blur::BlurPass,
}

impl AoPass {
    pub(crate) fn new(ctx: &GpuContext, label: &'static str, source: String) -> Result<AoPass> {
        Ok(AoPass {
            raw: ComputePass::new(ctx, label, source)?,
            blur: blur::BlurPass::new(ctx)?,
        })
    }

    /// Run the raw pass (`patterns` bound after the G-buffer textures, output last), then the
    /// blur when `blur` is given; without it, `clamp` clamps the raw values to [0, 1] on
    /// readback (as the reference does for GTAO).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        params: &wgpu::Buffer,
        patterns: &[&wgpu::Buffer],
        blur: Option<&ssgi_reference::ao::blur::BlurSettings>,
        clamp: bool,
        timer: Option<&GpuTimer>,
    ) -> Result<AoRun> {
        let out = ao_buffer(ctx, "ao_raw_out", gb.pixel_count());
        let mut bindings = vec![
            Binding::Buffer(params),
            Binding::Texture(&gb.position),
            Binding::Texture(&gb.normal),
        ];
        bindings.extend(patterns.iter().map(|b| Binding::Buffer(b)));
        bindings.push(Binding::Buffer(&out));
        let raw_ms = self.raw.run(ctx, &bindings, gb.width, gb.height, timer)?;
        let (image, blur_ms) = match blur {
            Some(settings) => {
                let (blurred, ms) = self.blur.run(ctx, gb, &out, settings, timer)?;
                (read_ao(ctx, gb, &blurred)?, Some(ms))
            }
            None => {
                let mut img = read_ao(ctx, gb, &out)?;
                if clamp {
                    for v in &mut img.value {
                        *v = v.clamp(0.0, 1.0);
                    }
                }
                (img, None)
            }
        };
        Ok(AoRun {
            image,
            raw_ms,
            blur_ms,
        })
    }
}
