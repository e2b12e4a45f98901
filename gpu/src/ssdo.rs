//! SSDO's direct light on the GPU: twin of `ssgi_reference::ssdo`.

use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::image::ColorImage;
use ssgi_reference::params::BlurParams;
use ssgi_reference::scene::Environment;
use ssgi_reference::ssdo::{SsdoSettings, environment_texels, kernel};

use crate::compute::Stage;
use crate::compute::{Binding, ComputePass, color_buffer, read_color};
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::timing::GpuTimer;
use crate::{shaders, upload};

/// The compiled SSDO (direct and indirect) and colour-blur passes.
pub struct SsdoPass {
    raw: ComputePass,
    indirect: ComputePass,
    blur: ComputePass,
}

/// An SSDO image and its pass times (ms; timestamps with a timer, else wall time).
pub struct SsdoRun {
    pub image: ColorImage,
    pub raw_ms: f64,
    pub blur_ms: Option<f64>,
}

impl SsdoPass {
    pub fn new(ctx: &GpuContext) -> Result<SsdoPass> {
        Ok(SsdoPass {
            raw: ComputePass::new(ctx, "ssdo", shaders::ssdo())?,
            indirect: ComputePass::new(ctx, "ssdo_indirect", shaders::ssdo_indirect())?,
            blur: ComputePass::new(ctx, "ssdo_blur", shaders::ssdo_blur())?,
        })
    }

