//! The pass interface, version 1: how a user's WGSL estimator is composed, checked, bound and
//! run (`docs/pass-interface-v1.md`).
//!
//! The user writes one compute entry point `main` with `@workgroup_size(8, 8)` and no bindings.
//! ssgi prepends the screen and hash helpers, the `Params` struct generated from the shader's
//! TOML and `shaders/interface/v1.wgsl` (the camera block, the G-buffer textures, `params` and
//! `output`), compiles the whole with naga, and reports an error in the user's own file, line
//! and column. It binds the reference's G-buffer (so a check measures the estimator on exactly
//! the truth's surface points), fills `output` with a sentinel first, and counts afterwards the
//! covered pixels never written, the uncovered ones written and the non-finite values.
//!
//! The module's files, one job each: [`params`] (the parameter block and its TOML),
//! [`patterns`] (the sample patterns a block asks for), [`compose`] (the prelude and the
//! compiler: naga's errors in the user's own lines), [`inputs`] (what the shader is bound to),
//! [`run`] (binding and dispatching a pass, and counting what it wrote) and [`probe`] (probe
//! mode's records).

mod compose;
mod inputs;
mod params;
mod patterns;
mod probe;
mod run;

pub use compose::*;
pub use inputs::*;
pub use params::*;
pub use patterns::*;
pub use probe::*;
pub use run::*;

use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::params::InterfaceCamera;
use ssgi_reference::rsm::{RsmSettings, RsmTexel, RsmView};
use ssgi_reference::scene::{Environment, EnvironmentLevels};

use crate::compute::ComputePass;
use crate::context::GpuContext;
use crate::error::{GpuError, Result};
use crate::gpu_gbuffer::{GpuGBuffer, texture_with};
use crate::readback::read_buffer;
use crate::rsm::GpuTexels;
use crate::{shaders, upload};

/// The interface's version, stated in its docs and in every check's output: 2 adds the frame
/// index and the frame before (`history`, `motion`, `history_position`, `history_normal`) as
/// optional inputs; a version-1 shader reads none of them and runs unchanged.
pub const VERSION: u32 = 2;

/// The binding of a shader's first pattern (the others follow).
pub const PATTERN_BINDING: u32 = 15;

/// The interface's bindings, which a user's shader must not declare itself: the first seven
/// always bound; the [`OPTIONAL`] inputs (the environment, the back layer, the reflective
/// shadow maps, the frame before) only where `main` reads them; `probe_log` only in probe mode
/// ([`InterfacePass::probing`]). The shader's patterns are at [`PATTERN_BINDING`] on.
pub const BINDINGS: [&str; 19] = [
    "camera",
    "gbuffer_position",
    "gbuffer_normal",
    "gbuffer_geonormal",
    "gbuffer_albedo",
    "params",
    "output",
    "environment",
    "gbuffer_back_position",
    "probe_log",
    "rsm",
    "rsm_position",
    "rsm_normal",
    "rsm_flux",
    "rsm_maps",
    "history",
    "motion",
    "history_position",
    "history_normal",
];

/// The frame before's inputs (v2): the previous output, the reprojection and the previous
/// G-buffer's position and normal.
pub const TEMPORAL_INPUTS: [&str; 4] = ["history", "motion", "history_position", "history_normal"];

/// The reflective shadow maps' inputs (v1.wgsl's `rsm` … bindings).
pub const RSM_INPUTS: [&str; 5] = ["rsm", "rsm_position", "rsm_normal", "rsm_flux", "rsm_maps"];

/// The optional inputs: the scene's environment map, the depth-peeled back layer and the
/// reflective shadow maps.
pub const OPTIONAL: [&str; 11] = [
    "environment",
    "gbuffer_back_position",
    "rsm",
    "rsm_position",
    "rsm_normal",
    "rsm_flux",
    "rsm_maps",
    "history",
    "motion",
    "history_position",
    "history_normal",
];

/// What the shader writes per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputKind {
    /// One `f32`: an accessibility (AO).
    Scalar,
    /// One `vec4<f32>`, w = 0: linear RGB radiance.
    Rgb,
}

impl OutputKind {
    fn wgsl(self) -> &'static str {
        match self {
            OutputKind::Scalar => "f32",
            OutputKind::Rgb => "vec4<f32>",
        }
    }
    fn components(self) -> usize {
        match self {
            OutputKind::Scalar => 1,
            OutputKind::Rgb => 4,
        }
    }
}

/// A compiled user pass.
pub struct InterfacePass {
    pass: ComputePass,
    shader: UserShader,
    /// Composed with [`probe_prelude`]: [`InterfacePass::probe`] runs it.
    probing: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parameter_block_is_read_packed_and_set() {
        let mut b = ParamBlock::from_toml(
            "[params]\nradius = { type = \"f32\", default = 0.5 }\nsamples = { type = \"u32\", default = 16 }\n",
        )
        .unwrap();
        assert_eq!(
            b.wgsl(),
            "struct Params {\n    radius: f32,\n    samples: u32,\n}\n"
        );
        assert_eq!(&b.bytes()[..8], &[0, 0, 0, 63, 16, 0, 0, 0]);
        assert_eq!(b.bytes().len(), 16);
        b.set("samples", "32").unwrap();
        assert_eq!(b.params[1].value, 32.0);
        assert!(
            b.set("samples", "1.5")
                .unwrap_err()
                .contains("not a valid U32")
        );
        assert!(
            b.set("radus", "1")
                .unwrap_err()
                .contains("it has: radius, samples")
        );
        let bad = ParamBlock::from_toml("[params]\nr = { type = \"f64\", default = 1 }\n");
        let e = bad.unwrap_err();
        assert!(
            e.contains("params.r")
                && e.contains(r#"type must be "f32", "u32" or "i32", got "f64""#),
            "{e}"
        );
        let bad = ParamBlock::from_toml("[params]\noutput = { type = \"f32\", default = 1 }\n");
        assert!(bad.unwrap_err().contains("not a usable WGSL member name"));
        assert_eq!(ParamBlock::from_toml("").unwrap().bytes().len(), 16);
    }
}
