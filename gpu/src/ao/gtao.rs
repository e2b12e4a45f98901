//! GTAO on the GPU: twin of `ssgi_reference::ao::gtao`.

use ssgi_reference::ao::gtao::GtaoSettings;
use ssgi_reference::ao::rotation_pattern;
use ssgi_reference::camera::CameraMatrices;

use crate::ao::{AoInputs, AoPass, AoRun, Finish};
use crate::compute::{Run, Stage};
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::{shaders, upload};

pub struct GtaoPass(AoPass);

impl GtaoPass {
    pub fn new(ctx: &GpuContext) -> Result<GtaoPass> {
        Ok(GtaoPass(AoPass::new(ctx, "gtao", shaders::gtao())?))
    }

    /// GTAO with the settings' blur; a raw run (`Run::RAW`) skips the blur and returns the unclamped raw
    /// value (what the reference's `gtao_raw` returns).
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        s: &GtaoSettings,
        run: Run,
    ) -> Result<AoRun> {
        let params = upload::uniform(ctx, "gtao_params", &s.params(cam));
        let pattern = upload::storage(ctx, "gtao_pattern", &rotation_pattern());
        // Without the blur the reference clamps the final value, except for the raw image.
        let unblurred = match run.stage {
            Stage::Raw => Finish::AsIs,
            Stage::Final => Finish::Clamp,
        };
        let inputs = AoInputs {
            params: &params,
            patterns: &[("pattern", &pattern)],
            finish: Finish::of(s.blur, &s.blur_settings, run.stage, unblurred),
        };
        self.0.run(ctx, gb, inputs, run.timer)
    }
}
