//! Parity of the GPU G-buffer render pass with the CPU rasterizer, on shipped scenes, with
//! mutation checks that prove the tolerance can fail.

mod common;
mod parity;

use glam::{Mat4, Vec3};
use parity::{assert_mutation_caught, assert_parity, gpu, tolerances::GBUFFER};
use ssgi::gpu::gbuffer::{GBufferPass, GpuMesh};
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::scene::Scene;

fn parity_on(test: &str, scene: &Scene) {
    let ctx = gpu();
    let cam = scene.matrices().unwrap();
    let pass = GBufferPass::new(&ctx).unwrap();
    let mesh = GpuMesh::upload(&ctx, &scene.mesh);
    let cpu = GBuffer::rasterize(&scene.mesh, &cam).to_image();
    let gpu_image = pass.render(&ctx, &mesh, &cam).unwrap().to_image();
    assert_parity(test, &ctx.description, &cpu, &gpu_image, &GBUFFER);

    // Mutation 1: the camera moved by 0.35 pixel (a translation of clip space).
    let mut shifted = cam;
    shifted.view_proj =
        Mat4::from_translation(Vec3::new(0.7 / cam.width as f32, 0.0, 0.0)) * cam.view_proj;
    let moved = pass.render(&ctx, &mesh, &shifted).unwrap().to_image();
    assert_mutation_caught("camera moved by 0.35 px", &cpu, &moved, &GBUFFER);

    // Every pixel where the two saw different primitives must be a depth tie: the GPU's
    // primitive lies at the CPU's depth along that pixel's ray (within f32 rounding).
    let gpu_g = pass.render(&ctx, &mesh, &cam).unwrap();
    let cpu_g = GBuffer::rasterize(&scene.mesh, &cam);
    for k in (0..cpu_g.len())
        .filter(|&k| cpu_g.covered(k) && gpu_g.covered(k) && cpu_g.prim[k] != gpu_g.prim[k])
    {
        let (i, j) = (
            (k % cam.width as usize) as u32,
            (k / cam.width as usize) as u32,
        );
        let ray = cam.view_ray(i, j);
        let depth_of = |prim: u32| {
            let p = scene
                .mesh
                .triangle(prim as usize)
                .map(|v| cam.view.transform_point3(v));
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            // Plane n·(x − p₀) = 0 along x = ray · d: d = n·p₀ / n·ray (view depth, ray z = −1).
            n.dot(p[0]) / n.dot(ray)
        };
        let (a, b) = (depth_of(cpu_g.prim[k]), depth_of(gpu_g.prim[k]));
        assert!(
            (a - b).abs() <= 1e-5 * a.abs(),
            "{test}: pixel ({i}, {j}) sees primitive {} on the CPU at depth {a} but {} on the GPU at depth {b}: not a tie",
            cpu_g.prim[k],
            gpu_g.prim[k]
        );
    }

    // Mutation 2: one large triangle's shading normals tilted by 31° (a wrong mesh upload).
    let mut flipped = scene.mesh.clone();
    // The triangle that covers the most pixels.
    let cpu_prims = GBuffer::rasterize(&scene.mesh, &cam).prim;
    let mut counts = vec![0usize; flipped.triangle_count()];
    for &p in cpu_prims
        .iter()
        .filter(|&&p| p != ssgi::reference::raster::NO_PRIMITIVE)
    {
        counts[p as usize] += 1;
    }
    let t = (0..counts.len()).max_by_key(|&t| counts[t]).unwrap();
    for k in 0..3 {
        let n = flipped.normals[3 * t + k];
        let (tangent, _) = ssgi::reference::sampling::orthonormal_basis(n);
        flipped.normals[3 * t + k] = (n + 0.6 * tangent).normalize();
    }
    let wrong = pass
        .render(&ctx, &GpuMesh::upload(&ctx, &flipped), &cam)
        .unwrap()
        .to_image();
    assert_mutation_caught(
        "one triangle's normals tilted by 31°",
        &cpu,
        &wrong,
        &GBUFFER,
    );

    // Mutation 3: albedo scaled by 1.01.
    let mut dimmer = scene.mesh.clone();
    for a in &mut dimmer.albedo {
        *a *= 1.01;
    }
    let wrong = pass
        .render(&ctx, &GpuMesh::upload(&ctx, &dimmer), &cam)
        .unwrap()
        .to_image();
    assert_mutation_caught("albedo × 1.01", &cpu, &wrong, &GBUFFER);
}

#[test]
fn cornell_box() {
    parity_on(
        "gbuffer_cornell_box",
        &common::shipped("cornell-box", 256, 256),
    );
}

#[test]
fn courtyard() {
    parity_on("gbuffer_courtyard", &common::shipped("courtyard", 256, 192));
}

#[test]
fn analytic_scenes() {
    for name in ["plane", "slab", "corner"] {
        parity_on(&format!("gbuffer_{name}"), &common::shipped(name, 128, 128));
    }
}

