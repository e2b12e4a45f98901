//! The WGSL sources. WGSL has no includes, so each pass's module is its own file with the
//! shared files of `shaders/common/` prepended.

/// Twin of `ssgi_reference::params::CameraParams`.
pub const CAMERA: &str = include_str!("../shaders/common/camera.wgsl");
/// Twin of `ssgi_reference::hash`.
pub const HASH: &str = include_str!("../shaders/common/hash.wgsl");

/// The G-buffer render pass (`shaders/gbuffer.wgsl`).
pub fn gbuffer() -> String {
    [CAMERA, TEXTURE, include_str!("../shaders/gbuffer.wgsl")].concat()
}

/// Base-colour maps (twin of `ssgi_reference::scene::texture`); the including shader declares
/// the storage buffer `albedo_maps` (`crate::texture`).
pub const TEXTURE: &str = include_str!("../shaders/common/texture.wgsl");

/// The depth-peeling variant of the G-buffer pass (`shaders/gbuffer_peel.wgsl`).
pub fn gbuffer_peel() -> String {
    [gbuffer().as_str(), GBUFFER_PEEL].concat()
}

/// The peeling entry point, appended to the G-buffer pass's source.
pub const GBUFFER_PEEL: &str = include_str!("../shaders/gbuffer_peel.wgsl");

/// Screen-space helpers of the AO passes (twin of `ssgi_reference::ao`).
pub const SCREEN: &str = include_str!("../shaders/common/screen.wgsl");

/// Crytek SSAO (`shaders/ao/ssao.wgsl`).
///
/// Written against the pass interface v1, as GTAO and HBAO.
pub fn ssao() -> String {
    interface_pass(SSAO_PARAMS, SSAO_SOURCE)
}

/// `shaders/ao/ssao.wgsl` as written (an interface-v1 shader, before the prelude).
pub const SSAO_SOURCE: &str = include_str!("../shaders/ao/ssao.wgsl");

/// SSAO's parameter block and patterns (pass interface v1).
pub const SSAO_PARAMS: &str = include_str!("../shaders/ao/ssao.toml");

/// HBAO (`shaders/ao/hbao.wgsl`).
///
/// Written against the pass interface v1, as GTAO.
pub fn hbao() -> String {
    interface_pass(HBAO_PARAMS, HBAO_SOURCE)
}

/// `shaders/ao/hbao.wgsl` as written.
pub const HBAO_SOURCE: &str = include_str!("../shaders/ao/hbao.wgsl");

/// HBAO's parameter block (pass interface v1).
pub const HBAO_PARAMS: &str = include_str!("../shaders/ao/hbao.toml");

/// A built-in AO pass written against the pass interface v1: the prelude with its parameter
/// block, then its source, exactly as `ssgi check` composes a user's shader.
pub fn interface_pass(params: &str, source: &str) -> String {
    composed(params, source, crate::interface::OutputKind::Scalar)
}

/// A built-in light pass (RGB output) written against the pass interface v1.
pub fn rgb_interface_pass(params: &str, source: &str) -> String {
    composed(params, source, crate::interface::OutputKind::Rgb)
}

fn composed(params: &str, source: &str, output: crate::interface::OutputKind) -> String {
    let params = crate::interface::ParamBlock::from_toml(params)
        .expect("a built-in pass's TOML is a valid parameter block (tested)");
    [
        crate::interface::prelude(&params, output),
        source.to_string(),
    ]
    .concat()
}

/// GTAO (`shaders/ao/gtao.wgsl`).
///
/// Written against the pass interface v1: the interface's prelude with gtao.toml's parameter
/// block, then the shader, exactly as `ssgi check` composes a user's shader.
pub fn gtao() -> String {
    interface_pass(GTAO_PARAMS, GTAO_SOURCE)
}

/// `shaders/ao/gtao.wgsl` as written.
pub const GTAO_SOURCE: &str = include_str!("../shaders/ao/gtao.wgsl");

/// GTAO's parameter block (pass interface v1).
pub const GTAO_PARAMS: &str = include_str!("../shaders/ao/gtao.toml");

