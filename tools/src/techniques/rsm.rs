//! Reflective shadow maps (Dachsbacher and Stamminger 2005): the gather, its low-resolution
//! interpolation, VPL shooting with a cut-off, multi-resolution splatting (Nichols and Wyman
//! 2009) and the exhaustive sum. All read the shared `[rsm]` table. Each approximates one
//! bounce of the lights' light with full visibility; an RSM carries no visibility for the
//! bounce and its senders are lit by the lights alone, so each matches that truth.

use anyhow::Result;
use ssgi_gpu::gbuffer::GpuMesh;
use ssgi_gpu::rsm::{GpuTexels, RsmIndirect};
use ssgi_reference::rsm::lowres::{LowResSettings, gather_interpolated};
use ssgi_reference::rsm::multires::{MultiresSettings, multires};
use ssgi_reference::rsm::shoot::{ShootSettings, select_vpls, shoot};
use ssgi_reference::rsm::{RsmSettings, RsmTexel, RsmView, exhaustive, gather, generate};
use ssgi_reference::scene::Scene;

use ssgi_gpu::interface::OutputKind;
use ssgi_gpu::shaders;

use super::{Family, Fixed, GpuFrame, Output, Shader, Technique, TruthKind};

/// The maps of the scene's lights (CPU).
fn maps(scene: &Scene, s: &RsmSettings) -> Vec<RsmView> {
    generate(&scene.mesh, &scene.lights, s)
}

/// How many VPLs shooting takes from the scene's maps.
fn vpl_count(scene: &Scene, s: &RsmSettings, sh: &ShootSettings) -> usize {
    select_vpls(&maps(scene, s), sh).len()
}

/// The scene's maps rendered on the GPU and kept there, and the generation's wall time, ms.
fn resident_maps(f: &GpuFrame, s: &RsmSettings) -> Result<(GpuTexels, f64)> {
    let start = std::time::Instant::now();
    let (scene, rsm) = (f.scene, &f.passes.rsm);
    let gpu_mesh = GpuMesh::upload(f.ctx, &scene.mesh);
    let maps = rsm.generate_resident(f.ctx, &scene.mesh, &gpu_mesh, &scene.lights, s)?;
    Ok((maps, start.elapsed().as_secs_f64() * 1e3))
}

/// The maps on the GPU read by the RSM pass as `how` says (shooting selects its VPLs there
/// and reads back only those, for the splat rectangles the CPU computes for both backends).
/// The time is the generation's wall time plus the pass's.
fn indirect_on_gpu(f: &GpuFrame, s: &RsmSettings, how: RsmIndirect) -> Result<(Output, f64)> {
    let (maps, generate_ms) = resident_maps(f, s)?;
    let (image, ms) = f
        .passes
        .rsm
        .indirect_from(f.ctx, f.gb, f.cam, &maps, s, &how)?;
    Ok((Output::Color(image), generate_ms + ms))
}

/// The VPLs selected on the GPU from maps rendered there; the wall time of both, ms.
fn resident_vpls(
    f: &GpuFrame,
    s: &RsmSettings,
    sh: &ShootSettings,
) -> Result<(Vec<RsmTexel>, f64)> {
    let (maps, generate_ms) = resident_maps(f, s)?;
    let start = std::time::Instant::now();
    let vpls = f.passes.rsm.select_vpls(f.ctx, &maps, s, sh)?;
    Ok((vpls, generate_ms + start.elapsed().as_secs_f64() * 1e3))
}

fn one_bounce<S>(_: &S) -> TruthKind {
    TruthKind::OneBounce
}

fn no_visibility_lights<S>(_: &S) -> TruthKind {
    TruthKind::OneBounceNoVisLights
}

pub const RSM_GATHER: Technique<RsmSettings> = Technique {
    name: "rsm-gather",
    doc: "One bounce of the lights' light gathered from reflective shadow maps (Dachsbacher and Stamminger 2005): a few hundred texels around the receiver's projection, no visibility",
    family: Family::ReflectiveShadowMaps,
    in_report: true,
    defaults: RsmSettings::default,
    fixed: &[],
    occlusion_radius: false,
    physical_truth: one_bounce,
    matched_truth: no_visibility_lights,
    vpls: None,
    cpu: |s, f| Ok(Output::Color(gather(f.g, f.cam, &maps(f.scene, s), s))),
    gpu: |s, f| indirect_on_gpu(f, s, RsmIndirect::Gather),
    gpu_timestamps: false,
    shader: Some(Shader {
        path: "gpu/shaders/rsm/gather.wgsl",
        source: shaders::RSM_GATHER_SOURCE,
        output: OutputKind::Rgb,
        block: ssgi_gpu::rsm::gather_params,
    }),
};

