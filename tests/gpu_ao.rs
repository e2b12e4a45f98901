//! Parity of the GPU AO passes with their CPU twins, for every AO technique of the registry:
//! first each pass fed the CPU's own G-buffer (raw, then blurred), then the whole GPU pipeline
//! (GPU G-buffer → GPU AO) against the whole CPU pipeline; each with mutation checks. A
//! technique is run as every tool runs it, through the registry; its tolerance and mutations
//! are looked up here by name, and a registered AO technique without them fails.

mod common;
mod parity;

use ssgi::gpu::compute::Run;

use parity::tolerances::{AO, AO_EXACT, AO_PIPELINE, SPHERE_AO_PIPELINE, Tolerance};
use parity::{assert_mutation_caught, assert_parity, gpu};
use ssgi::gpu::GpuContext;
use ssgi::gpu::ao::gtao::GtaoPass;
use ssgi::gpu::ao::vbao::VbaoPass;
use ssgi::gpu::gbuffer::{GBufferPass, GpuMesh};
use ssgi::gpu::gpu_gbuffer::GpuGBuffer;
use ssgi::reference::ao::gtao::{GtaoSettings, gtao_raw};
use ssgi::reference::ao::vbao::{VbaoSettings, vbao_raw};
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::image::Image;
use ssgi::reference::scene::Scene;
use ssgi::tools::techniques::{Entry, Family, Frame, GpuFrame, GpuPasses, REGISTRY};

/// A deliberately wrong setting: what it is, the key, and how its default is changed.
#[derive(Clone, Copy)]
enum Wrong {
    Times(&'static str, &'static str, f64),
    Plus(&'static str, &'static str, f64),
}

/// Each AO technique's level-1 and end-to-end bounds (`tests/parity/tolerances.rs`) and its
/// mutations, the first of which is also run end to end.
const PARITY: &[(&str, &Tolerance, &Tolerance, &[Wrong])] = &[
    ("ssao", &AO_EXACT, &AO_PIPELINE, SSAO_WRONG),
    ("ssao-hemisphere", &AO_EXACT, &AO_PIPELINE, SSAO_WRONG),
    (
        "hbao",
        &AO_EXACT,
        &AO_PIPELINE,
        &[
            Wrong::Times("radius × 1.05", "radius", 1.05),
            Wrong::Plus("one step dropped", "steps", -1.0),
            Wrong::Plus("angle bias + 0.05", "angle_bias", 0.05),
        ],
    ),
    (
        "gtao",
        &AO,
        &AO_PIPELINE,
        &[
            Wrong::Times("radius × 1.05", "radius", 1.05),
            Wrong::Plus("one step dropped", "steps", -1.0),
        ],
    ),
    (
        "vbao",
        &AO,
        &AO_PIPELINE,
        &[
            Wrong::Times("radius × 1.05", "radius", 1.05),
            Wrong::Plus("one step dropped", "steps", -1.0),
            Wrong::Times("thickness × 1.5", "thickness", 1.5),
        ],
    ),
    (
        "unsharp-ao",
        &AO,
        &AO_PIPELINE,
        &[
            Wrong::Times("gain × 1.05", "gain", 1.05),
            Wrong::Plus("σ one pixel narrower", "sigma", -1.0),
        ],
    ),
    (
        "sphere-ao",
        &AO,
        &SPHERE_AO_PIPELINE,
        &[
            Wrong::Times("radius × 1.05", "radius", 1.05),
            Wrong::Plus("one sample dropped", "samples", -1.0),
        ],
    ),
    (
        "starcraft-ao",
        &AO,
        &AO_PIPELINE,
        &[
            Wrong::Times("radius × 1.05", "radius", 1.05),
            Wrong::Plus("one sample dropped", "samples", -1.0),
            Wrong::Times("fade × 1.5", "fade", 1.5),
            Wrong::Times("bias × 2", "bias", 2.0),
        ],
    ),
];

const SSAO_WRONG: &[Wrong] = &[
    Wrong::Times("radius × 1.05", "radius", 1.05),
    Wrong::Plus("two samples dropped", "samples", -2.0),
    Wrong::Times("bias × 2", "bias", 2.0),
];

