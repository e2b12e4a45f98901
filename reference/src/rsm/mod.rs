//! Reflective shadow maps (Dachsbacher and Stamminger, "Reflective Shadow Maps", I3D 2005):
//! generation, exhaustive evaluation and gathering.
//!
//! An RSM is a shadow map that also stores, per texel p, the world position x_p, the normal
//! n_p (facing the light) and the flux Φ_p the surface seen there reflects: every directly lit
//! surface is a small Lambertian emitter. The texel's light views are those of the shadow maps
//! ([`crate::shadow::light_views`]). Flux per texel (linear RGB, watts):
//!
//! - spot and point lights (intensity I): the texel subtends Δω = (2 t / N)² / (1 + u² + v²)^{3/2}
//!   from the light (t = tan(fov/2), (u, v) the texel centre on the image plane at distance 1),
//!   so the surface receives I Δω and reflects Φ_p = ρ I Δω (zero outside a spot's cone);
//! - directional lights (irradiance E₀): the texel's beam has area A = (2r/N)², Φ_p = ρ E₀ A.
//!
//! A pixel light emits the intensity Φ_p cos θ_p / π, so the irradiance it gives a receiver x
//! with normal n is
//!
//!   E_p(x, n) = Φ_p/π · max(0, n_p·(x − x_p)) · max(0, n·(x_p − x)) / ‖x − x_p‖⁴
//!
//! (the paper's formula, whose Φ_p absorbs the 1/π), with no visibility between x_p and x;
//! the indirect radiance is L(x) = ρ(x)/π Σ_p E_p(x). Summed over every texel (exhaustive)
//! this converges, as N grows, to the ray-traced one bounce without visibility
//! ([`crate::truth::bounce::Visibility::None`]) of the scene's lights.

pub mod lowres;
pub mod multires;
pub mod occlusion;
pub mod receivers;
pub mod shoot;

use glam::{Vec2, Vec3};

use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::hash::{pcg4d, unit_float};
use crate::image::ColorImage;
use crate::raster::{NO_PRIMITIVE, rasterize};
use crate::rsm::occlusion::{Occlusion, counts};
use crate::scene::{Light, Mesh};
use crate::settings::{Key, Range, Settings};
use crate::shadow::light_views;
use serde::{Deserialize, Serialize};

/// One RSM texel; `flux` is zero where nothing was drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RsmTexel {
    pub position: Vec3,
    pub normal: Vec3,
    pub flux: Vec3,
}

/// One light view of a reflective shadow map.
#[derive(Clone, Debug)]
pub struct RsmView {
    pub view: CameraMatrices,
    pub texels: Vec<RsmTexel>,
}

/// Settings of RSM generation and gathering (table `[rsm]`, shared by the RSM techniques;
/// the keys are [`RsmSettings::KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RsmSettings {
    /// Side of each map, texels (default 256).
    pub resolution: u32,
    /// Pixel lights gathered per receiver (default 400).
    pub samples: u32,
    /// Gathering radius, as a fraction of the map's side (default 0.5). Measured on
    /// `cornell-box-dark` (128² image, 128² map, 400 samples), error against the exhaustive
    /// sum: radius 0.1 → RMSE 0.057, bias −0.042 (the walls' texels lie far from the floor's
    /// projection and are never gathered); 0.3 → 0.035, −0.026; 0.5 → 0.016, −0.009;
    /// 0.7 → 0.011, −0.003. 0.5 keeps the pattern denser near the centre while reaching most
    /// of a light's map.
    pub radius: f32,
    /// Ray-march steps of the occlusion test between receiver and pixel light in the camera's
    /// depth buffer ([`occlusion`]; default 0: none, the paper's choice). Read by the gather,
    /// its low-resolution variant, shooting and multi-resolution splatting; the exhaustive
    /// sum stays without (it is the sampling split's reference).
    pub occlusion_steps: u32,
}

impl Default for RsmSettings {
    fn default() -> Self {
        RsmSettings {
            resolution: 256,
            samples: 400,
            radius: 0.5,
            occlusion_steps: 0,
        }
    }
}

impl Settings for RsmSettings {
    const TABLE: &'static str = "rsm";
    const KEYS: &'static [&'static [Key]] = &[&[
        Key::new(
            "resolution",
            "texels",
            Range::Count { min: 1, max: 4096 },
            "side of each reflective shadow map",
        ),
        Key::new(
            "samples",
            "",
            Range::Count { min: 1, max: 4096 },
            "pixel lights gathered per receiver",
        ),
        Key::new(
            "radius",
            "",
            Range::Positive,
            "gathering radius, as a fraction of the map's side",
        ),
        Key::new(
            "occlusion_steps",
            "",
            Range::Count { min: 0, max: 64 },
            "ray-march steps of the occlusion test in the camera's depth buffer (0: none)",
        ),
    ]];
}

