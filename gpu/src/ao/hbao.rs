//! HBAO on the GPU: twin of `ssgi_reference::ao::hbao`.

use ssgi_reference::ao::hbao::HbaoSettings;
use ssgi_reference::ao::rotation_pattern;
use ssgi_reference::camera::CameraMatrices;

use crate::ao::{AoPass, AoRun};
use crate::compute::Stage;
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::timing::GpuTimer;
use crate::{shaders, upload};

pub struct HbaoPass(AoPass);

impl HbaoPass {
    pub fn new(ctx: &GpuContext) -> Result<HbaoPass> {
        Ok(HbaoPass(AoPass::new(ctx, "hbao", shaders::hbao())?))
    }

    /// HBAO with the settings' blur; `Stage::Raw` skips the blur whatever the settings say.
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        s: &HbaoSettings,
        stage: Stage,
        timer: Option<&GpuTimer>,
    ) -> Result<AoRun> {
        let raw_only = stage == Stage::Raw;
        let params = upload::uniform(ctx, "hbao_params", &s.params(cam));
        let pattern = upload::storage(ctx, "hbao_pattern", &rotation_pattern());
        let blur = (s.blur && !raw_only).then_some(&s.blur_settings);
        self.0
            .run(ctx, gb, &params, &[&pattern], blur, false, timer)
    }
}
