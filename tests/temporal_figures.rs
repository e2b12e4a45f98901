//! The error-over-time figures on cases with known answers (reference/src/temporal/figures.rs):
//! an exact estimate has no instability; a still estimate on a static view has the truth's
//! noise as its instability, which the truth's measured frame-to-frame change matches; and the
//! ages of the passing scene's pixels follow its geometry.

mod common;

use ssgi::reference::bvh::Tracer;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::temporal::figures::{FrameInput, TemporalFigures};
use ssgi::reference::temporal::reprojection::Reprojected;
use ssgi::reference::temporal::sequence::Frame;
use ssgi::reference::truth::Estimate;
use ssgi::reference::truth::ao::{AoTruthSettings, ao_truth};

/// The AO truth of a static view at R = 0.5 m traced with seed `seed`.
fn truth(
    tracer: &Tracer,
    g: &GBuffer,
    cam: &ssgi::reference::camera::CameraMatrices,
    seed: u32,
) -> Estimate {
    let s = AoTruthSettings {
        spp: 32,
        seed,
        radius: 0.5,
        ..Default::default()
    };
    ao_truth(tracer, g, cam, &s, &|_| {}).unwrap()
}

fn run(
    estimate: impl Fn(u32, &Estimate) -> Vec<f32>,
) -> ssgi::reference::temporal::figures::SequenceFigures {
    let scene = common::shipped("cornell-box", 64, 64);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let still = vec![
        Reprojected {
            depth: 0.0,
            ..Default::default()
        };
        g.len()
    ];
    // A static view: zero motion, the same depth and normal.
    let reprojection: Vec<Reprojected> = (0..g.len())
        .map(|k| Reprojected {
            depth: if g.covered(k) { g.depth[k] } else { 0.0 },
            normal: g.normal[k],
            ..still[k]
        })
        .collect();
    let coverage = g.coverage();
    let mut figures = TemporalFigures::new(4, 0.02, 0.9);
    for k in 0..6 {
        let t = truth(&tracer, &g, &cam, k);
        let e = estimate(k, &t);
        figures.push(&FrameInput {
            width: 64,
            height: 64,
            estimate: &e,
            truth: &t.mean,
            truth_variance: &t.variance,
            coverage: &coverage,
            depth: &g.depth,
            normal: &g.normal,
            reprojection: &reprojection,
        });
    }
    figures.finish()
}

#[test]
fn an_exact_estimate_has_no_instability() {
    let f = run(|_, t| t.mean.clone());
    assert_eq!(f.instability, 0.0);
    assert_eq!(f.rmse, 0.0);
    assert!(f.flicker > 0.0 && (f.flicker - f.truth_change).abs() < 1e-12);
}

/// A still estimate (the same image every frame) against truths traced with new seeds: its
/// error changes only by the truth's noise, so I = N; the truth's measured change agrees with
/// the N its variances predict (5 %); the excess instability is small beside both.
#[test]
fn a_still_estimate_has_the_truths_noise() {
    let f = run(|_, t| t.mean.iter().map(|_| 0.8).collect());
    println!(
        "I {:.5} N {:.5} ΔR {:.5} excess {:.5}",
        f.instability, f.truth_noise, f.truth_change, f.excess_instability
    );
    assert!(
        (f.instability - f.truth_change).abs() < 1e-12,
        "Δe = −ΔR exactly"
    );
    assert!(
        (f.truth_change / f.truth_noise - 1.0).abs() < 0.05,
        "{} vs {}",
        f.truth_change,
        f.truth_noise
    );
    assert_eq!(f.flicker, 0.0);
    assert!(
        f.excess_instability < 0.35 * f.truth_noise,
        "{}",
        f.excess_instability
    );
    // No pixel is disoccluded on a static view: after frame 0 every pixel is paired.
    assert!(
        f.frames[1..]
            .iter()
            .all(|fr| fr.paired == f.frames[1].paired && fr.paired > 3000)
    );
    assert_eq!(f.recent_pixels, 0);
}

/// On the passing scene, pixels of the wall behind the box's previous position are young
/// (age 0 in the frame they appear), and pixels seen since frame 0 are as old as the frame.
#[test]
fn ages_follow_the_passing_box() {
    let scene = common::shipped("passing", 96, 72);
    let fps = scene.motion.as_ref().unwrap().fps;
    let mut figures = TemporalFigures::new(4, 0.02, 0.9);
    let mut prev: Option<Frame> = None;
    for k in 0..6u32 {
        let f = Frame::new(&scene, k, fps).unwrap();
        let r = match &prev {
            Some(p) => f.reproject_to(p),
            None => vec![Reprojected::default(); f.g.len()],
        };
        let zeros = vec![0.0f32; f.g.len()];
        let coverage = f.g.coverage();
        let fig = figures.push(&FrameInput::on(
            &f.g,
            &coverage,
            (&zeros, &zeros, &zeros),
            &r,
        ));
        let ages = figures.ages().unwrap();
        let max = ages.iter().copied().max().unwrap();
        assert_eq!(
            max, k,
            "frame {k}: the oldest pixels are seen since frame 0"
        );
        if k > 0 {
            // Some pixels are new (the wall revealed behind the box, the view's new edge).
            assert!(fig.recent > 0 && fig.paired > coverage.iter().filter(|c| **c).count() / 2);
        }
        prev = Some(f);
    }
}
