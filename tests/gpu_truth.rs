//! The ray-traced AO truth on the GPU against the CPU's, ray for ray: the same pcg4d samples
//! through the same BVH. A ray's hit decision may differ only where rounding decides it (WGSL
//! lets the compiler fuse a·b + c; its sin and cos are not the CPU's, so a direction differs
//! in its last bits), which touches a ray that passes within about 10⁻⁶ (relative) of a
//! triangle's edge or ends there. On the test scenes at 64 rays per pixel the bound is one
//! differing ray per 2000 (measured: see each check), and no pixel differs by more than two
//! rays. A mutation (boxes entered 1 cm late, so near hits are missed) breaks the bound.

mod common;
mod parity;

use ssgi::gpu::shaders;
use ssgi::gpu::truth::{AoTruthPass, GpuBvh};
use ssgi::reference::bvh::Tracer;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::truth::Estimate;
use ssgi::reference::truth::ao::{AoFalloff, AoTruthSettings, AoWeight, ao_truth};

use parity::gpu;

/// (differing rays, rays, largest per-pixel difference in rays, largest |Δ mean| of a
/// pixel).
fn differences(cpu: &Estimate, gpu: &Estimate, spp: u32) -> (f64, f64, f64, f64) {
    let (mut diff, mut rays, mut worst, mut worst_mean) = (0.0, 0.0, 0.0f64, 0.0f64);
    for k in 0..cpu.mean.len() {
        if !cpu.coverage[k] {
            continue;
        }
        let d = (cpu.mean[k] as f64 - gpu.mean[k] as f64).abs();
        let in_rays = d * spp as f64;
        diff += in_rays;
        rays += spp as f64;
        worst = worst.max(in_rays);
        worst_mean = worst_mean.max(d);
    }
    (diff, rays, worst, worst_mean)
}

fn run(scene: &str, s: &AoTruthSettings, source: Option<String>) -> (f64, f64, f64, f64) {
    let ctx = gpu();
    let scene = common::shipped(scene, 64, 48);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let cpu = ao_truth(&tracer, &g, &cam, s, &|_| {}).unwrap();
    let bvh = GpuBvh::upload(&ctx, &tracer).unwrap();
    let pass = match source {
        Some(src) => AoTruthPass::with_source(&ctx, src).unwrap(),
        None => AoTruthPass::new(&ctx).unwrap(),
    };
    let (gpu, _) = pass.run(&ctx, &bvh, &g, &cam, s).unwrap();
    differences(&cpu, &gpu, s.spp)
}

#[test]
fn gpu_ao_truth_equals_the_cpu_truth_ray_for_ray() {
    for scene in ["cornell-box", "courtyard"] {
        for (weight, falloff, radius) in [
            (AoWeight::Cosine, AoFalloff::None, 0.5),
            (AoWeight::Cosine, AoFalloff::None, f32::INFINITY),
            (AoWeight::Uniform, AoFalloff::Quadratic, 0.5),
        ] {
            let s = AoTruthSettings {
                spp: 64,
                seed: 1,
                radius,
                weight,
                falloff,
            };
            let (diff, rays, worst, worst_mean) = run(scene, &s, None);
            let what = format!("{scene} {weight:?} {falloff:?} R = {radius}");
            eprintln!(
                "{what}: {diff} of {rays} rays differ, worst pixel {worst} rays, |Δ mean| ≤ {worst_mean}"
            );
            // Measured on lavapipe and llvmpipe GL: 0 rays without falloff; with the
            // quadratic falloff the t² of the same hits differ by rounding alone (0.004 rays
            // in all, 1.8e-7 at worst in a pixel's mean).
            assert!(
                diff <= rays / 2000.0,
                "{what}: {diff} of {rays} rays differ"
            );
            assert!(worst <= 2.0, "{what}: a pixel differs by {worst} rays");
        }
    }
}

#[test]
fn a_mutated_traversal_is_caught() {
    // Boxes entered 1 cm late: hits near the ray's origin are lost.
    let source = shaders::truth_ao().replace(
        "let tn = max(max(near.x, near.y), max(near.z, 0.0));",
        "let tn = max(max(near.x, near.y), max(near.z, 0.0)) + 0.01;",
    );
    assert_ne!(source, shaders::truth_ao(), "the mutation applies");
    let s = AoTruthSettings {
        spp: 64,
        seed: 1,
        radius: 0.5,
        ..Default::default()
    };
    let (diff, rays, worst, _) = run("cornell-box", &s, Some(source));
    eprintln!("mutated: {diff} of {rays} rays differ, worst pixel {worst}");
    assert!(diff > rays / 2000.0 || worst > 2.0, "{diff} of {rays}");
}
