//! The screen-space AO truth (reference/src/truth/screen.rs): where the screen sees every
//! occluder it is the physical truth; its exact march agrees with a brute-force one at tiny
//! steps; a thin occluder costs a height field what its thickness predicts; the same bits
//! whatever the thread count.

mod common;

use glam::Vec3;
use ssgi::reference::bvh::Tracer;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::hash::{pcg4d, unit_float};
use ssgi::reference::truth::ao::{AoTruthSettings, ao_truth};
use ssgi::reference::truth::screen::{ScreenScene, ScreenVisibility, screen_ao_truth};

fn settings(spp: u32, radius: f32) -> AoTruthSettings {
    AoTruthSettings {
        spp,
        radius,
        ..Default::default()
    }
}

/// The open plane: nothing above it, so both truths are 1 at every pixel.
#[test]
fn the_open_plane_is_open_on_the_screen_too() {
    let scene = common::shipped("plane", 64, 64);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let screen = ScreenScene {
        g: &g,
        back: None,
        cam: &cam,
        visibility: ScreenVisibility::HeightField,
    };
    let e = screen_ao_truth(&screen, &settings(64, 0.5)).unwrap();
    let covered = (0..g.len()).filter(|&k| g.covered(k)).count();
    assert!(covered > 1000);
    for k in (0..g.len()).filter(|&k| g.covered(k)) {
        assert_eq!(e.mean[k], 1.0, "pixel {k}");
    }
}

/// The corner (a floor meeting a wall, seen from in front of the wall): every occluder within
/// R of a pixel more than R's width (about 20 px here) from the image's sides is the wall or
/// the floor in view, and there the screen-space truth with the same rays is the physical one
/// (but at a few grazing rays); nearer the sides the rays reach the wall and floor beyond the
/// image, which the screen does not have, and the screen-space truth is the more open.
#[test]
fn where_the_screen_sees_every_occluder_the_truths_agree() {
    let scene = common::shipped("corner", 96, 96);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let s = settings(128, 0.5);
    let physical = ao_truth(&Tracer::build(&scene.mesh), &g, &cam, &s, &|_| {}).unwrap();
    let screen = screen_ao_truth(
        &ScreenScene {
            g: &g,
            back: None,
            cam: &cam,
            visibility: ScreenVisibility::HeightField,
        },
        &s,
    )
    .unwrap();
    let margin = 24;
    let (mut inner, mut edge) = ((0.0f64, 0usize), (0.0f64, 0usize));
    for k in (0..g.len()).filter(|&k| g.covered(k)) {
        let x = k % 96;
        let d = (screen.mean[k] - physical.mean[k]) as f64;
        if x >= margin && x < 96 - margin {
            inner.0 += d * d;
            inner.1 += 1;
        } else {
            edge.0 += d;
            edge.1 += 1;
        }
    }
    let rmse = (inner.0 / inner.1 as f64).sqrt();
    let edge_bias = edge.0 / edge.1 as f64;
    println!(
        "corner: RMSE(screen − physical) {rmse:.5} over {} inner pixels; mean difference {edge_bias:+.4} near the sides",
        inner.1
    );
    // The rays are the same: one sample of 128 flipped is 1/128 = 0.0078.
    assert!(rmse < 0.005, "{rmse}");
    assert!(
        edge_bias > 0.002,
        "the screen lacks what is beside the image: {edge_bias}"
    );
}

