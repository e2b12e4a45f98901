//! Compute passes over the image and their outputs: a compiled pass with its bindings given
//! in order ([`ComputePass`], [`Binding`]), and the one-`vec4`-per-pixel colour buffers the
//! light passes write ([`color_buffer`], [`read_color`]).

use ssgi_reference::image::ColorImage;

use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::readback::read_buffer;
use crate::timing::GpuTimer;

/// Which image a technique's GPU run returns: its raw pass alone (what the level-1 parity
/// tests compare before the blur), or the final image, blurred when its settings ask for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Raw,
    Final,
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

/// A storage buffer of one `vec4<f32>` per pixel.
pub fn color_buffer(ctx: &GpuContext, label: &str, pixels: usize) -> wgpu::Buffer {
    ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: (pixels.max(1) * 16) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

/// Read a colour buffer back as the reference's image type.
pub fn read_color(ctx: &GpuContext, gb: &GpuGBuffer, buffer: &wgpu::Buffer) -> Result<ColorImage> {
    let values: Vec<[f32; 4]> = read_buffer(ctx, buffer, gb.pixel_count())?;
    Ok(ColorImage {
        width: gb.width,
        height: gb.height,
        value: values
            .iter()
            .map(|v| glam::Vec3::new(v[0], v[1], v[2]))
            .collect(),
        coverage: gb.coverage.clone(),
    })
}
