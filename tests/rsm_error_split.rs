//! Reflective shadow maps against the ray-traced one bounce, with the error split of the RSM
//! issue: sampling (gathering vs exhaustive), discretisation (exhaustive vs the one bounce
//! without visibility) and missing visibility (without vs with visibility).

mod common;

use ssgi::reference::bvh::Tracer;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::metrics::compare;
use ssgi::reference::rsm::{RsmSettings, exhaustive, gather, generate};
use ssgi::reference::scene::Scene;
use ssgi::reference::truth::ao::AoTruthSettings;
use ssgi::reference::truth::bounce::{Visibility, bounce_truth};

/// The Cornell box lit by its spot light alone (no sky, whose bounce an RSM does not carry).
fn dark_cornell() -> Scene {
    common::shipped("cornell-box-dark", 40, 40)
}

#[test]
fn error_split_on_the_cornell_box() {
    let scene = dark_cornell();
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let s = AoTruthSettings {
        spp: 1024,
        seed: 2,
        ..Default::default()
    };
    let vis = bounce_truth(&scene, &tracer, &g, &cam, &s, Visibility::Full, &|_| {})
        .unwrap()
        .to_image();
    let novis = bounce_truth(&scene, &tracer, &g, &cam, &s, Visibility::None, &|_| {})
        .unwrap()
        .to_image();
    let settings = RsmSettings {
        resolution: 64,
        samples: 400,
        radius: 0.3,
        occlusion_steps: 0,
    };
    let views = generate(&scene.mesh, &scene.lights, &settings);
    let full = exhaustive(&g, &cam, &views).to_image();
    let gathered = gather(&g, &cam, &views, &settings).to_image();
    let sampling = compare(&full, &gathered).unwrap();
    let discretisation = compare(&novis, &full).unwrap();
    let visibility = compare(&vis, &novis).unwrap();
    let mean = |img: &ssgi::reference::image::Image| {
        let r = img.f32_channel("R").unwrap();
        r.iter().map(|&x| x as f64).sum::<f64>() / r.len() as f64
    };
    eprintln!(
        "means: one bounce {:.4}, without visibility {:.4}, RSM exhaustive {:.4}, gathered {:.4}",
        mean(&vis),
        mean(&novis),
        mean(&full),
        mean(&gathered)
    );
    eprintln!(
        "RMSE: sampling {:.4} (bias {:+.4}), discretisation {:.4} (bias {:+.4}, noise-corrected {:.4}), visibility {:.4} (bias {:+.4})",
        sampling.rmse,
        sampling.bias,
        discretisation.rmse,
        discretisation.bias,
        discretisation.rmse_noise_corrected.unwrap(),
        visibility.rmse,
        visibility.bias
    );
    // Measured (40² image, 64² maps, 1024 rays per pixel): means 0.0439 (one bounce), 0.0499
    // (no visibility), 0.0495 (exhaustive), 0.0212 (gathered, radius 0.3).
    // Visibility only removes light, by far more than the truths' noise.
    assert!(
        visibility.bias > 0.003,
        "visibility bias {}",
        visibility.bias
    );
    // The exhaustive sum converges to the visibility-free integral: what is left is the
    // texels' discretisation, small next to the signal.
    let signal = mean(&novis);
    assert!(
        discretisation.bias.abs() < 0.03 * signal,
        "{discretisation:?}"
    );
    assert!(
        discretisation.rmse_noise_corrected.unwrap() < 0.2 * signal,
        "{discretisation:?}"
    );
    // The disk misses every texel outside it (the weights are unbiased inside), so the gather
    // is darker than the exhaustive sum, and a wider disk misses less.
    assert!(sampling.bias < -0.1 * signal, "{sampling:?}");
    let wider = RsmSettings {
        radius: 0.5,
        ..settings
    };
    let wider_bias = compare(&full, &gather(&g, &cam, &views, &wider).to_image())
        .unwrap()
        .bias;
    assert!(
        sampling.bias < wider_bias && wider_bias < 0.0,
        "radius 0.3 bias {}, radius 0.5 bias {wider_bias}",
        sampling.bias
    );
}

#[test]
fn gathering_the_whole_map_converges_to_the_exhaustive_sum() {
    // With a disk that covers every texel from anywhere (r_max = 1.5 map sides) the gathered
    // estimate is unbiased for the exhaustive sum; 4096 samples bring it within a few percent.
    let scene = dark_cornell();
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let settings = RsmSettings {
        resolution: 32,
        samples: 4096,
        radius: 1.5,
        occlusion_steps: 0,
    };
    let views = generate(&scene.mesh, &scene.lights, &settings);
    let full = exhaustive(&g, &cam, &views).to_image();
    let gathered = gather(&g, &cam, &views, &settings).to_image();
    let c = compare(&full, &gathered).unwrap();
    let mean = full
        .f32_channel("R")
        .unwrap()
        .iter()
        .map(|&x| x as f64)
        .sum::<f64>()
        / (40.0 * 40.0);
    eprintln!(
        "whole-map gathering: bias {:+.5}, RMSE {:.5}, exhaustive mean {mean:.5}",
        c.bias, c.rmse
    );
    // Measured: bias −0.0003 and RMSE 0.0025 against a mean of 0.0506.
    assert!(
        c.bias.abs() < 0.02 * mean,
        "bias {} against a mean of {mean}",
        c.bias
    );
    assert!(
        c.rmse < 0.1 * mean,
        "RMSE {} against a mean of {mean}",
        c.rmse
    );
}
