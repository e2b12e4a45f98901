//! GTAO on the GPU: twin of `ssgi_reference::ao::gtao`.

use ssgi_reference::ao::gtao::GtaoSettings;
use ssgi_reference::ao::rotation_pattern;
use ssgi_reference::camera::CameraMatrices;

use crate::ao::{AoPass, AoRun};
use crate::compute::Stage;
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::timing::GpuTimer;
use crate::{shaders, upload};

pub struct GtaoPass(AoPass);

impl GtaoPass {
    pub fn new(ctx: &GpuContext) -> Result<GtaoPass> {
        Ok(GtaoPass(AoPass::new(ctx, "gtao", shaders::gtao())?))
    }

    /// GTAO with the settings' blur; `Stage::Raw` skips the blur and returns the unclamped raw
    /// value (what the reference's `gtao_raw` returns).
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        s: &GtaoSettings,
        stage: Stage,
        timer: Option<&GpuTimer>,
    ) -> Result<AoRun> {
        let raw_only = stage == Stage::Raw;
        let params = upload::uniform(ctx, "gtao_params", &s.params(cam));
        let pattern = upload::storage(ctx, "gtao_pattern", &rotation_pattern());
        let blur = (s.blur && !raw_only).then_some(&s.blur_settings);
        // Without the blur the reference clamps the final value, except for the raw image.
        self.0
            .run(ctx, gb, &params, &[&pattern], blur, !raw_only, timer)
    }
}
