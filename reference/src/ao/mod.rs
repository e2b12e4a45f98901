//! Screen-space ambient occlusion: estimates of accessibility from the G-buffer alone.
//!
//! - [`ssao`]: Crytek's sphere-sampling SSAO (Mittring 2007; Kajalin, ShaderX7) and its
//!   normal-oriented hemisphere variant;
//! - [`hbao`]: horizon-based AO (Bavoil and Sainz 2008);
//! - [`gtao`]: ground-truth AO (Jimenez et al. 2016), exact cosine integration per slice;
//! - [`blur`]: the geometry-aware 4×4 blur they share.
//!
//! Shared conventions, mirrored in `gpu/shaders/common/screen.wgsl`: a view-space point
//! projects to pixel coordinates with [`Projection::to_pixel`]; a sample reads the G-buffer at
//! the pixel containing that point ([`Projection::pixel_index`]); every per-pixel random choice
//! comes from a 4×4 tile of 16 patterns ([`tile_index`]), generated once in Rust and uploaded,
//! so that the 4×4 blur averages all 16.

pub mod blur;
pub mod gtao;
pub mod hbao;
pub mod ssao;

use glam::{Vec2, Vec3};

use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::image::{Channel, Image};

/// An accessibility image (1 = unoccluded), `A` and `Y` in EXR.
#[derive(Clone, Debug, PartialEq)]
pub struct AoImage {
    pub width: u32,
    pub height: u32,
    pub value: Vec<f32>,
    pub coverage: Vec<bool>,
}

impl AoImage {
    pub fn to_image(&self) -> Image {
        let mut img = Image::new(self.width, self.height);
        img.push(Channel::coverage(&self.coverage));
        img.push(Channel::f32("Y", self.value.clone()));
        img
    }

    /// Build from a G-buffer's coverage and a per-pixel function (0 where uncovered).
    pub(crate) fn from_fn(g: &GBuffer, f: impl Fn(u32, u32, usize) -> f32 + Sync) -> AoImage {
        AoImage {
            width: g.width,
            height: g.height,
            value: g.map_covered(f),
            coverage: g.coverage(),
        }
    }
}

/// What a screen-space pass needs of the projection: x_ndc = p00 · x / −z,
/// y_ndc = p11 · y / −z, and the image size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    pub p00: f32,
    pub p11: f32,
    pub width: f32,
    pub height: f32,
}

impl Projection {
    pub fn new(cam: &CameraMatrices) -> Projection {
        Projection {
            p00: cam.proj.x_axis.x,
            p11: cam.proj.y_axis.y,
            width: cam.width as f32,
            height: cam.height as f32,
        }
    }

    /// As uploaded: (p00, p11, width, height).
    pub fn to_array(&self) -> [f32; 4] {
        [self.p00, self.p11, self.width, self.height]
    }

    /// Pixel coordinates (x right, y down, pixel centres at +½) of a view-space point in
    /// front of the camera: ((x_ndc · ½ + ½) W, (½ − y_ndc · ½) H).
    #[inline(always)]
    pub fn to_pixel(&self, v: Vec3) -> Vec2 {
        let inv = 1.0 / -v.z;
        let ndc = Vec2::new(self.p00 * v.x * inv, self.p11 * v.y * inv);
        Vec2::new(
            (ndc.x * 0.5 + 0.5) * self.width,
            (0.5 - ndc.y * 0.5) * self.height,
        )
    }

    /// The view-space direction (z = −1) of the ray through pixel coordinates `q`: the
    /// inverse of [`Projection::to_pixel`].
    #[inline(always)]
    pub fn ray(&self, q: Vec2) -> Vec3 {
        let ndc = Vec2::new(q.x / self.width * 2.0 - 1.0, 1.0 - q.y / self.height * 2.0);
        Vec3::new(ndc.x / self.p00, ndc.y / self.p11, -1.0)
    }

