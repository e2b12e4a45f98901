//! Screen-space indirect lighting with a visibility bitmask (Therrien, Levesque and Gilet,
//! "Screen Space Indirect Lighting with Visibility Bitmask", 2023): the one-bounce light of
//! the visibility bitmask's slices ([`crate::ao::vbao`], whose settings it shares).
//!
//! Marching a slice as VB-AO does, each sample occludes the sectors between its front and back
//! surfaces; the sectors it occludes first — not already occluded by a nearer sample of the
//! slice — are the directions in which the receiver x sees that sample's surface. That
//! surface sends the radiance L_s of the direct-lit buffer (a Lambertian sender's radiance is
//! the same in every direction), when it faces x (n_s·(x − p_s) > 0). With the sectors'
//! cosine-weighted measure w_k = |n_p| (W(h_{k+1}) − W(h_k)) ([`crate::ao::slice::Slice`]) and
//! the normalization of VB-AO,
//!
//!   L_ind(x) = ρ Σ_slices Σ_samples [n_s·(x − p_s) > 0] L_s Σ_{k newly occluded} w_k
//!              / Σ_slices |n_p| (cos γ + γ sin γ),
//!
//! an estimate of ρ/π ∫ L(ω) cos θ dω over the directions the depth buffer occludes (the
//! sectors' measure over the whole's is the share of (1/π) ∫ cos θ dω). The paper's
//! implementation counts each newly occluded sector uniformly and weighs a sample by n·l and
//! n_s·(−l) (l towards the sample); here the sector measure carries the receiver's cosine
//! exactly, and the sender needs no cosine of its own. The matched truth is the ray-traced
//! one-bounce light (`ssgi truth --quantity onebounce`), as for SSDO's bounce, with the same
//! direct-lit senders.

use glam::Vec3;

use crate::ao::Projection;
use crate::ao::slice::{March, Slice, slice_directions};
use crate::ao::vbao::{VbaoSettings, sectors_measure, slab_sectors};
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::image::ColorImage;
use crate::settings::Settings;
use crate::ssdo::blur_color;

/// The bounce before the blur; `direct` is the direct-lit buffer the senders' radiance is
/// read from.
pub fn ssilvb_raw(
    g: &GBuffer,
    cam: &CameraMatrices,
    direct: &ColorImage,
    s: &VbaoSettings,
) -> ColorImage {
    let proj = Projection::new(cam);
    let dirs = slice_directions(s.slices);
    ColorImage::from_fn(g, |i, j, k| {
        let m = March::new(g, &proj, s.radius, s.steps, (i, j, k));
        let back = m.v * s.thickness;
        let (mut light, mut open) = (Vec3::ZERO, 0.0f32);
        let slices = s.slices as usize;
        for &dir in &dirs[m.tile * slices..(m.tile + 1) * slices] {
            let Some(slice) = Slice::new(m.v, m.n, dir) else {
                continue;
            };
            let sin_g = slice.gamma.sin();
            let mut mask = 0u32;
            m.for_each_sample(g, &proj, slice.screen, |side, idx, dv, r2| {
                let bits = slab_sectors(&slice, m.n, side, dv, r2, back);
                let new = bits & !mask;
                mask |= bits;
                // The sender faces the receiver: n_s·(x − p_s) = −n_s·D > 0.
                if new != 0 && g.normal[idx].dot(dv) < 0.0 {
                    light += direct.value[idx] * (slice.len * sectors_measure(&slice, new, sin_g));
                }
            });
            open += slice.open(sin_g);
        }
        if open > 0.0 {
            g.albedo[k] * light / open
        } else {
            Vec3::ZERO
        }
    })
}

/// The bounce, blurred by SSDO's colour blur when the settings ask for it.
pub fn ssilvb(
    g: &GBuffer,
    cam: &CameraMatrices,
    direct: &ColorImage,
    s: &VbaoSettings,
) -> crate::Result<ColorImage> {
    s.validate()?;
    let raw = ssilvb_raw(g, cam, direct, s);
    Ok(if s.blur {
        blur_color(g, &raw, &s.blur_settings)
    } else {
        raw
    })
}
