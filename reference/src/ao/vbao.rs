//! Visibility-bitmask AO (Therrien, Levesque and Gilet, "Screen Space Indirect Lighting with
//! Visibility Bitmask", The Visual Computer 2023; arXiv 2301.11376).
//!
//! GTAO ([`crate::ao::gtao`]) keeps one horizon per side of a slice: everything below it is
//! taken as occluded, as if the depth buffer were a height field of infinite depth. The
//! visibility bitmask instead treats each depth sample as a slab of constant thickness t: the
//! stored surface D and the point behind it, D − t v (v the pixel's view vector), span an
//! interval of the slice's angles, and only that interval is occluded; light passes behind a
//! thin object. The slice's hemisphere (the angles h = γ − π/2 … γ + π/2 from v around the
//! projected normal, [`crate::ao::slice`]) is cut into 32 sectors of equal angle, sector k
//! covering x ∈ [k/32, (k + 1)/32) of x = (h − γ + π/2)/π, and a 32-bit mask marks the ones a
//! sample occludes.
//!
//! A sample on side 0 at elevation α above the tangent line lies at h = γ + π/2 − α (x = 1 −
//! α/π), on side 1 at h = γ − π/2 + α (x = α/π); its front (D) and back (D − t v) elevations,
//! sin α = n·D/(|D| |n_p|) as in GTAO, bound an interval [x_lo, x_hi], clamped to [0, 1], and
//! it occludes the sectors whose centre (k + ½)/32 lies in that interval (the paper's `round`
//! rule: a sector half covered counts; with `ceil`, a sample grazing the tangent line would
//! mark the first sector, and an open plane would not come out as 1).
//!
//! The sectors are counted with their cosine-weighted measure in the slice, the measure GTAO
//! integrates (W of [`crate::ao::slice::Slice::measure`]): sector k weighs |n_p| (W(h_{k+1}) −
//! W(h_k)), and, as in ssgi's GTAO, the slices' open sectors are divided by the same slices'
//! whole hemispheres,
//!
//!   A = Σ_slices Σ_{k open} |n_p| (W(h_{k+1}) − W(h_k)) / Σ_slices |n_p| (cos γ + γ sin γ),
//!
//! so that an open surface gives exactly 1 and, with t → ∞, a slice's open sectors are GTAO's
//! arc from horizon to horizon (up to the sectors' quantisation). The paper counts sectors
//! uniformly (1 − bits/32 per slice, noting that the cosine is left out); Blender's EEVEE
//! weighs each by the cosine of its centre's angle from n_p without the slice's |sin h| and
//! |n_p|. Here the weight is the exact integral of the same cos θ dω the physical truth
//! integrates, so that the matched truth is the physical one (cosine, occluders within R).
//! Only samples within R count, as in GTAO (the paper has no radius but the screen search).

use std::f32::consts::{FRAC_PI_2, PI};

use crate::ao::blur::{BLUR_KEYS, BlurSettings, blur};
use crate::ao::slice::{March, Slice, slice_directions};
use crate::ao::{AoImage, Projection};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Sectors per slice: the bits of a u32.
pub const SECTORS: u32 = 32;

/// Settings of VB-AO (table `[vbao]`; the keys are [`VbaoSettings::KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct VbaoSettings {
    /// Radius R, metres (default 0.5, as GTAO's).
    pub radius: f32,
    /// Slices per pixel (default 2, as GTAO's).
    pub slices: u32,
    /// Steps per side of a slice (default 8, as GTAO's).
    pub steps: u32,
    /// Thickness t of every depth sample, metres (default 0.25; to be tuned against the truth,
    /// issue 16's `ssgi tune`).
    pub thickness: f32,
    /// Apply the geometry-aware 4×4 blur (default true).
    pub blur: bool,
    #[serde(flatten)]
    pub blur_settings: BlurSettings,
}

impl Settings for VbaoSettings {
    const TABLE: &'static str = "vbao";
    const KEYS: &'static [&'static [Key]] = &[
        &[
            Key::new("radius", "m", Range::Positive, "radius R"),
            Key::new(
                "slices",
                "",
                Range::Count { min: 1, max: 64 },
                "slices per pixel",
            ),
            Key::new(
                "steps",
                "",
                Range::Count { min: 1, max: 64 },
                "steps per side of a slice",
            ),
            Key::new(
                "thickness",
                "m",
                Range::Positive,
                "thickness of every depth sample (the slab that occludes)",
            ),
            Key::new("blur", "", Range::Flag, "apply the geometry-aware 4×4 blur"),
        ],
        &BLUR_KEYS,
    ];
}

impl Default for VbaoSettings {
    fn default() -> Self {
        VbaoSettings {
            radius: 0.5,
            slices: 2,
            steps: 8,
            thickness: 0.25,
            blur: true,
            blur_settings: BlurSettings::default(),
        }
    }
}

/// The sectors whose centre (k + ½)/32 lies in [lo, hi] (clamped to [0, 1]), as a mask.
#[inline]
pub fn sectors(lo: f32, hi: f32) -> u32 {
    let n = SECTORS as f32;
    let (lo, hi) = (lo.clamp(0.0, 1.0), hi.clamp(0.0, 1.0));
    // First and last k with lo ≤ (k + ½)/32 ≤ hi.
    let first = (lo * n - 0.5).ceil().max(0.0) as u32;
    let last = (hi * n - 0.5).floor();
    if last < first as f32 {
        return 0;
    }
    let count = last as u32 - first + 1;
    let ones = if count >= SECTORS {
        u32::MAX
    } else {
        (1u32 << count) - 1
    };
    ones << first
}

