//! Multi-resolution splatting (`reference::rsm::multires`): its patches tile the covered
//! screen, one level is the full-resolution splat, and the default pyramid stays close to it
//! with far fewer shading points.

mod common;

use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::metrics::compare;
use ssgi::reference::rsm::multires::{MultiresSettings, multires, patches};
use ssgi::reference::rsm::shoot::{ShootSettings, shoot};
use ssgi::reference::rsm::{RsmSettings, generate};

fn setup(
    name: &str,
    w: u32,
    h: u32,
) -> (
    GBuffer,
    ssgi::reference::camera::CameraMatrices,
    Vec<ssgi::reference::rsm::RsmView>,
) {
    let scene = common::shipped(name, w, h);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let s = RsmSettings {
        resolution: 64,
        ..Default::default()
    };
    let views = generate(&scene.mesh, &scene.lights, &s);
    (g, cam, views)
}

#[test]
fn patches_tile_the_covered_pixels_once() {
    let (g, _, _) = setup("courtyard", 100, 75);
    let mut hits = vec![0u32; g.len()];
    for p in patches(&g, &MultiresSettings::default()) {
        let side = 1u32 << p.level;
        for j in p.y * side..((p.y + 1) * side).min(g.height) {
            for i in p.x * side..((p.x + 1) * side).min(g.width) {
                hits[(j * g.width + i) as usize] += 1;
            }
        }
    }
    for (k, &h) in hits.iter().enumerate() {
        assert_eq!(h, u32::from(g.covered(k)), "pixel {k}");
    }
}

#[test]
fn one_level_is_the_full_resolution_splat_and_the_pyramid_stays_close() {
    let (g, cam, views) = setup("cornell-box-dark", 128, 128);
    let sh = ShootSettings {
        cutoff: 0.0,
        ..Default::default()
    };
    let full = shoot(&g, &cam, &views, &sh);
    let flat = MultiresSettings {
        levels: 0,
        ..Default::default()
    };
    let (one, count) = multires(&g, &cam, &views, &sh, &flat);
    assert_eq!(count, g.coverage_count());
    // Same VPLs, same order; the patch normal is renormalised (an ulp apart).
    for (a, b) in one.value.iter().zip(&full.value) {
        assert!(
            (*a - *b).abs().max_element() <= 1e-5 * (1.0 + b.max_element()),
            "{a} vs {b}"
        );
    }
    // The pyramid against the full splat of the same VPLs, averaged over 8 independent draws
    // (common::independent_draws): one draw's error is dominated by the VPL that lands next
    // to a receiver (a 1/d² spike the full splat keeps and a patch averages away).
    let draws = common::independent_draws(&views, 8);
    let full = shoot(&g, &cam, &draws, &sh);
    let (pyramid, count) = multires(&g, &cam, &draws, &sh, &MultiresSettings::default());
    let c = compare(&full.to_image(), &pyramid.to_image()).unwrap();
    let mean = full.value.iter().map(|v| v.x as f64).sum::<f64>() / g.coverage_count() as f64;
    let fraction = count as f64 / g.coverage_count() as f64;
    eprintln!(
        "multires: {count} patches for {} pixels ({:.1} %); vs full splat RMSE {:.4}, bias {:+.5}, mean {mean:.4}",
        g.coverage_count(),
        100.0 * fraction,
        c.rmse,
        c.bias
    );
    // Measured: 17.9 % of the pixels as patches, RMSE 0.0099 over 8 draws (20 % of the mean:
    // the full splat's VPL spikes next to walls are averaged over patches), bias +0.0001;
    // without the depth/normal refinement 0.0467.
    assert!(fraction < 0.35, "{fraction}");
    assert!(c.rmse < 0.25 * mean, "{c:?}");
    assert!(c.bias.abs() < 0.03 * mean, "{c:?}");
    // Refinement is what keeps it close: the same pyramid refined only at coverage edges
    // (no depth or normal test) is further from the full splat.
    let coarse = MultiresSettings {
        depth_threshold: 1e6,
        normal_threshold: -1.0,
        ..Default::default()
    };
    let (blocky, _) = multires(&g, &cam, &draws, &sh, &coarse);
    let cb = compare(&full.to_image(), &blocky.to_image()).unwrap();
    eprintln!("without depth/normal refinement: RMSE {:.4}", cb.rmse);
    assert!(cb.rmse > 1.5 * c.rmse, "{cb:?}");
}

/// The per-texel rule (uniform here, not uniform one level up) is the paper's coarsest-first
/// refinement: split a splat into four sub-splats wherever it fails the tests.
#[test]
fn the_per_texel_rule_is_the_coarsest_first_refinement() {
    use ssgi::reference::rsm::multires::Pyramid;
    let (g, _, _) = setup("courtyard", 100, 75);
    for s in [
        MultiresSettings::default(),
        MultiresSettings {
            levels: 6,
            depth_threshold: 0.2,
            normal_threshold: 0.5,
            ..Default::default()
        },
    ] {
        let pyramid = Pyramid::build(&g, s.levels);
        let mut expected = Vec::new();
        let top = s.levels;
        let (w, h, _) = &pyramid.levels[top as usize];
        let mut stack: Vec<(u32, u32, u32)> = (0..*h)
            .flat_map(|y| (0..*w).map(move |x| (top, x, y)))
            .collect();
        while let Some((level, x, y)) = stack.pop() {
            let (lw, lh, _) = &pyramid.levels[level as usize];
            if x >= *lw || y >= *lh {
                continue;
            }
            if pyramid.node(level, x, y).is_uniform(level, &s) {
                expected.push((level, x, y));
            } else if level > 0 {
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    stack.push((level - 1, 2 * x + dx, 2 * y + dy));
                }
            }
        }
        let mut got: Vec<(u32, u32, u32)> = patches(&g, &s)
            .iter()
            .map(|p| (p.level, p.x, p.y))
            .collect();
        expected.sort();
        got.sort();
        assert!(got.len() > 100);
        assert_eq!(got, expected, "{s:?}");
    }
}

/// The bilinear merge against the nearest-neighbour one: closer to the exhaustive sum over the
/// same maps (the pyramid's own error, every texel a VPL), and identical at level 0.
#[test]
fn the_bilinear_merge_is_closer_than_the_nearest() {
    use ssgi::reference::rsm::exhaustive;
    for (name, w, h) in [("cornell-box-dark", 128, 128), ("courtyard", 160, 120)] {
        let (g, cam, views) = setup(name, w, h);
        let all = exhaustive(&g, &cam, &views).to_image();
        let sh = ShootSettings {
            stride: 1,
            cutoff: 0.0,
            volume: false,
        };
        let m = MultiresSettings::default();
        let rmse = |m: MultiresSettings| {
            compare(&all, &multires(&g, &cam, &views, &sh, &m).0.to_image())
                .unwrap()
                .rmse
        };
        let (bilinear, nearest) = (
            rmse(m),
            rmse(MultiresSettings {
                bilinear: false,
                ..m
            }),
        );
        eprintln!(
            "{name}: pyramid RMSE against the exhaustive sum, bilinear {bilinear:.5}, nearest {nearest:.5}"
        );
        assert!(bilinear < nearest, "{name}: {bilinear} vs {nearest}");
        let flat = |bilinear| MultiresSettings {
            levels: 0,
            bilinear,
            ..m
        };
        let a = multires(&g, &cam, &views, &sh, &flat(true)).0;
        let b = multires(&g, &cam, &views, &sh, &flat(false)).0;
        assert_eq!(a.value, b.value, "{name}: level 0");
    }
}
