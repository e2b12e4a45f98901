//! What a pass is bound to: the G-buffer, the camera, the environment and the reflective
//! shadow maps, as the interface lays them out.

use super::*;

/// The `environment` input: a header (width, height, levels, 0) and every prefiltered level's
/// texels, as v1.wgsl's `InterfaceEnvironment` lays them out.
pub fn environment_buffer(ctx: &GpuContext, env: &Environment) -> wgpu::Buffer {
    upload::storage(ctx, "interface_environment", &environment_words(env))
}

/// The `environment` input's words: (width, height, levels, 0) of level 0, then the texels'
/// RGBA f32 bits, level after level (`ssgi_reference::scene::EnvironmentLevels`: level 0 is
/// the map, each next one half its sides).
pub fn environment_words(env: &Environment) -> Vec<[u32; 4]> {
    let levels = EnvironmentLevels::new(env);
    let base = &levels.levels[0];
    let count = levels.levels.len() as u32;
    let mut words: Vec<[u32; 4]> = vec![[base.width, base.height, count, 0]];
    words.extend(
        levels
            .texels()
            .map(|t| t.extend(0.0).to_array().map(f32::to_bits)),
    );
    words
}

/// The `rsm` input's words, as v1.wgsl's `InterfaceRsm` lays them out: (side, views, 0, 0),
/// then each view's world → clip matrix, column by column (a zero matrix where there is no
/// view).
pub fn rsm_header_words(side: u32, views: &[CameraMatrices]) -> Vec<[u32; 4]> {
    let mut words = vec![[side, views.len() as u32, 0, 0]];
    for v in views {
        let m = v.view_proj.to_cols_array();
        words.extend((0..4).map(|c| [0, 1, 2, 3].map(|r| m[4 * c + r].to_bits())));
    }
    // A binding holds at least one element of the runtime array: a scene without lights
    // (no views) gets a zero matrix it never reads.
    if views.is_empty() {
        words.extend([[0; 4]; 4]);
    }
    words
}

/// The `rsm_position`, `rsm_normal` and `rsm_flux` inputs' words for `texels` (a map's views
/// one after another, or VPLs): xyz of each, w = 0.
pub fn rsm_texel_words(texels: &[RsmTexel]) -> [Vec<[f32; 4]>; 3] {
    let each = |f: &dyn Fn(&RsmTexel) -> glam::Vec3| -> Vec<[f32; 4]> {
        texels.iter().map(|t| f(t).extend(0.0).to_array()).collect()
    };
    [
        each(&|t| t.position),
        each(&|t| t.normal),
        each(&|t| t.flux),
    ]
}

/// What a run reads: the reference's G-buffer seen through a camera, and the optional inputs
/// the shader may read.
#[derive(Clone, Copy)]
pub struct Inputs<'a> {
    pub g: &'a GBuffer,
    pub cam: &'a CameraMatrices,
    /// The scene's environment, bound as `environment` where `main` reads it.
    pub environment: Option<&'a Environment>,
    /// The depth-peeled back layer, bound as `gbuffer_back_position` where `main` reads it.
    pub back: Option<&'a GBuffer>,
    /// The reflective shadow maps (all of one side), bound as `rsm` … where `main` reads them.
    pub rsm: Option<&'a [RsmView]>,
    /// The frame before (pass interface v2), bound as `history`, `motion`, `history_position`
    /// and `history_normal` where `main` reads them.
    pub temporal: Option<Temporal<'a>>,
}

/// The frame before, as a temporal pass reads it.
#[derive(Clone, Copy)]
pub struct Temporal<'a> {
    /// The shader's own output of the frame before, per pixel (AO in the first component);
    /// zeros on a sequence's first frame.
    pub history: &'a [[f32; 3]],
    /// This frame's reprojection into the frame before (depth 0: no history).
    pub reprojection: &'a [ssgi_reference::temporal::reprojection::Reprojected],
    /// The frame before's G-buffer.
    pub previous: &'a GBuffer,
}

impl<'a> Inputs<'a> {
    /// The G-buffer and camera alone.
    pub fn new(g: &'a GBuffer, cam: &'a CameraMatrices) -> Inputs<'a> {
        Inputs {
            g,
            cam,
            environment: None,
            back: None,
            rsm: None,
            temporal: None,
        }
    }
}
