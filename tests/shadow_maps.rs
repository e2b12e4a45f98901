//! Shadow-mapped direct light against the ray-traced direct light (lights only), for a spot
//! light (Cornell box), a directional light (courtyard) and a point light (a scene written
//! here). They must agree except near shadow edges, where a texel covers both sides.
//! Measured (1024² maps, default biases): within 2 % on 99.93 % (Cornell box, mean relative
//! error 0.0034), 98.93 % (courtyard, 0.0105) and 99.95 % (point light, 0.0008) of pixels.

mod common;

use common::{quads_obj, tmp_dir, write_scene};
use ssgi::reference::bvh::Tracer;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::scene::Scene;
use ssgi::reference::shadow::{ShadowSettings, direct_lights, render_shadow_maps};
use ssgi::reference::truth::ao::AoTruthSettings;
use ssgi::reference::truth::direct::{DirectSources, direct_truth};

/// (fraction of lit-by-truth pixels within 2 % of the truth, mean |error| / mean truth).
fn agreement(scene: &Scene) -> (f64, f64) {
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let s = AoTruthSettings {
        spp: 1,
        ..Default::default()
    };
    let truth = direct_truth(
        scene,
        &tracer,
        &g,
        &cam,
        &s,
        DirectSources::LightsOnly,
        &|_| {},
    )
    .unwrap();
    let settings = ShadowSettings::default();
    let maps = render_shadow_maps(&scene.mesh, &scene.lights, &settings);
    let sm = direct_lights(&g, &cam, &scene.lights, &maps, &settings);
    let (mut close, mut n, mut err, mut sum) = (0usize, 0usize, 0.0f64, 0.0f64);
    for k in 0..g.len() {
        if !g.covered(k) {
            continue;
        }
        let (t, m) = (truth.mean[k], sm.value[k]);
        let d = (t - m).abs().max_element() as f64;
        err += d;
        sum += t.max_element() as f64;
        n += 1;
        close += (d <= 0.02 * t.max_element().max(1e-3) as f64) as usize;
    }
    (close as f64 / n as f64, err / sum)
}

fn check(name: &str, scene: &Scene, min_close: f64, max_rel: f64) {
    let (close, rel) = agreement(scene);
    eprintln!(
        "{name}: {:.2} % of pixels within 2 %, mean relative error {rel:.4}",
        100.0 * close
    );
    assert!(
        close >= min_close && rel <= max_rel,
        "{name}: {close} within 2 %, relative error {rel}"
    );
}

#[test]
fn spot_light_cornell_box() {
    check(
        "cornell-box",
        &common::shipped("cornell-box", 160, 160),
        0.995,
        0.006,
    );
}

#[test]
fn directional_light_courtyard() {
    check(
        "courtyard",
        &common::shipped("courtyard", 160, 120),
        0.98,
        0.02,
    );
}

#[test]
fn point_light_and_a_box() {
    let l = 5.0f32;
    let floor = [[-l, 0.0, l], [l, 0.0, l], [l, 0.0, -l], [-l, 0.0, -l]];
    let roof = [
        [-0.5, 0.8, -0.5],
        [-0.5, 0.8, 0.5],
        [0.5, 0.8, 0.5],
        [0.5, 0.8, -0.5],
    ];
    let d = tmp_dir("shadow_point");
    let toml = "mesh = \"MESH\"\n[camera]\neye = [0.0, 3.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\nfov_y_degrees = 60.0\n[image]\nwidth = 160\nheight = 160\n[[lights]]\nkind = \"point\"\nposition = [0.3, 2.0, 0.2]\nintensity = [10.0, 10.0, 10.0]\n";
    let scene = Scene::load(&write_scene(&d, "point", toml, &quads_obj(&[floor, roof]))).unwrap();
    check("point light", &scene, 0.995, 0.002);
}
