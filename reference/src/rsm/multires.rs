//! Multi-resolution splatting of VPLs (Nichols and Wyman, "Multiresolution Splatting for
//! Indirect Illumination", I3D 2009).
//!
//! Indirect light is smooth except where the geometry is not, so the screen is shaded at
//! several resolutions. A min-max pyramid of the G-buffer ([`Pyramid`]) holds, for every
//! level ℓ texel (2^ℓ × 2^ℓ pixels), the covered pixels' minimum and maximum linear depth,
//! the component-wise minimum and maximum of their view-space normals (a box around the
//! normals: the normal-variation measure), whether every pixel in the image is covered, and
//! the sums of their positions and normals. Each level is built from the four texels below
//! it — min of mins, max of maxes, sums of sums, in the order (0,0), (1,0), (0,1), (1,1) — so
//! the GPU twin builds the same bits.
//!
//! A texel may be shaded as one patch (it is *uniform*) when every pixel is covered and, above
//! level 0,
//!
//!   z_max − z_min ≤ τ_z · z_min   and   ‖n_max − n_min‖² ≤ 2 (1 − τ_n).
//!
//! The second bound keeps any two normals n_a, n_b of the patch within the angle arccos τ_n:
//! their chord ‖n_a − n_b‖² = 2 − 2 n_a·n_b is at most the box's squared diagonal. Both tests
//! only get easier towards finer levels (a child's ranges lie inside its parent's and its
//! z_min is no smaller), so uniformity is monotone and
//!
//!   patch(ℓ, x, y)  ⇔  uniform(ℓ, x, y)  and  (ℓ = L  or  not uniform(ℓ + 1, ⌊x/2⌋, ⌊y/2⌋)),
//!
//! which is the paper's coarsest-first refinement (a splat that fails a test is split into
//! four sub-splats one level finer) decided per texel with no list to walk. The refinement
//! depends only on the G-buffer, so every VPL is splatted into every patch: each patch is
//! shaded once per VPL at its mean position and normal, E_patch = Σ_v E_v(x̄, n̄) — no
//! clamping, every VPL reaches the whole screen. The levels are then merged: each pixel
//! interpolates bilinearly between the patches of its own patch's level around it (only
//! those that are patches and whose mean depth and normal agree with the pixel's, so light
//! bleeds neither across a refined edge nor across a discontinuity between sibling patches;
//! see [`merge_bilinear`]), or with `bilinear = false` takes its own patch's irradiance (the
//! nearest-neighbour merge the course notes show), and L = ρ(pixel)/π · E.
//!
//! With L = 0 every patch is a pixel and the result is the full-resolution splat of the same
//! VPLs, [`crate::rsm::shoot::shoot`] without cut-off.

use glam::Vec3;

use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::image::ColorImage;
use crate::rsm::occlusion::{Occlusion, counts};
use crate::rsm::shoot::{ShootSettings, select_vpls};
use crate::rsm::{RsmTexel, RsmView, pixel_light};
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Settings of multi-resolution splatting (table `[rsm]`; the keys are
/// [`MultiresSettings::KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MultiresSettings {
    /// Coarsest level L: patches of up to 2^L × 2^L pixels (default 4: 16 × 16).
    pub levels: u32,
    /// τ_z: largest depth range of a patch, as a fraction of its nearest depth (default 0.05).
    pub depth_threshold: f32,
    /// τ_n: smallest cosine between two normals of one patch, kept by the normal box's
    /// diagonal (default 0.9, about 26°).
    pub normal_threshold: f32,
    /// Merge by bilinear interpolation between the patches of a pixel's level (default), or
    /// take the pixel's own patch (nearest neighbour).
    pub bilinear: bool,
}

impl Default for MultiresSettings {
    fn default() -> Self {
        MultiresSettings {
            levels: 4,
            depth_threshold: 0.05,
            normal_threshold: 0.9,
            bilinear: true,
        }
    }
}

