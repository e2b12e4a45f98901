//! Screen-space directional occlusion (Ritschel, Grosch and Seidel, "Approximating Dynamic
//! Global Illumination in Image Space", I3D 2009), its direct-light part.
//!
//! Ambient occlusion darkens the lighting by one scalar; SSDO instead integrates the incoming
//! radiance over the directions the depth buffer leaves open, so shadows keep their
//! direction and colour. N sample points q_k = x + λ_k R ω_k around the view-space point x, the
//! ω_k cosine-distributed in the normal's hemisphere (rotated per pixel by the 4×4 tile pattern
//! about n) and λ_k ∈ (0, 1] their distances, are projected into the depth buffer; a sample is
//! blocked when the stored surface is in front of it (the test of [`crate::ao::ssao`], with the
//! same slope-scaled bias). Each unblocked direction brings the environment's radiance:
//!
//!   L_ssdo(x) = ρ/π ∫ L_env(ω) V(ω) cos θ dω  ≈  ρ · (1/N) Σ_k L_env(ω_k) V_k,
//!
//! cosine sampling cancelling the cosine and π. With `prefilter`, L_env(ω_k) is read from the
//! sky's prefiltered levels at the level that matches the sample's solid angle π/(N cos θ_k)
//! (the course notes' "prefiltered environment maps"; [`crate::scene::environment_levels`]),
//! so that a sample stands for the sky around its direction instead of one point of it. The matched truth is the ray-traced direct
//! light from the environment with occluders within R (`ssgi truth --quantity direct
//! --environment-only --radius R`). The 4×4 geometry-aware blur of the AO techniques then
//! removes the pattern's noise.

use glam::{Mat3, Vec3};

use crate::ao::blur::{BLUR_KEYS, BlurSettings, for_each_similar};
use crate::ao::{Projection, rotation_pattern};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::hash::{pcg4d, unit_float};
use crate::image::ColorImage;
use crate::sampling::{TurnedBasis, cosine_hemisphere};
use crate::scene::{Environment, EnvironmentLevels};
use crate::settings::{Key, Range, Settings};
use serde::{Deserialize, Serialize};

/// Settings of SSDO (table `[ssdo]`; the keys are [`SsdoSettings::KEYS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SsdoSettings {
    /// Radius R of the sampled hemisphere, metres (default 0.5).
    pub radius: f32,
    /// Samples per pixel (default 16).
    pub samples: u32,
    /// Depth bias, metres (default 0.02), plus the slope-scaled bias of SSAO.
    pub bias: f32,
    /// Ray-march steps along each sample direction (default 0: the paper's test of the sample
    /// point at distance λR alone). With M ≥ 1, M points evenly spaced out to R are tested
    /// and the direction is blocked when any is behind the depth buffer — the fix its
    /// limitations section proposes, an estimate of V_R(ω) itself.
    pub march_steps: u32,
    /// Read each open direction's sky from the prefiltered levels, at the level matching its
    /// solid angle (default true; see [`crate::scene::environment_levels`]). Without it, the
    /// nearest texel of the map itself.
    pub prefilter: bool,
    /// Apply the geometry-aware 4×4 blur (default true).
    pub blur: bool,
    #[serde(flatten)]
    pub blur_settings: BlurSettings,
}

impl Settings for SsdoSettings {
    const TABLE: &'static str = "ssdo";
    const KEYS: &'static [&'static [Key]] = &[
        &[
            Key::new(
                "radius",
                "m",
                Range::Positive,
                "radius R of the sampled hemisphere",
            ),
            Key::new(
                "samples",
                "",
                Range::Count { min: 1, max: 256 },
                "samples per pixel",
            ),
            Key::new(
                "bias",
                "m",
                Range::NonNegative,
                "depth bias, plus SSAO's slope-scaled bias",
            )
            .tuned(0.0, 0.1),
            Key::new(
                "march_steps",
                "",
                Range::Count { min: 0, max: 64 },
                "points tested along each direction out to R (0: the sample point alone)",
            ),
            Key::new(
                "prefilter",
                "",
                Range::Flag,
                "read the sky's prefiltered level matching each sample's solid angle",
            ),
            Key::new("blur", "", Range::Flag, "apply the geometry-aware 4×4 blur"),
        ],
        &BLUR_KEYS,
    ];
}

impl Default for SsdoSettings {
    fn default() -> Self {
        SsdoSettings {
            radius: 0.5,
            samples: 16,
            bias: 0.02,
            march_steps: 0,
            prefilter: true,
            blur: true,
            blur_settings: BlurSettings::default(),
        }
    }
}

