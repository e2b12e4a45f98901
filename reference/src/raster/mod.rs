//! A CPU triangle rasterizer that follows the Vulkan rasterization rules, so that the G-buffer
//! it produces matches a GPU's pixel for pixel:
//!
//! - vertices are transformed by the shared view-projection matrix and clipped to 0 ≤ z ≤ w
//!   (plus a far guard band, see [`clip`]);
//! - screen positions are snapped to a grid of 1/256 pixel ([`SUBPIXEL_BITS`] = 8, the
//!   `subPixelPrecisionBits` of common GPUs and of lavapipe), so edge functions are exact
//!   64-bit integers;
//! - a pixel is covered when its centre (i + ½, j + ½) is inside the triangle, with the
//!   top-left rule deciding centres exactly on an edge;
//! - depth is NDC z interpolated linearly in screen space and tested with LESS against a
//!   buffer cleared to 1; equal depths keep the earlier primitive, as a GPU does when
//!   primitives are submitted in order;
//! - attributes and depth use perspective-correct barycentrics (interpolate b/w and 1/w,
//!   divide) computed from the *unsnapped* screen positions: snapping decides coverage only,
//!   as in Mesa's rasterizer, so a sub-pixel triangle's attributes are not skewed by the snap.
//!
//! Work is split into horizontal bands of [`BAND_ROWS`] rows, processed in parallel by rayon;
//! each band visits its triangles in primitive order, so the result does not depend on the
//! thread count. Both faces of every triangle are drawn (no culling).

pub mod clip;

use glam::{Vec3, Vec4};
use rayon::prelude::*;

use crate::camera::CameraMatrices;
use crate::raster::clip::{ClipVertex, clip_triangle};
use crate::scene::Mesh;

/// Fractional bits of the fixed-point screen coordinates.
pub const SUBPIXEL_BITS: u32 = 8;
const SUB: i64 = 1 << SUBPIXEL_BITS;
/// Rows per band of parallel work.
pub const BAND_ROWS: usize = 16;
/// Primitive id of a pixel that no triangle covers.
pub const NO_PRIMITIVE: u32 = u32::MAX;

/// What the rasterizer leaves in each pixel: the nearest fragment's primitive, its
/// perspective-correct barycentric coordinates in that primitive and its NDC depth.
#[derive(Clone, Debug)]
pub struct Fragments {
    pub width: u32,
    pub height: u32,
    /// Primitive id per pixel, [`NO_PRIMITIVE`] where nothing is covered.
    pub prim: Vec<u32>,
    /// Barycentric weights of the primitive's vertices 0, 1, 2 (sum to one).
    pub bary: Vec<Vec3>,
    /// NDC depth in [0, 1]; 1 where nothing is covered.
    pub depth: Vec<f32>,
}

/// One triangle after clipping and projection, ready for scan conversion.
#[derive(Clone, Copy, Debug)]
struct ScreenTri {
    /// Fixed-point screen positions (1/256 pixel), y down.
    x: [i64; 3],
    y: [i64; 3],
    /// The same positions before snapping, pixels.
    xf: [f64; 3],
    yf: [f64; 3],
    z: [f32; 3],
    inv_w: [f32; 3],
    /// Barycentrics of the original triangle at each vertex, divided by w.
    bary_w: [Vec3; 3],
    prim: u32,
    /// Pixel bounds (inclusive) clamped to the image.
    x0: i32,
    x1: i32,
    y0: i32,
    y1: i32,
}

/// Rasterize every triangle of `mesh` as seen through `cam`.
pub fn rasterize(mesh: &Mesh, cam: &CameraMatrices) -> Fragments {
    let mut out = Fragments {
        width: 0,
        height: 0,
        prim: Vec::new(),
        bary: Vec::new(),
        depth: Vec::new(),
    };
    rasterize_into(mesh, cam, &mut out);
    out
}

/// [`rasterize`] into existing buffers (no allocation when the size is unchanged).
pub fn rasterize_into(mesh: &Mesh, cam: &CameraMatrices, out: &mut Fragments) {
    rasterize_layer(mesh, cam, out, None);
}