#[test]
fn second_layer_by_depth_peeling() {
    // The back layer of a two-layer G-buffer, GPU (fs_peel) against CPU (rasterize_behind).
    let ctx = gpu();
    let pass = GBufferPass::new(&ctx).unwrap();
    for scene in [
        common::shipped("cornell-box", 160, 160),
        common::shipped("courtyard", 160, 120),
    ] {
        let cam = scene.matrices().unwrap();
        let mesh = GpuMesh::upload(&ctx, &scene.mesh);
        let (cpu_front, cpu_back) = GBuffer::rasterize_layers(&scene.mesh, &cam);
        let (gpu_front, gpu_back) = pass.render_layers(&ctx, &mesh, &cam).unwrap();
        assert_parity(
            &format!("gbuffer_front_{}", scene.name),
            &ctx.description,
            &cpu_front.to_image(),
            &gpu_front.to_image(),
            &GBUFFER,
        );
        assert!(
            cpu_back.coverage_count() > cpu_back.len() / 50,
            "{}: the back layer is nearly empty",
            scene.name
        );
        assert_parity(
            &format!("gbuffer_back_{}", scene.name),
            &ctx.description,
            &cpu_back.to_image(),
            &gpu_back.to_image(),
            &parity::tolerances::GBUFFER_BACK,
        );
        // Every back-layer pixel lies behind the front one.
        for k in 0..cpu_back.len() {
            if cpu_back.covered(k) {
                assert!(
                    cpu_back.depth[k] > cpu_front.depth[k],
                    "{}: pixel {k}",
                    scene.name
                );
            }
        }
        // Mutation: the front layer passed off as the back one must fail the back layer's
        // own (looser) tolerance.
        assert_mutation_caught(
            "front layer as back layer",
            &cpu_back.to_image(),
            &gpu_front.to_image(),
            &parity::tolerances::GBUFFER_BACK,
        );
    }
}

/// A wgpu error outside any error scope (a buffer over the adapter's size limit, as a huge
/// image makes, or here one every adapter refuses: mapped at creation with a size that is not
/// a multiple of 4) comes back as an error from the next wait, not as wgpu's panic.
#[test]
fn an_uncaptured_wgpu_error_is_an_error_not_a_panic() {
    use ssgi::gpu::wgpu;
    let ctx = gpu();
    let _buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("misaligned"),
        size: 6,
        usage: wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: true,
    });
    let e = ctx.wait().unwrap_err().to_string();
    assert!(e.contains("misaligned"), "{e}");
    // Reported once: later work goes on.
    ctx.scoped("later", || ()).unwrap();
    ctx.wait().unwrap();
}

/// The textured living room (glTF: every wrap mode, both filters, a texture transform, node
/// transforms): the albedo at each pixel centre by the one sampling rule, GPU against CPU,
/// and four mutations of the GPU's texture sampling that the tolerance must catch.
#[test]
fn textured_scene() {
    let ctx = gpu();
    let scene = common::shipped("living-room", 192, 144);
    assert!(scene.mesh.is_textured());
    let cam = scene.matrices().unwrap();
    let mesh = GpuMesh::upload(&ctx, &scene.mesh);
    let cpu_g = GBuffer::rasterize(&scene.mesh, &cam);
    let cpu = cpu_g.to_image();
    let pass = GBufferPass::new(&ctx).unwrap();
    let gpu_g = pass.render(&ctx, &mesh, &cam).unwrap();
    assert_parity(
        "gbuffer_textured",
        &ctx.description,
        &cpu,
        &gpu_g.to_image(),
        &parity::tolerances::GBUFFER_TEXTURED,
    );
    // The texture shows: the albedo varies within triangles (not one value per primitive).
    let varied = (0..cpu_g.len())
        .filter(|&k| k > 0 && cpu_g.prim[k] == cpu_g.prim[k - 1])
        .filter(|&k| (cpu_g.albedo[k] - cpu_g.albedo[k - 1]).abs().max_element() > 0.05)
        .count();
    assert!(
        varied > cpu_g.len() / 20,
        "only {varied} pixels differ from their left neighbour"
    );

    let source = ssgi::gpu::shaders::gbuffer();
    for (what, from, to) in [
        (
            "texels not decoded from sRGB",
            "return bitcast<f32>(albedo_maps[code & 255u]);",
            "return f32(code & 255u) / 255.0;",
        ),
        (
            "nearest filter everywhere",
            "if ((albedo_maps[r + 3u] >> 4u) & 1u) == 1u {",
            "if true {",
        ),
        (
            "texture transform ignored",
            "let uv = vec2<f32>(m0 * uv_in.x + m1 * uv_in.y + m2, m3 * uv_in.x + m4 * uv_in.y + m5);",
            "let uv = uv_in + 0.0 * (m0 + m1 + m2 + m3 + m4 + m5);",
        ),
        (
            "mirrored repeat read as repeat",
            "if mode == 2u {",
            "if mode == 99u {",
        ),
        (
            "clamp to edge read as repeat",
            "if mode == 1u {",
            "if mode == 99u {",
        ),
    ] {
        assert!(
            source.contains(from),
            "mutation `{what}`: `{from}` not in the shader"
        );
        let mutated = GBufferPass::with_source(&ctx, source.replace(from, to)).unwrap();
        let wrong = mutated.render(&ctx, &mesh, &cam).unwrap().to_image();
        assert_mutation_caught(what, &cpu, &wrong, &parity::tolerances::GBUFFER_TEXTURED);
    }
}
