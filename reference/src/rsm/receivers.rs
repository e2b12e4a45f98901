//! A row of receivers laid out for the vector units, and one pixel light added over a span of
//! it: the inner loop of the exhaustive sum and of VPL shooting.
//!
//! Both sums run, at every pixel, over the pixel lights in index order:
//!
//!   E(x_i) = Σ_p E_p(x_i, n_i),   E_p(x, n) = Φ_p/π · max(0, n_p·d) · max(0, −n·d) / ‖d‖⁴,
//!   d = x − x_p
//!
//! ([`crate::rsm::pixel_light`]). Turned around — for each light, every pixel of a span —
//! each pixel still receives its lights in the same order, so the sums are the same, and the
//! pixels of the span are independent lanes: with the receivers' coordinates in separate
//! arrays (structure of arrays) and no branch in the loop, LLVM computes eight pixels per
//! instruction (AVX2). Every lane evaluates `pixel_light`'s expression with the same
//! operations in the same order (glam's dot product is (x·x' + y·y') + z·z'; Rust never
//! contracts a·b + c into an FMA), so the bits are those of the scalar loop: where
//! `pixel_light` returns zero (d = 0) the lane adds +0, which leaves its sum unchanged, since
//! a sum of non-negative terms from +0 is never −0.

use std::ops::Range;

use glam::Vec3;

use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::image::ColorImage;
use crate::rsm::RsmTexel;

/// One image row's covered pixels as receivers: world points x_i and unit normals n_i, a
/// coordinate per array, in column order.
#[derive(Clone, Debug, Default)]
pub struct Receivers {
    px: Vec<f32>,
    py: Vec<f32>,
    pz: Vec<f32>,
    nx: Vec<f32>,
    ny: Vec<f32>,
    nz: Vec<f32>,
    /// The column of each receiver.
    columns: Vec<u32>,
    /// Per column c, the receivers left of it: the receivers in columns a..=b are
    /// `before[a]..before[b + 1]`.
    before: Vec<u32>,
    /// The image row.
    row: usize,
}

impl Receivers {
    /// The covered pixels of row `j` of `g`: x = `cam.to_world_point(position)`,
    /// n = `cam.to_world_dir(normal)` normalised, as every RSM technique computes them.
    pub fn row(g: &GBuffer, cam: &CameraMatrices, j: usize) -> Receivers {
        let w = g.width as usize;
        let mut r = Receivers {
            before: Vec::with_capacity(w + 1),
            row: j,
            ..Default::default()
        };
        for i in 0..w {
            r.before.push(r.px.len() as u32);
            let k = j * w + i;
            if !g.covered(k) {
                continue;
            }
            let x = cam.to_world_point(g.position[k]);
            let n = cam.to_world_dir(g.normal[k]).normalize();
            r.push(x, n, i as u32);
        }
        r.before.push(r.px.len() as u32);
        r
    }

    fn push(&mut self, x: Vec3, n: Vec3, column: u32) {
        self.px.push(x.x);
        self.py.push(x.y);
        self.pz.push(x.z);
        self.nx.push(n.x);
        self.ny.push(n.y);
        self.nz.push(n.z);
        self.columns.push(column);
    }

    /// The receivers in columns `a..=b`.
    pub fn columns(&self, a: u32, b: u32) -> Range<usize> {
        self.before[a as usize] as usize..self.before[b as usize + 1] as usize
    }

    /// The image row they lie on.
    pub fn row_index(&self) -> usize {
        self.row
    }

    /// Every receiver.
    pub fn all(&self) -> Range<usize> {
        0..self.len()
    }

    /// Receiver `i`: (x, n).
    pub fn get(&self, i: usize) -> (Vec3, Vec3) {
        (
            Vec3::new(self.px[i], self.py[i], self.pz[i]),
            Vec3::new(self.nx[i], self.ny[i], self.nz[i]),
        )
    }

    /// The column of receiver `i`.
    pub fn column(&self, i: usize) -> usize {
        self.columns[i] as usize
    }

    pub fn len(&self) -> usize {
        self.px.len()
    }

    pub fn is_empty(&self) -> bool {
        self.px.is_empty()
    }
}

/// A row's irradiance sums, a channel per array, from +0.
#[derive(Clone, Debug)]
pub struct RowSums {
    r: Vec<f32>,
    g: Vec<f32>,
    b: Vec<f32>,
}

impl RowSums {
    pub fn zeros(len: usize) -> RowSums {
        RowSums {
            r: vec![0.0; len],
            g: vec![0.0; len],
            b: vec![0.0; len],
        }
    }

    /// The sum at receiver `i`.
    pub fn get(&self, i: usize) -> Vec3 {
        Vec3::new(self.r[i], self.g[i], self.b[i])
    }

    /// Add `e` at receiver `i` (the scalar path: the occlusion test).
    pub fn add(&mut self, i: usize, e: Vec3) {
        self.r[i] += e.x;
        self.g[i] += e.y;
        self.b[i] += e.z;
    }
}

