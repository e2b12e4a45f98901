//! Parity of the GPU shadow maps and shadow-mapped direct light with the CPU reference, with
//! mutation checks.

mod common;
mod parity;

use parity::tolerances::{DIRECT_LIGHTS, SHADOW_DEPTH};
use parity::{assert_mutation_caught, assert_parity, gpu};
use ssgi::gpu::gbuffer::GpuMesh;
use ssgi::gpu::gpu_gbuffer::GpuGBuffer;
use ssgi::gpu::shadow::{GpuShadowMaps, ShadowPass, Shadowed};
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::image::{Channel, Image};
use ssgi::reference::scene::Light;
use ssgi::reference::shadow::{ShadowSettings, direct_lights, render_shadow_maps};

fn depth_image(size: u32, depth: &[f32]) -> Image {
    let mut img = Image::new(size, size);
    img.push(Channel::f32(
        "A",
        depth
            .iter()
            .map(|&z| if z < 1.0 { 1.0 } else { 0.0 })
            .collect(),
    ));
    img.push(Channel::f32("Z", depth.to_vec()));
    img
}

/// A light moved 1 cm along each axis (so that every cube face sees it along its own axis),
/// or a directional light turned by about 0.01 rad.
fn moved(l: &Light) -> Light {
    let dx = glam::Vec3::splat(0.01);
    match *l {
        Light::Spot {
            position,
            direction,
            cone_degrees,
            intensity,
        } => Light::Spot {
            position: position + dx,
            direction,
            cone_degrees,
            intensity,
        },
        Light::Point {
            position,
            intensity,
        } => Light::Point {
            position: position + dx,
            intensity,
        },
        Light::Directional {
            direction,
            irradiance,
        } => Light::Directional {
            direction: (direction + dx).normalize(),
            irradiance,
        },
    }
}

#[test]
fn shadow_maps_and_direct_light() {
    let ctx = gpu();
    let pass = ShadowPass::new(&ctx).unwrap();
    let s = ShadowSettings {
        resolution: 256,
        ..Default::default()
    };
    // The mixed scene's point light renders its six cube faces (`point_face`).
    for scene in [
        common::shipped("cornell-box", 128, 128),
        common::shipped("courtyard", 128, 96),
        common::mixed_lights_scene("gpu_shadow_mixed"),
    ] {
        let cam = scene.matrices().unwrap();
        let gpu_mesh = GpuMesh::upload(&ctx, &scene.mesh);
        let cpu_maps = render_shadow_maps(&scene.mesh, &scene.lights, &s);
        let gpu_maps = pass
            .render_maps(&ctx, &scene.mesh, &gpu_mesh, &scene.lights, &s)
            .unwrap();
        let depths = gpu_maps.read(&ctx).unwrap();
        let texels = (s.resolution * s.resolution) as usize;
        // Mutation: the maps of lights moved 1 cm along each axis (a directional light turned by
        // about 0.01 rad), which the depths must show.
        let moved: Vec<Light> = scene.lights.iter().map(moved).collect();
        let moved_maps = render_shadow_maps(&scene.mesh, &moved, &s);
        for (k, (map, wrong)) in cpu_maps
            .iter()
            .flatten()
            .zip(moved_maps.iter().flatten())
            .enumerate()
        {
            let test = format!("shadow_depth_{}_{k}", scene.name);
            let gpu_depth = depth_image(s.resolution, &depths[k * texels..(k + 1) * texels]);
            let cpu_depth = depth_image(s.resolution, &map.depth);
            assert_parity(
                &test,
                &ctx.description,
                &cpu_depth,
                &gpu_depth,
                &SHADOW_DEPTH,
            );
            assert_mutation_caught(
                &format!("{test}: light moved"),
                &depth_image(s.resolution, &wrong.depth),
                &gpu_depth,
                &SHADOW_DEPTH,
            );
        }
        // Level 1: the GPU pass fed the CPU's G-buffer and maps.
        let g = GBuffer::rasterize(&scene.mesh, &cam);
        let gb = GpuGBuffer::upload(&ctx, &g);
        let cpu = direct_lights(&g, &cam, &scene.lights, &cpu_maps, &s).to_image();
        let uploaded = GpuShadowMaps::upload(&ctx, &cpu_maps);
        let (gpu_img, _) = pass
            .direct(
                &ctx,
                &gb,
                &cam,
                Shadowed {
                    lights: &scene.lights,
                    maps: &uploaded,
                },
                &s,
                None,
            )
            .unwrap();
        let test = format!("direct_lights_{}", scene.name);
        assert_parity(
            &test,
            &ctx.description,
            &cpu,
            &gpu_img.to_image(),
            &DIRECT_LIGHTS,
        );
        // Mutations: a light 2 % brighter; a depth bias a hundred times larger.
        let brighter: Vec<Light> = scene.lights.iter().map(|l| l.scaled(1.02)).collect();
        let (wrong, _) = pass
            .direct(
                &ctx,
                &gb,
                &cam,
                Shadowed {
                    lights: &brighter,
                    maps: &uploaded,
                },
                &s,
                None,
            )
            .unwrap();
        assert_mutation_caught(
            &format!("{test}: light × 1.02"),
            &cpu,
            &wrong.to_image(),
            &DIRECT_LIGHTS,
        );
        let loose = ShadowSettings {
            depth_bias: s.depth_bias * 100.0,
            ..s
        };
        let (wrong, _) = pass
            .direct(
                &ctx,
                &gb,
                &cam,
                Shadowed {
                    lights: &scene.lights,
                    maps: &uploaded,
                },
                &loose,
                None,
            )
            .unwrap();
        assert_mutation_caught(
            &format!("{test}: depth bias × 100"),
            &cpu,
            &wrong.to_image(),
            &DIRECT_LIGHTS,
        );
        // Level 2: the GPU's own maps, and the same with lights 2 % brighter.
        let (end, _) = pass
            .direct(
                &ctx,
                &gb,
                &cam,
                Shadowed {
                    lights: &scene.lights,
                    maps: &gpu_maps,
                },
                &s,
                None,
            )
            .unwrap();
        assert_parity(
            &format!("{test}_gpu_maps"),
            &ctx.description,
            &cpu,
            &end.to_image(),
            &DIRECT_LIGHTS,
        );
        let (wrong, _) = pass
            .direct(
                &ctx,
                &gb,
                &cam,
                Shadowed {
                    lights: &brighter,
                    maps: &gpu_maps,
                },
                &s,
                None,
            )
            .unwrap();
        assert_mutation_caught(
            &format!("{test}_gpu_maps: light × 1.02"),
            &cpu,
            &wrong.to_image(),
            &DIRECT_LIGHTS,
        );
    }
}
