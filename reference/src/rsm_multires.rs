//! Multi-resolution splatting of VPLs (Nichols and Wyman, "Multiresolution Splatting for
//! Indirect Illumination", I3D 2009).
//!
//! Indirect light is smooth except where the geometry is not, so the screen is shaded at
//! several resolutions: a pyramid of the G-buffer, level ℓ covering 2^ℓ × 2^ℓ pixels per
//! texel, stores per texel the covered pixels' minimum and maximum linear depth and the
//! smallest cosine between their normals and the texel's mean normal. Starting from the
//! coarsest level L, a texel is refined into its four children when
//!
//!   not every pixel covered,  or  z_max − z_min > τ_z · z_min,  or  min_k n_k · n̄ < τ_n,
//!
//! and kept otherwise; at level 0 a covered pixel is always kept. The kept texels (the
//! patches) tile the covered screen. The refinement depends only on the G-buffer, so the
//! paper refines once and splats every VPL into every patch: each patch is shaded once per
//! VPL at its mean position and normal, E_patch = Σ_v E_v(x̄, n̄) — no clamping, every VPL
//! reaches the whole screen. The patches are then merged into the final image (each pixel
//! takes its patch's irradiance, nearest-neighbour: the paper upsamples each level
//! bilinearly before merging) and L = ρ(pixel)/π · E_patch.
//!
//! With L = 0 (or thresholds no region passes) every patch is a pixel and the result is the
//! full-resolution splat of the same VPLs, [`crate::rsm_shoot::shoot`] without cut-off.

use glam::Vec3;

use crate::ao::{cosine, parse, positive, unknown};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::rsm::{RsmView, pixel_light};
use crate::rsm_shoot::{ShootSettings, select_vpls};
use crate::ssdo::ColorImage;

/// Settings of multi-resolution splatting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MultiresSettings {
    /// Coarsest level L: patches of up to 2^L × 2^L pixels (default 4: 16 × 16).
    pub levels: u32,
    /// τ_z: largest depth range of a patch, as a fraction of its nearest depth (default 0.05).
    pub depth_threshold: f32,
    /// τ_n: smallest cosine between a pixel's normal and its patch's mean (default 0.9).
    pub normal_threshold: f32,
}

impl Default for MultiresSettings {
    fn default() -> Self {
        MultiresSettings {
            levels: 4,
            depth_threshold: 0.05,
            normal_threshold: 0.9,
        }
    }
}

impl MultiresSettings {
    pub fn validate(&self) -> crate::Result<()> {
        if self.levels > 10 {
            return Err(crate::Error::Setting {
                name: "rsm.levels".into(),
                message: format!("must be in 0..=10, got {}", self.levels),
            });
        }
        positive("rsm.depth_threshold", self.depth_threshold)?;
        cosine("rsm.normal_threshold", self.normal_threshold)
    }

    /// Set one setting by name (`levels`, `depth_threshold`, `normal_threshold`).
    pub fn set(&mut self, key: &str, value: &str) -> crate::Result<()> {
        let name = format!("rsm.{key}");
        match key {
            "levels" => self.levels = parse(&name, value)?,
            "depth_threshold" => self.depth_threshold = parse(&name, value)?,
            "normal_threshold" => self.normal_threshold = parse(&name, value)?,
            _ => {
                return Err(unknown(
                    "rsm",
                    key,
                    &["levels", "depth_threshold", "normal_threshold"],
                ));
            }
        }
        Ok(())
    }
}

/// A kept pyramid texel: level, texel coordinates, mean view-space position and normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    pub level: u32,
    pub x: u32,
    pub y: u32,
    pub position: Vec3,
    pub normal: Vec3,
}

/// The covered pixels of a level-ℓ texel, clipped to the image.
fn pixels(g: &GBuffer, level: u32, x: u32, y: u32) -> impl Iterator<Item = usize> + '_ {
    let side = 1u32 << level;
    let (x0, y0) = (x * side, y * side);
    let (x1, y1) = ((x0 + side).min(g.width), (y0 + side).min(g.height));
    (y0..y1).flat_map(move |j| (x0..x1).map(move |i| (j * g.width + i) as usize))
}

/// Whether a texel may be shaded as one patch; its mean position and normal if so.
fn uniform(g: &GBuffer, level: u32, x: u32, y: u32, s: &MultiresSettings) -> Option<(Vec3, Vec3)> {
    let (mut zmin, mut zmax) = (f32::INFINITY, 0.0f32);
    let (mut p, mut n, mut count) = (Vec3::ZERO, Vec3::ZERO, 0u32);
    for k in pixels(g, level, x, y) {
        if !g.covered(k) {
            return None;
        }
        zmin = zmin.min(g.depth[k]);
        zmax = zmax.max(g.depth[k]);
        p += g.position[k];
        n += g.normal[k];
        count += 1;
    }
    if count == 0 {
        return None;
    }
    let mean_n = n.try_normalize()?;
    if level > 0 {
        if zmax - zmin > s.depth_threshold * zmin {
            return None;
        }
        if pixels(g, level, x, y).any(|k| g.normal[k].dot(mean_n) < s.normal_threshold) {
            return None;
        }
    }
    Some((p / count as f32, mean_n))
}

/// Refine from the coarsest level down: the patches tiling the covered screen, coarse first.
pub fn patches(g: &GBuffer, s: &MultiresSettings) -> Vec<Patch> {
    let top = s.levels;
    let side = 1u32 << top;
    let mut stack: Vec<(u32, u32, u32)> = Vec::new();
    for y in (0..g.height.div_ceil(side)).rev() {
        for x in (0..g.width.div_ceil(side)).rev() {
            stack.push((top, x, y));
        }
    }
    let mut out = Vec::new();
    while let Some((level, x, y)) = stack.pop() {
        if (x << level) >= g.width || (y << level) >= g.height {
            continue;
        }
        if let Some((position, normal)) = uniform(g, level, x, y, s) {
            out.push(Patch {
                level,
                x,
                y,
                position,
                normal,
            });
        } else if level > 0 {
            for (dx, dy) in [(1, 1), (0, 1), (1, 0), (0, 0)] {
                stack.push((level - 1, 2 * x + dx, 2 * y + dy));
            }
        }
    }
    out
}

/// Indirect radiance of the VPLs (`shoot`'s selection, no cut-off) splatted into the patches;
/// also returns the patch count.
pub fn multires(
    g: &GBuffer,
    cam: &CameraMatrices,
    views: &[RsmView],
    sh: &ShootSettings,
    s: &MultiresSettings,
) -> (ColorImage, usize) {
    use rayon::prelude::*;
    let vpls = select_vpls(views, sh);
    let list = patches(g, s);
    let irradiance: Vec<Vec3> = list
        .par_iter()
        .map(|p| {
            let x = cam.to_world_point(p.position);
            let n = cam.to_world_dir(p.normal).normalize();
            vpls.iter()
                .map(|t| pixel_light(t, x, n))
                .fold(Vec3::ZERO, |a, b| a + b)
        })
        .collect();
    let mut e = vec![Vec3::ZERO; g.len()];
    for (p, v) in list.iter().zip(&irradiance) {
        for k in pixels(g, p.level, p.x, p.y) {
            e[k] = *v;
        }
    }
    let image = ColorImage::from_fn(g, |_, _, k| {
        g.albedo[k] * std::f32::consts::FRAC_1_PI * e[k]
    });
    (image, list.len())
}