/// L = ρ/π · E over the image, E summed row by row in parallel by `sum` from +0 at each row's
/// receivers ([`Receivers::row`]): what the exhaustive sum and VPL shooting return.
pub fn by_rows(
    g: &GBuffer,
    cam: &CameraMatrices,
    sum: impl Fn(&Receivers, &mut RowSums) + Sync,
) -> ColorImage {
    use rayon::prelude::*;
    let w = g.width as usize;
    let mut value = vec![Vec3::ZERO; g.len()];
    value.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
        let r = Receivers::row(g, cam, j);
        let mut e = RowSums::zeros(r.len());
        sum(&r, &mut e);
        for i in r.all() {
            let k = j * w + r.column(i);
            row[r.column(i)] = g.albedo[k] * std::f32::consts::FRAC_1_PI * e.get(i);
        }
    });
    ColorImage {
        width: g.width,
        height: g.height,
        value,
        coverage: g.coverage(),
    }
}

/// e_i += E_p(x_i, n_i) for every receiver i of `span`.
pub fn add_pixel_light(t: &RsmTexel, r: &Receivers, span: Range<usize>, e: &mut RowSums) {
    add_masked::<false>(t, r, span, f32::INFINITY, e);
}

/// e_i += E_p(x_i, n_i) for the receivers i of `span` whose point lies within the sphere
/// ‖x_i − x_p‖² ≤ r2 (the 3D volume's test, [`crate::rsm::shoot::Reach::contains`]).
pub fn add_pixel_light_within(
    t: &RsmTexel,
    r: &Receivers,
    span: Range<usize>,
    r2: f32,
    e: &mut RowSums,
) {
    add_masked::<true>(t, r, span, r2, e);
}

/// The loop of both: branch-free, so that it vectorizes; `WITHIN` adds the sphere test.
#[inline(always)]
fn add_masked<const WITHIN: bool>(
    t: &RsmTexel,
    r: &Receivers,
    span: Range<usize>,
    r2: f32,
    e: &mut RowSums,
) {
    let (p, np, flux) = (t.position, t.normal, t.flux);
    let (px, py, pz) = (
        &r.px[span.clone()],
        &r.py[span.clone()],
        &r.pz[span.clone()],
    );
    let (nx, ny, nz) = (
        &r.nx[span.clone()],
        &r.ny[span.clone()],
        &r.nz[span.clone()],
    );
    let (er, eg, eb) = (
        &mut e.r[span.clone()],
        &mut e.g[span.clone()],
        &mut e.b[span],
    );
    let n = px.len();
    let (py, pz, nx, ny, nz) = (&py[..n], &pz[..n], &nx[..n], &ny[..n], &nz[..n]);
    let (er, eg, eb) = (&mut er[..n], &mut eg[..n], &mut eb[..n]);
    for i in 0..n {
        // d = x − x_p; ‖d‖² (glam's length_squared: (dx·dx + dy·dy) + dz·dz).
        let (dx, dy, dz) = (px[i] - p.x, py[i] - p.y, pz[i] - p.z);
        let d2 = dx * dx + dy * dy + dz * dz;
        // max(0, n_p·d) and max(0, n·(−d)).
        let cos_p = (np.x * dx + np.y * dy + np.z * dz).max(0.0);
        let cos_x = (nx[i] * -dx + ny[i] * -dy + nz[i] * -dz).max(0.0);
        // Φ_p/π · cos_p · cos_x / ‖d‖⁴, and 0 where d = 0 (pixel_light's early return) or,
        // with WITHIN, outside the sphere.
        let s = std::f32::consts::FRAC_1_PI * cos_p * cos_x / (d2 * d2);
        // (`!(d2 <= 0)`, not `d2 > 0`: a NaN goes on as pixel_light lets it.)
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let lit = !(d2 <= 0.0) && (!WITHIN || d2 <= r2);
        er[i] += if lit { flux.x * s } else { 0.0 };
        eg[i] += if lit { flux.y * s } else { 0.0 };
        eb[i] += if lit { flux.z * s } else { 0.0 };
    }
}

