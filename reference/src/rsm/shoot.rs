//! RSM shooting: virtual point lights (VPLs) taken from the maps and splatted over the screen
//! with deferred shading, each restricted to the screen rectangle where its contribution
//! exceeds a cut-off (Dachsbacher and Stamminger 2005, section 5; no occlusion for indirect
//! light).
//!
//! Selection: the map is cut into `stride × stride` blocks and each block gives one VPL, its
//! texel picked by `pcg4d(block, view, 0x5407)` (stratified jitter) among the block's own
//! texels and its flux multiplied by their count, so that the VPLs' sum estimates the
//! exhaustive sum without bias. Where the map's side n is not a multiple of the stride s, the
//! last row and column of blocks are narrower, b = n − s·⌊n/s⌋ texels, and hold b·s or b²
//! texels, not s²: for block (bx, by) of extent (w, h),
//!
//!   x = bx·s + pick(hash₀, w),  y = by·s + pick(hash₁, h),  Φ_vpl = w·h · Φ(x, y),
//!
//! with [`pick`] a uniform index from the hash's top bits, so E[Φ_vpl] = Σ_block Φ (up to the
//! reduction's non-uniformity of w/2¹⁶). Texels that reflect nothing give no VPL.
//!
//! Cut-off: a VPL of flux Φ has intensity at most I₀ = |Φ|/π (along its normal), so the
//! irradiance it can give at distance d is at most I₀/d². It is splatted only where that
//! exceeds the fraction c of its value at the reference distance d₀ = 1 m, i.e. within
//! r = d₀/√c of the VPL (c = 1 % → 10 m, 5 % → 4.5 m, 7 % → 3.8 m; c = 0: everywhere). The
//! splat covers the screen rectangle of the cube of half-side r around the VPL (the whole
//! screen when a corner lies behind the eye), and inside the rectangle every pixel gets the
//! VPL's full E_p (see [`crate::rsm`]) — the rectangle, not the sphere, is what a splat
//! clips to, so light beyond r inside the rectangle is kept and light outside it is lost.
//!
//! The 3D bounding volume (the notes' alternative to the 2D rectangle; setting `volume`):
//! inside the rectangle, a pixel gets the VPL only where its surface point x lies within the
//! sphere, |x − p| ≤ r, as a depth-tested sphere would splat it. The light it drops is the
//! light the cut-off meant to drop, and the pairs it leaves out are the work it saves
//! ([`splat_work`]; the GPU twin skips whole tiles whose surface points' bounding box misses
//! the sphere).
//!
//! The GPU twin computes the same rectangles ([`splat_rects`], one invocation per VPL) and
//! bins them into screen tiles ([`tile_masks`]) so that a pixel visits only the VPLs whose
//! rectangle meets its tile: its work, like a rasterized splat's, is the splats' area. The
//! per-pixel sum runs over the VPLs in index order on both sides.

use glam::Vec3;