/// Depth peeling (Everitt, "Interactive Order-Independent Transparency", NVIDIA 2001): the
/// nearest fragments behind the first layer, those whose linear depth d = w exceeds the first
/// layer's `front_depth` (linear, 0 where uncovered) by more than the fraction ε:
/// d > d_front (1 + ε) — the second layer of a two-layer G-buffer. Linear rather than NDC depth
/// because that is what the GPU twin can read on every backend (GL cannot load a depth
/// texture). Pixels without a second surface stay empty.
pub fn rasterize_behind(
    mesh: &Mesh,
    cam: &CameraMatrices,
    front_depth: &[f32],
    epsilon: f32,
) -> Fragments {
    let mut out = Fragments {
        width: 0,
        height: 0,
        prim: Vec::new(),
        bary: Vec::new(),
        depth: Vec::new(),
    };
    rasterize_layer(mesh, cam, &mut out, Some((front_depth, epsilon)));
    out
}

/// Rasterize, keeping only fragments behind `floor` (depth, ε) when given.
fn rasterize_layer(
    mesh: &Mesh,
    cam: &CameraMatrices,
    out: &mut Fragments,
    floor: Option<(&[f32], f32)>,
) {
    let (w, h) = (cam.width as usize, cam.height as usize);
    let tris = setup_all(mesh, cam);

    // Bin triangles into bands, keeping primitive order inside each band.
    let bands = h.div_ceil(BAND_ROWS);
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); bands];
    for (k, t) in tris.iter().enumerate() {
        for bin in &mut bins[t.y0 as usize / BAND_ROWS..=t.y1 as usize / BAND_ROWS] {
            bin.push(k as u32);
        }
    }

    out.width = cam.width;
    out.height = cam.height;
    // Clear: no primitive, depth 1 (the far plane).
    out.prim.clear();
    out.prim.resize(w * h, NO_PRIMITIVE);
    out.bary.resize(w * h, Vec3::ZERO);
    out.depth.clear();
    out.depth.resize(w * h, 1.0);
    out.prim
        .par_chunks_mut(w * BAND_ROWS)
        .zip(out.bary.par_chunks_mut(w * BAND_ROWS))
        .zip(out.depth.par_chunks_mut(w * BAND_ROWS))
        .zip(bins.par_iter())
        .enumerate()
        .for_each(|(band, (((prim, bary), depth), bin))| {
            let row0 = band * BAND_ROWS;
            let rows = prim.len() / w;
            // This band's slice of the floor depths (peeling), empty otherwise.
            let band_floor = floor.map(|(f, eps)| (&f[row0 * w..row0 * w + rows * w], eps));
            for &k in bin {
                scan(
                    &tris[k as usize],
                    w,
                    row0,
                    rows,
                    prim,
                    bary,
                    depth,
                    band_floor,
                );
            }
        });
}

/// Transform, clip and project all triangles, in primitive order.
fn setup_all(mesh: &Mesh, cam: &CameraMatrices) -> Vec<ScreenTri> {
    const CHUNK: usize = 4096;
    let n = mesh.triangle_count();
    let chunks: Vec<Vec<ScreenTri>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut v = Vec::with_capacity(CHUNK);
            for t in c * CHUNK..((c + 1) * CHUNK).min(n) {
                setup(mesh, cam, t, &mut v);
            }
            v
        })
        .collect();
    chunks.concat()
}