impl Settings for MultiresSettings {
    const TABLE: &'static str = "rsm";
    const KEYS: &'static [&'static [Key]] = &[&[
        Key::new(
            "levels",
            "",
            Range::Count { min: 0, max: 10 },
            "coarsest level L: patches of up to 2^L × 2^L pixels",
        ),
        Key::new(
            "depth_threshold",
            "",
            Range::Positive,
            "τ_z: largest depth range of a patch, a fraction of its nearest depth",
        ),
        Key::new(
            "normal_threshold",
            "",
            Range::Cosine,
            "τ_n: smallest cosine between two normals of one patch",
        ),
        Key::new(
            "bilinear",
            "",
            Range::Flag,
            "merge bilinearly between the patches of a level (false: nearest)",
        ),
    ]];
}

/// One texel of the pyramid (see the module docs). Pixels outside the image are absent:
/// they count neither as covered nor as uncovered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    pub z_min: f32,
    pub z_max: f32,
    pub n_min: Vec3,
    pub n_max: Vec3,
    /// Every present pixel covered.
    pub all_covered: bool,
    /// Covered pixels.
    pub count: u32,
    pub position_sum: Vec3,
    pub normal_sum: Vec3,
}

impl Node {
    /// The identity of [`Node::merge`]: no pixel.
    pub const EMPTY: Node = Node {
        z_min: f32::MAX,
        z_max: 0.0,
        n_min: Vec3::splat(f32::MAX),
        n_max: Vec3::splat(-f32::MAX),
        all_covered: true,
        count: 0,
        position_sum: Vec3::ZERO,
        normal_sum: Vec3::ZERO,
    };

    /// Level 0: one pixel.
    fn pixel(g: &GBuffer, k: usize) -> Node {
        if !g.covered(k) {
            return Node {
                all_covered: false,
                ..Node::EMPTY
            };
        }
        Node {
            z_min: g.depth[k],
            z_max: g.depth[k],
            n_min: g.normal[k],
            n_max: g.normal[k],
            all_covered: true,
            count: 1,
            position_sum: g.position[k],
            normal_sum: g.normal[k],
        }
    }

    fn merge(self, o: Node) -> Node {
        Node {
            z_min: self.z_min.min(o.z_min),
            z_max: self.z_max.max(o.z_max),
            n_min: self.n_min.min(o.n_min),
            n_max: self.n_max.max(o.n_max),
            all_covered: self.all_covered && o.all_covered,
            count: self.count + o.count,
            position_sum: self.position_sum + o.position_sum,
            normal_sum: self.normal_sum + o.normal_sum,
        }
    }

    /// Whether the texel may be shaded as one patch at `level`.
    pub fn is_uniform(&self, level: u32, s: &MultiresSettings) -> bool {
        if !self.all_covered || self.count == 0 {
            return false;
        }
        if level == 0 {
            return true;
        }
        let d = self.n_max - self.n_min;
        self.z_max - self.z_min <= s.depth_threshold * self.z_min
            && d.x * d.x + d.y * d.y + d.z * d.z <= 2.0 * (1.0 - s.normal_threshold)
    }

    /// Whether the texel's mean depth and normal agree with a pixel's depth z and normal n
    /// by the refinement's thresholds (see [`merge_bilinear`]).
    pub fn agrees(&self, z: f32, n: Vec3, s: &MultiresSettings) -> bool {
        let c = self.count as f32;
        (-self.position_sum.z - c * z).abs() <= s.depth_threshold * z * c
            && self.normal_sum.dot(n) >= s.normal_threshold * self.normal_sum.length()
    }

    /// Mean view-space position and normal of the covered pixels.
    pub fn mean(&self) -> (Vec3, Vec3) {
        (
            self.position_sum / self.count as f32,
            self.normal_sum.normalize_or_zero(),
        )
    }
}

/// The min-max pyramid: level ℓ is ⌈W/2^ℓ⌉ × ⌈H/2^ℓ⌉ texels, rows from the top.
pub struct Pyramid {
    pub levels: Vec<(u32, u32, Vec<Node>)>,
}

