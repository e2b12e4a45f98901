//! The binding builder: a pass's resources are given by their WGSL names, read from the shader
//! by naga, and a name the shader does not have, a binding not given or one given twice is an
//! error naming it before anything is dispatched. A module with one entry point per mode binds
//! per entry point what that entry point uses.

use ssgi::gpu::GpuContext;
use ssgi::gpu::compute::{ComputePass, color_buffer};
use ssgi::gpu::shaders;
use ssgi::gpu::wgpu;

fn ctx() -> GpuContext {
    GpuContext::new().unwrap_or_else(|e| panic!("the binding tests need an adapter: {e}"))
}

#[test]
fn bindings_are_named_and_checked() {
    let ctx = ctx();
    let pass = ComputePass::new(&ctx, "ao_blur", shaders::ao_blur()).unwrap();
    let names: Vec<&str> = pass.binding_names().collect();
    assert_eq!(
        names,
        [
            "params",
            "gbuffer_position",
            "gbuffer_normal",
            "ao_in",
            "ao_out"
        ]
    );
    let b = color_buffer(&ctx, "any", 16);
    let t = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d {
            width: 4,
            height: 4,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Uint,
        usage: wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let all = |misspelt: &'static str| {
        pass.bind()
            .buffer("params", &b)
            .texture("gbuffer_position", &t)
            .texture("gbuffer_normal", &t)
            .buffer(misspelt, &b)
    };
    let e = all("ao_inn")
        .buffer("ao_out", &b)
        .dispatch(&ctx, 4, 4, None);
    let e = e.unwrap_err().to_string();
    assert_eq!(
        e,
        "ao_blur: the shader has no binding `ao_inn` (it has: params, gbuffer_position, \
         gbuffer_normal, ao_in, ao_out)"
    );
    let e = all("ao_in")
        .dispatch(&ctx, 4, 4, None)
        .unwrap_err()
        .to_string();
    assert_eq!(e, "ao_blur: binding `ao_out` (@binding(4)) not given");
    let e = all("ao_in")
        .buffer("ao_out", &b)
        .buffer("ao_in", &b)
        .dispatch(&ctx, 4, 4, None)
        .unwrap_err()
        .to_string();
    assert_eq!(e, "ao_blur: `ao_in` given twice");
}

#[test]
fn each_entry_point_binds_what_it_uses() {
    let ctx = ctx();
    let entry = |e| ComputePass::entry(&ctx, "rsm", shaders::rsm_gather(), e).unwrap();
    let uses = |p: &ComputePass, name: &str| p.binding_names().any(|n| n == name);
    let (exhaustive, gather, grid, interpolate) = (
        entry("exhaustive"),
        entry("main"),
        entry("grid_samples"),
        entry("interpolate"),
    );
    // Only interpolation reads the grid; the exhaustive sum needs no pattern; the grid's
    // samples are not shaded, so they read no albedo.
    assert!(uses(&interpolate, "grid") && !uses(&gather, "grid") && !uses(&exhaustive, "grid"));
    assert!(uses(&gather, "pattern") && !uses(&exhaustive, "pattern"));
    assert!(!uses(&grid, "gbuffer_albedo") && uses(&gather, "gbuffer_albedo"));
    // The gather is the interface's `main` now (rsm/gather.wgsl).
    let e = ComputePass::entry(&ctx, "rsm", shaders::rsm_gather(), "gather");
    assert!(
        e.err()
            .unwrap()
            .to_string()
            .contains("no entry point `gather`")
    );
}