/// The march against a brute-force one (1 mm steps, each point's pixel and plane tested), on
/// random rays from the Cornell box's pixels: the same verdict on all but a few grazing rays.
#[test]
fn the_exact_march_agrees_with_tiny_steps() {
    let scene = common::shipped("cornell-box", 48, 48);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let screen = ScreenScene {
        g: &g,
        back: None,
        cam: &cam,
        visibility: ScreenVisibility::Thick(0.3),
    };
    let brute = |o: Vec3, w: Vec3, t_max: f32| -> bool {
        let mut t = 0.0005f32;
        while t <= t_max {
            let q = o + w * t;
            if q.z >= -cam.near {
                return false;
            }
            let d = -q.z;
            let x = (1.0 + cam.proj.x_axis.x * q.x / d) * 0.5 * cam.width as f32;
            let y = (1.0 - cam.proj.y_axis.y * q.y / d) * 0.5 * cam.height as f32;
            if x < 0.0 || y < 0.0 || x >= cam.width as f32 || y >= cam.height as f32 {
                return false;
            }
            let k = y as usize * cam.width as usize + x as usize;
            if g.covered(k) {
                let (p, n) = (g.position[k], g.geo_normal[k]);
                if n.dot(q - p) < 0.0 {
                    let plane = n.dot(p) * d / n.dot(q);
                    if d - plane <= 0.3 {
                        return true;
                    }
                }
            }
            t += 0.001;
        }
        false
    };
    let (mut agree, mut total) = (0, 0);
    for k in (0..g.len()).filter(|&k| g.covered(k)).step_by(7) {
        let p = g.position[k];
        let n = g.geo_normal[k];
        let o = p + n * 0.002;
        for sample in 0..8u32 {
            let h = pcg4d([k as u32, sample, 1, 99]);
            let w = Vec3::new(
                2.0 * unit_float(h[0]) - 1.0,
                2.0 * unit_float(h[1]) - 1.0,
                2.0 * unit_float(h[2]) - 1.0,
            )
            .normalize();
            let w = if w.dot(n) < 0.0 { -w } else { w };
            total += 1;
            agree += (screen.march(o, w, 0.8).is_some() == brute(o, w, 0.8)) as usize;
        }
    }
    let share = agree as f64 / total as f64;
    println!("march against tiny steps: {agree} of {total} rays agree");
    assert!(total > 1000 && share > 0.995, "{agree} of {total}");
}

/// Thread count does not change a bit.
#[test]
fn the_same_bits_on_one_thread() {
    let scene = common::shipped("cornell-box", 40, 40);
    let cam = scene.matrices().unwrap();
    let (g, back) = GBuffer::rasterize_layers(&scene.mesh, &cam);
    let run = || {
        screen_ao_truth(
            &ScreenScene {
                g: &g,
                back: Some(&back),
                cam: &cam,
                visibility: ScreenVisibility::TwoLayer,
            },
            &settings(16, 0.5),
        )
        .unwrap()
        .mean
    };
    let many = run();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(run);
    assert_eq!(many, one);
}

/// A thin occluder: the shelves scene's shelf seen from the front. A height field extends it to
/// infinity behind itself, so the floor and wall below and behind it are more occluded on the
/// screen than in truth; a slab of the shelf's own thickness is closer to the truth than the
/// height field, and the two-layer G-buffer closer still where the back layer sees the shelf's
/// underside.
#[test]
fn a_thin_occluder_costs_a_height_field() {
    let scene = common::shelves_scene("screen_truth_shelves");
    let cam = scene.matrices().unwrap();
    let (g, back) = GBuffer::rasterize_layers(&scene.mesh, &cam);
    let s = settings(64, 0.5);
    let physical = ao_truth(&Tracer::build(&scene.mesh), &g, &cam, &s, &|_| {}).unwrap();
    let err = |visibility| {
        let e = screen_ao_truth(
            &ScreenScene {
                g: &g,
                back: Some(&back),
                cam: &cam,
                visibility,
            },
            &s,
        )
        .unwrap();
        let (mut sum, mut bias, mut n) = (0.0f64, 0.0f64, 0);
        for k in (0..g.len()).filter(|&k| g.covered(k)) {
            let d = (e.mean[k] - physical.mean[k]) as f64;
            sum += d * d;
            bias += d;
            n += 1;
        }
        ((sum / n as f64).sqrt(), bias / n as f64)
    };
    let (hf, hf_bias) = err(ScreenVisibility::HeightField);
    let (thick, _) = err(ScreenVisibility::Thick(0.05));
    let (two, _) = err(ScreenVisibility::TwoLayer);
    println!(
        "shelves: RMSE to the physical truth: height field {hf:.4} (bias {hf_bias:+.4}), 5 cm slabs {thick:.4}, two layers {two:.4}"
    );
    assert!(
        hf_bias < 0.0,
        "a height field occludes more than the scene: {hf_bias}"
    );
    assert!(thick < hf, "{thick} vs {hf}");
}