/// Scenes a technique is also held on, beyond the shipped two (VB-AO: thin shelves, where its
/// thickness matters).
fn extra_scenes(name: &str) -> Vec<Scene> {
    match name {
        "vbao" => vec![common::shelves_scene("vbao_parity")],
        _ => vec![],
    }
}

fn scenes() -> Vec<Scene> {
    vec![
        common::shipped("cornell-box", 192, 192),
        common::shipped("courtyard", 256, 192),
    ]
}

/// A blur without edge stops: every neighbour averaged whatever its depth and normal.
const NO_EDGE_STOPS: [&str; 2] = ["blur_depth=10", "blur_normal=-1"];

impl Wrong {
    fn what(self) -> &'static str {
        match self {
            Wrong::Times(w, ..) | Wrong::Plus(w, ..) => w,
        }
    }

    /// The `--set` that makes it, from the technique's default value of the key.
    fn set(self, t: &'static dyn Entry) -> String {
        let (key, op): (&str, Box<dyn Fn(f64) -> f64>) = match self {
            Wrong::Times(_, k, f) => (k, Box::new(move |v| v * f)),
            Wrong::Plus(_, k, d) => (k, Box::new(move |v| v + d)),
        };
        let default: f64 = t
            .keys()
            .iter()
            .find(|k| k.key.name == key)
            .unwrap_or_else(|| panic!("{}: no key `{key}` to mutate", t.name()))
            .default
            .parse()
            .unwrap();
        format!("{key}={}", op(default))
    }
}

/// The technique at `sets` on both sides: the CPU reference's image, and the GPU's on `gb`.
fn images(
    t: &'static dyn Entry,
    ctx: &GpuContext,
    passes: &GpuPasses,
    scene: &Scene,
    g: &GBuffer,
    gb: &GpuGBuffer,
    sets: &[String],
) -> (Image, Image) {
    images_at(t, ctx, passes, scene, g, gb, sets, 0)
}

/// [`images`] at frame `frame` of a sequence (the per-pixel patterns turned by it).
#[allow(clippy::too_many_arguments)]
fn images_at(
    t: &'static dyn Entry,
    ctx: &GpuContext,
    passes: &GpuPasses,
    scene: &Scene,
    g: &GBuffer,
    gb: &GpuGBuffer,
    sets: &[String],
    frame: u32,
) -> (Image, Image) {
    let cam = scene.matrices().unwrap().at_frame(frame);
    let c = t.configure(scene, sets).unwrap();
    let cpu = c
        .run_cpu(&Frame {
            g,
            cam: &cam,
            scene,
        })
        .unwrap()
        .to_image();
    let frame = GpuFrame {
        ctx,
        passes,
        gb,
        cam: &cam,
        scene,
        timer: None,
    };
    (cpu, c.run_gpu(&frame).unwrap().0.to_image())
}

