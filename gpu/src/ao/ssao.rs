//! Crytek SSAO on the GPU: twin of `ssgi_reference::ao::ssao`.

use ssgi_reference::ao::ssao::{SsaoSettings, kernel, rotations};
use ssgi_reference::camera::CameraMatrices;

use crate::ao::{AoPass, AoRun};
use crate::compute::Stage;
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::timing::GpuTimer;
use crate::{shaders, upload};

pub struct SsaoPass(AoPass);

impl SsaoPass {
    pub fn new(ctx: &GpuContext) -> Result<SsaoPass> {
        Ok(SsaoPass(AoPass::new(ctx, "ssao", shaders::ssao())?))
    }

    /// SSAO with the settings' blur; `Stage::Raw` skips the blur whatever the settings say.
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        s: &SsaoSettings,
        stage: Stage,
        timer: Option<&GpuTimer>,
    ) -> Result<AoRun> {
        let raw_only = stage == Stage::Raw;
        let params = upload::uniform(ctx, "ssao_params", &s.params(cam));
        let kernel = upload::storage(ctx, "ssao_kernel", &kernel(s));
        let rotations = upload::storage(ctx, "ssao_rotations", &rotations());
        let blur = (s.blur && !raw_only).then_some(&s.blur_settings);
        self.0
            .run(ctx, gb, &params, &[&kernel, &rotations], blur, false, timer)
    }
}
