//! Parity of GPU reflective-shadow-map generation with the CPU reference, with mutation checks.

mod common;
mod parity;

use glam::Vec3;
use parity::tolerances::RSM;
use parity::{assert_mutation_caught, assert_parity, gpu};
use ssgi::gpu::gbuffer::GpuMesh;
use ssgi::gpu::rsm::RsmPass;
use ssgi::reference::image::{Channel, Image};
use ssgi::reference::rsm::{RsmSettings, RsmView, generate};
use ssgi::reference::scene::Light;

fn image(v: &RsmView) -> Image {
    let n = v.view.width;
    let mut img = Image::new(n, n);
    img.push(Channel::f32(
        "A",
        v.texels
            .iter()
            .map(|t| if t.normal.length() > 0.5 { 1.0 } else { 0.0 })
            .collect(),
    ));
    let pos: Vec<Vec3> = v.texels.iter().map(|t| t.position).collect();
    let nor: Vec<Vec3> = v.texels.iter().map(|t| t.normal).collect();
    let flux: Vec<Vec3> = v.texels.iter().map(|t| t.flux).collect();
    img.push_vec3("P", ["X", "Y", "Z"], &pos);
    img.push_vec3("N", ["X", "Y", "Z"], &nor);
    img.push_vec3("Phi", ["R", "G", "B"], &flux);
    img
}

#[test]
fn rsm_generation_parity() {
    let ctx = gpu();
    let pass = RsmPass::new(&ctx).unwrap();
    let s = RsmSettings {
        resolution: 128,
        ..Default::default()
    };
    for scene in [
        common::shipped("cornell-box", 64, 64),
        common::shipped("courtyard", 64, 48),
    ] {
        let mesh = GpuMesh::upload(&ctx, &scene.mesh);
        let cpu = generate(&scene.mesh, &scene.lights, &s);
        let gpu_views = pass
            .generate(&ctx, &scene.mesh, &mesh, &scene.lights, &s)
            .unwrap();
        assert_eq!(cpu.len(), gpu_views.len());
        for (k, (c, g)) in cpu.iter().zip(&gpu_views).enumerate() {
            assert_parity(
                &format!("rsm_{}_{k}", scene.name),
                &ctx.description,
                &image(c),
                &image(g),
                &RSM,
            );
        }
        // Mutation: the light 2 % brighter.
        let brighter: Vec<Light> = scene
            .lights
            .iter()
            .map(|l| match *l {
                Light::Spot {
                    position,
                    direction,
                    cone_degrees,
                    intensity,
                } => Light::Spot {
                    position,
                    direction,
                    cone_degrees,
                    intensity: intensity * 1.02,
                },
                Light::Point {
                    position,
                    intensity,
                } => Light::Point {
                    position,
                    intensity: intensity * 1.02,
                },
                Light::Directional {
                    direction,
                    irradiance,
                } => Light::Directional {
                    direction,
                    irradiance: irradiance * 1.02,
                },
            })
            .collect();
        let wrong = pass
            .generate(&ctx, &scene.mesh, &mesh, &brighter, &s)
            .unwrap();
        assert_mutation_caught(
            &format!("rsm_{}: light × 1.02", scene.name),
            &image(&cpu[0]),
            &image(&wrong[0]),
            &RSM,
        );
    }
}
