//! HBAO on the GPU: twin of `ssgi_reference::ao::hbao`.

use ssgi_reference::ao::hbao::HbaoSettings;
use ssgi_reference::ao::rotation_pattern;
use ssgi_reference::camera::CameraMatrices;

use crate::ao::{AoInputs, AoPass, AoRun, Finish};
use crate::compute::Run;
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::{shaders, upload};

pub struct HbaoPass(AoPass);

impl HbaoPass {
    pub fn new(ctx: &GpuContext) -> Result<HbaoPass> {
        Ok(HbaoPass(AoPass::new(ctx, "hbao", shaders::hbao())?))
    }

    /// HBAO with the settings' blur; a raw run (`Run::RAW`) skips the blur whatever the settings say.
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        s: &HbaoSettings,
        run: Run,
    ) -> Result<AoRun> {
        let params = upload::uniform(ctx, "hbao_params", &s.params(cam));
        let pattern = upload::storage(ctx, "hbao_pattern", &rotation_pattern());
        let inputs = AoInputs {
            params: &params,
            patterns: &[("pattern", &pattern)],
            output: "ao",
            finish: Finish::of(s.blur, &s.blur_settings, run.stage, Finish::AsIs),
        };
        self.0.run(ctx, gb, inputs, run.timer)
    }
}