/// Visibility-bitmask AO (`shaders/ao/vbao.wgsl`), written against the pass interface v1 as
/// GTAO is.
pub fn vbao() -> String {
    interface_pass(VBAO_PARAMS, VBAO_SOURCE)
}

/// `shaders/ao/vbao.wgsl` as written.
pub const VBAO_SOURCE: &str = include_str!("../shaders/ao/vbao.wgsl");

/// The visibility bitmask's bounce (`shaders/ao/ssilvb.wgsl`): the interface's prelude with
/// VB-AO's parameter block, RGB output, and its own `direct` input.
pub fn ssilvb() -> String {
    rgb_interface_pass(VBAO_PARAMS, include_str!("../shaders/ao/ssilvb.wgsl"))
}

/// VB-AO's parameter block (pass interface v1).
pub const VBAO_PARAMS: &str = include_str!("../shaders/ao/vbao.toml");

/// Motion vectors (`shaders/temporal/reprojection.wgsl`).
pub fn reprojection() -> String {
    [
        SCREEN,
        include_str!("../shaders/temporal/reprojection.wgsl"),
    ]
    .concat()
}

/// Temporal accumulation (`shaders/temporal/accumulate.wgsl`).
pub fn accumulate() -> String {
    [SCREEN, include_str!("../shaders/temporal/accumulate.wgsl")].concat()
}

/// The geometry-aware AO blur (`shaders/ao/blur.wgsl`).
pub fn ao_blur() -> String {
    [SCREEN, include_str!("../shaders/ao/blur.wgsl")].concat()
}

/// Duff et al.'s orthonormal basis (twin of `ssgi_reference::sampling::orthonormal_basis`).
pub const BASIS: &str = include_str!("../shaders/common/basis.wgsl");

/// SSDO's direct light (`shaders/ssdo/ssdo.wgsl`), written against the pass interface v1
/// (RGB output) with its optional inputs `environment` and `gbuffer_back_position`.
pub fn ssdo() -> String {
    rgb_interface_pass(SSDO_PARAMS, SSDO_SOURCE)
}

/// SSDO's parameter block and patterns (pass interface v1).
pub const SSDO_PARAMS: &str = include_str!("../shaders/ssdo/ssdo.toml");

/// `shaders/ssdo/ssdo.wgsl` as written.
pub const SSDO_SOURCE: &str = include_str!("../shaders/ssdo/ssdo.wgsl");

/// SSDO's indirect bounce (`shaders/ssdo/indirect.wgsl`, entry point `indirect`), composed
/// after the direct pass's module, whose blocking test it shares.
pub fn ssdo_indirect() -> String {
    [
        rgb_interface_pass(SSDO_PARAMS, SSDO_SOURCE),
        include_str!("../shaders/ssdo/indirect.wgsl").to_string(),
    ]
    .concat()
}

/// The geometry-aware blur on colour (`shaders/ssdo/blur.wgsl`).
pub fn ssdo_blur() -> String {
    [SCREEN, include_str!("../shaders/ssdo/blur.wgsl")].concat()
}

/// Shadow-map depth from a light (`shaders/shadow_depth.wgsl`).
pub fn shadow_depth() -> String {
    include_str!("../shaders/shadow_depth.wgsl").to_string()
}

/// Shadow-mapped direct light (`shaders/direct_lights.wgsl`).
pub fn direct_lights() -> String {
    [
        SCREEN,
        LIGHT_PARAMS,
        include_str!("../shaders/direct_lights.wgsl"),
    ]
    .concat()
}

/// `environment_radiance(d)`: the lat-long lookup of a module that declares the
/// `environment` binding as the pass interface v1 does (twin of
/// `ssgi_reference::scene::Environment::radiance`).
pub const ENVIRONMENT: &str = include_str!("../shaders/common/environment.wgsl");

/// `environment_lod(Ω)`, `environment_lod_above(Ω, sin e)`, `environment_radiance_lod(d, λ)`:
/// the prefiltered levels of the `environment` binding (twin of
/// `ssgi_reference::scene::environment_levels`).
pub const ENVIRONMENT_LEVELS: &str = include_str!("../shaders/common/environment_levels.wgsl");