impl SsdoSettings {
    /// The blocking test of these settings on the G-buffer `g` (and its back layer).
    pub fn blocking<'a>(
        &self,
        g: &'a GBuffer,
        back: Option<&'a GBuffer>,
        cam: &CameraMatrices,
    ) -> Blocking<'a> {
        Blocking {
            g,
            back,
            proj: Projection::new(cam),
            march_steps: self.march_steps,
            radius: self.radius,
        }
    }
}

/// The kernel: N cosine-distributed directions about +z with distances λ ∈ (0, 1] in `w`,
/// λ_k = 0.1 + 0.9 (k + ½)/N, spread evenly out to R.
pub fn kernel(samples: u32) -> Vec<[f32; 4]> {
    (0..samples)
        .map(|k| {
            let h = pcg4d([k, 2, 0, 0x55d0]);
            let d = cosine_hemisphere(unit_float(h[0]), unit_float(h[1]));
            let t = (k as f32 + 0.5) / samples as f32;
            [d.x, d.y, d.z, 0.1 + 0.9 * t]
        })
        .collect()
}

/// The sky as SSDO's samples read it: the map's nearest texel, or with `prefilter` its
/// prefiltered levels at the level matching each kernel sample's solid angle.
pub struct Sky<'a> {
    env: &'a Environment,
    /// The levels and each kernel sample's level λ_k, with `prefilter`.
    levels: Option<(EnvironmentLevels, Vec<f32>)>,
}

impl<'a> Sky<'a> {
    /// The sky of `env` for `kernel` (see [`kernel`]) and these settings. Cosine sample k of
    /// N stands for Ω_k = 1/(N p(ω_k)) = π/(N cos θ_k) steradians, cos θ_k its z, which is also
    /// the sine of its elevation above the tangent plane (the level's cap).
    pub fn new(env: &'a Environment, kernel: &[[f32; 4]], s: &SsdoSettings) -> Sky<'a> {
        let levels = s.prefilter.then(|| {
            let levels = EnvironmentLevels::new(env);
            let n = s.samples as f32;
            let lods = kernel
                .iter()
                .map(|k| levels.lod_above(std::f32::consts::PI / (n * k[2]), k[2]))
                .collect();
            (levels, lods)
        });
        Sky { env, levels }
    }

    /// The radiance towards world direction `d` of kernel sample `k`.
    #[inline]
    pub fn radiance(&self, d: Vec3, k: usize) -> Vec3 {
        match &self.levels {
            Some((levels, lods)) => levels.radiance(d, lods[k]),
            None => self.env.radiance(d),
        }
    }
}

/// SSDO before the blur.
pub fn ssdo_raw(
    g: &GBuffer,
    cam: &CameraMatrices,
    env: &Environment,
    s: &SsdoSettings,
) -> ColorImage {
    ssdo_raw_layers(g, None, cam, env, s)
}

/// SSDO before the blur with a second, depth-peeled G-buffer layer `back` (the other fix of
/// the paper's limitations section): a sample point is blocked only when it lies between the
/// front surface and the surface behind it, z_front < z_q − b and (no back layer there or
/// z_q < z_back + b), so that the space behind a thin object lets light through.
pub fn ssdo_raw_layers(
    g: &GBuffer,
    back: Option<&GBuffer>,
    cam: &CameraMatrices,
    env: &Environment,
    s: &SsdoSettings,
) -> ColorImage {
    let blocking = s.blocking(g, back, cam);
    let kernel = kernel(s.samples);
    let sky = Sky::new(env, &kernel, s);
    let pattern = rotation_pattern();
    let to_world = Mat3::from_mat4(cam.inv_view);
    ColorImage::from_fn(g, |i, j, k| {
        let (p, n) = (g.position[k], g.normal[k]);
        let bias = s.bias + blocking.proj.depth_slope(p, n);
        // The kernel turned about n by the tile pattern's angle.
        let frame = TurnedBasis::new(
            n,
            std::f32::consts::TAU * pattern[blocking.proj.tile(i, j)][0],
        );
        let mut sum = Vec3::ZERO;
        for (index, kv) in kernel.iter().enumerate() {
            let w = frame.apply(*kv);
            if blocking.blocker(p, w, kv[3], bias).is_none() {
                sum += sky.radiance(to_world * w, index);
            }
        }
        g.albedo[k] * sum / s.samples as f32
    })
}

/// SSDO's blocking test: [`Blocking::blocker`] gives the pixel whose stored surface blocks
/// the kernel direction w (distance fraction λ) at the view-space point p, or `None` when the
/// direction is open. The paper's test (march_steps =
/// 0) tests the sample point q = p + λR w alone; ray-marched (march_steps = M ≥ 1), the M
/// points q_m = p + (m/M) R w, m = 1..M, along the whole direction out to R, and the first
/// that is blocked names the pixel — an estimate of V_R(ω) itself. A point is blocked when
/// the stored surface is in front of it, z_s < z_q − b, and, with a back layer, when it is not
/// behind that surface's back, z_q < z_back + b. The direct pass and the indirect bounce share
/// this test, so a sample that darkens the direct light is the one that sends the bounce.
pub struct Blocking<'a> {
    pub g: &'a GBuffer,
    /// The depth-peeled back layer, if any.
    pub back: Option<&'a GBuffer>,
    pub proj: Projection,
    pub march_steps: u32,
    pub radius: f32,
}

