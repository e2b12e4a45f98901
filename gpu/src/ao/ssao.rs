//! Crytek SSAO on the GPU: twin of `ssgi_reference::ao::ssao`.

use ssgi_reference::ao::ssao::{SsaoSettings, kernel, rotations};
use ssgi_reference::camera::CameraMatrices;

use crate::ao::{AoInputs, AoPass, AoRun, Finish};
use crate::compute::Run;
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::{shaders, upload};

pub struct SsaoPass(AoPass);

impl SsaoPass {
    pub fn new(ctx: &GpuContext) -> Result<SsaoPass> {
        Ok(SsaoPass(AoPass::new(ctx, "ssao", shaders::ssao())?))
    }

    /// SSAO with the settings' blur; a raw run (`Run::RAW`) skips the blur whatever the settings say.
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        s: &SsaoSettings,
        run: Run,
    ) -> Result<AoRun> {
        let params = upload::uniform(ctx, "ssao_params", &s.params(cam));
        let kernel = upload::storage(ctx, "ssao_kernel", &kernel(s));
        let rotations = upload::storage(ctx, "ssao_rotations", &rotations());
        let inputs = AoInputs {
            params: &params,
            patterns: &[("kernel", &kernel), ("rotations", &rotations)],
            output: "ao",
            finish: Finish::of(s.blur, &s.blur_settings, run.stage, Finish::AsIs),
        };
        self.0.run(ctx, gb, inputs, run.timer)
    }
}