fn parity_on(
    ctx: &GpuContext,
    passes: &GpuPasses,
    t: &'static dyn Entry,
    scene: &Scene,
    tol: &Tolerance,
    pipeline: &Tolerance,
    wrong: &[Wrong],
) {
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let gb = GpuGBuffer::upload(ctx, &g);
    let test = format!("{}_{}", t.name().replace('-', "_"), scene.name);
    // Level 1: the pass fed the CPU's G-buffer, before and after the blur (a technique
    // without one, as the registry says, has only its raw pass).
    let raw: Vec<String> = t.blur().map(|b| format!("{b}=false")).into_iter().collect();
    let (cpu_raw, gpu_raw) = images(t, ctx, passes, scene, &g, &gb, &raw);
    assert_parity(
        &format!("{test}_raw"),
        &ctx.description,
        &cpu_raw,
        &gpu_raw,
        tol,
    );
    let (cpu_final, gpu_final) = images(t, ctx, passes, scene, &g, &gb, &[]);
    if t.blur().is_some() {
        assert_parity(
            &format!("{test}_blurred"),
            &ctx.description,
            &cpu_final,
            &gpu_final,
            tol,
        );
    }
    assert!(!wrong.is_empty(), "{}: no mutations", t.name());
    for w in wrong {
        let sets = [raw.clone(), vec![w.set(t)]].concat();
        let (_, mutated) = images(t, ctx, passes, scene, &g, &gb, &sets);
        assert_mutation_caught(&format!("{test}: {}", w.what()), &cpu_raw, &mutated, tol);
    }
    // The GPU blur itself: one that ignores the depth and normal tests must fail.
    if t.blur().is_some() {
        let loose: Vec<String> = NO_EDGE_STOPS.iter().map(|s| s.to_string()).collect();
        let (_, loose) = images(t, ctx, passes, scene, &g, &gb, &loose);
        assert_mutation_caught(
            &format!("{test}: GPU blur without edge stops"),
            &cpu_final,
            &loose,
            tol,
        );
    }

    // Level 2: the whole GPU pipeline against the whole CPU pipeline.
    let gpu_gb = GBufferPass::new(ctx)
        .unwrap()
        .render_for_passes(ctx, &GpuMesh::upload(ctx, &scene.mesh), &cam)
        .unwrap();
    let (_, end_to_end) = images(t, ctx, passes, scene, &g, &gpu_gb, &[]);
    assert_parity(
        &format!("{test}_pipeline"),
        &ctx.description,
        &cpu_final,
        &end_to_end,
        pipeline,
    );
    let (_, wrong_end_to_end) = images(t, ctx, passes, scene, &g, &gpu_gb, &[wrong[0].set(t)]);
    assert_mutation_caught(
        &format!("{test} pipeline: {}", wrong[0].what()),
        &cpu_final,
        &wrong_end_to_end,
        pipeline,
    );
}

/// Every AO technique the registry has, each with its own tolerance and mutations.
#[test]
fn every_ao_technique_matches_its_cpu_twin() {
    let ctx = gpu();
    let passes = GpuPasses::new();
    let mut held = 0;
    for t in REGISTRY
        .iter()
        .copied()
        .filter(|t| t.family() == Family::AmbientOcclusion)
    {
        let (_, tol, pipeline, wrong) = PARITY
            .iter()
            .find(|(n, ..)| *n == t.name())
            .unwrap_or_else(|| {
                panic!(
                    "{}: no parity tolerance and mutations in gpu_ao.rs's PARITY",
                    t.name()
                )
            });
        for scene in scenes().into_iter().chain(extra_scenes(t.name())) {
            parity_on(&ctx, &passes, t, &scene, tol, pipeline, wrong);
        }
        held += 1;
    }
    assert!(held >= 5, "{held} AO techniques");
}

/// GTAO's `per_slice` normalisation (each slice over its own open value, averaged) on the GPU
/// matches the CPU's on the shipped scenes; the default normalisation's image is caught
/// against it (the shader ignoring the flag).
#[test]
fn gtao_per_slice_matches_its_cpu_twin() {
    let ctx = gpu();
    let passes = GpuPasses::new();
    let t = REGISTRY
        .iter()
        .copied()
        .find(|t| t.name() == "gtao")
        .unwrap();
    for scene in scenes() {
        let cam = scene.matrices().unwrap();
        let g = GBuffer::rasterize(&scene.mesh, &cam);
        let gb = GpuGBuffer::upload(&ctx, &g);
        let sets = ["blur=false".to_string(), "per_slice=true".to_string()];
        let (cpu, gpu_image) = images(t, &ctx, &passes, &scene, &g, &gb, &sets);
        let name = format!("gtao_per_slice_{}", scene.name);
        assert_parity(&name, &ctx.description, &cpu, &gpu_image, &AO);
        let (_, default) = images(t, &ctx, &passes, &scene, &g, &gb, &sets[..1]);
        assert_mutation_caught(&format!("{name}: the flag ignored"), &cpu, &default, &AO);
    }
}

/// Techniques whose image does not depend on the frame index: no per-pixel noise.
const NOISELESS: &[&str] = &["unsharp-ao"];

