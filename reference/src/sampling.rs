//! Sampling primitives shared by the estimators.

use std::f32::consts::TAU;

use glam::Vec3;

/// Cosine-weighted direction about +z (Malley's method): a uniform point on the unit disk,
/// r = √u₁, φ = 2π u₂, lifted to the hemisphere, z = √(1 − u₁). Its density is cos θ / π.
#[inline(always)]
pub fn cosine_hemisphere(u1: f32, u2: f32) -> Vec3 {
    let r = u1.sqrt();
    let (s, c) = (TAU * u2).sin_cos();
    Vec3::new(r * c, r * s, (1.0 - u1).max(0.0).sqrt())
}

/// Uniform direction about +z: z = u₁, r = √(1 − z²). Density 1 / 2π.
#[inline(always)]
pub fn uniform_hemisphere(u1: f32, u2: f32) -> Vec3 {
    let z = u1;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (TAU * u2).sin_cos();
    Vec3::new(r * c, r * s, z)
}

/// An orthonormal basis (t, b) with t × b = n for a unit n, without branches on near-poles:
/// Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017.
#[inline(always)]
pub fn orthonormal_basis(n: Vec3) -> (Vec3, Vec3) {
    // The paper's copysign(1, n_z), written as a comparison so that −0 gives +1 as in the
    // WGSL twin.
    let sign = if n.z >= 0.0 { 1.0f32 } else { -1.0 };
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        Vec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

/// The basis about a unit n turned by an angle φ about n: a kernel vector k (tangent-space
/// x, y, z) maps to
///
///   w = t (k.x cos φ − k.y sin φ) + b (k.x sin φ + k.y cos φ) + n k.z,
///
/// with (t, b) from [`orthonormal_basis`]. SSDO turns its kernel per pixel this way.
#[derive(Clone, Copy, Debug)]
pub struct TurnedBasis {
    t: Vec3,
    b: Vec3,
    n: Vec3,
    sin: f32,
    cos: f32,
}

impl TurnedBasis {
    pub fn new(n: Vec3, angle: f32) -> TurnedBasis {
        let (t, b) = orthonormal_basis(n);
        let (sin, cos) = angle.sin_cos();
        TurnedBasis { t, b, n, sin, cos }
    }

    /// w for the kernel vector (k[0], k[1], k[2]).
    #[inline(always)]
    pub fn apply(&self, k: [f32; 4]) -> Vec3 {
        let (x, y) = (
            k[0] * self.cos - k[1] * self.sin,
            k[0] * self.sin + k[1] * self.cos,
        );
        self.t * x + self.b * y + self.n * k[2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hash::{pcg4d, unit_float};

    #[test]
    fn basis_is_orthonormal() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.3, -0.5, 0.81).normalize(),
        ] {
            let (t, b) = orthonormal_basis(n);
            assert!(t.dot(b).abs() < 1e-6 && t.dot(n).abs() < 1e-6 && b.dot(n).abs() < 1e-6);
            assert!((t.cross(b) - n).length() < 1e-5, "{n}");
        }
    }

    #[test]
    fn turned_basis_is_a_rotation_about_n() {
        let n = Vec3::new(0.3, -0.5, 0.81).normalize();
        let (t, b) = orthonormal_basis(n);
        // A quarter turn takes the tangent x axis to b and the y axis to −t; z stays n.
        let f = TurnedBasis::new(n, std::f32::consts::FRAC_PI_2);
        assert!((f.apply([1.0, 0.0, 0.0, 0.0]) - b).length() < 1e-6);
        assert!((f.apply([0.0, 1.0, 0.0, 0.0]) + t).length() < 1e-6);
        assert!((f.apply([0.0, 0.0, 1.0, 0.0]) - n).length() < 1e-6);
        // Any turn keeps lengths and the height above the surface.
        let k = [0.6, -0.3, 0.5, 0.0];
        let w = TurnedBasis::new(n, 1.234).apply(k);
        let len = (k[0] * k[0] + k[1] * k[1] + k[2] * k[2]).sqrt();
        assert!((w.length() - len).abs() < 1e-6 && (w.dot(n) - k[2]).abs() < 1e-6);
    }

    #[test]
    fn cosine_samples_have_mean_cosine_two_thirds() {
        // E[cos θ] under the density cos θ / π is ∫cos²θ dω / π = 2/3.
        let n = 200_000u32;
        let mean: f64 = (0..n)
            .map(|s| {
                let h = pcg4d([1, 2, s, 0]);
                cosine_hemisphere(unit_float(h[0]), unit_float(h[1])).z as f64
            })
            .sum::<f64>()
            / n as f64;
        assert!((mean - 2.0 / 3.0).abs() < 3e-3, "{mean}");
    }
}