/// The light arriving through texel (tx, ty) of `view` from `light`: power per unit
/// reflectance (W), before the surface's albedo.
fn texel_power(light: &Light, view: &CameraMatrices, tx: u32, ty: u32) -> Vec3 {
    let n = view.width as f32;
    match *light {
        Light::Directional { irradiance, .. } => {
            // Orthographic: x_ndc = 2x / (2r) → r = 1 / proj.x_axis.x.
            let side = 2.0 / view.proj.x_axis.x / n;
            irradiance * side * side
        }
        Light::Point { intensity, .. } | Light::Spot { intensity, .. } => {
            let t = 1.0 / view.proj.y_axis.y;
            let uv = Vec2::new(
                (2.0 * (tx as f32 + 0.5) / n - 1.0) * t,
                (1.0 - 2.0 * (ty as f32 + 0.5) / n) * t,
            );
            let dw = (2.0 * t / n).powi(2) / (1.0 + uv.length_squared()).powf(1.5);
            let inside = match *light {
                Light::Spot {
                    direction,
                    cone_degrees,
                    ..
                } => {
                    // The texel's direction in world space against the spot's axis.
                    let d = view
                        .inv_view
                        .transform_vector3(Vec3::new(uv.x, uv.y, -1.0))
                        .normalize();
                    d.dot(direction) >= (0.5 * cone_degrees).to_radians().cos()
                }
                _ => true,
            };
            if inside { intensity * dw } else { Vec3::ZERO }
        }
    }
}

/// Rasterize every light's RSM views.
pub fn generate(mesh: &Mesh, lights: &[Light], s: &RsmSettings) -> Vec<RsmView> {
    let bounds = mesh.bounds();
    let mut views = Vec::new();
    for light in lights {
        for view in light_views(light, bounds, s.resolution) {
            let f = rasterize(mesh, &view);
            let eye = view.eye();
            let texels = (0..f.prim.len())
                .map(|k| {
                    let prim = f.prim[k];
                    if prim == NO_PRIMITIVE {
                        return RsmTexel::default();
                    }
                    let t = prim as usize;
                    let b = f.bary[k];
                    let p = mesh.triangle(t);
                    let position = p[0] * b.x + p[1] * b.y + p[2] * b.z;
                    // The normal of the side that faces the light.
                    let towards = match *light {
                        Light::Directional { direction, .. } => -direction,
                        _ => eye - position,
                    };
                    let face = mesh.face_normal(t);
                    let normal = if face.dot(towards) < 0.0 { -face } else { face };
                    let (tx, ty) = ((k as u32) % s.resolution, (k as u32) / s.resolution);
                    RsmTexel {
                        position,
                        normal,
                        flux: mesh.albedo_at(t, b) * texel_power(light, &view, tx, ty),
                    }
                })
                .collect();
            views.push(RsmView { view, texels });
        }
    }
    views
}

/// E_p(x, n) of one pixel light (see the module docs).
#[inline(always)]
pub fn pixel_light(t: &RsmTexel, x: Vec3, n: Vec3) -> Vec3 {
    let d = x - t.position;
    let d2 = d.length_squared();
    if d2 <= 0.0 {
        return Vec3::ZERO;
    }
    let (cos_p, cos_x) = (t.normal.dot(d).max(0.0), n.dot(-d).max(0.0));
    t.flux * (std::f32::consts::FRAC_1_PI * cos_p * cos_x / (d2 * d2))
}

/// Indirect radiance with every texel of every view a light (no sampling error): row by row,
/// each texel added over the row's receivers at once ([`receivers`]), so that every pixel sums
/// the texels in view and texel order.
pub fn exhaustive(g: &GBuffer, cam: &CameraMatrices, views: &[RsmView]) -> ColorImage {
    receivers::by_rows(g, cam, |r, e| {
        for v in views {
            for t in &v.texels {
                receivers::add_pixel_light(t, r, r.all(), e);
            }
        }
    })
}

