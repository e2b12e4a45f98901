//! Parameter blocks shared by both backends: `#[repr(C)]` bytemuck structs defined once here
//! and uploaded as is by the GPU crate, whose WGSL declares a struct of the same name and
//! fields. Only scalars, vec4s and matrices (four vec4 columns) appear, so that the C layout
//! and WGSL's uniform layout agree without hidden padding; a test reflects each WGSL struct
//! with naga and compares its size and member offsets with [`GpuParams::field_offsets`].

use glam::Mat4;

/// A parameter block with a WGSL twin of the same name.
pub trait GpuParams: bytemuck::Pod {
    /// Name of the WGSL struct.
    const WGSL_NAME: &'static str;
    /// (field name, byte offset) in declaration order.
    fn field_offsets() -> Vec<(&'static str, usize)>;
    /// Each field's type as WGSL names it (`f32`, `vec4<u32>`, `mat4x4<f32>`,
    /// `array<vec4<u32>, 11>`), in declaration order: see [`wgsl_type`].
    fn field_types() -> Vec<String>;
}

/// The WGSL type a field of Rust type `rust` (as written: `u32`, `[f32; 4]`, `[[f32; 4]; 4]`,
/// `[[u32; 4]; 11]`) is uploaded as: scalars as themselves, `[T; 4]` as `vec4<T>`, four
/// columns of f32 as `mat4x4<f32>`, and other arrays of `[T; 4]` as `array<vec4<T>, N>`.
pub fn wgsl_type(rust: &str) -> String {
    let t: String = rust.chars().filter(|c| !c.is_whitespace()).collect();
    match t.as_str() {
        "f32" | "u32" | "i32" => t,
        "[[f32;4];4]" => "mat4x4<f32>".into(),
        _ => {
            let inner = t
                .strip_prefix('[')
                .and_then(|r| r.strip_suffix(']'))
                .and_then(|r| r.rsplit_once(';'));
            match inner {
                Some((elem, "4")) if !elem.starts_with('[') => format!("vec4<{elem}>"),
                Some((elem, n)) => format!("array<{}, {n}>", wgsl_type(elem)),
                None => format!("unsupported Rust type {rust}"),
            }
        }
    }
}

/// Declare a parameter block: the struct, its derives and its [`GpuParams`] impl.
macro_rules! gpu_params {
    ($(#[$meta:meta])* pub struct $name:ident { $($(#[$fmeta:meta])* pub $field:ident: $ty:ty,)* }) => {
        $(#[$meta])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
        pub struct $name {
            $($(#[$fmeta])* pub $field: $ty,)*
        }

        impl GpuParams for $name {
            const WGSL_NAME: &'static str = stringify!($name);
            fn field_offsets() -> Vec<(&'static str, usize)> {
                vec![$((stringify!($field), core::mem::offset_of!($name, $field)),)*]
            }
            fn field_types() -> Vec<String> {
                vec![$(wgsl_type(stringify!($ty)),)*]
            }
        }
    };
}

gpu_params! {
    /// The camera of one image: the matrices of [`crate::camera::CameraMatrices`].
    pub struct CameraParams {
        /// World → view, column-major.
        pub view: [[f32; 4]; 4],
        /// World → wgpu clip space, column-major.
        pub view_proj: [[f32; 4]; 4],
        /// (width, height, near, far): pixels and metres.
        pub viewport: [f32; 4],
    }
}

gpu_params! {
    /// The camera block of the pass interface, version 1 (`Camera` in
    /// `gpu/shaders/interface/v1.wgsl`, `docs/pass-interface-v1.md`).
    pub struct InterfaceCamera {
        /// View → wgpu clip space, column-major, and its inverse.
        pub proj: [[f32; 4]; 4],
        pub inv_proj: [[f32; 4]; 4],
        /// World → view, and view → world.
        pub view: [[f32; 4]; 4],
        pub inv_view: [[f32; 4]; 4],
        /// (width, height, 1/width, 1/height).
        pub resolution: [f32; 4],
        /// (near, far, p00, p11).
        pub clip: [f32; 4],
        /// (frame index, 0, 0, 0): the frame of a sequence, 0 for a still image (pass
        /// interface v2; v1 shaders do not read it).
        pub frame: [u32; 4],
    }
}

impl InterfaceCamera {
    pub fn new(cam: &crate::camera::CameraMatrices) -> InterfaceCamera {
        let (w, h) = (cam.width as f32, cam.height as f32);
        InterfaceCamera {
            proj: cam.proj.to_cols_array_2d(),
            inv_proj: cam.proj.inverse().to_cols_array_2d(),
            view: cam.view.to_cols_array_2d(),
            inv_view: cam.inv_view.to_cols_array_2d(),
            resolution: [w, h, 1.0 / w, 1.0 / h],
            clip: [cam.near, cam.far, cam.proj.x_axis.x, cam.proj.y_axis.y],
            frame: [cam.frame, 0, 0, 0],
        }
    }
}

gpu_params! {
    /// Inputs of the hash-evaluation pass (the GPU check of `pcg4d`).
    pub struct HashParams {
        /// Number of inputs.
        pub count: u32,
        pub pad0: u32,
        pub pad1: u32,
        pub pad2: u32,
    }
}

gpu_params! {
    /// One light of the shadow-mapped direct pass (`ssgi_reference::shadow`), an element of a
    /// storage array.
    pub struct LightParams {
        /// World position (point, spot).
        pub position: [f32; 4],
        /// Unit direction (spot, directional) in xyz; w: cos(half cone angle) of a spot.
        pub direction: [f32; 4],
        /// Intensity (W/sr) or irradiance (directional), RGB.
        pub intensity: [f32; 4],
        /// 0 point, 1 spot, 2 directional.
        pub kind: u32,
        /// Index of its first shadow map.
        pub first_map: u32,
        pub pad0: u32,
        pub pad1: u32,
    }
}

gpu_params! {
    /// The shadow-mapped direct pass (`ssgi_reference::shadow::direct_lights`).
    pub struct ShadowParams {
        /// Columns of the view → world matrix.
        pub inv_view_x: [f32; 4],
        pub inv_view_y: [f32; 4],
        pub inv_view_z: [f32; 4],
        pub inv_view_w: [f32; 4],
        /// (width, height) of the image in zw (xy unused).
        pub image: [f32; 4],
        pub normal_offset: f32,
        pub depth_bias: f32,
        /// Side of every shadow map, texels.
        pub map_size: u32,
        pub light_count: u32,
    }
}

gpu_params! {
    /// The view-projection of one shadow-map render.
    pub struct ShadowViewParams {
        pub view_proj: [[f32; 4]; 4],
    }
}

gpu_params! {
    /// One light view of the RSM render pass (`ssgi_reference::rsm::generate`).
    pub struct RsmViewParams {
        pub view_proj: [[f32; 4]; 4],
        /// View → world, for the texel's direction (a spot's cone).
        pub inv_view: [[f32; 4]; 4],
        /// World position of the light (point, spot).
        pub light_position: [f32; 4],
        /// Unit direction (spot, directional) in xyz; w: cos(half cone) of a spot.
        pub light_direction: [f32; 4],
        /// Intensity or irradiance, RGB.
        pub intensity: [f32; 4],
        /// 0 point, 1 spot, 2 directional.
        pub kind: u32,
        /// Map side, texels.
        pub size: u32,
        /// tan(fov/2) of a perspective view.
        pub tan_half: f32,
        /// Texel side of an orthographic view, metres.
        pub texel_side: f32,
    }
}

gpu_params! {
    /// The low-resolution RSM gather's own block (`rsm/gather_passes.wgsl`, twin of
    /// `ssgi_reference::rsm::lowres`): the gather itself is an interface shader.
    pub struct RsmLowresParams {
        /// Block side, and the grid's size.
        pub factor: u32,
        pub grid_width: u32,
        pub grid_height: u32,
        pub pad0: u32,
        /// (τ_p, τ_n, 0, 0).
        pub thresholds: [f32; 4],
    }
}

gpu_params! {
    /// VPL shooting (`rsm/shoot.wgsl`): the camera's view → world transform and the image,
    /// and what the splat rectangles and tile masks are made from.
    pub struct RsmShootParams {
        /// Columns of the camera's view → world matrix.
        pub inv_view_x: [f32; 4],
        pub inv_view_y: [f32; 4],
        pub inv_view_z: [f32; 4],
        pub inv_view_w: [f32; 4],
        /// (width, height) of the image in zw.
        pub image: [f32; 4],
        /// World → wgpu clip space, column-major (the camera's `view_proj`).
        pub view_proj: [[f32; 4]; 4],
        /// (r, volume, occlusion steps, 0): the half side of a VPL's cut-off cube, m (0: no
        /// cut-off); 1 to splat inside its sphere only; the occlusion test's ray-march steps
        /// (`rsm::occlusion`; 0: none).
        pub splat: [f32; 4],
        /// (VPL slots, mask words per tile, tile columns, tile rows).
        pub counts: [u32; 4],
    }
}

gpu_params! {
    /// The geometry-aware blur (`ssgi_reference::ao::blur`).
    pub struct BlurParams {
        pub depth_threshold: f32,
        pub normal_threshold: f32,
        pub width: u32,
        pub height: u32,
    }
}

impl CameraParams {
    pub fn new(cam: &crate::camera::CameraMatrices) -> CameraParams {
        let cols = |m: Mat4| m.to_cols_array_2d();
        CameraParams {
            view: cols(cam.view),
            view_proj: cols(cam.view_proj),
            viewport: [cam.width as f32, cam.height as f32, cam.near, cam.far],
        }
    }
}

gpu_params! {
    /// Multi-resolution splatting (`ssgi_reference::rsm::multires`).
    pub struct RsmMultiresParams {
        /// Columns of the camera's view → world matrix.
        pub inv_view_x: [f32; 4],
        pub inv_view_y: [f32; 4],
        pub inv_view_z: [f32; 4],
        pub inv_view_w: [f32; 4],
        pub width: u32,
        pub height: u32,
        /// Coarsest level L.
        pub top: u32,
        pub pad: u32,
        /// The level a pass works on.
        pub level: u32,
        pub vpl_count: u32,
        /// Ray-march steps of the occlusion test (`rsm::occlusion`; 0: none).
        pub occlusion_steps: u32,
        /// 1: merge bilinearly (`MultiresSettings::bilinear`), 0: nearest.
        pub bilinear: u32,
        /// (τ_z, τ_n, 0, 0).
        pub thresholds: [f32; 4],
        /// Per level ℓ ≤ 10: (width, height, index of its first node, 0).
        pub levels: [[u32; 4]; 11],
        /// World → wgpu clip space, column-major (the occlusion test's projection).
        pub view_proj: [[f32; 4]; 4],
    }
}

gpu_params! {
    /// VPL selection (`ssgi_reference::rsm::shoot::select_vpls`, `rsm/vpls.wgsl`).
    pub struct RsmVplParams {
        /// Side of every map, texels.
        pub size: u32,
        pub stride: u32,
        /// Blocks per map side: ⌈size / stride⌉.
        pub blocks: u32,
        pub view_count: u32,
    }
}

gpu_params! {
    /// The ray-traced truths on the GPU (`truth/ao.wgsl`, `truth/direct.wgsl`).
    pub struct TruthParams {
        /// (width, height, rays per pixel (AO) or lights (direct), seed).
        pub image: [u32; 4],
        /// (R, 1/R², weight: 0 cosine / 1 uniform, falloff: 0 none / 1 quadratic).
        pub settings: [f32; 4],
    }
}

gpu_params! {
    /// The reprojection pass (`gpu/shaders/temporal/reprojection.wgsl`, twin of
    /// [`crate::temporal::reprojection`]).
    pub struct ReprojectionParams {
        /// The current frame's view → world, column-major.
        pub inv_view: [[f32; 4]; 4],
        /// The previous frame's world → view and world → clip.
        pub prev_view: [[f32; 4]; 4],
        pub prev_view_proj: [[f32; 4]; 4],
        /// (width, height, previous width, previous height), pixels.
        pub size: [u32; 4],
    }
}

gpu_params! {
    /// The temporal accumulation pass (`gpu/shaders/temporal/accumulate.wgsl`, twin of
    /// [`crate::temporal::accumulate`]).
    pub struct AccumulateParams {
        /// (width, height, channels, 1 when there is a history).
        pub size: [u32; 4],
        /// (α_min, γ, τ_d, τ_n).
        pub settings: [f32; 4],
        /// (1 to clip, 0, 0, 0).
        pub flags: [u32; 4],
    }
}