/// At a later frame of a sequence every AO technique still matches its CPU twin (the frame
/// index reaches the shader through the camera block, `frame_tile`), and its image differs
/// from frame 0's unless it has no noise to turn; a shader that ignores the frame (frame 0's
/// image at frame 7) is caught.
#[test]
fn every_ao_technique_matches_at_a_later_frame() {
    let ctx = gpu();
    let passes = GpuPasses::new();
    let scene = common::shipped("cornell-box", 128, 128);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let gb = GpuGBuffer::upload(&ctx, &g);
    for t in REGISTRY
        .iter()
        .copied()
        .filter(|t| t.family() == Family::AmbientOcclusion)
    {
        let (_, tol, ..) = PARITY.iter().find(|(n, ..)| *n == t.name()).unwrap();
        let raw: Vec<String> = t.blur().map(|b| format!("{b}=false")).into_iter().collect();
        let (cpu0, gpu0) = images_at(t, &ctx, &passes, &scene, &g, &gb, &raw, 0);
        let (cpu7, gpu7) = images_at(t, &ctx, &passes, &scene, &g, &gb, &raw, 7);
        let name = format!("{}_frame7", t.name().replace('-', "_"));
        assert_parity(&name, &ctx.description, &cpu7, &gpu7, tol);
        if NOISELESS.contains(&t.name()) {
            assert!(cpu0 == cpu7, "{}: noiseless, yet frame 7 differs", t.name());
        } else {
            assert!(cpu0 != cpu7, "{}: frame 7 is frame 0's image", t.name());
            assert_mutation_caught(&format!("{name}: frame ignored"), &cpu7, &gpu0, tol);
        }
    }
}

/// Mutations of the shaders themselves that their settings cannot express, each caught
/// against the CPU reference: for GTAO and VB-AO alike, an elevation's sine read without its
/// unfolding past n_p (the horizon fold: a sample between n_p and v mirrored about n_p); for
/// VB-AO, the slab's back point in front of the surface, the sectors' centres put at their
/// lower edges, and the sectors counted uniformly (the paper's 1 − bits/32). The scenes are
/// the shipped ones and the shelves, whose undersides are seen at grazing angles.
#[test]
fn slice_shader_mutations_are_caught() {
    use ssgi::gpu::shaders;
    let ctx = gpu();
    let fold = (
        "the elevation folded about n_p",
        "    if !beyond {\n        return sine;\n    }",
        "    return sine;",
    );
    let vbao_mutations = [
        fold,
        (
            "back point in front",
            "let db = d.dv - back;",
            "let db = d.dv + back;",
        ),
        (
            "the sector centres half a sector off",
            "return AO_SLICE_CENTRE_SINES[j];",
            "return sin(3.141592653589793 * f32(j) / 32.0);",
        ),
        (
            "sectors counted uniformly",
            "sum += above - below;",
            "sum += ao_slice_open(slice, sin_g) / (slice.len * f32(AO_SLICE_SECTORS));",
        ),
    ];
    let (gs, vs) = (GtaoSettings::default(), VbaoSettings::default());
    for scene in scenes()
        .into_iter()
        .chain([common::shelves_scene("slice_shader_mutations")])
    {
        let cam = scene.matrices().unwrap();
        let g = GBuffer::rasterize(&scene.mesh, &cam);
        let gb = GpuGBuffer::upload(&ctx, &g);
        let cpu_raw = gtao_raw(&g, &cam, &gs).to_image();
        for (what, from, to) in [fold] {
            let source = shaders::gtao();
            assert!(
                source.contains(from),
                "gtao {what}: `{from}` not in the shader"
            );
            let pass = GtaoPass::with_source(&ctx, source.replace(from, to)).unwrap();
            let img = pass
                .run(&ctx, &gb, &cam, &gs, Run::RAW)
                .unwrap()
                .image
                .to_image();
            assert_mutation_caught(&format!("gtao_{}: {what}", scene.name), &cpu_raw, &img, &AO);
        }
        let cpu_raw = vbao_raw(&g, &cam, &vs).to_image();
        for (what, from, to) in vbao_mutations {
            let source = shaders::vbao();
            assert!(
                source.contains(from),
                "vbao {what}: `{from}` not in the shader"
            );
            let pass = VbaoPass::with_source(&ctx, source.replace(from, to)).unwrap();
            let img = pass
                .run(&ctx, &gb, &cam, &vs, Run::RAW)
                .unwrap()
                .image
                .to_image();
            assert_mutation_caught(&format!("vbao_{}: {what}", scene.name), &cpu_raw, &img, &AO);
        }
    }
}
