//! Crytek SSAO on the GPU: twin of `ssgi_reference::ao::ssao`.

use ssgi_reference::ao::ssao::{SsaoSettings, kernel, rotations};
use ssgi_reference::camera::CameraMatrices;

use crate::ao::blur::BlurPass;
use crate::ao::{AoRun, ComputePass, GpuGBuffer, run_technique};
use crate::context::GpuContext;
use crate::error::Result;
use crate::timing::GpuTimer;
use crate::{shaders, upload};

pub struct SsaoPass {
    raw: ComputePass,
    blur: BlurPass,
}

impl SsaoPass {
    pub fn new(ctx: &GpuContext) -> Result<SsaoPass> {
        Ok(SsaoPass {
            raw: ComputePass::new(ctx, "ssao", shaders::ssao())?,
            blur: BlurPass::new(ctx)?,
        })
    }

    /// SSAO with the settings' blur; `raw_only` skips the blur whatever the settings say.
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        s: &SsaoSettings,
        raw_only: bool,
        timer: Option<&GpuTimer>,
    ) -> Result<AoRun> {
        let params = upload::uniform(ctx, "ssao_params", &s.params(cam));
        let kernel = upload::storage(ctx, "ssao_kernel", &kernel(s.samples));
        let rotations = upload::storage(ctx, "ssao_rotations", &rotations());
        let blur = (s.blur && !raw_only).then_some((&self.blur, &s.blur_settings));
        run_technique(
            ctx,
            gb,
            &self.raw,
            &params,
            &[&kernel, &rotations],
            blur,
            false,
            timer,
        )
    }
}