fn setup(mesh: &Mesh, cam: &CameraMatrices, t: usize, out: &mut Vec<ScreenTri>) {
    let p = mesh.triangle(t);
    let bary = [Vec3::X, Vec3::Y, Vec3::Z];
    let verts: [ClipVertex; 3] = std::array::from_fn(|k| ClipVertex {
        clip: cam.to_clip(p[k]),
        bary: bary[k],
    });
    let Some(poly) = clip_triangle(verts) else {
        return;
    };
    let (wf, hf) = (cam.width as f32, cam.height as f32);
    // Viewport transform: x_s = (x/w · ½ + ½) W, y_s = (½ − y/w · ½) H, then snap.
    let project = |c: Vec4| {
        let inv_w = 1.0 / c.w;
        let xs = (c.x * inv_w * 0.5 + 0.5) * wf;
        let ys = (0.5 - c.y * inv_w * 0.5) * hf;
        (
            (xs * SUB as f32).round() as i64,
            (ys * SUB as f32).round() as i64,
            c.z * inv_w,
            inv_w,
            xs as f64,
            ys as f64,
        )
    };
    let first = project(poly.v[0].clip);
    for k in 1..poly.len - 1 {
        let (a, b) = (project(poly.v[k].clip), project(poly.v[k + 1].clip));
        let idx = [0, k, k + 1];
        let mut x = [first.0, a.0, b.0];
        let mut y = [first.1, a.1, b.1];
        let mut z = [first.2, a.2, b.2];
        let mut inv_w = [first.3, a.3, b.3];
        let mut xf = [first.4, a.4, b.4];
        let mut yf = [first.5, a.5, b.5];
        let mut bary_w = idx.map(|i| poly.v[i].bary);
        for i in 0..3 {
            bary_w[i] *= inv_w[i];
        }
        let area = edge(x[0], y[0], x[1], y[1], x[2], y[2]);
        if area == 0 {
            continue;
        }
        if area < 0 {
            // Make the orientation positive so that "inside" is E ≥ 0 for every edge.
            x.swap(1, 2);
            y.swap(1, 2);
            z.swap(1, 2);
            inv_w.swap(1, 2);
            bary_w.swap(1, 2);
            xf.swap(1, 2);
            yf.swap(1, 2);
        }
        // Pixels whose centres can be covered: centre c = i·256 + 128 within [min, max].
        let lo = |v: i64| ((v - SUB / 2) as f64 / SUB as f64).ceil() as i64;
        let hi = |v: i64| ((v - SUB / 2) as f64 / SUB as f64).floor() as i64;
        let x0 = lo(*x.iter().min().unwrap()).max(0);
        let x1 = hi(*x.iter().max().unwrap()).min(cam.width as i64 - 1);
        let y0 = lo(*y.iter().min().unwrap()).max(0);
        let y1 = hi(*y.iter().max().unwrap()).min(cam.height as i64 - 1);
        if x0 > x1 || y0 > y1 {
            continue;
        }
        out.push(ScreenTri {
            x,
            y,
            xf,
            yf,
            z,
            inv_w,
            bary_w,
            prim: t as u32,
            x0: x0 as i32,
            x1: x1 as i32,
            y0: y0 as i32,
            y1: y1 as i32,
        });
    }
}

/// Edge function of edge a→b at point p: E = (b − a) × (p − a), positive on the inside of a
/// positively oriented triangle (y down).
#[inline]
fn edge(ax: i64, ay: i64, bx: i64, by: i64, px: i64, py: i64) -> i64 {
    (bx - ax) * (py - ay) - (by - ay) * (px - ax)
}

/// Top-left rule with y down: a top edge is horizontal with the interior below (dx > 0, dy = 0),
/// a left edge goes up (dy < 0). Centres exactly on other edges are not covered, which we
/// express as a bias of −1 on the integer edge function.
#[inline]
fn top_left_bias(ax: i64, ay: i64, bx: i64, by: i64) -> i64 {
    let (dx, dy) = (bx - ax, by - ay);
    if (dy == 0 && dx > 0) || dy < 0 { 0 } else { -1 }
}

