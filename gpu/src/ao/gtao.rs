//! GTAO on the GPU: twin of `ssgi_reference::ao::gtao`. Its shader is written against the pass
//! interface v1 (`gpu/shaders/ao/gtao.wgsl` + `gtao.toml`), so `ssgi check` runs the same
//! source as a user's shader.

use ssgi_reference::ao::gtao::GtaoSettings;
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::params::InterfaceCamera;

use crate::ao::{AoInputs, AoPass, AoRun, Finish};
use crate::compute::{Run, Stage};
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::interface::ParamBlock;
use crate::{shaders, upload};

pub struct GtaoPass(AoPass);

/// The interface parameter block of these settings (gtao.toml's members).
pub fn params(s: &GtaoSettings) -> ParamBlock {
    ParamBlock::builtin(shaders::GTAO_PARAMS, "gtao.toml", |name| {
        Some(match name {
            "radius" => s.radius as f64,
            "slices" => s.slices as f64,
            "steps" => s.steps as f64,
            "per_slice" => s.per_slice as u32 as f64,
            _ => return None,
        })
    })
}

impl GtaoPass {
    pub fn new(ctx: &GpuContext) -> Result<GtaoPass> {
        Self::with_source(ctx, shaders::gtao())
    }

    /// The pass compiled from `source` (the composed module; for mutation tests).
    #[doc(hidden)]
    pub fn with_source(ctx: &GpuContext, source: String) -> Result<GtaoPass> {
        Ok(GtaoPass(AoPass::new(ctx, "gtao", source)?))
    }

    /// GTAO with the settings' blur; a raw run (`Run::RAW`) skips the blur and returns the
    /// unclamped raw value (what the reference's `gtao_raw` returns).
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        s: &GtaoSettings,
        run: Run,
    ) -> Result<AoRun> {
        let params = upload::bytes(ctx, "gtao_params", &params(s).bytes());
        let camera = upload::uniform(ctx, "gtao_camera", &InterfaceCamera::new(cam));
        // Without the blur the reference clamps the final value, except for the raw image.
        let unblurred = match run.stage {
            Stage::Raw => Finish::AsIs,
            Stage::Final => Finish::Clamp,
        };
        let inputs = AoInputs {
            params: &params,
            patterns: &[("camera", &camera)],
            output: "output",
            finish: Finish::of(s.blur, &s.blur_settings, run.stage, unblurred),
        };
        self.0.run(ctx, gb, inputs, run.timer)
    }
}

crate::compiled_by_new!(GtaoPass);
