//! Temporal accumulation: the stage any screen-space technique can put after itself, so that
//! its per-frame noise (the patterns turned by the frame index, [`crate::ao::frame_tile`])
//! averages out over frames.
//!
//! Per covered pixel, with the current frame's value c (AO in the first channel, or RGB) and
//! the pixel's reprojection ([`super::reprojection`]: motion m, previous depth d', previous
//! normal n'):
//!
//! 1. **Reproject.** The history is read at q = (i + ½, j + ½) + m by bilinear weights over
//!    its four nearest texel centres.
//! 2. **Reject** (disocclusion). A tap counts only where the previous G-buffer saw a surface
//!    at the depth and with the normal this point had: |d_tap − d'| ≤ τ_d d' and
//!    n_tap · n' ≥ τ_n. The surviving taps' weights are renormalised; with less than
//!    [`MIN_WEIGHT`] of weight left (or d' = 0: the point was off screen or behind the
//!    previous camera) there is no history, and the output is c with a count of 1.
//! 3. **Clip** (Salvi 2016, "An excursion in temporal supersampling", GDC): the mean μ and
//!    standard deviation σ of the current frame over the pixel's covered 3×3 neighbourhood
//!    give a box μ ± γσ per channel; the history h is moved toward μ along h − μ until it is
//!    inside the box (for one channel this is a clamp).
//! 4. **Blend**, exponentially, with a weight that starts as a running mean:
//!
//!      out = h + α (c − h),   α = max(1 / (n + 1), α_min),   n_out = n + 1,
//!
//!    n the history's frame count (bilinear-weighted over the taps). With α_min = 0 and no
//!    clip a static view's output after N frames is exactly the mean of the N frames; with
//!    α_min > 0 it becomes an exponential moving average of time constant ≈ 1/α_min frames
//!    (Karis 2014, "High-quality temporal supersampling", SIGGRAPH course; Yang, Nehab, Sander
//!    et al. 2009, "Amortized supersampling", for the 1/n start).
//!
//! Departures from the cited methods, stated: the rejection is by depth and normal (as
//! Yang et al.'s and most engines' SSAO accumulation), not by colour alone as Karis's TAA;
//! the history is read bilinearly with per-tap rejection (no Catmull-Rom filter; the signal
//! accumulated here is a technique's image, not the frame's final colour); the clip uses the
//! mean and variance box of Salvi, not the min/max box of Karis.
//!
//! The history is what the stage returns: per pixel (value, count) as four floats
//! (RGB or AO in x; count in w), with the frame's depth and normal for the next frame's
//! rejection. The GPU twin (`gpu/shaders/temporal/accumulate.wgsl`) keeps the same layout.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::gbuffer::GBuffer;
use crate::settings::{Key, Range, Settings};
use crate::temporal::reprojection::Reprojected;

/// Below this much bilinear weight of surviving taps the history is rejected.
pub const MIN_WEIGHT: f32 = 1e-3;

/// The stage's settings: the `[temporal]` table (`--set temporal.alpha=0.05`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TemporalSettings {
    /// Put the stage after the technique (default false).
    pub accumulate: bool,
    /// α_min, the smallest weight of the current frame (default 0.1; 0: a running mean).
    pub alpha: f32,
    /// Clip the history to the current neighbourhood's variance box (default true).
    pub clip: bool,
    /// γ, the box's half size in standard deviations (default 1).
    pub gamma: f32,
    /// τ_d, the relative depth difference a history tap may have (default 0.02).
    pub depth_tolerance: f32,
    /// τ_n, the least cosine between a tap's normal and the reprojected one (default 0.9).
    pub normal_threshold: f32,
}

impl Default for TemporalSettings {
    fn default() -> Self {
        TemporalSettings {
            accumulate: false,
            alpha: 0.1,
            clip: true,
            gamma: 1.0,
            depth_tolerance: 0.02,
            normal_threshold: 0.9,
        }
    }
}

impl Settings for TemporalSettings {
    const TABLE: &'static str = "temporal";
    const KEYS: &'static [&'static [Key]] = &[&[
        Key::new(
            "accumulate",
            "",
            Range::Flag,
            "put the temporal accumulation stage after the technique",
        ),
        Key::new(
            "alpha",
            "",
            Range::Fraction,
            "smallest weight of the current frame (0: a running mean)",
        ),
        Key::new(
            "clip",
            "",
            Range::Flag,
            "clip the history to the current 3×3 neighbourhood's mean ± γσ",
        ),
        Key::new("gamma", "σ", Range::Positive, "half size of the clip box"),
        Key::new(
            "depth_tolerance",
            "",
            Range::NonNegative,
            "relative depth difference a history tap may have",
        ),
        Key::new(
            "normal_threshold",
            "",
            Range::Cosine,
            "least cosine between a history tap's normal and the reprojected one",
        ),
    ]];
}

/// The accumulated image and what the next frame needs of it.
#[derive(Clone, Debug, PartialEq)]
pub struct History {
    pub width: u32,
    pub height: u32,
    /// Per pixel (value, count): RGB or AO (x), and the frames accumulated (w); zero where
    /// no surface is seen.
    pub value: Vec<Vec4>,
    /// The frame's linear depth (0: no surface) and view-space normal.
    pub depth: Vec<f32>,
    pub normal: Vec<Vec3>,
}

impl History {
    /// The accumulated values' first `channels` channels, per pixel.
    pub fn channel(&self, c: usize) -> Vec<f32> {
        self.value.iter().map(|v| v[c]).collect()
    }
}

