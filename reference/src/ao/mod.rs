//! Screen-space ambient occlusion: estimates of accessibility from the G-buffer alone.
//!
//! - [`ssao`]: Crytek's sphere-sampling SSAO (Mittring 2007; Kajalin, ShaderX7) and its
//!   normal-oriented hemisphere variant;
//! - [`hbao`]: horizon-based AO (Bavoil and Sainz 2008);
//! - [`gtao`]: ground-truth AO (Jimenez et al. 2016), exact cosine integration per slice;
//! - [`vbao`]: the visibility bitmask (Therrien et al. 2023), GTAO's slices with samples of
//!   finite thickness occluding sectors;
//! - [`slice`]: the slices GTAO and the visibility bitmask share;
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
pub mod slice;
pub mod spheres;
pub mod ssao;
pub mod starcraft;
pub mod unsharp;
pub mod vbao;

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
    /// The camera's frame index, which turns the per-pixel patterns ([`frame_tile`]).
    pub frame: u32,
}

impl Projection {
    pub fn new(cam: &CameraMatrices) -> Projection {
        Projection {
            p00: cam.proj.x_axis.x,
            p11: cam.proj.y_axis.y,
            width: cam.width as f32,
            height: cam.height as f32,
            frame: cam.frame,
        }
    }

    /// The pattern index of pixel (i, j) at this projection's frame ([`frame_tile`]).
    #[inline(always)]
    pub fn tile(&self, i: u32, j: u32) -> usize {
        frame_tile(i, j, self.frame)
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

/// The pattern index of pixel (i, j) in frame f of a sequence: the tile's index advanced by
/// 5 per frame,
///
///   r(i, j, f) = (tile(i, j) + 5 f) mod 16.
///
/// 5 is coprime with 16, so every 16 consecutive frames give each pixel all 16 patterns once
/// (16 frames of a 1-slice GTAO accumulate the angles of a 16-slice one), and 5/16 is the
/// step closest to the golden ratio's 0.382 among those, so that any run of frames spreads
/// its patterns evenly (an additive recurrence, as XeGTAO's per-frame R2 offset, quantised to
/// the 16 patterns). Frame 0 is the still image's pattern.
#[inline(always)]
pub fn frame_tile(i: u32, j: u32, frame: u32) -> usize {
    (tile_index(i, j) + (frame.wrapping_mul(5) % 16) as usize) % 16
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
