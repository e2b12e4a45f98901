//! The truths a technique is compared with (computed by `ssgi_reference::truth`).

use ssgi_reference::truth::ao::{AoFalloff, AoWeight};

/// The truth a technique's image is compared with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TruthKind {
    /// Ground-truth AO with a weighting and a falloff, radius R.
    Ao(AoWeight, AoFalloff),
    /// Direct light from the environment alone, occluders within R (`finite`) or all.
    DirectEnvironment { finite: bool },
    /// One diffuse bounce of direct light, full visibility.
    OneBounce,
    /// One diffuse bounce of the lights alone, full visibility (the RSM error split's truth).
    OneBounceLights,
    /// One diffuse bounce of the lights alone, no visibility between the bounce surface and
    /// the receiver (what an RSM converges to).
    OneBounceNoVisLights,
    /// Direct light from the scene's lights, exact shadows.
    DirectLights,
}

impl TruthKind {
    /// Whether the truth depends on the occlusion radius R (AO, and the environment's direct
    /// light with occluders within R); the bounce and light truths do not.
    pub fn uses_radius(&self) -> bool {
        matches!(
            self,
            TruthKind::Ao(..) | TruthKind::DirectEnvironment { finite: true }
        )
    }

    /// A short name for files and tables.
    pub fn name(&self) -> String {
        match self {
            TruthKind::Ao(w, f) => format!(
                "{}-{}",
                format!("{w:?}").to_lowercase(),
                format!("{f:?}").to_lowercase()
            ),
            TruthKind::DirectEnvironment { finite: true } => "direct-environment-r".into(),
            TruthKind::DirectEnvironment { finite: false } => "direct-environment".into(),
            TruthKind::OneBounce => "onebounce".into(),
            TruthKind::OneBounceLights => "onebounce-lights".into(),
            TruthKind::OneBounceNoVisLights => "onebounce-novis-lights".into(),
            TruthKind::DirectLights => "direct-lights".into(),
        }
    }
}
