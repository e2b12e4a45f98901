//! Ray-traced ground truth, computed with the scene's BVH at exactly the surface points the
//! G-buffer sees.
//!
//! - [`ao`]: ambient occlusion as accessibility, A_R(x) = (1/π) ∫ V_R(x, ω) cos θ dω.
//! - [`direct`]: direct light from the scene's lights and environment, exact visibility;
//! - [`bounce`]: the one-bounce indirect integral, with and without visibility between the
//!   bounce surface and the receiver;
//! - [`primary`]: a G-buffer ray-cast through the pixel centres, to check the rasterizer.
//!
//! Every estimator returns the mean and the variance of the mean per pixel ([`Estimate`]), so
//! that error metrics can account for the reference's own noise.

pub mod ao;
pub mod bounce;
pub mod direct;
pub mod primary;
pub mod screen;

use crate::image::{Channel, Image};

/// A Monte Carlo estimate per pixel: the mean and the (unbiased) variance of the mean.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    pub width: u32,
    pub height: u32,
    pub mean: Vec<f32>,
    /// s² / N, with s² the unbiased sample variance of the N samples.
    pub variance: Vec<f32>,
    pub coverage: Vec<bool>,
}

impl Estimate {
    /// The EXR layout: `A` coverage, `Y` mean, `Y.var` variance of the mean.
    pub fn to_image(&self) -> Image {
        let mut img = Image::new(self.width, self.height);
        img.push(Channel::coverage(&self.coverage));
        img.push(Channel::f32("Y", self.mean.clone()));
        img.push(Channel::f32("Y.var", self.variance.clone()));
        img
    }
}

/// A Monte Carlo estimate of a colour per pixel: mean and variance of the mean per channel,
/// and the variance of the mean of the quantity the metrics compare, q = (R + G + B)/3, from
/// each sample's own q ([`ColorSums`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ColorEstimate {
    pub width: u32,
    pub height: u32,
    pub mean: Vec<glam::Vec3>,
    pub variance: Vec<glam::Vec3>,
    /// Var((R + G + B)/3) of the mean: the channels' variances alone bound it only, as
    /// (σ_R + σ_G + σ_B)²/9, exact when the channels move together and too large when they
    /// move apart (a red sky and a green one).
    pub quantity_variance: Vec<f32>,
    pub coverage: Vec<bool>,
}

/// One pixel's colour estimate (see [`ColorEstimate`]).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PixelColor {
    pub mean: glam::Vec3,
    pub variance: glam::Vec3,
    pub quantity_variance: f32,
}

/// The running sums of a pixel's colour samples v: Σv and Σv² per channel, and Σq and Σq² of
/// each sample's q = (v_R + v_G + v_B)/3.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ColorSums {
    sum: glam::DVec4,
    sum_sq: glam::DVec4,
}

impl ColorSums {
    #[inline]
    pub fn add(&mut self, v: glam::Vec3) {
        let x = v.extend((v.x + v.y + v.z) / 3.0).as_dvec4();
        self.sum += x;
        self.sum_sq += x * x;
    }

    /// Mean and variance of the mean of `n` samples (as [`mean_and_variance`]).
    pub fn estimate(&self, n: u32) -> PixelColor {
        let nf = n as f64;
        let mean = self.sum / nf;
        let var = if n > 1 {
            ((self.sum_sq - nf * mean * mean) / (nf - 1.0)).max(glam::DVec4::ZERO) / nf
        } else {
            glam::DVec4::ZERO
        };
        PixelColor {
            mean: mean.truncate().as_vec3(),
            variance: var.truncate().as_vec3(),
            quantity_variance: var.w as f32,
        }
    }
}

impl ColorEstimate {
    /// Evaluate `f(i, j)` for every pixel, rows in parallel.
    pub(crate) fn per_pixel(
        g: &crate::gbuffer::GBuffer,
        progress: &(dyn Fn(u64) + Sync),
        f: impl Fn(u32, u32) -> Option<PixelColor> + Sync,
    ) -> ColorEstimate {
        let [e] = Self::per_pixel_many(g, progress, |i, j| f(i, j).map(|x| [x]));
        e
    }

