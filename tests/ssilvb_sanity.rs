//! The visibility bitmask's bounce against its AO (`reference::ssilvb`, `reference::ao::vbao`):
//! with every sender lit by the same radiance L = 1 and facing the receiver, the sectors the
//! samples occlude first add up to all the occluded sectors, so the bounce is ρ (1 − A) with
//! A VB-AO's raw value, pixel by pixel; on an open plane it is 0.

mod common;

use glam::Vec3;
use ssgi::reference::ao::vbao::{VbaoSettings, vbao_raw};
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::image::ColorImage;
use ssgi::reference::ssilvb::ssilvb_raw;

fn lit_by_one(g: &GBuffer) -> ColorImage {
    ColorImage {
        width: g.width,
        height: g.height,
        value: vec![Vec3::ONE; g.len()],
        coverage: g.coverage(),
    }
}

/// On the corner (floor meeting a wall) every occluder faces the receiver: the wall the
/// floor, the floor the wall.
#[test]
fn a_uniformly_lit_corner_bounces_rho_times_the_occlusion() {
    let scene = common::shipped("corner", 96, 96);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    for thickness in [0.05, 0.25, 10.0] {
        let s = VbaoSettings {
            thickness,
            ..Default::default()
        };
        let ao = vbao_raw(&g, &cam, &s);
        let bounce = ssilvb_raw(&g, &cam, &lit_by_one(&g), &s);
        let (mut worst, mut occluded) = (0.0f32, 0);
        for k in (0..g.len()).filter(|&k| g.covered(k)) {
            let want = g.albedo[k] * (1.0 - ao.value[k]);
            worst = worst.max((bounce.value[k] - want).abs().max_element());
            occluded += (ao.value[k] < 0.999) as usize;
        }
        eprintln!(
            "t = {thickness}: {occluded} occluded pixels, worst |bounce − ρ(1 − A)| {worst:e}"
        );
        assert!(
            occluded > 500,
            "the wall must occlude the floor: {occluded}"
        );
        assert!(worst < 1e-5, "t = {thickness}: {worst}");
    }
}

#[test]
fn an_open_plane_receives_no_bounce() {
    let scene = common::shipped("plane", 64, 64);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let bounce = ssilvb_raw(&g, &cam, &lit_by_one(&g), &VbaoSettings::default());
    assert!(bounce.value.iter().all(|v| *v == Vec3::ZERO));
}

#[test]
fn the_bounce_is_bit_identical_for_1_and_3_threads() {
    let scene = common::shipped("courtyard", 128, 96);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let lit = ColorImage {
        value: (0..g.len())
            .map(|k| Vec3::new(k as f32 % 7.0, 1.0, 0.5))
            .collect(),
        ..lit_by_one(&g)
    };
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| ssilvb_raw(&g, &cam, &lit, &VbaoSettings::default()))
            .value
            .iter()
            .flat_map(|v| v.to_array().map(f32::to_bits))
            .collect::<Vec<_>>()
    };
    assert_eq!(on(1), on(3));
}
