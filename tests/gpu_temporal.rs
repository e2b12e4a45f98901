//! Parity of the GPU temporal passes with their CPU twins (reference/src/temporal/): the
//! reprojection (motion vectors) and the accumulation stage, each fed the CPU's own inputs
//! (level 1), then a whole sequence on each side (level 2); with mutation checks (the motion's
//! sign, the objects' motion ignored, no rejection, no clip).

mod common;
mod parity;

use glam::Vec3;
use parity::tolerances::{ACCUMULATE, REPROJECTION, TEMPORAL_PIPELINE};
use parity::{assert_mutation_caught, assert_parity, gpu};
use ssgi::gpu::GpuContext;
use ssgi::gpu::gbuffer::{GBufferPass, GpuMesh};
use ssgi::gpu::gpu_gbuffer::GpuGBuffer;
use ssgi::gpu::shaders;
use ssgi::gpu::temporal::accumulate::{AccumulatePass, GpuHistory, upload_current};
use ssgi::gpu::temporal::reprojection::{ReprojectionPass, upload_reprojection};
use ssgi::gpu::upload;
use ssgi::reference::ao::gtao::{GtaoSettings, gtao_raw};
use ssgi::reference::image::{Channel, Image};
use ssgi::reference::scene::Scene;
use ssgi::reference::temporal::accumulate::{History, TemporalSettings, accumulate};
use ssgi::reference::temporal::reprojection::Reprojected;
use ssgi::reference::temporal::sequence::Frame;

fn passing() -> (Scene, f32) {
    let scene = common::shipped("passing", 128, 96);
    let fps = scene.motion.as_ref().unwrap().fps;
    (scene, fps)
}

fn reprojection_image(g: &ssgi::reference::gbuffer::GBuffer, r: &[Reprojected]) -> Image {
    let mut img = Image::new(g.width, g.height);
    img.push(Channel::coverage(&g.coverage()));
    img.push(Channel::f32("M.X", r.iter().map(|r| r.motion.x).collect()));
    img.push(Channel::f32("M.Y", r.iter().map(|r| r.motion.y).collect()));
    img.push(Channel::f32("D", r.iter().map(|r| r.depth).collect()));
    img.push_vec3(
        "N",
        ["X", "Y", "Z"],
        &r.iter().map(|r| r.normal).collect::<Vec<_>>(),
    );
    img
}

fn history_image(h: &History, coverage: &[bool], channels: usize) -> Image {
    let mut img = Image::new(h.width, h.height);
    img.push(Channel::coverage(coverage));
    let names: &[&str] = if channels == 1 {
        &["Y"]
    } else {
        &["R", "G", "B"]
    };
    for (c, name) in names.iter().enumerate() {
        img.push(Channel::f32(name, h.channel(c)));
    }
    img.push(Channel::f32("count", h.channel(3)));
    img
}

/// The GPU reprojection of `f` into `p` on the CPU's G-buffer, from `source`.
fn gpu_reprojection(ctx: &GpuContext, source: String, f: &Frame, p: &Frame) -> Vec<Reprojected> {
    let pass = ReprojectionPass::with_source(ctx, source).unwrap();
    let gb = GpuGBuffer::upload(ctx, &f.g);
    let motion = f.motion_to(p);
    pass.run_read(ctx, &gb, &f.g.prim, &f.cam, &motion.previous(&p.cam))
        .unwrap()
}

#[test]
fn motion_vectors_match_their_cpu_twin() {
    let ctx = gpu();
    let (scene, fps) = passing();
    // Frames 11 and 12: the camera turning and moving, the box in mid-slide.
    let (p, f) = (
        Frame::new(&scene, 11, fps).unwrap(),
        Frame::new(&scene, 12, fps).unwrap(),
    );
    let cpu = reprojection_image(&f.g, &f.reproject_to(&p));
    let gpu_r = gpu_reprojection(&ctx, shaders::reprojection(), &f, &p);
    assert_parity(
        "reprojection",
        &ctx.description,
        &cpu,
        &reprojection_image(&f.g, &gpu_r),
        &REPROJECTION,
    );
    for (what, from, to) in [
        ("motion sign flipped", "q - centre", "centre - q"),
        (
            "objects' motion ignored",
            "let x_prev = (motion.displacement * vec4<f32>(x, 1.0)).xyz;",
            "let x_prev = x;",
        ),
    ] {
        let source = shaders::reprojection();
        assert!(source.contains(from), "{what}: `{from}` not in the shader");
        let wrong = gpu_reprojection(&ctx, source.replace(from, to), &f, &p);
        assert_mutation_caught(what, &cpu, &reprojection_image(&f.g, &wrong), &REPROJECTION);
    }
}