impl Pyramid {
    /// Levels 0..=`top`.
    pub fn build(g: &GBuffer, top: u32) -> Pyramid {
        use rayon::prelude::*;
        let base: Vec<Node> = (0..g.len())
            .into_par_iter()
            .map(|k| Node::pixel(g, k))
            .collect();
        let mut levels = vec![(g.width, g.height, base)];
        for _ in 0..top {
            let (w, h, below) = levels.last().expect("level 0 exists");
            let (w, h) = (*w, *h);
            let (nw, nh) = (w.div_ceil(2), h.div_ceil(2));
            let nodes: Vec<Node> = (0..(nw * nh) as usize)
                .into_par_iter()
                .map(|i| {
                    let (x, y) = (i as u32 % nw, i as u32 / nw);
                    let mut n = Node::EMPTY;
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let (cx, cy) = (2 * x + dx, 2 * y + dy);
                        if cx < w && cy < h {
                            n = n.merge(below[(cy * w + cx) as usize]);
                        }
                    }
                    n
                })
                .collect();
            levels.push((nw, nh, nodes));
        }
        Pyramid { levels }
    }

    pub fn node(&self, level: u32, x: u32, y: u32) -> &Node {
        let (w, _, nodes) = &self.levels[level as usize];
        &nodes[(y * w + x) as usize]
    }

    pub fn top(&self) -> u32 {
        self.levels.len() as u32 - 1
    }

    /// Whether texel (level, x, y) is a patch (see the module docs).
    pub fn is_patch(&self, level: u32, x: u32, y: u32, s: &MultiresSettings) -> bool {
        self.node(level, x, y).is_uniform(level, s)
            && (level == self.top() || !self.node(level + 1, x / 2, y / 2).is_uniform(level + 1, s))
    }

    /// The level of the patch over pixel (i, j), `None` where the pixel is not covered:
    /// the highest level whose texel above it is uniform.
    pub fn patch_level(&self, i: u32, j: u32, s: &MultiresSettings) -> Option<u32> {
        if !self.node(0, i, j).is_uniform(0, s) {
            return None;
        }
        let mut level = 0;
        while level < self.top()
            && self
                .node(level + 1, i >> (level + 1), j >> (level + 1))
                .is_uniform(level + 1, s)
        {
            level += 1;
        }
        Some(level)
    }
}

/// A patch: level, texel coordinates, mean view-space position and normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    pub level: u32,
    pub x: u32,
    pub y: u32,
    pub position: Vec3,
    pub normal: Vec3,
}

/// The patches tiling the covered screen, coarsest level first, rows from the top.
pub fn patches(g: &GBuffer, s: &MultiresSettings) -> Vec<Patch> {
    patches_of(&Pyramid::build(g, s.levels), s)
}

fn patches_of(pyramid: &Pyramid, s: &MultiresSettings) -> Vec<Patch> {
    let mut out = Vec::new();
    for level in (0..=pyramid.top()).rev() {
        let (w, h, _) = &pyramid.levels[level as usize];
        for y in 0..*h {
            for x in 0..*w {
                if pyramid.is_patch(level, x, y, s) {
                    let (position, normal) = pyramid.node(level, x, y).mean();
                    out.push(Patch {
                        level,
                        x,
                        y,
                        position,
                        normal,
                    });
                }
            }
        }
    }
    out
}

/// E_patch = Σ_v E_v(x̄, n̄) over the VPLs in index order, x̄ and n̄ taken to world space;
/// with `occlusion`, the VPLs it finds blocked from x̄ left out.
pub fn patch_irradiance(
    cam: &CameraMatrices,
    vpls: &[RsmTexel],
    position: Vec3,
    normal: Vec3,
    occlusion: Option<&Occlusion>,
) -> Vec3 {
    let x = cam.to_world_point(position);
    let n = cam.to_world_dir(normal).normalize();
    let mut e = Vec3::ZERO;
    for t in vpls {
        let light = pixel_light(t, x, n);
        if counts(occlusion, light, x, t.position) {
            e += light;
        }
    }
    e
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
    multires_occluded(g, cam, views, sh, s, 0)
}

