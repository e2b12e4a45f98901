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

    /// The map coordinates (u, v) ∈ [0, 1]² of a direction: u = φ/2π + ½, v = θ/π.
    #[inline]
    pub fn coordinates(d: Vec3) -> (f32, f32) {
        let phi = d.x.atan2(-d.z);
        let theta = d.y.clamp(-1.0, 1.0).acos();
        let u = phi * (0.5 / std::f32::consts::PI) + 0.5;
        let v = theta * std::f32::consts::FRAC_1_PI;
        (u, v)
    }

    /// The texel index a direction falls in (see the module docs).
    #[inline]
    pub fn texel_index(&self, d: Vec3) -> usize {
        let (u, v) = Self::coordinates(d);
        let x = ((u * self.width as f32).floor() as i64).rem_euclid(self.width as i64) as usize;
        let y = ((v * self.height as f32).floor() as usize).min(self.height as usize - 1);
        y * self.width as usize + x
    }

    /// The radiance towards `d` filtered bilinearly between the four texel centres around it
    /// (the prefiltered levels' lookup): with s = uW − ½ and t = vH − ½, x₀ = ⌊s⌋, y₀ = ⌊t⌋,
    /// f = s − x₀, g = t − y₀,
    ///
    ///   L = (1 − g) [(1 − f) L(x₀, y₀) + f L(x₀+1, y₀)] + g [(1 − f) L(x₀, y₀+1) + f L(x₀+1, y₀+1)],
    ///
    /// columns wrapping around, rows clamped at the poles.
    #[inline]
    pub fn bilinear(&self, d: Vec3) -> Vec3 {
        let (u, v) = Self::coordinates(d);
        self.bilinear_at(u, v)
    }

    /// [`LatLong::bilinear`] at map coordinates (u, v) (see [`LatLong::coordinates`]).
    #[inline]
    pub fn bilinear_at(&self, u: f32, v: f32) -> Vec3 {
        // A 1×1 map (a constant sky) is its texel, to the bit.
        if self.texels.len() == 1 {
            return self.texels[0];
        }
        let (w, h) = (self.width as i64, self.height as i64);
        let (s, t) = (u * self.width as f32 - 0.5, v * self.height as f32 - 0.5);
        let (x0, y0) = (s.floor(), t.floor());
        let (f, g) = (s - x0, t - y0);
        let column = |x: i64| x.rem_euclid(w) as usize;
        let row = |y: i64| y.clamp(0, h - 1) as usize;
        let (xa, xb) = (column(x0 as i64), column(x0 as i64 + 1));
        let (ya, yb) = (row(y0 as i64), row(y0 as i64 + 1));
        let at = |x: usize, y: usize| self.texels[y * self.width as usize + x];
        let top = at(xa, ya) * (1.0 - f) + at(xb, ya) * f;
        let bottom = at(xa, yb) * (1.0 - f) + at(xb, yb) * f;
        top * (1.0 - g) + bottom * g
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
