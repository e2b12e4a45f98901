//! Low-resolution RSM gathering with interpolation (`reference::rsm::lowres`): its limits are
//! the full-resolution gather, and on a real scene it stays close to it while refining only
//! the discontinuities.

mod common;

use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::metrics::compare;
use ssgi::reference::rsm::lowres::{LowResSettings, gather_interpolated};
use ssgi::reference::rsm::{RsmSettings, gather, generate};

fn settings() -> RsmSettings {
    RsmSettings {
        resolution: 64,
        ..Default::default()
    }
}

#[test]
fn factor_one_and_impossible_thresholds_are_the_full_gather() {
    let scene = common::shipped("cornell-box-dark", 48, 48);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let s = settings();
    let views = generate(&scene.mesh, &scene.lights, &s);
    let full = gather(&g, &cam, &views, &s);
    // One sample per pixel: each pixel's own sample carries weight 1.
    let (one, _) = gather_interpolated(
        &g,
        &cam,
        &views,
        &s,
        &LowResSettings {
            factor: 1,
            ..Default::default()
        },
    );
    assert_eq!(one.value, full.value);
    // No sample is ever suitable (no cosine reaches 2; validate() would refuse it): every
    // pixel is refined.
    let (strict, refined) = gather_interpolated(
        &g,
        &cam,
        &views,
        &s,
        &LowResSettings {
            normal_threshold: 2.0,
            ..Default::default()
        },
    );
    assert_eq!(refined, g.coverage_count());
    assert_eq!(strict.value, full.value);
}

#[test]
fn interpolation_stays_close_to_the_full_gather() {
    let scene = common::shipped("cornell-box-dark", 128, 128);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let s = settings();
    let views = generate(&scene.mesh, &scene.lights, &s);
    let full = gather(&g, &cam, &views, &s).to_image();
    let l = LowResSettings::default();
    let (low, refined) = gather_interpolated(&g, &cam, &views, &s, &l);
    let c = compare(&full, &low.to_image()).unwrap();
    let fraction = refined as f64 / g.coverage_count() as f64;
    let mean = {
        let r = full.f32_channel("R").unwrap();
        r.iter().map(|&x| x as f64).sum::<f64>() / r.len() as f64
    };
    eprintln!(
        "factor 4: {:.1} % of pixels refined; vs full gather RMSE {:.5}, bias {:+.5}, mean {mean:.4}",
        100.0 * fraction,
        c.rmse,
        c.bias
    );
    // Most of the Cornell box is flat walls: few pixels lie at a discontinuity, and the
    // interpolated irradiance of the rest differs from the gathered one only by the
    // pattern's noise moving between samples.
    assert!(fraction > 0.01 && fraction < 0.5, "refined {fraction}");
    // Measured: 19.8 % refined, RMSE 0.0022 (5.6 % of the mean), bias −0.00003.
    assert!(c.rmse < 0.1 * mean, "{c:?}");
    assert!(c.bias.abs() < 0.02 * mean, "{c:?}");
}

/// The gather without occlusion takes each pattern sample over a row of receivers at once
/// (`receivers::add_gathered`); at every pixel that is `gather_at`'s sum to the bit: a spot
/// (one view), a directional light (receivers whose pattern falls off the map) and the
/// living room's spot and point light (seven views, receivers behind a view's light).
/// Mutation: the views summed in reverse order at each pixel (the row's order changed)
/// differs.
#[test]
fn the_row_gather_is_gather_at_to_the_bit() {
    use ssgi::reference::rsm::{gather_at, gather_pattern};
    let bits = |v: &[glam::Vec3]| -> Vec<u32> {
        v.iter()
            .flat_map(|c| c.to_array().map(f32::to_bits))
            .collect()
    };
    for (name, w, h) in [
        ("cornell-box", 40, 40),
        ("courtyard", 48, 36),
        ("living-room", 48, 36),
    ] {
        let scene = common::shipped(name, w, h);
        let cam = scene.matrices().unwrap();
        let g = GBuffer::rasterize(&scene.mesh, &cam);
        let s = RsmSettings {
            resolution: 32,
            samples: 96,
            ..Default::default()
        };
        let views = generate(&scene.mesh, &scene.lights, &s);
        let pattern = gather_pattern(&s);
        let per_pixel = |views: &[ssgi::reference::rsm::RsmView]| -> Vec<glam::Vec3> {
            (0..g.len())
                .map(|k| match g.covered(k) {
                    false => glam::Vec3::ZERO,
                    true => {
                        let x = cam.to_world_point(g.position[k]);
                        let n = cam.to_world_dir(g.normal[k]).normalize();
                        let e = gather_at(x, n, views, &pattern, &s, None);
                        g.albedo[k] * std::f32::consts::FRAC_1_PI * e
                    }
                })
                .collect()
        };
        let rows = gather(&g, &cam, &views, &s);
        assert!(rows.value.iter().any(|v| v.x > 0.0), "{name}: some light");
        assert_eq!(bits(&rows.value), bits(&per_pixel(&views)), "{name}");
        if views.len() > 1 {
            let reversed: Vec<_> = views.iter().rev().cloned().collect();
            assert_ne!(
                bits(&rows.value),
                bits(&per_pixel(&reversed)),
                "{name} mutation"
            );
        }
    }
}
