//! The AO estimator converges like 1/√N, and its variance estimate predicts its actual error.
//!
//! Against a high-sample reference (another seed, so independent), the measured
//! MSE(N) = E[(Â_N − A)²] + var(reference). Subtracting the reference's own variance (its
//! `Y.var` channel, averaged) leaves the test image's error, whose log-log slope against N must
//! be −½, and whose size must match the mean of the test image's own variance estimates.

mod common;

use ssgi::reference::bvh::Tracer;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::metrics::compare;
use ssgi::reference::truth::ao::{AoTruthSettings, ao_truth};

#[test]
fn rmse_falls_like_one_over_sqrt_n() {
    let scene = common::shipped("cornell-box", 32, 32);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let run = |spp, seed| {
        let s = AoTruthSettings {
            spp,
            seed,
            radius: 0.5,
            ..Default::default()
        };
        ao_truth(&tracer, &g, &cam, &s, &|_| {}).unwrap()
    };
    let reference = run(16384, 1).to_image();
    let ns = [16u32, 64, 256, 1024];
    let mut points = Vec::new();
    for &n in &ns {
        let test = run(n, 2);
        let c = compare(&reference, &test.to_image()).unwrap();
        let rmse = c.rmse_noise_corrected.unwrap();
        // The estimator's own variance estimate, averaged, predicts its squared error.
        let covered: Vec<usize> = (0..test.mean.len()).filter(|&k| test.coverage[k]).collect();
        let predicted = covered
            .iter()
            .map(|&k| test.variance[k] as f64)
            .sum::<f64>()
            / covered.len() as f64;
        let ratio = rmse * rmse / predicted;
        assert!(
            (0.8..1.25).contains(&ratio),
            "N = {n}: MSE / predicted = {ratio:.3}"
        );
        points.push(((n as f64).ln(), rmse.ln()));
    }
    // Least-squares slope of ln RMSE against ln N.
    let k = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (sx / k, sy / k);
    let slope = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / points.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    assert!(
        (slope + 0.5).abs() < 0.05,
        "slope {slope:.3}, expected −0.5"
    );
}

#[test]
fn one_bounce_rmse_falls_like_one_over_sqrt_n() {
    use ssgi::reference::truth::bounce::{Visibility, bounce_truth};
    let scene = common::shipped("cornell-box", 24, 24);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let run = |spp, seed| {
        let s = AoTruthSettings {
            spp,
            seed,
            ..Default::default()
        };
        bounce_truth(&scene, &tracer, &g, &cam, &s, Visibility::Full, &|_| {}).unwrap()
    };
    let reference = run(8192, 1).to_image();
    let mut points = Vec::new();
    for n in [16u32, 64, 256] {
        let test = run(n, 2);
        let c = compare(&reference, &test.to_image()).unwrap();
        let rmse = c.rmse_noise_corrected.unwrap();
        points.push(((n as f64).ln(), rmse.ln()));
    }
    let slope = (points[2].1 - points[0].1) / (points[2].0 - points[0].0);
    assert!(
        (slope + 0.5).abs() < 0.08,
        "one-bounce RMSE slope {slope:.3}, expected −0.5"
    );
}
