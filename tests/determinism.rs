//! Same inputs, same bits, whatever the thread count.

mod common;

use ssgi::reference::bvh::Tracer;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::truth::ao::{AoTruthSettings, ao_truth};

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn gbuffer_and_truth_are_bit_identical_for_1_and_3_threads() {
    let scene = common::shipped("courtyard", 160, 120);
    let cam = scene.matrices().unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let g = GBuffer::rasterize(&scene.mesh, &cam);
            let tracer = Tracer::build(&scene.mesh);
            let s = AoTruthSettings {
                spp: 16,
                seed: 9,
                radius: 1.0,
                ..Default::default()
            };
            let e = ao_truth(&tracer, &g, &cam, &s, &|_| {}).unwrap();
            (g, e)
        })
    };
    let (g1, e1) = run(1);
    let (g3, e3) = run(3);
    assert_eq!(g1.prim, g3.prim);
    assert_eq!(bits(&g1.depth), bits(&g3.depth));
    let flat = |v: &[glam::Vec3]| v.iter().flat_map(|p| p.to_array()).collect::<Vec<_>>();
    assert_eq!(bits(&flat(&g1.position)), bits(&flat(&g3.position)));
    assert_eq!(bits(&flat(&g1.normal)), bits(&flat(&g3.normal)));
    assert_eq!(bits(&e1.mean), bits(&e3.mean));
    assert_eq!(bits(&e1.variance), bits(&e3.variance));
    // And a different seed gives a different (independent) image.
    let s = AoTruthSettings {
        spp: 16,
        seed: 10,
        radius: 1.0,
        ..Default::default()
    };
    let e = ao_truth(&Tracer::build(&scene.mesh), &g1, &cam, &s, &|_| {}).unwrap();
    assert_ne!(bits(&e.mean), bits(&e1.mean));
}

/// The RSM techniques (maps, gather, shooting, multi-resolution splatting) for 1 and 3
/// threads.
#[test]
fn rsm_techniques_are_bit_identical_for_1_and_3_threads() {
    use ssgi::reference::rsm::multires::{MultiresSettings, multires};
    use ssgi::reference::rsm::shoot::{ShootSettings, shoot};
    use ssgi::reference::rsm::{RsmSettings, gather, generate};
    let scene = common::shipped("courtyard", 96, 72);
    let cam = scene.matrices().unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let g = GBuffer::rasterize(&scene.mesh, &cam);
            let s = RsmSettings {
                resolution: 64,
                ..Default::default()
            };
            let views = generate(&scene.mesh, &scene.lights, &s);
            let sh = ShootSettings {
                stride: 4,
                ..Default::default()
            };
            let flat = |v: &[glam::Vec3]| v.iter().flat_map(|p| p.to_array()).collect::<Vec<_>>();
            [
                flat(&views[0].texels.iter().map(|t| t.flux).collect::<Vec<_>>()),
                flat(&gather(&g, &cam, &views, &s).value),
                flat(&shoot(&g, &cam, &views, &sh).value),
                flat(
                    &multires(&g, &cam, &views, &sh, &MultiresSettings::default())
                        .0
                        .value,
                ),
            ]
        })
    };
    let (one, three) = (run(1), run(3));
    for (k, (a, b)) in one.iter().zip(&three).enumerate() {
        assert!(a.iter().any(|&v| v > 0.0), "output {k} is black");
        assert_eq!(bits(a), bits(b), "output {k}");
    }
}