/// Scan-convert one triangle into the rows [row0, row0 + rows) of the band buffers.
#[allow(clippy::too_many_arguments)]
fn scan(
    t: &ScreenTri,
    w: usize,
    row0: usize,
    rows: usize,
    prim: &mut [u32],
    bary: &mut [Vec3],
    depth: &mut [f32],
    floor: Option<(&[f32], f32)>,
) {
    let y_start = (t.y0 as usize).max(row0);
    let y_end = (t.y1 as usize).min(row0 + rows - 1);
    if y_start > y_end {
        return;
    }
    let (x, y) = (&t.x, &t.y);
    // Edge k is opposite vertex k: E0 = edge(v1, v2), E1 = edge(v2, v0), E2 = edge(v0, v1).
    let e = [(1, 2), (2, 0), (0, 1)];
    let bias = e.map(|(a, b)| top_left_bias(x[a], y[a], x[b], y[b]));
    // Steps of each edge function per pixel in x and in y.
    let step_x = e.map(|(a, b)| -(y[b] - y[a]) * SUB);
    let step_y = e.map(|(a, b)| (x[b] - x[a]) * SUB);
    let px0 = t.x0 as i64 * SUB + SUB / 2;
    let py0 = y_start as i64 * SUB + SUB / 2;
    let mut row_e: [i64; 3] = std::array::from_fn(|k| {
        edge(x[e[k].0], y[e[k].0], x[e[k].1], y[e[k].1], px0, py0) + bias[k]
    });
    // Screen-space barycentrics from the unsnapped positions: l_k = E_k(p) / (2 area), with
    // E_k the float edge function of the edge opposite vertex k.
    let (xf, yf) = (&t.xf, &t.yf);
    let area_f = (xf[1] - xf[0]) * (yf[2] - yf[0]) - (yf[1] - yf[0]) * (xf[2] - xf[0]);
    let inv_area = 1.0 / area_f;
    let edge_f = |a: usize, b: usize, px: f64, py: f64| {
        ((xf[b] - xf[a]) * (py - yf[a]) - (yf[b] - yf[a]) * (px - xf[a])) * inv_area
    };
    for py in y_start..=y_end {
        let mut ev = row_e;
        let base = (py - row0) * w;
        let cy = py as f64 + 0.5;
        for px in t.x0 as usize..=t.x1 as usize {
            if (ev[0] | ev[1] | ev[2]) >= 0 {
                let cx = px as f64 + 0.5;
                let l = [
                    edge_f(1, 2, cx, cy) as f32,
                    edge_f(2, 0, cx, cy) as f32,
                    edge_f(0, 1, cx, cy) as f32,
                ];
                let z = l[0] * t.z[0] + l[1] * t.z[1] + l[2] * t.z[2];
                let i = base + px;
                // Peeling: the fragment's linear depth 1 / Σ l_k / w_k against the floor's.
                let behind_floor = floor.is_none_or(|(f, eps)| {
                    let d = 1.0 / (l[0] * t.inv_w[0] + l[1] * t.inv_w[1] + l[2] * t.inv_w[2]);
                    f[i] <= 0.0 || d > f[i] * (1.0 + eps)
                });
                if z < depth[i] && (0.0..=1.0).contains(&z) && behind_floor {
                    // Perspective-correct: b = Σ l_k b_k / w_k ÷ Σ l_k / w_k.
                    let one_over_w = l[0] * t.inv_w[0] + l[1] * t.inv_w[1] + l[2] * t.inv_w[2];
                    let b =
                        (t.bary_w[0] * l[0] + t.bary_w[1] * l[1] + t.bary_w[2] * l[2]) / one_over_w;
                    depth[i] = z;
                    prim[i] = t.prim;
                    bary[i] = b;
                }
            }
            for k in 0..3 {
                ev[k] += step_x[k];
            }
        }
        for k in 0..3 {
            row_e[k] += step_y[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;

    /// A camera looking down −Z at the z = 0 plane from z = 1 with a 90° field of view, so the
    /// visible square is [−1, 1]² and one pixel of an 8×8 image is 0.25 units wide.
    fn cam8() -> CameraMatrices {
        Camera {
            eye: Vec3::new(0.0, 0.0, 1.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_degrees: 90.0,
            near: 0.1,
            far: 10.0,
        }
        .matrices(8, 8)
        .unwrap()
    }

    fn mesh(tris: &[[Vec3; 3]]) -> Mesh {
        let mut m = Mesh::default();
        for t in tris {
            m.push(*t, None, Vec3::ONE);
        }
        m
    }

    #[test]
    fn two_triangles_sharing_an_edge_cover_each_pixel_once() {
        // A full-screen quad split along the diagonal, through pixel centres: every pixel must
        // be covered by exactly one of the two triangles (top-left rule), none twice or never.
        let (a, b, c, d) = (
            Vec3::new(-2.0, -2.0, 0.0),
            Vec3::new(2.0, -2.0, 0.0),
            Vec3::new(2.0, 2.0, 0.0),
            Vec3::new(-2.0, 2.0, 0.0),
        );
        let m = mesh(&[[a, b, c], [a, c, d]]);
        let f = rasterize(&m, &cam8());
        assert!(f.prim.iter().all(|&p| p != NO_PRIMITIVE));
        // Mirror test: drawn in the other order the same pixels go to the same triangles.
        let m2 = mesh(&[[a, c, d], [a, b, c]]);
        let f2 = rasterize(&m2, &cam8());
        for i in 0..64 {
            assert_eq!(f.prim[i], 1 - f2.prim[i], "pixel {i}");
        }
    }

    #[test]
    fn pixel_centre_on_an_edge_follows_top_left() {
        // Square [−0.5, 0.5]² covers pixels 2..=5 in x and y exactly (centres at 0.125 + k/4).
        // Its edges fall between centres, so 16 pixels are covered whatever the rule. Shift it
        // so that its left edge passes exactly through centres of column 2 (x = −0.375): a left
        // edge includes them, while the right edge through column 5's centres (x = 0.375) does not.
        let s = |x0: f32, x1: f32, y0: f32, y1: f32| {
            [
                [
                    Vec3::new(x0, y0, 0.0),
                    Vec3::new(x1, y0, 0.0),
                    Vec3::new(x1, y1, 0.0),
                ],
                [
                    Vec3::new(x0, y0, 0.0),
                    Vec3::new(x1, y1, 0.0),
                    Vec3::new(x0, y1, 0.0),
                ],
            ]
        };
        let m = mesh(&s(-0.375, 0.375, -0.6, 0.6));
        let f = rasterize(&m, &cam8());
        let covered: Vec<usize> = (0..8)
            .filter(|&i| f.prim[3 * 8 + i] != NO_PRIMITIVE)
            .collect();
        assert_eq!(covered, vec![2, 3, 4]);
    }

    #[test]
    fn nearer_triangle_wins_and_ties_keep_the_first() {
        let quad = |z: f32| {
            [
                Vec3::new(-2.0, -2.0, z),
                Vec3::new(2.0, -2.0, z),
                Vec3::new(0.0, 2.0, z),
            ]
        };
        let f = rasterize(&mesh(&[quad(0.0), quad(0.2)]), &cam8());
        assert_eq!(f.prim[27], 1);
        let f = rasterize(&mesh(&[quad(0.2), quad(0.0)]), &cam8());
        assert_eq!(f.prim[27], 0);
        let f = rasterize(&mesh(&[quad(0.1), quad(0.1)]), &cam8());
        assert_eq!(f.prim[27], 0);
    }

    #[test]
    fn perspective_correct_barycentrics_reproduce_positions() {
        // A slanted triangle: interpolated world positions must lie on the pixel's view ray.
        let cam = cam8();
        let t = [
            Vec3::new(-3.0, -3.0, -2.0),
            Vec3::new(3.0, -3.0, 0.5),
            Vec3::new(0.0, 3.0, -0.5),
        ];
        let m = mesh(&[t]);
        let f = rasterize(&m, &cam);
        let mut checked = 0;
        for j in 0..8 {
            for i in 0..8 {
                let k = (j * 8 + i) as usize;
                if f.prim[k] == NO_PRIMITIVE {
                    continue;
                }
                let b = f.bary[k];
                let p = t[0] * b.x + t[1] * b.y + t[2] * b.z;
                let v = cam.view.transform_point3(p);
                let dir = cam.view_ray(i, j);
                let on_ray = dir * (-v.z);
                assert!(
                    (on_ray - v).length() < 1e-4 * v.length(),
                    "{i},{j}: {v} vs {on_ray}"
                );
                checked += 1;
            }
        }
        assert!(checked > 20);
    }
}