/// The mask one sample sets: its front elevation sine `front` and back elevation sine `back`
/// on `side` (see the module docs).
#[inline]
pub fn sample_sectors(side: usize, front: f32, back: f32) -> u32 {
    let (a, b) = (front.asin() / PI, back.asin() / PI);
    let (lo, hi) = (a.min(b), a.max(b));
    if side == 0 {
        sectors(1.0 - hi, 1.0 - lo)
    } else {
        sectors(lo, hi)
    }
}

/// The open sectors' cosine-weighted measure in `slice`, over |n_p| (Σ_{k open} W(h_{k+1}) −
/// W(h_k), h_k = γ − π/2 + π k/32).
#[inline]
pub fn open_measure(slice: &Slice, mask: u32, sin_g: f32) -> f32 {
    let h = |k: u32| slice.gamma - FRAC_PI_2 + PI * (k as f32 / SECTORS as f32);
    let mut sum = 0.0f32;
    let mut below = slice.measure(h(0), sin_g);
    for k in 0..SECTORS {
        let above = slice.measure(h(k + 1), sin_g);
        if mask & (1 << k) == 0 {
            sum += above - below;
        }
        below = above;
    }
    sum
}

/// VB-AO before the blur (not clamped).
pub fn vbao_raw(g: &GBuffer, cam: &CameraMatrices, s: &VbaoSettings) -> AoImage {
    let proj = Projection::new(cam);
    let dirs = slice_directions(s.slices);
    AoImage::from_fn(g, |i, j, k| {
        let m = March::new(g, &proj, s.radius, s.steps, (i, j, k));
        let back = m.v * s.thickness;
        let (mut visibility, mut open) = (0.0f32, 0.0f32);
        let slices = s.slices as usize;
        for &dir in &dirs[m.tile * slices..(m.tile + 1) * slices] {
            let Some(slice) = Slice::new(m.v, m.n, dir) else {
                continue;
            };
            // Each sample occludes the sectors between its front and back surfaces.
            let mut mask = 0u32;
            m.for_each_sample(g, &proj, slice.screen, |side, dv, r2| {
                let front = slice.elevation(m.n, dv, r2);
                let db = dv - back;
                let behind = slice.elevation(m.n, db, db.length_squared());
                mask |= sample_sectors(side, front, behind);
            });
            let sin_g = slice.gamma.sin();
            visibility += slice.len * open_measure(&slice, mask, sin_g);
            open += slice.open(sin_g);
        }
        if open > 0.0 { visibility / open } else { 1.0 }
    })
}

/// VB-AO, blurred (and clamped) when the settings ask for it, clamped to [0, 1] otherwise.
pub fn vbao(g: &GBuffer, cam: &CameraMatrices, s: &VbaoSettings) -> crate::Result<AoImage> {
    s.validate()?;
    let mut raw = vbao_raw(g, cam, s);
    Ok(if s.blur {
        blur(g, &raw, &s.blur_settings)
    } else {
        for v in &mut raw.value {
            *v = v.clamp(0.0, 1.0);
        }
        raw
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sectors_are_those_whose_centre_is_covered() {
        assert_eq!(sectors(0.0, 1.0), u32::MAX);
        assert_eq!(sectors(0.0, 0.0), 0);
        assert_eq!(sectors(1.0, 1.0), 0);
        // Sector 0's centre is 1/64: covered from 0 to 1/32, not by [0, 1/100].
        assert_eq!(sectors(0.0, 1.0 / 32.0), 1);
        assert_eq!(sectors(0.0, 0.01), 0);
        // [0.5, 0.75] holds the centres of sectors 16..=23.
        assert_eq!(sectors(0.5, 0.75), 0xff << 16);
        // Clamped to the hemisphere.
        assert_eq!(sectors(-1.0, 0.02), 1);
        assert_eq!(sectors(0.98, 3.0), 1 << 31);
    }

    /// The measure of all 32 sectors is the open slice's (cos γ + γ sin γ), for any γ; a
    /// sample on the tangent line (front and back at or below it) occludes nothing.
    #[test]
    fn the_sectors_measure_the_whole_slice() {
        for gamma in [-1.2f32, -0.4, 0.0, 0.3, 1.1] {
            let slice = Slice {
                screen: glam::Vec2::X,
                len: 1.0,
                cos_n: gamma.cos(),
                gamma,
            };
            let sin_g = gamma.sin();
            let all = open_measure(&slice, 0, sin_g);
            let open = slice.open(sin_g);
            assert!((all - open).abs() < 1e-5 * open, "γ {gamma}: {all} vs {open}");
            assert_eq!(open_measure(&slice, u32::MAX, sin_g), 0.0);
        }
        assert_eq!(sample_sectors(0, 0.0, -0.3), 0);
        assert_eq!(sample_sectors(1, 0.0, -0.3), 0);
        // A sample straight above the tangent's end (α = π/2) covers half the slice at most.
        assert_eq!(sample_sectors(1, 1.0, 0.0), 0xffff);
        assert_eq!(sample_sectors(0, 1.0, 0.0), 0xffff << 16);
    }
}
