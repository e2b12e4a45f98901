//! SSDO's direct light on the GPU: twin of `ssgi_reference::ssdo`.

use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::params::BlurParams;
use ssgi_reference::scene::Environment;
use ssgi_reference::ssdo::{ColorImage, SsdoSettings, environment_texels, kernel};

use crate::ao::{Binding, ComputePass, GpuGBuffer};
use crate::context::GpuContext;
use crate::error::Result;
use crate::readback::read_buffer;
use crate::timing::GpuTimer;
use crate::{shaders, upload};

/// The compiled SSDO and colour-blur passes.
pub struct SsdoPass {
    raw: ComputePass,
    blur: ComputePass,
}

/// An SSDO image and its pass times (ms; timestamps with a timer, else wall time).
pub struct SsdoRun {
    pub image: ColorImage,
    pub raw_ms: f64,
    pub blur_ms: Option<f64>,
}

fn color_buffer(ctx: &GpuContext, label: &str, pixels: usize) -> wgpu::Buffer {
    ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: (pixels.max(1) * 16) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

impl SsdoPass {
    pub fn new(ctx: &GpuContext) -> Result<SsdoPass> {
        Ok(SsdoPass {
            raw: ComputePass::new(ctx, "ssdo", shaders::ssdo())?,
            blur: ComputePass::new(ctx, "ssdo_blur", shaders::ssdo_blur())?,
        })
    }

    /// SSDO with the settings' blur; `raw_only` skips the blur.
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        env: &Environment,
        s: &SsdoSettings,
        raw_only: bool,
        timer: Option<&GpuTimer>,
    ) -> Result<SsdoRun> {
        let (size, texels) = environment_texels(env);
        let params = upload::uniform(ctx, "ssdo_params", &s.params(cam, size));
        let kernel = upload::storage(ctx, "ssdo_kernel", &kernel(s.samples));
        let pattern = upload::storage(ctx, "ssdo_pattern", &ssgi_reference::ao::rotation_pattern());
        let env_buffer = upload::storage(ctx, "ssdo_environment", &texels);
        let n = gb.pixel_count();
        let out = color_buffer(ctx, "ssdo_out", n);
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
            ],
            gb.width,
            gb.height,
            timer,
        )?;
        let (result, blur_ms) = if s.blur && !raw_only {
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
            let blurred = color_buffer(ctx, "ssdo_blur_out", n);
            let ms = self.blur.run(
                ctx,
                &[
                    Binding::Buffer(&blur_params),
                    Binding::Texture(&gb.position),
                    Binding::Texture(&gb.normal),
                    Binding::Buffer(&out),
                    Binding::Buffer(&blurred),
                ],
                gb.width,
                gb.height,
                timer,
            )?;
            (blurred, Some(ms))
        } else {
            (out, None)
        };
        let values: Vec<[f32; 4]> = read_buffer(ctx, &result, n)?;
        Ok(SsdoRun {
            image: ColorImage {
                width: gb.width,
                height: gb.height,
                value: values
                    .iter()
                    .map(|v| glam::Vec3::new(v[0], v[1], v[2]))
                    .collect(),
                coverage: gb.coverage.clone(),
            },
            raw_ms,
            blur_ms,
        })
    }
}
