//! The geometry-aware 4×4 blur on the GPU: twin of `ssgi_reference::ao::blur`.

use ssgi_reference::ao::blur::BlurSettings;
use ssgi_reference::params::BlurParams;

use crate::ao::ao_buffer;
use crate::compute::ComputePass;
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::timing::GpuTimer;
use crate::{shaders, upload};

pub struct BlurPass {
    pass: ComputePass,
}

impl BlurPass {
    pub fn new(ctx: &GpuContext) -> Result<BlurPass> {
        Ok(BlurPass {
            pass: ComputePass::new(ctx, "ao_blur", shaders::ao_blur())?,
        })
    }

    /// Blur `input` (one f32 per pixel) into a new buffer.
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        input: &wgpu::Buffer,
        s: &BlurSettings,
        timer: Option<&GpuTimer>,
    ) -> Result<(wgpu::Buffer, f64)> {
        let params = upload::uniform(
            ctx,
            "ao_blur_params",
            &BlurParams {
                depth_threshold: s.depth_threshold,
                normal_threshold: s.normal_threshold,
                width: gb.width,
                height: gb.height,
            },
        );
        let out = ao_buffer(ctx, "ao_blur_out", gb.pixel_count());
        let ms = self
            .pass
            .bind()
            .buffer("params", &params)
            .gbuffer(gb)
            .buffer("ao_in", input)
            .buffer("ao_out", &out)
            .dispatch(ctx, gb.width, gb.height, timer)?;
        Ok((out, ms))
    }
}