/// The slices of GTAO and the visibility bitmask (twin of `ssgi_reference::ao::slice`).
pub const AO_SLICE: &str = include_str!("../shaders/common/ao_slice.wgsl");

/// Twin of `ssgi_reference::params::LightParams`.
pub const LIGHT_PARAMS: &str = include_str!("../shaders/common/light_params.wgsl");

/// Reflective shadow map generation (`shaders/rsm/rsm.wgsl`).
pub fn rsm() -> String {
    [TEXTURE, include_str!("../shaders/rsm/rsm.wgsl")].concat()
}

/// E_p of an RSM texel or VPL (twin of `ssgi_reference::rsm::pixel_light`).
pub const PIXEL_LIGHT: &str = include_str!("../shaders/common/pixel_light.wgsl");

/// The occlusion test of RSM indirect light (twin of `ssgi_reference::rsm::occlusion`).
pub const RSM_OCCLUSION: &str = include_str!("../shaders/common/rsm_occlusion.wgsl");

/// VPLs read through a uniform buffer, a chunk at a time (`crate::rsm::chunks`).
pub const VPL_CHUNK: &str = include_str!("../shaders/common/vpl_chunk.wgsl");

/// The view → world transforms of the RSM passes that bind their own blocks.
pub const RSM_LIGHT: &str = include_str!("../shaders/common/rsm_light.wgsl");

/// Multi-resolution splatting (`shaders/rsm/multires.wgsl`).
pub fn rsm_multires() -> String {
    [
        SCREEN,
        PIXEL_LIGHT,
        RSM_LIGHT,
        RSM_OCCLUSION,
        VPL_CHUNK,
        include_str!("../shaders/rsm/multires.wgsl"),
    ]
    .concat()
}

/// Indirect light gathered from RSMs (`shaders/rsm/gather.wgsl`), written against the pass
/// interface v1 (RGB output) with its optional `rsm` inputs; then the exhaustive sum and the
/// low-resolution gather (`shaders/rsm/gather_passes.wgsl`), which share its `gather_at`.
pub fn rsm_gather() -> String {
    [
        rgb_interface_pass(RSM_GATHER_TOML, RSM_GATHER_SOURCE),
        include_str!("../shaders/rsm/gather_passes.wgsl").to_string(),
    ]
    .concat()
}

/// `shaders/rsm/gather.wgsl` as written.
pub const RSM_GATHER_SOURCE: &str = include_str!("../shaders/rsm/gather.wgsl");

/// The RSM gather's parameter block (pass interface v1).
pub const RSM_GATHER_TOML: &str = include_str!("../shaders/rsm/gather.toml");

/// VPL selection from the maps (`shaders/rsm/vpls.wgsl`).
pub fn rsm_vpls() -> String {
    [HASH, include_str!("../shaders/rsm/vpls.wgsl")].concat()
}

/// Padded RSM rows packed (`shaders/rsm/unpack.wgsl`).
pub fn rsm_unpack() -> String {
    include_str!("../shaders/rsm/unpack.wgsl").to_string()
}

/// VPL shooting: splat rectangles, tile masks and the splats (`shaders/rsm/shoot.wgsl`).
pub fn rsm_shoot() -> String {
    [
        SCREEN,
        RSM_SHOOT_PARAMS,
        PIXEL_LIGHT,
        RSM_LIGHT,
        RSM_OCCLUSION,
        VPL_CHUNK,
        include_str!("../shaders/rsm/shoot.wgsl"),
    ]
    .concat()
}

/// Twin of `ssgi_reference::params::RsmShootParams`.
pub const RSM_SHOOT_PARAMS: &str = include_str!("../shaders/common/rsm_shoot_params.wgsl");

/// The truths' common modules: the hash, the basis and hemisphere samples, the BVH traversal
/// (`shaders/truth/bvh.wgsl`) and the receivers, followed by `rest`.
fn truth_module(rest: &[&str]) -> String {
    let mut parts = vec![
        HASH,
        BASIS,
        include_str!("../shaders/truth/sampling.wgsl"),
        include_str!("../shaders/truth/bvh.wgsl"),
        include_str!("../shaders/truth/receivers.wgsl"),
    ];
    parts.extend_from_slice(rest);
    parts.concat()
}