    /// SSDO with the settings' blur; `Stage::Raw` skips the blur.
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        env: &Environment,
        s: &SsdoSettings,
        stage: Stage,
        timer: Option<&GpuTimer>,
    ) -> Result<SsdoRun> {
        let (buffer, raw_ms, blur_ms) =
            self.direct_buffer(ctx, gb, None, cam, env, s, stage, timer)?;
        Ok(SsdoRun {
            image: read_color(ctx, gb, &buffer)?,
            raw_ms,
            blur_ms,
        })
    }

    /// Two-layer SSDO (twin of `ssgi_reference::ssdo::ssdo_layers`): `back` is the
    /// depth-peeled second layer.
    #[allow(clippy::too_many_arguments)]
    pub fn run_layers(
        &self,
        ctx: &GpuContext,
        front: &GpuGBuffer,
        back: &GpuGBuffer,
        cam: &CameraMatrices,
        env: &Environment,
        s: &SsdoSettings,
        stage: Stage,
        timer: Option<&GpuTimer>,
    ) -> Result<SsdoRun> {
        let (buffer, raw_ms, blur_ms) =
            self.direct_buffer(ctx, front, Some(&back.position), cam, env, s, stage, timer)?;
        Ok(SsdoRun {
            image: read_color(ctx, front, &buffer)?,
            raw_ms,
            blur_ms,
        })
    }

    /// The indirect bounce with senders lit by `direct` (the CPU's direct buffer, for testing
    /// the pass on exactly the reference's input).
    pub fn run_indirect_from(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        direct: &ColorImage,
        s: &SsdoSettings,
        stage: Stage,
    ) -> Result<SsdoRun> {
        let texels: Vec<[f32; 4]> = direct
            .value
            .iter()
            .map(|v| v.extend(0.0).to_array())
            .collect();
        let buffer = upload::storage(ctx, "ssdo_direct_in", &texels);
        self.indirect_from_buffer(ctx, gb, cam, &buffer, s, stage, None)
    }

    /// Direct then indirect, the direct buffer staying on the GPU: (direct, indirect).
    pub fn run_with_indirect(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        env: &Environment,
        s: &SsdoSettings,
        timer: Option<&GpuTimer>,
    ) -> Result<(SsdoRun, SsdoRun)> {
        let (buffer, raw_ms, blur_ms) =
            self.direct_buffer(ctx, gb, None, cam, env, s, Stage::Final, timer)?;
        let indirect = self.indirect_from_buffer(ctx, gb, cam, &buffer, s, Stage::Final, timer)?;
        let direct = SsdoRun {
            image: read_color(ctx, gb, &buffer)?,
            raw_ms,
            blur_ms,
        };
        Ok((direct, indirect))
    }

    #[allow(clippy::too_many_arguments)]
    fn indirect_from_buffer(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        direct: &wgpu::Buffer,
        s: &SsdoSettings,
        stage: Stage,
        timer: Option<&GpuTimer>,
    ) -> Result<SsdoRun> {
        let params = upload::uniform(ctx, "ssdo_indirect_params", &s.params(cam, (1, 1)));
        let kernel = upload::storage(ctx, "ssdo_kernel", &kernel(s.samples));
        let pattern = upload::storage(ctx, "ssdo_pattern", &ssgi_reference::ao::rotation_pattern());
        let out = color_buffer(ctx, "ssdo_indirect_out", gb.pixel_count());
        let raw_ms = self.indirect.run(
            ctx,
            &[
                Binding::Buffer(&params),
                Binding::Texture(&gb.position),
                Binding::Texture(&gb.normal),
                Binding::Texture(&gb.albedo),
                Binding::Buffer(&kernel),
                Binding::Buffer(&pattern),
                Binding::Buffer(direct),
                Binding::Buffer(&out),
            ],
            gb.width,
            gb.height,
            timer,
        )?;
        let (result, blur_ms) = self.maybe_blur(ctx, gb, out, s, stage, timer)?;
        Ok(SsdoRun {
            image: read_color(ctx, gb, &result)?,
            raw_ms,
            blur_ms,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn direct_buffer(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        back: Option<&wgpu::Texture>,
        cam: &CameraMatrices,
        env: &Environment,
        s: &SsdoSettings,
        stage: Stage,
        timer: Option<&GpuTimer>,
    ) -> Result<(wgpu::Buffer, f64, Option<f64>)> {
        let (size, texels) = environment_texels(env);
        let mut block = s.params(cam, size);
        block.layers = if back.is_some() { 2 } else { 1 };
        let params = upload::uniform(ctx, "ssdo_params", &block);
        let kernel = upload::storage(ctx, "ssdo_kernel", &kernel(s.samples));
        let pattern = upload::storage(ctx, "ssdo_pattern", &ssgi_reference::ao::rotation_pattern());
        let env_buffer = upload::storage(ctx, "ssdo_environment", &texels);
        let out = color_buffer(ctx, "ssdo_out", gb.pixel_count());
        let raw_ms = self.raw.run(
            ctx,
            &[
                Binding::Buffer(&params),
                Binding::Texture(&gb.position),
                Binding::Texture(&gb.normal),
                Binding::Texture(&gb.albedo),
                Binding::Buffer(&kernel),
                Binding::Buffer(&pattern),
                Binding::Buffer(&env_buffer),
                Binding::Buffer(&out),
                // Unused (layers = 1) without a back layer: the front one stands in.
                Binding::Texture(back.unwrap_or(&gb.position)),
            ],
            gb.width,
            gb.height,
            timer,
        )?;
        let (result, blur_ms) = self.maybe_blur(ctx, gb, out, s, stage, timer)?;
        Ok((result, raw_ms, blur_ms))
    }

    /// The colour blur of `input` when the settings ask for it and the stage is final.
    fn maybe_blur(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        input: wgpu::Buffer,
        s: &SsdoSettings,
        stage: Stage,
        timer: Option<&GpuTimer>,
    ) -> Result<(wgpu::Buffer, Option<f64>)> {
        if !s.blur || stage == Stage::Raw {
            return Ok((input, None));
        }
        let blur_params = upload::uniform(
            ctx,
            "ssdo_blur_params",
            &BlurParams {
                depth_threshold: s.blur_settings.depth_threshold,
                normal_threshold: s.blur_settings.normal_threshold,
                width: gb.width,
                height: gb.height,
            },
        );
        let blurred = color_buffer(ctx, "ssdo_blur_out", gb.pixel_count());
        let ms = self.blur.run(
            ctx,
            &[
                Binding::Buffer(&blur_params),
                Binding::Texture(&gb.position),
                Binding::Texture(&gb.normal),
                Binding::Buffer(&input),
                Binding::Buffer(&blurred),
            ],
            gb.width,
            gb.height,
            timer,
        )?;
        Ok((blurred, Some(ms)))
    }
}