    /// `N` estimates at once: `f(i, j)` → N pixel estimates, rows in parallel.
    pub(crate) fn per_pixel_many<const N: usize>(
        g: &crate::gbuffer::GBuffer,
        progress: &(dyn Fn(u64) + Sync),
        f: impl Fn(u32, u32) -> Option<[PixelColor; N]> + Sync,
    ) -> [ColorEstimate; N] {
        use rayon::prelude::*;
        let w = g.width as usize;
        let rows: Vec<Vec<Option<[PixelColor; N]>>> = (0..g.height as usize)
            .into_par_iter()
            .map(|j| {
                let row = (0..w).map(|i| f(i as u32, j as u32)).collect();
                progress(1);
                row
            })
            .collect();
        std::array::from_fn(|n| {
            let pixels = || {
                rows.iter()
                    .flatten()
                    .map(|p| p.map(|p| p[n]).unwrap_or_default())
            };
            ColorEstimate {
                width: g.width,
                height: g.height,
                mean: pixels().map(|p| p.mean).collect(),
                variance: pixels().map(|p| p.variance).collect(),
                quantity_variance: pixels().map(|p| p.quantity_variance).collect(),
                coverage: g.coverage(),
            }
        })
    }

    /// An estimate of no light at the covered pixels of `g`.
    pub fn black(g: &crate::gbuffer::GBuffer) -> ColorEstimate {
        ColorEstimate {
            width: g.width,
            height: g.height,
            mean: vec![glam::Vec3::ZERO; g.len()],
            variance: vec![glam::Vec3::ZERO; g.len()],
            quantity_variance: vec![0.0; g.len()],
            coverage: g.coverage(),
        }
    }

    /// `N` estimates that draw the same directions: at every covered pixel, for each sample
    /// a cosine-distributed direction w about the shading normal (pcg4d(i, j, sample, seed),
    /// the first two numbers), and `f(receiver, w, hash)` → its N values (the hash's last two
    /// numbers are the caller's); a direction below the geometric surface gives zeros.
    pub(crate) fn cosine_samples<const N: usize>(
        g: &crate::gbuffer::GBuffer,
        cam: &crate::camera::CameraMatrices,
        s: &crate::truth::ao::AoTruthSettings,
        progress: &(dyn Fn(u64) + Sync),
        f: impl Fn(&Receiver, glam::Vec3, [u32; 4]) -> [glam::Vec3; N] + Sync,
    ) -> [ColorEstimate; N] {
        use crate::hash::pcg4d;
        Self::per_pixel_many(g, progress, |i, j| {
            let k = (j * g.width + i) as usize;
            if !g.covered(k) {
                return None;
            }
            let r = Receiver::at(g, cam, k);
            let mut sums = [ColorSums::default(); N];
            for sample in 0..s.spp {
                let h = pcg4d([i, j, sample, s.seed]);
                let w = r.cosine_direction(h);
                let values = if w.dot(r.ng) > 0.0 {
                    f(&r, w, h)
                } else {
                    [glam::Vec3::ZERO; N]
                };
                for (sum, v) in sums.iter_mut().zip(values) {
                    sum.add(v);
                }
            }
            Some(sums.map(|sum| sum.estimate(s.spp)))
        })
    }

    /// The EXR layout: `A`, `R`, `G`, `B`, `R.var`, `G.var`, `B.var`, and `RGB.var` (the
    /// variance of the mean of (R + G + B)/3).
    pub fn to_image(&self) -> Image {
        let mut img = Image::new(self.width, self.height);
        img.push(Channel::coverage(&self.coverage));
        for (k, name) in ["R", "G", "B"].iter().enumerate() {
            img.push(Channel::f32(name, self.mean.iter().map(|v| v[k]).collect()));
            img.push(Channel::f32(
                &format!("{name}.var"),
                self.variance.iter().map(|v| v[k]).collect(),
            ));
        }
        img.push(Channel::f32(
            crate::metrics::QUANTITY_VARIANCE,
            self.quantity_variance.clone(),
        ));
        img
    }
}

/// Where the truths' rays leave from at G-buffer pixel `k` (before the geometric-normal
/// offset): the G-buffer's surface point moved towards the eye along its view ray by the depth test's resolution there
/// ([`CameraMatrices::depth_resolution`]), p · (1 − δ(d)/d) in view space, then to world space.
///
/// Two things make the surface point alone the wrong place to start. A pixel centre can lie
/// exactly on two planes: on the line where a wall meets the floor, the point is in the wall
/// and in the floor's plane, and a ray from it meets the floor at t = 0 whichever way it goes,
/// so no rule about t can tell the rays into the floor from those away from it. And the depth
/// test cannot order surfaces closer than δ: under a decal or a duplicated face a hair above
/// another, the G-buffer may keep the lower one, whose rays then meet the upper one at once.
/// The camera sees the point from in front of every surface within δ of it and from the side
/// of every plane through it that it sees: moving towards the eye puts the origin there (the
/// limit of the neighbouring pixels' answers at a crease), and leaves an open surface's
/// answer unchanged. The move is 4·10⁻⁵ m at 3 m with the default near and far planes
/// (0.0014 % of the depth); the geometric-normal offset ([`crate::bvh::offset_origin`])
/// follows it. Only the rays start there: what a truth integrates (a light's distance and
/// angle) is taken at the surface point itself.
///
/// [`CameraMatrices::depth_resolution`]: crate::camera::CameraMatrices::depth_resolution
pub fn ray_start(
    g: &crate::gbuffer::GBuffer,
    cam: &crate::camera::CameraMatrices,
    k: usize,
) -> glam::Vec3 {
    let d = g.depth[k];
    let towards_eye = 1.0 - cam.depth_resolution(d) / d;
    cam.to_world_point(g.position[k] * towards_eye)
}

