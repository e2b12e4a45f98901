//! Every shared parameter block against its WGSL twin (size and member offsets, by naga
//! reflection), and every shader module through naga's validator. Needs no GPU.

use ssgi::gpu::shaders;
use ssgi::reference::params::{
    AccumulateParams, BlurParams, CameraParams, GpuParams, HashParams, InterfaceCamera,
    LightParams, ReprojectionParams, RsmLowresParams, RsmMultiresParams, RsmShootParams,
    RsmViewParams, RsmVplParams, ShadowParams, ShadowViewParams, TruthParams,
};

/// Compare a Rust block with the WGSL struct of the same name in `source`.
fn layout_matches<T: GpuParams>(source: &str) -> Result<(), String> {
    let (size, members) = shaders::struct_layout(source, T::WGSL_NAME)?;
    let rust = T::field_offsets();
    if size as usize != std::mem::size_of::<T>() {
        return Err(format!(
            "{}: WGSL size {size}, Rust size {}",
            T::WGSL_NAME,
            std::mem::size_of::<T>()
        ));
    }
    let wgsl: Vec<(&str, usize)> = members
        .iter()
        .map(|(n, o)| (n.as_str(), *o as usize))
        .collect();
    if wgsl != rust {
        return Err(format!(
            "{}: WGSL members {wgsl:?}, Rust fields {rust:?}",
            T::WGSL_NAME
        ));
    }
    // Same offsets and sizes can still hide a u32 read as f32: compare the types too.
    let (wgsl_types, rust_types) = (
        shaders::struct_member_types(source, T::WGSL_NAME)?,
        T::field_types(),
    );
    if wgsl_types != rust_types {
        return Err(format!(
            "{}: WGSL member types {wgsl_types:?}, Rust field types {rust_types:?}",
            T::WGSL_NAME
        ));
    }
    Ok(())
}

#[test]
fn parameter_blocks_match_their_wgsl_twins() {
    layout_matches::<CameraParams>(&shaders::gbuffer()).unwrap();
    layout_matches::<HashParams>(&shaders::hash()).unwrap();
    // The pass interface's camera block, as GTAO (written against it) declares it.
    layout_matches::<InterfaceCamera>(&shaders::gtao()).unwrap();
    layout_matches::<BlurParams>(&shaders::ao_blur()).unwrap();
    layout_matches::<ReprojectionParams>(&shaders::reprojection()).unwrap();
    layout_matches::<AccumulateParams>(&shaders::accumulate()).unwrap();
    layout_matches::<BlurParams>(&shaders::ssdo_blur()).unwrap();
    // The interface's environment input as `interface::environment_buffer` packs it: a
    // (width, height, 0, 0) header, then the texels.
    let (_, members) = shaders::struct_layout(&shaders::ssdo(), "InterfaceEnvironment").unwrap();
    assert_eq!(
        members,
        [("size".to_string(), 0), ("texels".to_string(), 16)]
    );
    layout_matches::<RsmViewParams>(&shaders::rsm()).unwrap();
    layout_matches::<RsmLowresParams>(&shaders::rsm_gather()).unwrap();
    layout_matches::<RsmShootParams>(&shaders::rsm_shoot()).unwrap();
    layout_matches::<TruthParams>(&shaders::truth_ao()).unwrap();
    layout_matches::<RsmMultiresParams>(&shaders::rsm_multires()).unwrap();
    layout_matches::<RsmVplParams>(&shaders::rsm_vpls()).unwrap();
    layout_matches::<LightParams>(&shaders::direct_lights()).unwrap();
    layout_matches::<LightParams>(&shaders::truth_direct()).unwrap();
    layout_matches::<ShadowParams>(&shaders::direct_lights()).unwrap();
    layout_matches::<ShadowViewParams>(&shaders::shadow_depth()).unwrap();
}

/// Every block `gpu_params!` declares in `reference/src/params.rs` is checked above: the
/// list there is kept by hand, so this holds it to the source.
#[test]
fn every_parameter_block_is_checked() {
    let here = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gpu_layout.rs"),
    )
    .unwrap();
    let body = &here[here
        .find("fn parameter_blocks_match_their_wgsl_twins")
        .unwrap()..here.find("fn every_parameter_block_is_checked").unwrap()];
    let params = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/src/params.rs"),
    )
    .unwrap();
    let mut declared = Vec::new();
    for block in params.split("gpu_params! {").skip(1) {
        let name = block
            .split("pub struct ")
            .nth(1)
            .and_then(|r| r.split(|c: char| !c.is_alphanumeric()).next())
            .unwrap();
        declared.push(name.to_string());
    }
    assert!(declared.len() >= 13, "{declared:?}");
    for name in &declared {
        assert!(
            body.contains(&format!("layout_matches::<{name}>")),
            "{name} is declared in params.rs but its layout is not checked"
        );
    }
}

#[test]
fn a_layout_drift_is_caught() {
    // A vec3 padding member is 16-byte aligned in WGSL: the struct grows to 32 bytes.
    let drifted = shaders::hash().replace(
        "    pad0: u32,\n    pad1: u32,\n    pad2: u32,",
        "    pad: vec3<u32>,",
    );
    assert_ne!(
        drifted,
        shaders::hash(),
        "the mutation must change the source"
    );
    let err = layout_matches::<HashParams>(&drifted).unwrap_err();
    assert!(err.contains("size 32"), "{err}");
    // Reordered members with the same size are caught too.
    let swapped = shaders::CAMERA.replace(
        "    view: mat4x4<f32>,      // world -> view\n    view_proj: mat4x4<f32>, // world -> wgpu clip space",
        "    view_proj: mat4x4<f32>,\n    view: mat4x4<f32>,",
    );
    assert_ne!(swapped, shaders::CAMERA);
    let source = [
        swapped.as_str(),
        "@group(0) @binding(0) var<uniform> c: CameraParams;",
    ]
    .concat();
    assert!(layout_matches::<CameraParams>(&source).is_err());
    // A u32 that became an f32 keeps every offset and the size: the types catch it.
    let retyped = shaders::hash().replace("    pad1: u32,", "    pad1: f32,");
    assert_ne!(retyped, shaders::hash());
    let err = layout_matches::<HashParams>(&retyped).unwrap_err();
    assert!(err.contains("types"), "{err}");
}

#[test]
fn every_shader_module_validates() {
    for (name, source) in shaders::all() {
        if let Err(e) = shaders::reflect(&source) {
            panic!("shader module {name} does not validate:\n{e}");
        }
    }
}