/// GTAO with one slice at frame k: the noisy image an accumulation is for.
fn noisy(f: &Frame) -> Vec<f32> {
    let s = GtaoSettings {
        slices: 1,
        blur: false,
        ..Default::default()
    };
    gtao_raw(&f.g, &f.cam, &s).value
}

/// Frame 4 of the passing scene accumulated on the GPU from the CPU's own image, reprojection
/// and history (frames 0..3 accumulated on the CPU), for AO and for an RGB image, against the
/// CPU's frame 4; then with the shader's rejection, clip and motion sign broken.
#[test]
fn accumulation_matches_its_cpu_twin() {
    let ctx = gpu();
    let (scene, fps) = passing();
    let s = TemporalSettings {
        accumulate: true,
        ..Default::default()
    };
    let frames: Vec<Frame> = (0..5)
        .map(|k| Frame::new(&scene, k, fps).unwrap())
        .collect();
    for channels in [1usize, 3] {
        // RGB: the AO tinted by the albedo, so that the three channels differ.
        let image = |f: &Frame| -> Vec<Vec3> {
            noisy(f)
                .iter()
                .zip(&f.g.albedo)
                .map(|(&v, &a)| {
                    if channels == 1 {
                        Vec3::new(v, 0.0, 0.0)
                    } else {
                        a * v
                    }
                })
                .collect()
        };
        let mut history: Option<History> = None;
        for k in 0..4 {
            let r = match k {
                0 => vec![Reprojected::default(); frames[0].g.len()],
                _ => frames[k].reproject_to(&frames[k - 1]),
            };
            history = Some(accumulate(
                &image(&frames[k]),
                channels,
                &frames[k].g,
                &r,
                history.as_ref(),
                &s,
            ));
        }
        let (f, p) = (&frames[4], &frames[3]);
        let h = history.unwrap();
        let r = f.reproject_to(p);
        let current = image(f);
        let cpu = accumulate(&current, channels, &f.g, &r, Some(&h), &s);
        let coverage = f.g.coverage();
        let expected = history_image(&cpu, &coverage, channels);
        let run = |source: String| {
            let pass = AccumulatePass::with_source(&ctx, source).unwrap();
            let past = GpuHistory {
                value: upload::storage(
                    &ctx,
                    "history",
                    &h.value.iter().map(|v| v.to_array()).collect::<Vec<_>>(),
                ),
                gbuffer: GpuGBuffer::upload(&ctx, &p.g),
            };
            let out = pass
                .run(
                    &ctx,
                    GpuGBuffer::upload(&ctx, &f.g),
                    &upload_current(&ctx, &current),
                    channels as u32,
                    &upload_reprojection(&ctx, &r),
                    Some(&past),
                    &s,
                )
                .unwrap();
            history_image(&out.read(&ctx).unwrap(), &coverage, channels)
        };
        let name = format!("accumulate_{channels}ch");
        assert_parity(
            &name,
            &ctx.description,
            &expected,
            &run(shaders::accumulate()),
            &ACCUMULATE,
        );
        for (what, from, to) in [
            (
                "no rejection",
                "let same = d > 0.0 && abs(d - depth) <= params.settings.z * depth\n                && dot(n, normal) >= params.settings.w;",
                "let same = d > 0.0;",
            ),
            ("no clip", "if params.flags.x == 1u {", "if false {"),
            ("motion sign flipped", "centre + r.xy", "centre - r.xy"),
        ] {
            let source = shaders::accumulate();
            assert!(source.contains(from), "{what}: `{from}` not in the shader");
            let wrong = run(source.replace(from, to));
            assert_mutation_caught(&format!("{name}: {what}"), &expected, &wrong, &ACCUMULATE);
        }
    }
}

