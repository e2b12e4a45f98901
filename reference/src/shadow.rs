//! Shadow maps (Williams, "Casting Curved Shadows on Curved Surfaces", SIGGRAPH 1978) and the
//! direct light they give: the screen-space counterpart of the ray-traced
//! [`crate::truth::direct`], and the direct-lit buffer SSDO's bounce reads.
//!
//! Each light is rasterized from its own point of view by the same Vulkan-rules rasterizer
//! as the G-buffer ([`crate::raster`]), keeping NDC depth: a spot light through a perspective
//! map whose field of view is its cone, a directional light through an orthographic map
//! covering the scene's bounds, a point light through six 90° cube faces. A surface point x
//! with normal n is lit when, moved by a normal offset o along n (against self-shadowing),
//! it projects to a texel no nearer than its own depth minus a bias b:
//!
//!   V(x) = [ z_ndc(x + o n) − b ≤ depth(texel) ],  texel = ⌊(ndc · ½ + ½) · size⌋ (y down),
//!
//! and the direct light is L(x) = ρ/π Σ_l E_l(x) max(0, n·l) V_l(x) (see [`crate::light`]).

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::image::ColorImage;
use crate::light::incident;
use crate::raster::rasterize;
use crate::scene::{Light, Mesh};
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Settings of the shadow maps (table `[shadow]`; the keys are [`ShadowSettings::KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ShadowSettings {
    /// Side of each (square) map, texels (default 1024).
    pub resolution: u32,
    /// Normal offset o, metres (default 0.02).
    pub normal_offset: f32,
    /// Depth bias b, NDC units (default 1e-4).
    pub depth_bias: f32,
}

impl Default for ShadowSettings {
    fn default() -> Self {
        ShadowSettings {
            resolution: 1024,
            normal_offset: 0.02,
            depth_bias: 1e-4,
        }
    }
}

impl Settings for ShadowSettings {
    const TABLE: &'static str = "shadow";
    const KEYS: &'static [&'static [Key]] = &[&[
        Key::new(
            "resolution",
            "texels",
            Range::Count { min: 1, max: 8192 },
            "side of each square map",
        ),
        Key::new(
            "normal_offset",
            "m",
            Range::Positive,
            "normal offset o of the lookup point",
        ),
        Key::new("depth_bias", "", Range::Positive, "depth bias b, NDC units"),
    ]];
}

/// One light's view: its matrices and its depth map (NDC z, 1 where nothing was drawn).
#[derive(Clone, Debug)]
pub struct ShadowMap {
    pub view: CameraMatrices,
    pub depth: Vec<f32>,
}

/// A light's camera: view and projection as [`CameraMatrices`] (for the rasterizer).
fn light_camera(view: Mat4, proj: Mat4, size: u32, near: f32, far: f32) -> CameraMatrices {
    CameraMatrices {
        width: size,
        height: size,
        view,
        proj,
        view_proj: proj * view,
        inv_view: view.inverse(),
        tan_half: Vec2::ONE,
        near,
        far,
        frame: 0,
    }
}

/// An up vector not parallel to `dir`.
fn up_for(dir: Vec3) -> Vec3 {
    if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y }
}

/// The views of one light over a scene with the given bounds.
pub fn light_views(light: &Light, bounds: (Vec3, Vec3), size: u32) -> Vec<CameraMatrices> {
    let (lo, hi) = bounds;
    let centre = (lo + hi) * 0.5;
    let radius = (hi - lo).length() * 0.5 + 1e-3;
    let perspective = |eye: Vec3, dir: Vec3, fov_degrees: f32| {
        let far = (eye - centre).length() + radius + 1.0;
        let near = 0.01;
        let view = glam::camera::rh::view::look_at_mat4(eye, eye + dir, up_for(dir));
        let proj =
            glam::camera::rh::proj::directx::perspective(fov_degrees.to_radians(), 1.0, near, far);
        light_camera(view, proj, size, near, far)
    };
    match *light {
        Light::Spot {
            position,
            direction,
            cone_degrees,
            ..
        } => vec![perspective(position, direction, cone_degrees.min(170.0))],
        Light::Point { position, .. } => [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z]
            .into_iter()
            .map(|dir| perspective(position, dir, 90.0))
            .collect(),
        Light::Directional { direction, .. } => {
            let eye = centre - direction * (radius + 1.0);
            let view = glam::camera::rh::view::look_at_mat4(eye, centre, up_for(direction));
            let (near, far) = (0.01, 2.0 * radius + 2.0);
            let proj = glam::camera::rh::proj::directx::orthographic(
                -radius, radius, -radius, radius, near, far,
            );
            vec![light_camera(view, proj, size, near, far)]
        }
    }
}

/// Render every light's maps.
pub fn render_shadow_maps(
    mesh: &Mesh,
    lights: &[Light],
    s: &ShadowSettings,
) -> Vec<Vec<ShadowMap>> {
    let bounds = mesh.bounds();
    lights
        .iter()
        .map(|light| {
            light_views(light, bounds, s.resolution)
                .into_iter()
                .map(|view| ShadowMap {
                    depth: rasterize(mesh, &view).depth,
                    view,
                })
                .collect()
        })
        .collect()
}

/// Which of a light's maps sees world point x: the cube face of the major axis for a point
/// light, the only map otherwise.
fn map_for<'a>(light: &Light, maps: &'a [ShadowMap], x: Vec3) -> &'a ShadowMap {
    match *light {
        Light::Point { position, .. } => {
            let d = x - position;
            let a = d.abs();
            let face = if a.x >= a.y && a.x >= a.z {
                if d.x >= 0.0 { 0 } else { 1 }
            } else if a.y >= a.z {
                if d.y >= 0.0 { 2 } else { 3 }
            } else if d.z >= 0.0 {
                4
            } else {
                5
            };
            &maps[face]
        }
        _ => &maps[0],
    }
}

/// Shadow-map visibility of world point x with world normal n (1 lit, 0 shadowed).
pub fn visibility(map: &ShadowMap, x: Vec3, n: Vec3, s: &ShadowSettings) -> f32 {
    let c: Vec4 = map.view.view_proj * (x + n * s.normal_offset).extend(1.0);
    if c.w <= 0.0 {
        return 1.0;
    }
    let ndc = c.truncate() / c.w;
    if ndc.x.abs() > 1.0 || ndc.y.abs() > 1.0 || ndc.z < 0.0 || ndc.z > 1.0 {
        return 1.0; // outside the map: nothing drawn there can shadow it
    }
    let size = map.view.width as f32;
    let tx = ((ndc.x * 0.5 + 0.5) * size).floor().clamp(0.0, size - 1.0) as usize;
    let ty = ((0.5 - ndc.y * 0.5) * size).floor().clamp(0.0, size - 1.0) as usize;
    if ndc.z - s.depth_bias <= map.depth[ty * map.view.width as usize + tx] {
        1.0
    } else {
        0.0
    }
}

/// Direct light from the scene's lights through their shadow maps, per G-buffer pixel:
/// L = ρ/π Σ_l E_l max(0, n·l) V_l.
pub fn direct_lights(
    g: &GBuffer,
    cam: &CameraMatrices,
    lights: &[Light],
    maps: &[Vec<ShadowMap>],
    s: &ShadowSettings,
) -> ColorImage {
    ColorImage::from_fn(g, |_, _, k| {
        let x = cam.to_world_point(g.position[k]);
        let n = cam.to_world_dir(g.normal[k]).normalize();
        let mut e = Vec3::ZERO;
        for (light, light_maps) in lights.iter().zip(maps) {
            let Some((l, _, irradiance)) = incident(light, x) else {
                continue;
            };
            let cos = n.dot(l);
            if cos <= 0.0 {
                continue;
            }
            e += irradiance * cos * visibility(map_for(light, light_maps, x), x, n, s);
        }
        g.albedo[k] * std::f32::consts::FRAC_1_PI * e
    })
}

/// The lights as the GPU pass reads them, with the index of each one's first map.
pub fn light_params(lights: &[Light]) -> Vec<crate::params::LightParams> {
    let mut first = 0u32;
    lights
        .iter()
        .map(|light| {
            let (kind, position, direction, cos_half, intensity, maps) = match *light {
                Light::Point {
                    position,
                    intensity,
                } => (0, position, Vec3::ZERO, 0.0, intensity, 6),
                Light::Spot {
                    position,
                    direction,
                    cone_degrees,
                    intensity,
                } => (
                    1,
                    position,
                    direction,
                    (0.5 * cone_degrees).to_radians().cos(),
                    intensity,
                    1,
                ),
                Light::Directional {
                    direction,
                    irradiance,
                } => (2, Vec3::ZERO, direction, 0.0, irradiance, 1),
            };
            let p = crate::params::LightParams {
                position: position.extend(0.0).to_array(),
                direction: direction.extend(cos_half).to_array(),
                intensity: intensity.extend(0.0).to_array(),
                kind,
                first_map: first,
                pad0: 0,
                pad1: 0,
            };
            first += maps;
            p
        })
        .collect()
}