/// The gathering pattern: N offsets in texels (x, y) and weights (z), uploaded as is to the
/// GPU. Sample i lies at radius r = r_max ξ₁ and angle 2π ξ₂, so its density over the disk is
/// 1 / (2π r_max r); the weight 2π r_max r / N = 2π r_max² ξ₁ / N makes Σ_i w_i E_{p_i} an
/// unbiased estimate of the sum over all texels within r_max (the paper weights by ξ₁²).
pub fn gather_pattern(s: &RsmSettings) -> Vec<[f32; 4]> {
    let r_max = s.radius * s.resolution as f32;
    (0..s.samples)
        .map(|i| {
            let h = pcg4d([i, 3, 0, 0x75a1]);
            let (xi1, xi2) = (unit_float(h[0]), unit_float(h[1]));
            let (sn, cs) = (std::f32::consts::TAU * xi2).sin_cos();
            let r = r_max * xi1;
            [
                r * sn,
                r * cs,
                std::f32::consts::TAU * r_max * r / s.samples as f32,
                0.0,
            ]
        })
        .collect()
}

/// Indirect radiance gathered from a few hundred pixel lights around each receiver's
/// projection into each view (see [`gather_pattern`]). Without the occlusion test, a row's
/// receivers gather each pattern sample together ([`receivers::add_gathered`]: the same
/// terms in the same order at every pixel as [`gather_at`], so the same bits).
pub fn gather(g: &GBuffer, cam: &CameraMatrices, views: &[RsmView], s: &RsmSettings) -> ColorImage {
    let pattern = gather_pattern(s);
    let occlusion = Occlusion::new(g, cam, s.occlusion_steps);
    if occlusion.is_none() {
        return receivers::by_rows(g, cam, |r, e| {
            for v in views {
                receivers::add_gathered(v, &pattern, s.resolution, r, e);
            }
        });
    }
    ColorImage::from_fn(g, |_, _, k| {
        let x = cam.to_world_point(g.position[k]);
        let n = cam.to_world_dir(g.normal[k]).normalize();
        let e = gather_at(x, n, views, &pattern, s, occlusion.as_ref());
        g.albedo[k] * std::f32::consts::FRAC_1_PI * e
    })
}

/// Σ_i w_i E_{p_i}(x, n) over the pattern in every view: the gathered irradiance at one
/// receiver (world position and unit normal), before ρ/π; with `occlusion`, the pixel lights
/// it finds blocked left out.
pub fn gather_at(
    x: Vec3,
    n: Vec3,
    views: &[RsmView],
    pattern: &[[f32; 4]],
    s: &RsmSettings,
    occlusion: Option<&Occlusion>,
) -> Vec3 {
    let size = s.resolution as f32;
    let mut e = Vec3::ZERO;
    for v in views {
        let centre = gather_centre(v, x, size);
        for p in pattern {
            let q = (centre + Vec2::new(p[0], p[1])).floor();
            if q.x < 0.0 || q.y < 0.0 || q.x >= size || q.y >= size {
                continue;
            }
            let t = &v.texels[q.y as usize * s.resolution as usize + q.x as usize];
            let light = pixel_light(t, x, n);
            if counts(occlusion, light, x, t.position) {
                e += light * p[2];
            }
        }
    }
    e
}

/// Where the pattern is centred for the receiver at world point x in view `v` (a map of
/// `size` texels a side): its projection into the map, clamped to the map; a receiver behind
/// the light (a ceiling above a spot) has no projection and gathers around the map's centre.
pub(crate) fn gather_centre(v: &RsmView, x: Vec3, size: f32) -> Vec2 {
    let c = v.view.view_proj * x.extend(1.0);
    if c.w > 0.0 {
        Vec2::new(
            (c.x / c.w * 0.5 + 0.5) * size,
            (0.5 - c.y / c.w * 0.5) * size,
        )
        .clamp(Vec2::ZERO, Vec2::splat(size))
    } else {
        Vec2::splat(0.5 * size)
    }
}

/// The parameter block of one RSM view for the GPU twin.
pub fn view_params(light: &Light, view: &CameraMatrices) -> crate::params::RsmViewParams {
    let lp = &crate::shadow::light_params(std::slice::from_ref(light))[0];
    crate::params::RsmViewParams {
        view_proj: view.view_proj.to_cols_array_2d(),
        inv_view: view.inv_view.to_cols_array_2d(),
        light_position: lp.position,
        light_direction: lp.direction,
        intensity: lp.intensity,
        kind: lp.kind,
        size: view.width,
        tan_half: 1.0 / view.proj.y_axis.y,
        texel_side: 2.0 / view.proj.x_axis.x / view.width as f32,
    }
}
