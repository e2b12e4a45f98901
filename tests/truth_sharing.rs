//! Truths that share their rays, computed in one pass (what `ssgi report` does), equal the
//! same truths computed alone, to the bit.

mod common;

use ssgi::reference::bvh::Tracer;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::truth::ColorEstimate;
use ssgi::reference::truth::ao::AoTruthSettings;
use ssgi::reference::truth::bounce::{Visibility, bounce_truth, bounce_truths_shared};
use ssgi::reference::truth::direct::{DirectSources, direct_truth, environment_truths_shared};

fn bits(e: &ColorEstimate) -> Vec<u32> {
    e.mean
        .iter()
        .chain(&e.variance)
        .flat_map(|v| v.to_array())
        .map(f32::to_bits)
        .collect()
}

#[test]
fn shared_truths_equal_the_truths_alone() {
    // The Cornell box has lights and an environment; its corners put hits at tiny t.
    let scene = common::shipped("cornell-box", 40, 40);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let s = AoTruthSettings {
        spp: 16,
        seed: 3,
        radius: f32::INFINITY,
        ..Default::default()
    };
    let shared = bounce_truths_shared(&scene, &tracer, &g, &cam, &s, &|_| {}).unwrap();
    let lights = scene.lights_only();
    let alone = [
        bounce_truth(&scene, &tracer, &g, &cam, &s, Visibility::Full, &|_| {}).unwrap(),
        bounce_truth(&lights, &tracer, &g, &cam, &s, Visibility::Full, &|_| {}).unwrap(),
        bounce_truth(&lights, &tracer, &g, &cam, &s, Visibility::None, &|_| {}).unwrap(),
    ];
    for (k, (a, b)) in shared.iter().zip(&alone).enumerate() {
        assert_eq!(bits(a), bits(b), "one-bounce truth {k}");
    }
    // The three differ from one another, so a pass that swapped them would be caught.
    assert_ne!(bits(&shared[0]), bits(&shared[1]));
    assert_ne!(bits(&shared[1]), bits(&shared[2]));

    let r = AoTruthSettings { radius: 0.5, ..s };
    let shared = environment_truths_shared(&scene, &tracer, &g, &cam, &r, &|_| {}).unwrap();
    let env = |s: &AoTruthSettings| {
        direct_truth(
            &scene,
            &tracer,
            &g,
            &cam,
            s,
            DirectSources::EnvironmentOnly,
            &|_| {},
        )
        .unwrap()
    };
    assert_eq!(bits(&shared[0]), bits(&env(&r)), "environment within R");
    assert_eq!(bits(&shared[1]), bits(&env(&s)), "environment within ∞");
    assert_ne!(bits(&shared[0]), bits(&shared[1]));
}
