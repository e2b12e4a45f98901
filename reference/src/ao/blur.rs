//! The geometry-aware 4×4 blur of screen-space AO (Mittring 2007's post-process; also the
//! cross-bilateral filter HBAO uses, in its simplest box form).
//!
//! Every AO pass varies its pattern over a 4×4 tile of 16 patterns ([`super::tile_index`]), so
//! a 4×4 window — offsets −2..=1 in x and y — contains each pattern exactly once and turns the
//! banding-free noise back into a smooth value:
//!
//!   Â(p) = Σ_q w(p, q) A(q) / Σ_q w(p, q),  w = 1 if |z_q − z_p| ≤ τ_z · z_p and n_p·n_q ≥ τ_n,
//!
//! else 0 (the centre always counts), so the average never crosses a depth or normal
//! discontinuity. The result is clamped to [0, 1].

use crate::ao::AoImage;
use crate::gbuffer::GBuffer;
use crate::params::BlurParams;
use crate::settings::{Key, Range};
use serde::{Deserialize, Serialize};

/// Settings of the geometry-aware blur, flattened into each AO pass's table as
/// `blur_depth` and `blur_normal` ([`BLUR_KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BlurSettings {
    /// Largest relative depth difference |Δz| / z of a neighbour that is averaged (default 0.05).
    #[serde(rename = "blur_depth")]
    pub depth_threshold: f32,
    /// Smallest cosine between normals of a neighbour that is averaged (default 0.8).
    #[serde(rename = "blur_normal")]
    pub normal_threshold: f32,
}

/// The blur's keys, listed after each pass's own.
pub const BLUR_KEYS: [Key; 2] = [
    Key::new(
        "blur_depth",
        "",
        Range::Positive,
        "largest relative depth difference |Δz|/z the blur averages across",
    )
    .tuned(0.01, 0.3),
    Key::new(
        "blur_normal",
        "",
        Range::Cosine,
        "smallest cosine between normals the blur averages across",
    )
    .tuned(0.5, 0.99),
];

impl Default for BlurSettings {
    fn default() -> Self {
        BlurSettings {
            depth_threshold: 0.05,
            normal_threshold: 0.8,
        }
    }
}

impl BlurSettings {
    pub fn params(&self, g: &GBuffer) -> BlurParams {
        BlurParams {
            depth_threshold: self.depth_threshold,
            normal_threshold: self.normal_threshold,
            width: g.width,
            height: g.height,
        }
    }
}

/// Call `f(q)` for every pixel q of the 4×4 window of pixel (i, j) = k that the blur averages.
#[inline]
pub(crate) fn for_each_similar(
    g: &GBuffer,
    s: &BlurSettings,
    i: u32,
    j: u32,
    k: usize,
    mut f: impl FnMut(usize),
) {
    let (w, h) = (g.width as i32, g.height as i32);
    let (z, n) = (g.depth[k], g.normal[k]);
    for dy in -2..=1 {
        for dx in -2..=1 {
            let (x, y) = (i as i32 + dx, j as i32 + dy);
            if x < 0 || y < 0 || x >= w || y >= h {
                continue;
            }
            let q = (y * w + x) as usize;
            let similar = g.covered(q)
                && (g.depth[q] - z).abs() <= s.depth_threshold * z
                && g.normal[q].dot(n) >= s.normal_threshold;
            if q == k || similar {
                f(q);
            }
        }
    }
}

/// Blur `ao` over 4×4 windows, respecting the geometry of `g`.
pub fn blur(g: &GBuffer, ao: &AoImage, s: &BlurSettings) -> AoImage {
    AoImage::from_fn(g, |i, j, k| {
        let (mut sum, mut weight) = (0.0f32, 0.0f32);
        for_each_similar(g, s, i, j, k, |q| {
            sum += ao.value[q];
            weight += 1.0;
        });
        (sum / weight).clamp(0.0, 1.0)
    })
}