/// Five frames of the passing scene entirely on the GPU (its G-buffer rendered per frame,
/// GTAO at the frame's index, motion vectors from the GPU's primitive ids, the history kept on
/// the GPU) against five frames entirely on the CPU; then the same with the accumulation's
/// motion sign flipped.
#[test]
fn a_gpu_sequence_matches_the_cpu_sequence() {
    use ssgi::tools::techniques::{GpuFrame, GpuPasses, lookup};
    let ctx = gpu();
    let (scene, fps) = passing();
    let s = TemporalSettings {
        accumulate: true,
        ..Default::default()
    };
    let gtao = lookup("gtao").unwrap();
    let sets = ["slices=1".to_string(), "blur=false".to_string()];
    let configured = gtao.configure(&scene, &sets).unwrap();
    let passes = GpuPasses::new();
    let gbuffer = GBufferPass::new(&ctx).unwrap();
    let run_gpu = |accumulate_source: String| {
        let acc = AccumulatePass::with_source(&ctx, accumulate_source).unwrap();
        let reproject = ReprojectionPass::new(&ctx).unwrap();
        let mut history: Option<GpuHistory> = None;
        let mut prev: Option<(Frame, ssgi::reference::gbuffer::GBuffer)> = None;
        for k in 0..5 {
            let f = Frame::new(&scene, k, fps).unwrap();
            let g = gbuffer
                .render(&ctx, &GpuMesh::upload(&ctx, &f.scene.mesh), &f.cam)
                .unwrap();
            let gb = GpuGBuffer::upload(&ctx, &g);
            let ao = configured
                .run_gpu(&GpuFrame {
                    ctx: &ctx,
                    passes: &passes,
                    gb: &gb,
                    cam: &f.cam,
                    scene: &f.scene,
                    timer: None,
                })
                .unwrap()
                .0
                .to_image();
            let values: Vec<Vec3> = ao
                .f32_channel("Y")
                .unwrap()
                .iter()
                .map(|&v| Vec3::new(v, 0.0, 0.0))
                .collect();
            let r = match &prev {
                Some((p, _)) => {
                    let motion = f.motion_to(p);
                    reproject
                        .run(&ctx, &gb, &g.prim, &f.cam, &motion.previous(&p.cam))
                        .unwrap()
                }
                None => upload_reprojection(&ctx, &vec![Reprojected::default(); g.len()]),
            };
            let out = acc
                .run(
                    &ctx,
                    gb,
                    &upload_current(&ctx, &values),
                    1,
                    &r,
                    history.as_ref(),
                    &s,
                )
                .unwrap();
            history = Some(out);
            prev = Some((f, g));
        }
        let h = history.unwrap().read(&ctx).unwrap();
        let coverage = prev.unwrap().1.coverage();
        history_image(&h, &coverage, 1)
    };
    // The CPU sequence.
    let mut history: Option<History> = None;
    let mut prev: Option<Frame> = None;
    for k in 0..5 {
        let f = Frame::new(&scene, k, fps).unwrap();
        let r = match &prev {
            Some(p) => f.reproject_to(p),
            None => vec![Reprojected::default(); f.g.len()],
        };
        let current: Vec<Vec3> = noisy(&f).iter().map(|&v| Vec3::new(v, 0.0, 0.0)).collect();
        history = Some(accumulate(&current, 1, &f.g, &r, history.as_ref(), &s));
        prev = Some(f);
    }
    let coverage = prev.unwrap().g.coverage();
    let expected = history_image(&history.unwrap(), &coverage, 1);
    assert_parity(
        "temporal_pipeline",
        &ctx.description,
        &expected,
        &run_gpu(shaders::accumulate()),
        &TEMPORAL_PIPELINE,
    );
    let wrong = run_gpu(shaders::accumulate().replace("centre + r.xy", "centre - r.xy"));
    assert_mutation_caught(
        "temporal pipeline: motion sign flipped",
        &expected,
        &wrong,
        &TEMPORAL_PIPELINE,
    );
}