/// The lights' irradiance with shadow rays (`shaders/truth/lights.wgsl`).
const TRUTH_LIGHTS: [&str; 2] = [LIGHT_PARAMS, include_str!("../shaders/truth/lights.wgsl")];

/// The colour truths' output (`shaders/truth/color_estimate.wgsl`).
const TRUTH_COLOR_ESTIMATE: &str = include_str!("../shaders/truth/color_estimate.wgsl");

/// The environment map as the truths bind it and read it.
const TRUTH_ENVIRONMENT: [&str; 2] = [
    include_str!("../shaders/truth/environment_map.wgsl"),
    ENVIRONMENT,
];

/// The ray-traced AO truth (`shaders/truth/ao.wgsl`).
pub fn truth_ao() -> String {
    truth_module(&[include_str!("../shaders/truth/ao.wgsl")])
}

/// The ray-traced direct light of the scene's lights (`shaders/truth/direct.wgsl`).
pub fn truth_direct() -> String {
    truth_module(&[
        TRUTH_LIGHTS[0],
        TRUTH_LIGHTS[1],
        include_str!("../shaders/truth/direct.wgsl"),
    ])
}

/// The ray-traced direct light of the environment (`shaders/truth/environment.wgsl`).
pub fn truth_environment() -> String {
    truth_module(&[
        TRUTH_ENVIRONMENT[0],
        TRUTH_ENVIRONMENT[1],
        TRUTH_COLOR_ESTIMATE,
        include_str!("../shaders/truth/environment.wgsl"),
    ])
}

/// The ray-traced one-bounce indirect light (`shaders/truth/bounce.wgsl`).
pub fn truth_bounce() -> String {
    truth_module(&[
        TRUTH_LIGHTS[0],
        TRUTH_LIGHTS[1],
        TRUTH_ENVIRONMENT[0],
        TRUTH_ENVIRONMENT[1],
        TRUTH_COLOR_ESTIMATE,
        TEXTURE,
        include_str!("../shaders/truth/bounce.wgsl"),
    ])
}

/// The hash-evaluation compute pass (`shaders/hash_check.wgsl`).
pub fn hash() -> String {
    [HASH, include_str!("../shaders/hash_check.wgsl")].concat()
}

/// Every module, by name, for validation and layout tests.
pub fn all() -> Vec<(&'static str, String)> {
    vec![
        ("gbuffer", gbuffer()),
        ("truth_ao", truth_ao()),
        ("truth_direct", truth_direct()),
        ("truth_environment", truth_environment()),
        ("truth_bounce", truth_bounce()),
        ("gbuffer_peel", gbuffer_peel()),
        ("hash", hash()),
        ("rsm_unpack", rsm_unpack()),
        ("ssao", ssao()),
        ("hbao", hbao()),
        ("gtao", gtao()),
        ("vbao", vbao()),
        ("ssilvb", ssilvb()),
        ("ao_blur", ao_blur()),
        ("ssdo", ssdo()),
        ("ssdo_blur", ssdo_blur()),
        ("ssdo_indirect", ssdo_indirect()),
        ("shadow_depth", shadow_depth()),
        ("direct_lights", direct_lights()),
        ("rsm", rsm()),
        ("rsm_gather", rsm_gather()),
        ("rsm_vpls", rsm_vpls()),
        ("rsm_shoot", rsm_shoot()),
        ("rsm_multires", rsm_multires()),
    ]
}

/// Parse and validate a module with naga, returning its IR (for reflection).
pub fn reflect(source: &str) -> Result<(naga::Module, naga::valid::ModuleInfo), String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    Ok((module, info))
}

/// Size and member offsets of the WGSL struct `name`, from naga's layouter.
pub fn struct_layout(source: &str, name: &str) -> Result<(u32, Vec<(String, u32)>), String> {
    let (module, _) = reflect(source)?;
    for (_, ty) in module.types.iter() {
        if ty.name.as_deref() == Some(name)
            && let naga::TypeInner::Struct { members, span } = &ty.inner
        {
            return Ok((
                *span,
                members
                    .iter()
                    .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                    .collect(),
            ));
        }
    }
    Err(format!("no struct {name} in the module"))
}