    /// The pixel containing pixel coordinates `p`, if inside the image.
    #[inline(always)]
    pub fn pixel_index(&self, p: Vec2) -> Option<usize> {
        let (x, y) = (p.x.floor(), p.y.floor());
        if x >= 0.0 && y >= 0.0 && x < self.width && y < self.height {
            Some(y as usize * self.width as usize + x as usize)
        } else {
            None
        }
    }

    /// How much the depth of the plane through view-space `p` with normal `n` can differ
    /// between a point and the centre of the pixel containing it: half a pixel in x and y,
    /// 0.5 (|∂z/∂x| + |∂z/∂y|). Along the ray through pixel (x, y) with direction d (d_z = −1)
    /// the plane is at depth s = (n·p)/(n·d), so ∂s/∂x = −2 s² n_x / (W p00 (n·p)) at p, and
    /// likewise in y. This is the slope-scaled depth bias of shadow mapping, for depth-buffer
    /// lookups: infinite when the plane is seen edge-on (n·p = 0).
    #[inline(always)]
    pub fn depth_slope(&self, p: Vec3, n: Vec3) -> f32 {
        let depth = -p.z;
        let np = n.dot(p).abs();
        depth * depth / np
            * (n.x.abs() / (self.width * self.p00) + n.y.abs() / (self.height * self.p11))
    }

    /// Metres at depth `d` → pixels: a length r seen at depth d spans r · p11 · H / (2d).
    #[inline(always)]
    pub fn pixels_per_metre(&self, depth: f32) -> f32 {
        self.p11 * self.height * 0.5 / depth
    }
}

/// Index 0..16 of the pattern used at pixel (i, j): a 4×4 ordered-dither (Bayer) tile, so that
/// neighbouring pixels get patterns far apart in the sequence.
#[inline(always)]
pub fn tile_index(i: u32, j: u32) -> usize {
    const BAYER: [[u8; 4]; 4] = [[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]];
    BAYER[(j & 3) as usize][(i & 3) as usize] as usize
}

/// Stratified per-pixel pattern for the horizon methods: pattern r has the angle offset
/// (r + ½)/16 of one angular step and a step jitter (7r mod 16 + ½)/16, as vec4s
/// (offset, jitter, 0, 0).
pub fn rotation_pattern() -> Vec<[f32; 4]> {
    (0..16u32)
        .map(|r| {
            [
                (r as f32 + 0.5) / 16.0,
                (((7 * r) % 16) as f32 + 0.5) / 16.0,
                0.0,
                0.0,
            ]
        })
        .collect()
}

/// Check a setting is positive and finite.
pub(crate) fn positive(name: &str, v: f32) -> crate::Result<()> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(crate::Error::Setting {
            name: name.to_string(),
            message: format!("must be positive and finite, got {v}"),
        })
    }
}

/// Check a setting is a cosine, in [-1, 1].
pub(crate) fn cosine(name: &str, v: f32) -> crate::Result<()> {
    if (-1.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(crate::Error::Setting {
            name: name.to_string(),
            message: format!("must be a cosine in [-1, 1], got {v}"),
        })
    }
}

/// Check a count is in 1..=max.
pub(crate) fn count(name: &str, v: u32, max: u32) -> crate::Result<()> {
    if (1..=max).contains(&v) {
        Ok(())
    } else {
        Err(crate::Error::Setting {
            name: name.to_string(),
            message: format!("must be in 1..={max}, got {v}"),
        })
    }
}

/// Parse a setting's value, naming the setting in the error.
pub(crate) fn parse<T: std::str::FromStr>(name: &str, value: &str) -> crate::Result<T> {
    value.trim().parse().map_err(|_| crate::Error::Setting {
        name: name.to_string(),
        message: format!(
            "cannot parse `{value}` as {}",
            match std::any::type_name::<T>() {
                "bool" => "bool (true or false)",
                "u32" => "a whole number",
                "f32" => "a number",
                other => other,
            }
        ),
    })
}