/// [`multires`] with the occlusion test of `occlusion_steps` steps between each patch's mean
/// point and each VPL ([`crate::rsm::occlusion`]; 0: none).
pub fn multires_occluded(
    g: &GBuffer,
    cam: &CameraMatrices,
    views: &[RsmView],
    sh: &ShootSettings,
    s: &MultiresSettings,
    occlusion_steps: u32,
) -> (ColorImage, usize) {
    use rayon::prelude::*;
    let vpls = select_vpls(views, sh);
    let occlusion = Occlusion::new(g, cam, occlusion_steps);
    let pyramid = Pyramid::build(g, s.levels);
    let list = patches_of(&pyramid, s);
    let irradiance: Vec<Vec3> = list
        .par_iter()
        .map(|p| patch_irradiance(cam, &vpls, p.position, p.normal, occlusion.as_ref()))
        .collect();
    // Each level's shaded texels, then every pixel reads the level of its patch.
    let mut shaded: Vec<Vec<Vec3>> = pyramid
        .levels
        .iter()
        .map(|(w, h, _)| vec![Vec3::ZERO; (w * h) as usize])
        .collect();
    for (p, e) in list.iter().zip(&irradiance) {
        let w = pyramid.levels[p.level as usize].0;
        shaded[p.level as usize][(p.y * w + p.x) as usize] = *e;
    }
    let image = ColorImage::from_fn(g, |i, j, k| {
        let level = pyramid
            .patch_level(i, j, s)
            .expect("from_fn visits covered pixels");
        let w = pyramid.levels[level as usize].0;
        let at = |x: u32, y: u32| shaded[level as usize][(y * w + x) as usize];
        let e = if s.bilinear {
            merge_bilinear(&pyramid, level, (i, j), (g.depth[k], g.normal[k]), s, at)
        } else {
            at(i >> level, j >> level)
        };
        g.albedo[k] * std::f32::consts::FRAC_1_PI * e
    });
    (image, list.len())
}

/// The merge's upsampling at pixel (i, j) whose patch is at `level`, depth z and normal n:
/// bilinear between the four level texels around the pixel centre, over those that are
/// patches at that level and agree with the pixel's geometry, weights renormalised — so light
/// is interpolated neither across a refined edge nor across a depth or normal discontinuity
/// between two sibling patches (a bilateral upsampling),
///
///   E = Σ_t w_t a_t E_t / Σ_t w_t a_t,  w_t = (1 − |u − u_t|)(1 − |v − v_t|),
///
/// with (u, v) = ((i + ½)/2^ℓ − ½, (j + ½)/2^ℓ − ½) the pixel centre in texel units and a_t
/// whether patch t could have been one patch with the pixel, by the refinement's own tests
/// on its mean depth z̄_t and mean normal n̄_t:
///
///   a_t ⇔ |z̄_t − z| ≤ τ_z · z  and  n̄_t · n ≥ τ_n,
///
/// written without divisions, |Σ_t z − c_t z| ≤ τ_z z c_t and (Σ_t n)·n ≥ τ_n |Σ_t n| (c_t the
/// texel's pixel count), so that the GPU twin decides alike. The pixel's own texel always
/// counts (its weight is at least ¼); at level 0 it is the only one (nearest).
pub fn merge_bilinear(
    pyramid: &Pyramid,
    level: u32,
    (i, j): (u32, u32),
    (depth, normal): (f32, Vec3),
    s: &MultiresSettings,
    at: impl Fn(u32, u32) -> Vec3,
) -> Vec3 {
    let (w, h, _) = &pyramid.levels[level as usize];
    let side = (1u32 << level) as f32;
    let u = (i as f32 + 0.5) / side - 0.5;
    let v = (j as f32 + 0.5) / side - 0.5;
    let (x0, y0) = (u.floor(), v.floor());
    let (fx, fy) = (u - x0, v - y0);
    let own = (i >> level, j >> level);
    let (mut sum, mut weight) = (Vec3::ZERO, 0.0f32);
    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
        let (x, y) = (x0 + dx as f32, y0 + dy as f32);
        if x < 0.0 || y < 0.0 || x >= *w as f32 || y >= *h as f32 {
            continue;
        }
        let (x, y) = (x as u32, y as u32);
        if !pyramid.is_patch(level, x, y, s) {
            continue;
        }
        if (x, y) != own && !pyramid.node(level, x, y).agrees(depth, normal, s) {
            continue;
        }
        let wt = (if dx == 0 { 1.0 - fx } else { fx }) * (if dy == 0 { 1.0 - fy } else { fy });
        sum += at(x, y) * wt;
        weight += wt;
    }
    sum / weight
}
