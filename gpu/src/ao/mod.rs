//! The AO passes on the GPU: twins of `ssgi_reference::ao`. Each is a compute pass over the
//! G-buffer textures writing one f32 per pixel into a storage buffer.

pub mod blur;
pub mod gtao;
pub mod hbao;
pub mod ssao;

use ssgi_reference::ao::AoImage;

use crate::compute::{Binding, ComputePass};
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::readback::read_buffer;
use crate::timing::GpuTimer;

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