/// The gather ([`crate::rsm::gather_at`]) of view `v` over a row: e_i += Σ_p w_p E_{t_ip}(x_i,
/// n_i), p in pattern order, t_ip the texel under the receiver's centre plus offset p (none
/// where that falls off the map). Each pattern sample is taken by every receiver of the row
/// before the next, so each still sums its terms in `gather_at`'s order, each term with
/// `pixel_light`'s operations and then its weight; a sample off the map, or at the light's
/// own point, adds +0, which leaves the sum as it was.
pub fn add_gathered(
    v: &crate::rsm::RsmView,
    pattern: &[[f32; 4]],
    resolution: u32,
    r: &Receivers,
    e: &mut RowSums,
) {
    let size = resolution as f32;
    let n = r.len();
    let (cx, cy): (Vec<f32>, Vec<f32>) = (0..n)
        .map(|i| {
            let c = crate::rsm::gather_centre(v, r.get(i).0, size);
            (c.x, c.y)
        })
        .unzip();
    let texels = &v.texels[..];
    let (px, py, pz) = (&r.px[..n], &r.py[..n], &r.pz[..n]);
    let (nx, ny, nz) = (&r.nx[..n], &r.ny[..n], &r.nz[..n]);
    let (er, eg, eb) = (&mut e.r[..n], &mut e.g[..n], &mut e.b[..n]);
    for p in pattern {
        for i in 0..n {
            // q = ⌊centre + offset⌋; off the map: nothing (the texel read is then texel 0's,
            // for a load that needs no branch).
            let (qx, qy) = ((cx[i] + p[0]).floor(), (cy[i] + p[1]).floor());
            let on = !(qx < 0.0 || qy < 0.0 || qx >= size || qy >= size);
            let k = if on {
                qy as usize * resolution as usize + qx as usize
            } else {
                0
            };
            let t = &texels[k];
            // pixel_light(t, x_i, n_i), as `add_masked` computes it.
            let (dx, dy, dz) = (
                px[i] - t.position.x,
                py[i] - t.position.y,
                pz[i] - t.position.z,
            );
            let d2 = dx * dx + dy * dy + dz * dz;
            let cos_p = (t.normal.x * dx + t.normal.y * dy + t.normal.z * dz).max(0.0);
            let cos_x = (nx[i] * -dx + ny[i] * -dy + nz[i] * -dz).max(0.0);
            let s = std::f32::consts::FRAC_1_PI * cos_p * cos_x / (d2 * d2);
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            let lit = on && !(d2 <= 0.0);
            // e += (Φ_p s) w.
            er[i] += if lit { t.flux.x * s * p[2] } else { 0.0 };
            eg[i] += if lit { t.flux.y * s * p[2] } else { 0.0 };
            eb[i] += if lit { t.flux.z * s * p[2] } else { 0.0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rsm::pixel_light;

    /// The lanes give `pixel_light`'s bits, the sphere test `Reach::contains`'s decision,
    /// on receivers around a light: grazing, behind, at the light itself, far.
    #[test]
    fn lanes_match_the_scalar_pixel_light() {
        let t = RsmTexel {
            position: Vec3::new(0.1, 0.2, -0.3),
            normal: Vec3::new(0.3, 0.9, 0.1).normalize(),
            flux: Vec3::new(0.7, 0.2, 1e-3),
        };
        let mut r = Receivers::default();
        let mut want = Vec::new();
        let mut k = 0u32;
        for i in 0..37 {
            for j in 0..11 {
                k = k.wrapping_mul(1664525).wrapping_add(1013904223);
                let jitter = (k >> 8) as f32 / (1 << 24) as f32;
                let x = match (i + j) % 7 {
                    0 => t.position,
                    _ => Vec3::new(i as f32 * 0.13 - 2.0, j as f32 * 0.21 - 1.0, jitter),
                };
                let n = Vec3::new(jitter - 0.5, -1.0, (i as f32).sin()).normalize();
                r.push(x, n, want.len() as u32);
                want.push((x, n));
            }
        }
        let r2 = 1.7f32;
        let (mut all, mut within) = (RowSums::zeros(r.len()), RowSums::zeros(r.len()));
        // Twice over a span that leaves the first and last pixels out: sums, not one term.
        for _ in 0..2 {
            add_pixel_light(&t, &r, 1..r.len() - 1, &mut all);
            add_pixel_light_within(&t, &r, 1..r.len() - 1, r2, &mut within);
        }
        for (i, &(x, n)) in want.iter().enumerate() {
            let inside = i > 0 && i + 1 < want.len();
            let e = pixel_light(&t, x, n);
            let near = (x - t.position).length_squared() <= r2;
            let twice = |e: Vec3| if inside { e + e } else { Vec3::ZERO };
            assert_eq!(
                all.get(i).to_array().map(f32::to_bits),
                twice(e).to_array().map(f32::to_bits),
                "pixel {i}"
            );
            let w = if near { e } else { Vec3::ZERO };
            assert_eq!(
                within.get(i).to_array().map(f32::to_bits),
                twice(w).to_array().map(f32::to_bits),
                "pixel {i} within"
            );
            assert_eq!(r.get(i), (x, n));
        }
        // The case covers lit pixels on both sides of the sphere and the light's own point.
        let lit = |i: usize| pixel_light(&t, want[i].0, want[i].1).x > 0.0;
        let near = |i: usize| (want[i].0 - t.position).length_squared() <= r2;
        assert!((1..want.len() - 1).any(|i| lit(i) && near(i)));
        assert!((1..want.len() - 1).any(|i| lit(i) && !near(i)));
        assert!(want.iter().any(|&(x, _)| x == t.position));
    }
}
