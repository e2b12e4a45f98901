//! Light from infinitely far away: a constant radiance or a lat-long (equirectangular) map.
//!
//! Lat-long convention (both backends): a world direction d maps to φ = atan2(d_x, −d_z) and
//! θ = acos(d_y), and to the texel (⌊(φ/2π + ½) W⌋ mod W, min(⌊θ/π · H⌋, H − 1)): row 0 is
//! straight up (+Y), the centre column looks along −Z. Lookups are nearest-texel, so that the
//! CPU reference and the GPU read the same texel.

use std::path::Path;

use glam::Vec3;

use crate::error::{Error, Result};
use crate::image::exr::read_exr;

/// A lat-long map: `width × height` linear RGB texels, row 0 at the top (+Y).
#[derive(Clone, Debug, PartialEq)]
pub struct LatLong {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<Vec3>,
}

impl LatLong {
    /// Read an EXR with `R`, `G`, `B` channels.
    pub fn load(path: &Path) -> Result<LatLong> {
        let img = read_exr(path)?;
        let err = |message: &str| Error::Image {
            path: path.to_path_buf(),
            message: message.to_string(),
        };
        let (r, g, b) = match (
            img.f32_channel("R"),
            img.f32_channel("G"),
            img.f32_channel("B"),
        ) {
            (Some(r), Some(g), Some(b)) => (r, g, b),
            _ => return Err(err("a lat-long environment needs R, G and B channels")),
        };
        if img.width < 2 || img.height < 1 {
            return Err(err("a lat-long environment must be at least 2×1 texels"));
        }
        let texels: Vec<Vec3> = (0..r.len()).map(|i| Vec3::new(r[i], g[i], b[i])).collect();
        if texels
            .iter()
            .any(|t| !t.is_finite() || t.min_element() < 0.0)
        {
            return Err(err("radiance must be finite and non-negative"));
        }
        Ok(LatLong {
            width: img.width,
            height: img.height,
            texels,
        })
    }

    /// The texel index a direction falls in (see the module docs).
    #[inline]
    pub fn texel_index(&self, d: Vec3) -> usize {
        let phi = d.x.atan2(-d.z);
        let theta = d.y.clamp(-1.0, 1.0).acos();
        let u = phi * (0.5 / std::f32::consts::PI) + 0.5;
        let v = theta * std::f32::consts::FRAC_1_PI;
        let x = ((u * self.width as f32).floor() as i64).rem_euclid(self.width as i64) as usize;
        let y = ((v * self.height as f32).floor() as usize).min(self.height as usize - 1);
        y * self.width as usize + x
    }

    #[inline]
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        self.texels[self.texel_index(d)]
    }
}

/// Light arriving from infinitely far away.
#[derive(Clone, Debug, PartialEq)]
pub enum Environment {
    /// The same radiance (W/(m² sr)) from every direction.
    Constant { radiance: Vec3 },
    /// A lat-long map of radiance.
    LatLong(LatLong),
}

impl Environment {
    /// Radiance arriving from world direction `d` (unit).
    #[inline]
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        match self {
            Environment::Constant { radiance } => *radiance,
            Environment::LatLong(map) => map.radiance(d),
        }
    }
}