/// An unknown setting name: the error lists the known ones.
pub(crate) fn unknown(technique: &str, key: &str, known: &[&str]) -> crate::Error {
    crate::Error::UnknownSetting {
        name: format!("{technique}.{key}"),
        known: known.iter().map(|k| k.to_string()).collect(),
    }
}

impl blur::BlurSettings {
    /// Set `blur_depth` or `blur_normal` by name; `false` if the key is not a blur setting.
    pub(crate) fn set(&mut self, technique: &str, key: &str, value: &str) -> crate::Result<bool> {
        match key {
            "blur_depth" => {
                let name = format!("{technique}.{key}");
                self.depth_threshold = parse(&name, value)?;
                positive(&name, self.depth_threshold)?
            }
            "blur_normal" => {
                let name = format!("{technique}.{key}");
                self.normal_threshold = parse(&name, value)?;
                cosine(&name, self.normal_threshold)?
            }
            _ => return Ok(false),
        }
        Ok(true)
    }
}

impl ssao::SsaoSettings {
    /// Set one setting by name (`radius`, `samples`, `range_check`, `bias`, `hemisphere`,
    /// `blur`, `blur_depth`, `blur_normal`) from its text.
    pub fn set(&mut self, key: &str, value: &str) -> crate::Result<()> {
        let name = format!("ssao.{key}");
        match key {
            "radius" => self.radius = parse(&name, value)?,
            "samples" => self.samples = parse(&name, value)?,
            "range_check" => self.range_check = parse(&name, value)?,
            "bias" => self.bias = parse(&name, value)?,
            "hemisphere" => self.hemisphere = parse(&name, value)?,
            "blur" => self.blur = parse(&name, value)?,
            _ if self.blur_settings.set("ssao", key, value)? => {}
            _ => {
                return Err(unknown(
                    "ssao",
                    key,
                    &[
                        "radius",
                        "samples",
                        "range_check",
                        "bias",
                        "hemisphere",
                        "blur",
                        "blur_depth",
                        "blur_normal",
                    ],
                ));
            }
        }
        Ok(())
    }
}

impl hbao::HbaoSettings {
    /// Set one setting by name (`radius`, `directions`, `steps`, `angle_bias`, `attenuation`,
    /// `blur`, `blur_depth`, `blur_normal`) from its text.
    pub fn set(&mut self, key: &str, value: &str) -> crate::Result<()> {
        let name = format!("hbao.{key}");
        match key {
            "radius" => self.radius = parse(&name, value)?,
            "directions" => self.directions = parse(&name, value)?,
            "steps" => self.steps = parse(&name, value)?,
            "angle_bias" => self.angle_bias = parse(&name, value)?,
            "attenuation" => self.attenuation = parse(&name, value)?,
            "blur" => self.blur = parse(&name, value)?,
            _ if self.blur_settings.set("hbao", key, value)? => {}
            _ => {
                return Err(unknown(
                    "hbao",
                    key,
                    &[
                        "radius",
                        "directions",
                        "steps",
                        "angle_bias",
                        "attenuation",
                        "blur",
                        "blur_depth",
                        "blur_normal",
                    ],
                ));
            }
        }
        Ok(())
    }
}

impl gtao::GtaoSettings {
    /// Set one setting by name (`radius`, `slices`, `steps`, `blur`, `blur_depth`,
    /// `blur_normal`) from its text.
    pub fn set(&mut self, key: &str, value: &str) -> crate::Result<()> {
        let name = format!("gtao.{key}");
        match key {
            "radius" => self.radius = parse(&name, value)?,
            "slices" => self.slices = parse(&name, value)?,
            "steps" => self.steps = parse(&name, value)?,
            "blur" => self.blur = parse(&name, value)?,
            _ if self.blur_settings.set("gtao", key, value)? => {}
            _ => {
                return Err(unknown(
                    "gtao",
                    key,
                    &[
                        "radius",
                        "slices",
                        "steps",
                        "blur",
                        "blur_depth",
                        "blur_normal",
                    ],
                ));
            }
        }
        Ok(())
    }
}