impl Blocking<'_> {
    /// See [`Blocking`].
    pub fn blocker(&self, p: Vec3, w: Vec3, lambda: f32, bias: f32) -> Option<usize> {
        let (g, proj) = (self.g, &self.proj);
        let (steps, length) = if self.march_steps == 0 {
            (1, lambda * self.radius)
        } else {
            (self.march_steps, self.radius)
        };
        (1..=steps).find_map(|m| {
            let q = p + w * (length * m as f32 / steps as f32);
            if q.z >= 0.0 {
                return None;
            }
            let idx = proj.pixel_index(proj.to_pixel(q))?;
            let blocked = g.covered(idx)
                && g.depth[idx] < -q.z - bias
                && self
                    .back
                    .is_none_or(|b| !b.covered(idx) || -q.z < b.depth[idx] + bias);
            blocked.then_some(idx)
        })
    }
}

/// The 4×4 geometry-aware blur of [`crate::ao::blur`], on colour.
pub fn blur_color(g: &GBuffer, img: &ColorImage, s: &BlurSettings) -> ColorImage {
    ColorImage::from_fn(g, |i, j, k| {
        let (mut sum, mut weight) = (Vec3::ZERO, 0.0f32);
        for_each_similar(g, s, i, j, k, |q| {
            sum += img.value[q];
            weight += 1.0;
        });
        sum / weight
    })
}

/// Two-layer SSDO, blurred when the settings ask for it (see [`ssdo_raw_layers`]).
pub fn ssdo_layers(
    front: &GBuffer,
    back: &GBuffer,
    cam: &CameraMatrices,
    env: &Environment,
    s: &SsdoSettings,
) -> crate::Result<ColorImage> {
    s.validate()?;
    let raw = ssdo_raw_layers(front, Some(back), cam, env, s);
    Ok(if s.blur {
        blur_color(front, &raw, &s.blur_settings)
    } else {
        raw
    })
}

/// SSDO, blurred when the settings ask for it.
pub fn ssdo(
    g: &GBuffer,
    cam: &CameraMatrices,
    env: &Environment,
    s: &SsdoSettings,
) -> crate::Result<ColorImage> {
    s.validate()?;
    let raw = ssdo_raw(g, cam, env, s);
    Ok(if s.blur {
        blur_color(g, &raw, &s.blur_settings)
    } else {
        raw
    })
}

/// Smallest sender distance, as a fraction of R: d² is clamped to (0.1 R)² so that a sender
/// next to the receiver does not blow up the 1/d² of the form factor.
pub const MIN_DISTANCE: f32 = 0.1;