/// The world-space surface a G-buffer pixel sees, as the light truths start from it.
pub(crate) struct Receiver {
    /// The surface point (the G-buffer's).
    pub x: glam::Vec3,
    /// Shading normal, geometric normal.
    pub n: glam::Vec3,
    pub ng: glam::Vec3,
    pub prim: u32,
    pub albedo: glam::Vec3,
    /// Ray origin: [`ray_start`] offset along the geometric normal (see
    /// [`crate::bvh::offset_origin`]).
    pub origin: glam::Vec3,
    /// Tangent frame of n.
    pub t: glam::Vec3,
    pub b: glam::Vec3,
}

impl Receiver {
    pub fn at(
        g: &crate::gbuffer::GBuffer,
        cam: &crate::camera::CameraMatrices,
        k: usize,
    ) -> Receiver {
        let x = cam.to_world_point(g.position[k]);
        let n = cam.to_world_dir(g.normal[k]).normalize();
        let ng = cam.to_world_dir(g.geo_normal[k]).normalize();
        let (t, b) = crate::sampling::orthonormal_basis(n);
        Receiver {
            x,
            n,
            ng,
            prim: g.prim[k],
            albedo: g.albedo[k],
            origin: crate::bvh::offset_origin(ray_start(g, cam, k), ng),
            t,
            b,
        }
    }

    /// World direction of local direction `l` (z along n).
    #[inline]
    pub fn world(&self, l: glam::Vec3) -> glam::Vec3 {
        self.t * l.x + self.b * l.y + self.n * l.z
    }

    /// The cosine-distributed direction about n that a sample's hash `h` draws (its first two
    /// numbers; the light truths all draw their directions so).
    #[inline]
    pub fn cosine_direction(&self, h: [u32; 4]) -> glam::Vec3 {
        use crate::hash::unit_float;
        self.world(crate::sampling::cosine_hemisphere(
            unit_float(h[0]),
            unit_float(h[1]),
        ))
    }
}

/// Mean and variance of the mean from a sum and a sum of squares of `n` samples:
/// m = Σx / n, s² = (Σx² − n m²) / (n − 1), var(m) = s² / n.
#[inline]
pub fn mean_and_variance(sum: f64, sum_sq: f64, n: u32) -> (f32, f32) {
    let n = n as f64;
    let mean = sum / n;
    let var = if n > 1.0 {
        ((sum_sq - n * mean * mean) / (n - 1.0)).max(0.0) / n
    } else {
        0.0
    };
    (mean as f32, var as f32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// Samples alternating (1, 0, 0) and (0, 1, 0), a red sky and a green one: each channel
    /// varies, but every sample's q = (R + G + B)/3 is 1/3, so the mean the metrics compare
    /// has no variance at all, where the channels' bound (σ_R + σ_G + σ_B)²/9 gives
    /// 4σ²/9 with σ² = 1/4 · n/(n − 1) / n.
    #[test]
    fn anti_correlated_channels_give_a_quantity_without_variance() {
        let mut sums = ColorSums::default();
        let n = 64;
        for k in 0..n {
            sums.add(if k % 2 == 0 { Vec3::X } else { Vec3::Y });
        }
        let p = sums.estimate(n);
        assert_eq!(p.mean, Vec3::new(0.5, 0.5, 0.0));
        assert_eq!(p.quantity_variance, 0.0);
        let channel = 0.25 * n as f32 / (n as f32 - 1.0) / n as f32;
        assert!((p.variance.x - channel).abs() < 1e-7 && p.variance.z == 0.0);
        // Grey samples, where the channels move together: the quantity's variance is the
        // channels' own, and the bound is exact.
        let mut grey = ColorSums::default();
        for k in 0..n {
            grey.add(Vec3::splat((k % 2) as f32));
        }
        let p = grey.estimate(n);
        assert!((p.quantity_variance - p.variance.x).abs() < 1e-9);
    }
}