/// The history as read at continuous position q (pixels) for a point of previous depth d' and
/// normal n': the surviving taps' (value, count), or `None`.
fn read_history(h: &History, q: Vec2, r: &Reprojected, s: &TemporalSettings) -> Option<Vec4> {
    if r.depth <= 0.0 {
        return None;
    }
    let t = q - Vec2::splat(0.5);
    let base = t.floor();
    let f = t - base;
    let (x0, y0) = (base.x as i64, base.y as i64);
    let mut sum = Vec4::ZERO;
    let mut weight = 0.0f32;
    for (dy, wy) in [(0i64, 1.0 - f.y), (1, f.y)] {
        for (dx, wx) in [(0i64, 1.0 - f.x), (1, f.x)] {
            let (x, y) = (x0 + dx, y0 + dy);
            if x < 0 || y < 0 || x >= h.width as i64 || y >= h.height as i64 {
                continue;
            }
            let k = y as usize * h.width as usize + x as usize;
            let d = h.depth[k];
            let same = d > 0.0
                && (d - r.depth).abs() <= s.depth_tolerance * r.depth
                && h.normal[k].dot(r.normal) >= s.normal_threshold;
            if same {
                let w = wx * wy;
                sum += w * h.value[k];
                weight += w;
            }
        }
    }
    (weight >= MIN_WEIGHT).then(|| sum / weight)
}

/// Mean and standard deviation of the current values over pixel (i, j)'s covered 3×3
/// neighbourhood (itself included), per channel.
fn neighbourhood(current: &[Vec3], g: &GBuffer, i: u32, j: u32) -> (Vec3, Vec3) {
    let (w, h) = (g.width as i64, g.height as i64);
    let mut sum = Vec3::ZERO;
    let mut sum2 = Vec3::ZERO;
    let mut m = 0.0f32;
    for dy in -1i64..=1 {
        for dx in -1i64..=1 {
            let (x, y) = (i as i64 + dx, j as i64 + dy);
            if x < 0 || y < 0 || x >= w || y >= h {
                continue;
            }
            let k = (y * w + x) as usize;
            if !g.covered(k) {
                continue;
            }
            let v = current[k];
            sum += v;
            sum2 += v * v;
            m += 1.0;
        }
    }
    let mean = sum / m;
    let var = (sum2 / m - mean * mean).max(Vec3::ZERO);
    (mean, Vec3::new(var.x.sqrt(), var.y.sqrt(), var.z.sqrt()))
}

/// h moved toward μ along h − μ until inside the box μ ± γσ (channels beyond `channels` are
/// ignored).
fn clip(h: Vec3, mean: Vec3, sigma: Vec3, gamma: f32, channels: usize) -> Vec3 {
    let d = h - mean;
    let mut t = 1.0f32;
    for c in 0..channels {
        let half = gamma * sigma[c];
        let dc = d[c].abs();
        if dc > half {
            // dc > half ≥ 0: the largest scale keeping channel c inside is half / dc.
            t = t.min(half / dc);
        }
    }
    mean + d * t
}

/// One frame of the stage: `current` (per pixel, AO in x or RGB; `channels` 1 or 3) of the
/// frame whose G-buffer is `g`, reprojected by `reprojection` into `history` (`None` on the
/// first frame).
pub fn accumulate(
    current: &[Vec3],
    channels: usize,
    g: &GBuffer,
    reprojection: &[Reprojected],
    history: Option<&History>,
    s: &TemporalSettings,
) -> History {
    let w = g.width as usize;
    let mut value = vec![Vec4::ZERO; g.len()];
    value.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
        for (i, out) in row.iter_mut().enumerate() {
            let k = j * w + i;
            if !g.covered(k) {
                continue;
            }
            let c = current[k];
            let r = &reprojection[k];
            let centre = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
            let Some(past) = history.and_then(|h| read_history(h, centre + r.motion, r, s)) else {
                *out = c.extend(1.0);
                continue;
            };
            let (mut h, n) = (past.truncate(), past.w);
            if s.clip {
                let (mean, sigma) = neighbourhood(current, g, i as u32, j as u32);
                h = clip(h, mean, sigma, s.gamma, channels);
            }
            let alpha = (1.0 / (n + 1.0)).max(s.alpha);
            *out = (h + alpha * (c - h)).extend(n + 1.0);
        }
    });
    History {
        width: g.width,
        height: g.height,
        value,
        depth: (0..g.len())
            .map(|k| if g.covered(k) { g.depth[k] } else { 0.0 })
            .collect(),
        normal: g.normal.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_schema_matches_the_struct() {
        let errors = crate::settings::schema_errors::<TemporalSettings>();
        assert!(errors.is_empty(), "{errors:?}");
    }

    #[test]
    fn clipping_one_channel_is_a_clamp() {
        let m = Vec3::splat(0.5);
        let s = Vec3::splat(0.1);
        assert_eq!(clip(Vec3::splat(0.9), m, s, 1.0, 1).x, 0.6);
        assert_eq!(clip(Vec3::splat(0.45), m, s, 1.0, 1).x, 0.45);
        // RGB: moved along h − μ, so the channels keep their ratio to the mean.
        let h = clip(Vec3::new(0.9, 0.5, 0.7), m, s, 1.0, 3);
        assert!((h - Vec3::new(0.6, 0.5, 0.55)).length() < 1e-6, "{h}");
    }
}