pub const RSM_EXHAUSTIVE: Technique<RsmSettings> = Technique {
    name: "rsm-exhaustive",
    doc: "Every RSM texel of every view a pixel light: the gather's limit without sampling error (slow: texels × pixels, so 64² maps by default; not in the report or bench)",
    in_report: false,
    defaults: || RsmSettings {
        resolution: 64,
        ..Default::default()
    },
    cpu: |s, f| Ok(Output::Color(exhaustive(f.g, f.cam, &maps(f.scene, s)))),
    gpu: |s, f| indirect_on_gpu(f, s, RsmIndirect::Exhaustive),
    // Its pass is an entry point composed after the gather (rsm/gather_passes.wgsl), not an
    // interface `main`.
    gpu_timestamps: false,
    shader: None,
    ..RSM_GATHER
};

pub const RSM_INTERPOLATED: Technique<(RsmSettings, LowResSettings)> = Technique {
    name: "rsm-interpolated",
    doc: "The gather on a low-resolution grid, interpolated where the grid's samples lie on the pixel's surface and gathered at full resolution elsewhere (the paper's speed-up)",
    family: Family::ReflectiveShadowMaps,
    in_report: true,
    defaults: Default::default,
    fixed: &[],
    occlusion_radius: false,
    physical_truth: one_bounce,
    matched_truth: no_visibility_lights,
    vpls: None,
    cpu: |(s, l), f| {
        let views = maps(f.scene, s);
        Ok(Output::Color(
            gather_interpolated(f.g, f.cam, &views, s, l).0,
        ))
    },
    gpu: |(s, l), f| indirect_on_gpu(f, s, RsmIndirect::Interpolated(*l)),
    gpu_timestamps: false,
    shader: None,
};

pub const RSM_SHOOT: Technique<(RsmSettings, ShootSettings)> = Technique {
    name: "rsm-shoot",
    doc: "VPLs from the maps splatted within the screen rectangle of their cut-off radius",
    family: Family::ReflectiveShadowMaps,
    in_report: true,
    defaults: Default::default,
    fixed: &[],
    occlusion_radius: false,
    physical_truth: one_bounce,
    matched_truth: no_visibility_lights,
    vpls: Some(|(s, sh), scene| vpl_count(scene, s, sh)),
    cpu: |(s, sh), f| Ok(Output::Color(shoot(f.g, f.cam, &maps(f.scene, s), sh))),
    gpu: |(s, sh), f| indirect_on_gpu(f, s, RsmIndirect::Shoot(*sh)),
    gpu_timestamps: false,
    shader: None,
};

pub const RSM_MULTIRES: Technique<(RsmSettings, ShootSettings, MultiresSettings)> = Technique {
    name: "rsm-multires",
    doc: "The VPLs splatted, without cut-off, into the patches of a min-max pyramid of the G-buffer refined at depth and normal edges (Nichols and Wyman 2009)",
    family: Family::ReflectiveShadowMaps,
    in_report: true,
    defaults: || {
        let every_vpl_reaches_the_screen = ShootSettings {
            cutoff: 0.0,
            ..Default::default()
        };
        (
            RsmSettings::default(),
            every_vpl_reaches_the_screen,
            MultiresSettings::default(),
        )
    },
    fixed: &[Fixed {
        key: "cutoff",
        why: "0: splatting keeps every VPL's reach",
    }],
    occlusion_radius: false,
    physical_truth: one_bounce,
    matched_truth: no_visibility_lights,
    vpls: Some(|(s, sh, _), scene| vpl_count(scene, s, sh)),
    cpu: |(s, sh, m), f| {
        Ok(Output::Color(
            multires(f.g, f.cam, &maps(f.scene, s), sh, m).0,
        ))
    },
    gpu: |(s, sh, m), f| {
        let (vpls, generate_ms) = resident_vpls(f, s, sh)?;
        let run = f
            .passes
            .multires
            .run_vpls(f.ctx, f.gb, f.cam, &vpls, m, None)?;
        Ok((Output::Color(run.image), generate_ms + run.ms))
    },
    gpu_timestamps: false,
    shader: None,
};