use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::hash::pcg4d;
use crate::image::ColorImage;
use crate::rsm::occlusion::{Occlusion, counts};
use crate::rsm::{RsmTexel, RsmView, pixel_light, receivers};
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Settings of VPL shooting (table `[rsm]`; the keys are [`ShootSettings::KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ShootSettings {
    /// Side of the map block one VPL stands for, texels (default 8: 1024 VPLs per 256² map).
    pub stride: u32,
    /// c: the cut-off as a fraction of the VPL's irradiance at 1 m (default 0.05; 0 = none).
    pub cutoff: f32,
    /// Splat only where the receiver lies inside the sphere of the cut-off radius (the notes'
    /// 3D bounding volume), not over the whole screen rectangle (default false).
    pub volume: bool,
}

impl Default for ShootSettings {
    fn default() -> Self {
        ShootSettings {
            stride: 8,
            cutoff: 0.05,
            volume: false,
        }
    }
}

impl Settings for ShootSettings {
    const TABLE: &'static str = "rsm";
    const KEYS: &'static [&'static [Key]] = &[&[
        Key::new(
            "stride",
            "texels",
            Range::Count { min: 1, max: 4096 },
            "side of the map block one VPL stands for",
        ),
        Key::new(
            "cutoff",
            "",
            Range::Fraction,
            "c: the cut-off, a fraction of the VPL's irradiance at 1 m (0: none)",
        ),
        Key::new(
            "volume",
            "",
            Range::Flag,
            "splat only inside the sphere of the cut-off radius, not the whole rectangle",
        ),
    ]];
}

impl ShootSettings {
    /// Whether a receiver is inside the splat volume of a VPL ([`Reach::contains`]): always
    /// without the volume test or without a cut-off, else |x − p|² ≤ r² (the same
    /// expression as the WGSL twin's), r² computed once.
    #[inline(always)]
    pub fn reach(&self) -> Reach {
        let r = self.radius();
        Reach {
            r2: (self.volume && r.is_finite()).then_some(r * r),
        }
    }

    /// r = 1 m / √c, infinite without a cut-off.
    pub fn radius(&self) -> f32 {
        if self.cutoff > 0.0 {
            1.0 / self.cutoff.sqrt()
        } else {
            f32::INFINITY
        }
    }
}

/// [`ShootSettings::reach`]: r², or `None` where every receiver is reached.
#[derive(Clone, Copy, Debug)]
pub struct Reach {
    r2: Option<f32>,
}

impl Reach {
    #[inline(always)]
    pub fn contains(&self, p: Vec3, x: Vec3) -> bool {
        self.r2.is_none_or(|r2| (x - p).length_squared() <= r2)
    }
}

/// Texels of block `b` along a side of `n` texels cut into blocks of `stride`: min(stride,
/// n − b·stride).
#[inline(always)]
pub fn block_extent(n: u32, b: u32, stride: u32) -> u32 {
    stride.min(n - b * stride)
}

/// An index in 0..n from a hash output h, by the hash's top 16 bits: ⌊(h >> 16) · n / 2¹⁶⌋.
/// Not h mod n: pcg4d's low bits are not uniform (its lowest is odd 55 % of the time over
/// the blocks of 256 maps), which made every block favour odd offsets. The top bits are; the
/// reduction is uniform up to n/2¹⁶ (1.2e-4 for n = 8). Integer-only, as in the WGSL twin.
#[inline(always)]
pub fn pick(h: u32, n: u32) -> u32 {
    ((h >> 16) * n) >> 16
}

/// One VPL per block of every view (see the module docs).
pub fn select_vpls(views: &[RsmView], s: &ShootSettings) -> Vec<RsmTexel> {
    let mut out = Vec::new();
    for (v, view) in views.iter().enumerate() {
        let n = view.view.width;
        let blocks = n.div_ceil(s.stride);
        for by in 0..blocks {
            for bx in 0..blocks {
                let h = pcg4d([bx, by, v as u32, 0x5407]);
                // The block's own extent: s, or what is left of the side in the last one.
                let (w, hgt) = (block_extent(n, bx, s.stride), block_extent(n, by, s.stride));
                let x = bx * s.stride + pick(h[0], w);
                let y = by * s.stride + pick(h[1], hgt);
                let t = view.texels[(y * n + x) as usize];
                if t.flux == Vec3::ZERO {
                    continue;
                }
                out.push(RsmTexel {
                    flux: t.flux * (w * hgt) as f32,
                    ..t
                });
            }
        }
    }
    out
}

/// Each VPL's splat rectangle [x0, y0, x1, y1] in pixels, inclusive (x0 > x1: empty).
pub fn splat_rects(vpls: &[RsmTexel], cam: &CameraMatrices, s: &ShootSettings) -> Vec<[u32; 4]> {
    let (w, h) = (cam.width, cam.height);
    let full = [0, 0, w - 1, h - 1];
    let r = s.radius();
    vpls.iter()
        .map(|t| {
            if !r.is_finite() {
                return full;
            }
            let (mut lo, mut hi) = (
                glam::Vec2::splat(f32::INFINITY),
                glam::Vec2::splat(-f32::INFINITY),
            );
            for k in 0..8 {
                let corner = t.position
                    + Vec3::new(
                        if k & 1 == 0 { -r } else { r },
                        if k & 2 == 0 { -r } else { r },
                        if k & 4 == 0 { -r } else { r },
                    );
                let c = cam.to_clip(corner);
                if c.w <= 1e-6 {
                    return full;
                }
                let p = glam::Vec2::new(
                    (c.x / c.w * 0.5 + 0.5) * w as f32,
                    (0.5 - c.y / c.w * 0.5) * h as f32,
                );
                lo = lo.min(p);
                hi = hi.max(p);
            }
            if hi.x < 0.0 || hi.y < 0.0 || lo.x >= w as f32 || lo.y >= h as f32 {
                return [1, 1, 0, 0];
            }
            let clamp = |v: f32, n: u32| (v.max(0.0).floor() as u32).min(n - 1);
            [
                clamp(lo.x, w),
                clamp(lo.y, h),
                clamp(hi.x, w),
                clamp(hi.y, h),
            ]
        })
        .collect()
}

/// Indirect radiance from the VPLs, each added where its rectangle covers the pixel (and,
/// with `volume`, where the pixel's surface lies inside its cut-off sphere). Splatted
/// row by row: a row visits only the VPLs whose rectangle spans it and adds each over its
/// columns, so the work is the splats' area; every pixel still sums its VPLs in index order.
pub fn shoot(
    g: &GBuffer,
    cam: &CameraMatrices,
    views: &[RsmView],
    s: &ShootSettings,
) -> ColorImage {
    splat::<false>(g, cam, views, s, None).0
}

/// [`shoot`] with the occlusion test of `occlusion_steps` steps between each receiver and
/// each VPL ([`crate::rsm::occlusion`]; 0: none).
pub fn shoot_occluded(
    g: &GBuffer,
    cam: &CameraMatrices,
    views: &[RsmView],
    s: &ShootSettings,
    occlusion_steps: u32,
) -> ColorImage {
    let occlusion = Occlusion::new(g, cam, occlusion_steps);
    splat::<false>(g, cam, views, s, occlusion.as_ref()).0
}

/// [`shoot`]'s image and its work: the (pixel, VPL) pairs over covered pixels that the
/// rectangles hold and, of those, the pairs inside the cut-off spheres (what the 3D volume
/// evaluates), whatever `s.volume` says.
pub fn shoot_counted(
    g: &GBuffer,
    cam: &CameraMatrices,
    views: &[RsmView],
    s: &ShootSettings,
) -> (ColorImage, SplatWork) {
    splat::<true>(g, cam, views, s, None)
}

/// Shooting, counting its work only when `COUNT` (the plain image does not pay for it). Row by
/// row: a row visits the VPLs whose rectangle spans it and adds each over the receivers of its
/// columns at once ([`receivers`]), so that every pixel sums its VPLs in index order; with
/// the occlusion test, receiver by receiver.
fn splat<const COUNT: bool>(
    g: &GBuffer,
    cam: &CameraMatrices,
    views: &[RsmView],
    s: &ShootSettings,
    occlusion: Option<&Occlusion>,
) -> (ColorImage, SplatWork) {
    let vpls = select_vpls(views, s);
    let rects = splat_rects(&vpls, cam, s);
    let with_volume = ShootSettings { volume: true, ..*s }.reach();
    let reach = s.reach();
    // The counts, summed over the rows in any order (integers: the same totals).
    use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
    let (rectangle, volume) = (AtomicU64::new(0), AtomicU64::new(0));
    let image = receivers::by_rows(g, cam, |r, e| {
        let j = r.row_index() as u32;
        let mut counted = SplatWork::default();
        for (t, rect) in vpls.iter().zip(&rects) {
            if j < rect[1] || j > rect[3] || rect[0] > rect[2] {
                continue;
            }
            let span = r.columns(rect[0], rect[2]);
            if COUNT {
                counted.rectangle += span.len() as u64;
                counted.volume += span
                    .clone()
                    .filter(|&i| with_volume.contains(t.position, r.get(i).0))
                    .count() as u64;
            }
            match (occlusion, reach.r2) {
                (None, None) => receivers::add_pixel_light(t, r, span, e),
                (None, Some(r2)) => receivers::add_pixel_light_within(t, r, span, r2, e),
                (Some(_), _) => {
                    for i in span {
                        let (x, n) = r.get(i);
                        if !reach.contains(t.position, x) {
                            continue;
                        }
                        let light = pixel_light(t, x, n);
                        if counts(occlusion, light, x, t.position) {
                            e.add(i, light);
                        }
                    }
                }
            }
        }
        if COUNT {
            rectangle.fetch_add(counted.rectangle, Relaxed);
            volume.fetch_add(counted.volume, Relaxed);
        }
    });
    let work = SplatWork {
        rectangle: rectangle.into_inner(),
        volume: volume.into_inner(),
    };
    (image, work)
}

/// Side of the GPU twin's tiles, pixels.
pub const TILE: u32 = 16;

/// Words of a tile's mask for `vpls` VPLs: one bit per VPL, ⌈vpls / 32⌉.
pub fn mask_words(vpls: usize) -> u32 {
    vpls.div_ceil(32) as u32
}

/// For every `TILE`-pixel tile (rows from the top) a bit mask of the VPLs whose rectangle
/// meets it: bit b of word w of tile t, at `t · words + w`, is VPL 32w + b; `words` is
/// [`mask_words`]. A pixel visits the set bits in ascending order, so the sum runs in index
/// order as the reference's does. A mask, unlike a list, has a size known before the
/// rectangles are (tiles × words), so the GPU fills it in place, one word per invocation,
/// with no count, scan or readback.
pub fn tile_masks(rects: &[[u32; 4]], width: u32, height: u32) -> Vec<u32> {
    let (tw, th) = (width.div_ceil(TILE), height.div_ceil(TILE));
    let words = mask_words(rects.len()) as usize;
    let mut masks = vec![0u32; (tw * th) as usize * words];
    for (v, r) in rects.iter().enumerate() {
        if r[0] > r[2] || r[1] > r[3] {
            continue;
        }
        for ty in r[1] / TILE..=r[3] / TILE {
            for tx in r[0] / TILE..=r[2] / TILE {
                masks[(ty * tw + tx) as usize * words + v / 32] |= 1 << (v % 32);
            }
        }
    }
    masks
}

/// The work of splatting: (pixel, VPL) pairs over covered pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct SplatWork {
    /// Pairs a splat over the screen rectangle evaluates.
    pub rectangle: u64,
    /// Pairs whose receiver lies inside the VPL's cut-off sphere: what a depth-tested 3D
    /// volume evaluates (equal to `rectangle` without a cut-off).
    pub volume: u64,
}

impl SplatWork {
    /// The fraction of the rectangle's pairs the volume leaves out.
    pub fn saved(&self) -> f64 {
        if self.rectangle == 0 {
            0.0
        } else {
            1.0 - self.volume as f64 / self.rectangle as f64
        }
    }
}

/// How many (pixel, VPL) pairs shooting with `s`'s cut-off evaluates over covered pixels,
/// by rectangle and by volume (whatever `s.volume` says): [`shoot_counted`]'s count.
pub fn splat_work(
    g: &GBuffer,
    cam: &CameraMatrices,
    views: &[RsmView],
    s: &ShootSettings,
) -> SplatWork {
    shoot_counted(g, cam, views, s).1
}