/// SSDO's one indirect bounce before the blur (Ritschel et al. 2009, section 3.2).
///
/// Every sample of the direct pass that is blocked ([`Blocking`], the same test, ray-marched
/// when the direct pass is) marks the surface patch seen at the blocking pixel as a small
/// diffuse sender: position p_s and normal n_s from the G-buffer, outgoing radiance L_s from
/// the direct-lit buffer `direct` (whatever lit it: the environment through SSDO's direct
/// pass, and the shadow-mapped lights where the caller adds them), area A_s = π R² / N. Its
/// contribution to the receiver x (normal n) is that of a small patch,
///
///   L_ind(x) = ρ/π Σ_{blocked k} L_s · A_s · max(0, n_s·(x − p_s)/d) · max(0, n·(p_s − x)/d) / max(d², d_min²),
///
/// with d = |p_s − x| the true distance (the cosines are those of unit vectors) and only the
/// inverse square clamped, at d_min = 0.1 R ([`MIN_DISTANCE`]): a sender closer than d_min
/// gives cos·cos·A_s/d_min². A sender at d = 0 has no direction and gives nothing. The
/// matched truth is the ray-traced one-bounce light (`ssgi truth --quantity onebounce`).
pub fn ssdo_indirect_raw(
    g: &GBuffer,
    cam: &CameraMatrices,
    direct: &ColorImage,
    s: &SsdoSettings,
) -> ColorImage {
    let blocking = s.blocking(g, None, cam);
    let kernel = kernel(s.samples);
    let pattern = rotation_pattern();
    let area = std::f32::consts::PI * s.radius * s.radius / s.samples as f32;
    let d2_min = (MIN_DISTANCE * s.radius).powi(2);
    ColorImage::from_fn(g, |i, j, k| {
        let (p, n) = (g.position[k], g.normal[k]);
        let bias = s.bias + blocking.proj.depth_slope(p, n);
        let frame = TurnedBasis::new(
            n,
            std::f32::consts::TAU * pattern[blocking.proj.tile(i, j)][0],
        );
        let mut sum = Vec3::ZERO;
        for kv in &kernel {
            let w = frame.apply(*kv);
            let Some(idx) = blocking.blocker(p, w, kv[3], bias) else {
                continue; // not blocked: no sender
            };
            let f = sender_factor(p, n, g.position[idx], g.normal[idx], d2_min);
            sum += direct.value[idx] * (area * f);
        }
        g.albedo[k] * std::f32::consts::FRAC_1_PI * sum
    })
}

/// The geometric factor of a sender at p_s (normal n_s) for the receiver at x (normal n),
///
///   F = max(0, n_s·(x − p_s)/d) · max(0, n·(p_s − x)/d) / max(d², d_min²),  d = |x − p_s|,
///
/// 0 for d = 0 (see [`ssdo_indirect_raw`]); `d2_min` is d_min².
#[inline(always)]
pub fn sender_factor(x: Vec3, n: Vec3, ps: Vec3, ns: Vec3, d2_min: f32) -> f32 {
    let dv = x - ps;
    let d2 = dv.length_squared();
    if d2 == 0.0 {
        return 0.0;
    }
    // Unit-vector cosines with the true distance; only the inverse square is clamped.
    let d = d2.sqrt();
    let cos_s = (ns.dot(dv) / d).max(0.0);
    let cos_r = (n.dot(-dv) / d).max(0.0);
    cos_s * cos_r / d2.max(d2_min)
}

/// SSDO's indirect bounce, blurred when the settings ask for it; `direct` is the direct-lit
/// buffer the senders' radiance is read from (normally [`ssdo`]'s result).
pub fn ssdo_indirect(
    g: &GBuffer,
    cam: &CameraMatrices,
    direct: &ColorImage,
    s: &SsdoSettings,
) -> crate::Result<ColorImage> {
    s.validate()?;
    let raw = ssdo_indirect_raw(g, cam, direct, s);
    Ok(if s.blur {
        blur_color(g, &raw, &s.blur_settings)
    } else {
        raw
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sender inside the clamp (d < d_min = 0.1 R) gives cos·cos / d_min², not the
    /// cos·cos·d²/d_min⁴ that dividing the cosines by the clamped distance gave.
    #[test]
    fn a_sender_inside_the_clamp_gives_cos_cos_over_d_min_squared() {
        let r = 0.5f32;
        let d2_min = (MIN_DISTANCE * r).powi(2);
        let (x, n) = (Vec3::ZERO, Vec3::Y);
        let a = 0.6f32; // angle of the sender direction from the receiver's normal
        for d in [0.01f32, 0.03, 0.049] {
            let ps = Vec3::new(a.sin(), a.cos(), 0.0) * d;
            // The sender faces the receiver: cos_s = 1, cos_r = cos a.
            let ns = -ps.normalize();
            let f = sender_factor(x, n, ps, ns, d2_min);
            let expected = a.cos() / d2_min;
            assert!(
                (f - expected).abs() < 1e-4 * expected,
                "d {d}: {f} vs {expected}"
            );
        }
        // Outside the clamp it is the plain cos·cos/d².
        let d = 0.2f32;
        let ps = Vec3::new(a.sin(), a.cos(), 0.0) * d;
        let f = sender_factor(x, n, ps, -ps.normalize(), d2_min);
        assert!((f - a.cos() / (d * d)).abs() < 1e-4 * f);
        // Coincident points have no direction, and senders facing away give nothing.
        assert_eq!(sender_factor(x, n, x, Vec3::Y, d2_min), 0.0);
        assert_eq!(sender_factor(x, n, ps, ps.normalize(), d2_min), 0.0);
    }
}