/// The types of the WGSL struct `name`'s members as WGSL writes them (`f32`, `vec4<u32>`,
/// `mat4x4<f32>`, `array<vec4<u32>, 11>`), from naga's IR.
pub fn struct_member_types(source: &str, name: &str) -> Result<Vec<String>, String> {
    let (module, _) = reflect(source)?;
    fn scalar(s: naga::Scalar) -> String {
        let kind = match s.kind {
            naga::ScalarKind::Float => "f",
            naga::ScalarKind::Uint => "u",
            naga::ScalarKind::Sint => "i",
            naga::ScalarKind::Bool => return "bool".into(),
            _ => "?",
        };
        format!("{kind}{}", 8 * s.width)
    }
    fn name_of(module: &naga::Module, ty: naga::Handle<naga::Type>) -> String {
        match &module.types[ty].inner {
            naga::TypeInner::Scalar(s) => scalar(*s),
            naga::TypeInner::Vector { size, scalar: s } => {
                format!("vec{}<{}>", *size as u8, scalar(*s))
            }
            naga::TypeInner::Matrix {
                columns,
                rows,
                scalar: s,
            } => format!("mat{}x{}<{}>", *columns as u8, *rows as u8, scalar(*s)),
            naga::TypeInner::Array {
                base,
                size: naga::ArraySize::Constant(n),
                ..
            } => format!("array<{}, {n}>", name_of(module, *base)),
            other => format!("{other:?}"),
        }
    }
    for (_, ty) in module.types.iter() {
        if ty.name.as_deref() == Some(name)
            && let naga::TypeInner::Struct { members, .. } = &ty.inner
        {
            return Ok(members.iter().map(|m| name_of(&module, m.ty)).collect());
        }
    }
    Err(format!("no struct {name} in the module"))
}

/// How a `@group(0)` binding is bound: what a bind group layout entry declares for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BindingKind {
    Uniform,
    StorageRead,
    StorageReadWrite,
    /// A `texture_2d<u32>` (the G-buffer's f32 bit patterns).
    TextureUint,
    /// A `texture_2d_array<u32>` (the reflective shadow maps' layers, `rsm_maps`).
    TextureUintArray,
}

/// One `@group(0)` binding of a module, read by naga: its name, index, kind, and whether the
/// entry point asked about reaches it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Binding {
    pub name: String,
    pub binding: u32,
    pub kind: BindingKind,
    pub used: bool,
}

/// Every `@group(0)` binding `source` declares, by index, with whether `entry` uses it (so a
/// page, a test or a tool can build the bind group layout from naga's reading rather than
/// from a second list).
pub fn bindings(source: &str, entry: &str) -> Result<Vec<Binding>, String> {
    let (module, info) = reflect(source)?;
    let index = module
        .entry_points
        .iter()
        .position(|e| e.name == entry)
        .ok_or_else(|| format!("no entry point `{entry}`"))?;
    let uses = info.get_entry_point(index);
    let mut out = Vec::new();
    for (handle, var) in module.global_variables.iter() {
        let Some(b) = var.binding.as_ref().filter(|b| b.group == 0) else {
            continue;
        };
        let kind = match var.space {
            naga::AddressSpace::Uniform => BindingKind::Uniform,
            naga::AddressSpace::Storage { access } => {
                if access.contains(naga::StorageAccess::STORE) {
                    BindingKind::StorageReadWrite
                } else {
                    BindingKind::StorageRead
                }
            }
            naga::AddressSpace::Handle => match module.types[var.ty].inner {
                naga::TypeInner::Image { arrayed: false, .. } => BindingKind::TextureUint,
                naga::TypeInner::Image { arrayed: true, .. } => BindingKind::TextureUintArray,
                ref other => return Err(format!("binding {:?}: unsupported {other:?}", var.name)),
            },
            other => {
                return Err(format!(
                    "binding {:?}: unsupported space {other:?}",
                    var.name
                ));
            }
        };
        out.push(Binding {
            name: var.name.clone().unwrap_or_default(),
            binding: b.binding,
            kind,
            used: !uses[handle].is_empty(),
        });
    }
    out.sort_by_key(|b| b.binding);
    Ok(out)
}
