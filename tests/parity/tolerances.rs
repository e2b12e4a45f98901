//! The tolerances of every parity test, in one table, each with what sets it.

use super::Diff;

/// Bounds for one parity test.
#[derive(Clone, Debug)]
pub struct Tolerance {
    pub name: &'static str,
    /// Largest fraction of pixels whose coverage may differ.
    pub coverage_fraction: f64,
    /// Per channel-name prefix: bound on max |error| / (1 + |expected|).
    pub channel_max_scaled: &'static [(&'static str, f64)],
    /// Per channel-name prefix: bound on the 99.9th percentile of |error| (empty: none).
    pub channel_p999: &'static [(&'static str, f64)],
    /// Per channel-name prefix: (scaled error e, largest fraction of compared pixels above
    /// e), for the few pixels a rounding flip may move far (empty: none).
    pub channel_outliers: &'static [(&'static str, f64, f64)],
    /// Per integer channel: largest fraction of compared pixels that may differ.
    pub id_fraction: f64,
    /// Compare float channels only where this integer channel agrees.
    pub ids_agree: Option<&'static str>,
    /// What sets these bounds.
    pub why: &'static str,
}

impl Tolerance {
    pub fn check(&self, d: &Diff) -> Result<(), String> {
        // Two empty images agree on every pixel they compare: a test that compares nothing
        // proves nothing.
        if d.compared == 0 {
            return Err(format!(
                "no pixel was compared ({} pixels, none covered in both)",
                d.pixels
            ));
        }
        let cov = d.coverage_mismatch as f64 / d.pixels.max(1) as f64;
        if cov > self.coverage_fraction {
            return Err(format!(
                "coverage differs on {:.4} % of pixels (bound {:.4} %)",
                100.0 * cov,
                100.0 * self.coverage_fraction
            ));
        }
        for c in &d.channels {
            let bound = self
                .channel_max_scaled
                .iter()
                .find(|(prefix, _)| c.name.starts_with(prefix))
                .map(|b| b.1)
                .unwrap_or_else(|| {
                    panic!(
                        "tolerance {} has no bound for channel {}",
                        self.name, c.name
                    )
                });
            if c.max_scaled > bound {
                return Err(format!(
                    "channel {}: max scaled error {:.3e} > {bound:.1e}",
                    c.name, c.max_scaled
                ));
            }
            let p999 = self
                .channel_p999
                .iter()
                .find(|(prefix, _)| c.name.starts_with(prefix));
            if let Some((_, p)) = p999
                && c.p999 > *p
            {
                return Err(format!(
                    "channel {}: 99.9th percentile error {:.3e} > {p:.1e}",
                    c.name, c.p999
                ));
            }
            if let Some((_, e, fraction)) = self
                .channel_outliers
                .iter()
                .find(|(prefix, _, _)| c.name.starts_with(prefix))
            {
                let n = c.count_above(*e);
                if n as f64 > fraction * d.compared as f64 {
                    return Err(format!(
                        "channel {}: {n} of {} pixels have scaled error above {e:.0e} (bound {:.4} %)",
                        c.name,
                        d.compared,
                        100.0 * fraction
                    ));
                }
            }
        }
        for (name, n) in &d.id_mismatch {
            let frac = *n as f64 / d.compared.max(1) as f64;
            if frac > self.id_fraction {
                return Err(format!(
                    "channel {name}: {n} pixels differ ({:.4} %)",
                    100.0 * frac
                ));
            }
        }
        Ok(())
    }
}

/// G-buffer render pass vs the CPU rasterizer. Measured on lavapipe (Mesa 22.3.6): no coverage
/// mismatch on any shipped scene; 4 of 40 580 courtyard pixels see another (tied) primitive;
/// largest scaled errors P 5e-5 (slab), 2e-5 (plane), 2e-6 (courtyard), 5e-7 (Cornell box);
/// N 1.8e-4 (courtyard), 2e-7 elsewhere; Ng below 1e-7; albedo 0. Bounds are about 4× that.
pub const GBUFFER: Tolerance = Tolerance {
    name: "gbuffer",
    // Both snap to 1/256 pixel and apply the top-left rule; a vertex exactly on a snapping
    // boundary could still land one step apart after differently rounded viewport
    // transforms, flipping a silhouette pixel. None does on the shipped scenes.
    coverage_fraction: 1e-4,
    channel_max_scaled: &[
        // Positions and depth (metres, scaled by 1 + |x|): interpolation of view-space
        // vertices in f32 (GPU plane equations vs CPU barycentrics from the same unsnapped
        // screen positions); largest where the clipper cuts a 1 km plane at the far plane.
        ("P.", 2e-4),
        ("Z", 2e-4),
        // Shading normals: the same interpolation, normalized; largest on sub-pixel triangles
        // of the courtyard's fluted columns, whose vertex normals differ by up to 40°.
        ("N.", 1e-3),
        // Face normals: the same uploaded vector rotated and normalized (a few ulps).
        ("Ng.", 1e-6),
        // Albedo is copied, not computed.
        ("albedo.", 0.0),
    ],
    channel_p999: &[],
    channel_outliers: &[],
    // The same primitive wherever coverage agrees, except depth ties between coplanar
    // overlapping triangles, which f32 rounding of the interpolated depth decides (the test
    // checks that every differing pixel is such a tie).
    id_fraction: 5e-4,
    ids_agree: Some("primid"),
    why: "f32 interpolation on both sides; depth ties of coplanar triangles",
};

/// The G-buffer of a textured scene (living-room, 192×144). Measured on lavapipe (Mesa 22.3.6):
/// albedo max 2.5e-4 (1.5e-4 scaled), p99.9 1.0e-4; on llvmpipe GL max 2.4e-4, p99.9 1.7e-4;
/// no pixel above 1e-3 on either; positions, normals and ids as [`GBUFFER`]. The albedo is the base-colour map sampled by the same rule on both sides
/// (ssgi_reference::scene::texture), from the same 8-bit texels and sRGB table, at texture
/// coordinates the GPU interpolates itself (perspective-correct) where the CPU interpolates
/// them with its barycentrics: a few ulps apart, which the bilinear weights pass on (× the
/// texel contrast, at most 1) and a nearest-filtered texel boundary can turn into a whole
/// texel in a pixel whose centre lies on it.
pub const GBUFFER_TEXTURED: Tolerance = Tolerance {
    name: "gbuffer_textured",
    channel_max_scaled: &[
        ("P.", 2e-4),
        ("Z", 2e-4),
        ("N.", 1e-3),
        ("Ng.", 1e-6),
        ("albedo.", 1.0),
    ],
    channel_p999: &[("albedo.", 5e-4)],
    // About 7× the largest error measured; a pixel in a thousand may flip a nearest texel.
    channel_outliers: &[("albedo.", 1e-3, 1e-3)],
    why: "texture coordinates interpolated in f32 on both sides; nearest-texel ties",
    ..GBUFFER
};

/// SSAO (both variants) and HBAO fed the CPU's own G-buffer: the same operations in the same
/// order on the same f32 inputs, no transcendental but HBAO's per-direction sin and cos, which
/// come from the uploaded pattern. Measured on lavapipe and llvmpipe GL (Cornell box 192²,
/// courtyard 256×192, raw and blurred): bit-identical. Bound: 10⁻⁶ (a few ulps of an
/// accessibility), for an adapter that contracts a multiply-add; any mutation of the settings
/// moves pixels by 10⁻³ or more.
pub const AO_EXACT: Tolerance = Tolerance {
    name: "ao_exact",
    coverage_fraction: 0.0,
    channel_max_scaled: &[("Y", 1e-6)],
    channel_p999: &[("Y", 1e-6)],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "the same operations in the same order",
};

/// GTAO and VB-AO (and the unsharp mask, the sphere occluders, StarCraft II's SSAO) fed the
/// CPU's own G-buffer. Measured on lavapipe and llvmpipe GL (Cornell box 192², courtyard
/// 256×192, the shelves 128×96; raw and blurred): the unsharp mask ≤ 4.9e-6 scaled (its exp),
/// the spheres and StarCraft II's ≤ 3e-7 (bit-identical on lavapipe); GTAO ≤ 2.8e-4 (its
/// horizons' asin, now also of 2 − κ past the normal, and the arcs' cos), VB-AO ≤ 7.1e-5
/// scaled (its sectors compared as elevation keys: with an arcsine, lavapipe's asin flipped
/// whole sectors, 2.6e-2 at 42 pixels). Bound: 10⁻³ (3.6× GTAO's worst).
pub const AO: Tolerance = Tolerance {
    name: "ao",
    coverage_fraction: 0.0,
    // GTAO calls acos, cos and sin per slice; WGSL only promises a few ulps (absolute error
    // 2^-11 for acos near ±1 in the spec's accuracy table), and the arcs amplify that.
    channel_max_scaled: &[("Y", 1e-3)],
    channel_p999: &[("Y", 1e-3)],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "same inputs; WGSL transcendental precision (GTAO)",
};

/// The sphere occluders, GPU G-buffer → GPU pass against CPU G-buffer → CPU pass: where the
/// two G-buffers differ by rounding (see [`GBUFFER`]) a sampled pixel's sphere can fall on the
/// other side of R, and each sample stands for thousands of pixels, so such a pixel can move by
/// most of its accessibility. Measured on lavapipe and llvmpipe GL (Cornell box 192², courtyard
/// 256×192): the Cornell box within 3.2e-4 everywhere; on the courtyard p99.9 ≤ 9.5e-5, 10 of
/// 40 580 pixels above 10⁻³ on lavapipe (1 on GL), the largest 0.63 (0.46 scaled). Fed the CPU's
/// own G-buffer the pass is within 3e-7 of the CPU's ([`AO`]). Bounds: the 99.9th percentile at 10⁻³ and at most
/// 0.1 % of pixels above it; no bound on the few (a whole accessibility, 1).
pub const SPHERE_AO_PIPELINE: Tolerance = Tolerance {
    name: "sphere_ao_pipeline",
    coverage_fraction: 1e-4,
    channel_max_scaled: &[("Y", 1.0)],
    channel_p999: &[("Y", 1e-3)],
    channel_outliers: &[("Y", 1e-3, 1e-3)],
    id_fraction: 0.0,
    ids_agree: None,
    why: "a sample's sphere across R where the G-buffers differ by rounding, weighted by its window",
};

/// GPU G-buffer → GPU AO against CPU G-buffer → CPU AO. Measured on lavapipe and llvmpipe GL
/// (Cornell box 192², courtyard 256×192): Cornell box within 2e-4 everywhere (GTAO); on the
/// courtyard p99.9 ≤ 1.7e-4, and at most 9 of 40 580 pixels (0.022 %, GTAO on lavapipe)
/// above 1e-3 scaled, the largest 4.1e-2 (GTAO), 3.2e-2 (HBAO), 7.8e-3 (SSAO hemisphere);
/// VB-AO 9 pixels on lavapipe (largest 3.1e-2), none on GL.
pub const AO_PIPELINE: Tolerance = Tolerance {
    name: "ao_pipeline",
    coverage_fraction: 1e-4,
    // The two G-buffers differ by ~1e-6 m and at a few depth-tied pixels (see GBUFFER); where
    // a sample or horizon lands exactly on such a difference its comparison flips, which moves
    // that pixel by about one direction's worth (1/N_d = 0.125 for HBAO's 8, 0.06 scaled).
    // Bounds: max 0.1 (2.5× the worst), at most 0.1 % of pixels above 1e-3 (4.5× the worst),
    // and the 99.9th percentile at the level-1 precision.
    channel_max_scaled: &[("Y", 0.1)],
    channel_p999: &[("Y", 1e-3)],
    channel_outliers: &[("Y", 1e-3, 1e-3)],
    id_fraction: 0.0,
    ids_agree: None,
    why: "sample comparisons flipped by G-buffer rounding at a few pixels",
};

/// SSDO's passes (direct, marched, two-layer, indirect, raw and blurred) fed the CPU's own
/// G-buffer. Measured: bit-identical on lavapipe on the red-green scene (lat-long sky), the
/// Cornell box and the courtyard; on llvmpipe GL the indirect bounce within 1.8e-7 scaled
/// (p99.9 6e-8), everything else bit-identical.
pub const SSDO: Tolerance = Tolerance {
    name: "ssdo",
    coverage_fraction: 0.0,
    // The same operations in the same order on both sides; the bounce's sqrt and divisions
    // round within an ulp or two on GL. Bounds ~50× the worst: a sample direction landing in
    // another sky texel (atan2/acos rounded differently on some other adapter) would move a
    // pixel by up to L/16 and fail here, as it should be looked at.
    channel_max_scaled: &[("R", 1e-5), ("G", 1e-5), ("B", 1e-5)],
    channel_p999: &[("R", 1e-6), ("G", 1e-6), ("B", 1e-6)],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "same inputs; sky-texel choice at region boundaries",
};

/// SSDO with the prefiltered sky (`ssdo.prefilter`), fed the CPU's G-buffer: the levels are
/// the CPU's (uploaded), but the level λ = ½ log2(…) and the bilinear weights come from the
/// GPU's log2, atan2 and acos, a few ulps from the CPU's, and the texels they weigh differ
/// by up to 30 (the spots sky's discs against its sky). Since a sample's level is capped by
/// its elevation (the samples near the horizon read level 0, whose texel-to-texel steps are
/// the map's own, no longer blurred ones), the same rounding of the bilinear weights weighs
/// larger steps. Measured on lavapipe and llvmpipe GL (spots 128×96, red-green 96², the
/// test's own scene; N = 8 and 32, raw and blurred): max scaled 5.8e-4, p99.9 9.6e-4, mean
/// 3.7e-5 on both, all on spots at N = 8 raw (before the cap 1.44e-4, 2.1e-4, 3e-5). (On GL a
/// negative operand of `%`, which GLSL leaves undefined, once wrapped the bilinear columns
/// wrongly: 1.3e-2 scaled, caught here.) Bounds: max scaled 2e-3 (3.4×), p99.9 2e-3 (2×); the
/// mutations (one level coarser, nearest texel, the level fraction dropped, prefilter off,
/// the cap dropped) err by 2e-2 to 3.4.
pub const SSDO_PREFILTER: Tolerance = Tolerance {
    name: "ssdo_prefilter",
    coverage_fraction: 0.0,
    channel_max_scaled: &[("R", 2e-3), ("G", 2e-3), ("B", 2e-3)],
    channel_p999: &[("R", 2e-3), ("G", 2e-3), ("B", 2e-3)],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "the level and bilinear weights from the GPU's transcendentals",
};

/// The visibility bitmask's bounce (`ssilvb`) fed the CPU's G-buffer and direct-lit buffer:
/// its sectors compared as sines as VB-AO's, so the same sectors on both sides; each sector's
/// measure calls cos on the GPU, a few ulps off, times a sender's radiance. Measured on
/// lavapipe and llvmpipe GL (Cornell box 160², courtyard 192×144, the tests' own shelves
/// 128×96; raw and blurred): max 3.0e-5 scaled, p99.9 2.8e-5. Bounds: max 5e-4 scaled, p99.9 1e-4; the mutations (radius,
/// thickness, a 2 % dimmer direct buffer, sectors counted again, back-facing senders) err by
/// 4e-3 to 0.5.
pub const SSILVB: Tolerance = Tolerance {
    name: "ssilvb",
    coverage_fraction: 0.0,
    channel_max_scaled: &[("R", 5e-4), ("G", 5e-4), ("B", 5e-4)],
    channel_p999: &[("R", 1e-4), ("G", 1e-4), ("B", 1e-4)],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "same sectors; the sectors' measure from the GPU's cos",
};

/// The bounce on the GPU's own G-buffer against the CPU's (the same direct-lit buffer). The
/// G-buffers differ by ~1e-6 m; a sample whose sector test or facing test lands on that
/// difference hands its sectors to the next sample along the slice, a sender of another
/// radiance, and the spot-lit senders of the Cornell box are bright. Measured (lavapipe; GL):
/// Cornell box 160² 82 (170) of 25 600 pixels above 1e-3 scaled, p99.9 4.1e-3 (1.0e-2), max
/// 1.4e-2 (2.4e-2); courtyard 192×144 6 (7) of 22 817, max 6.9e-2 (0.15); level 1 within
/// 3.0e-5 everywhere (the shelves' pipeline too). Bounds: max 0.3, p99.9 2e-2, at most 1.5 % of
/// pixels above 1e-3 (about 2× the worst each); the radius 5 % long and the senders 10 %
/// dimmer fail them on every scene (`tests/gpu_ssilvb.rs`).
pub const SSILVB_PIPELINE: Tolerance = Tolerance {
    name: "ssilvb_pipeline",
    coverage_fraction: 1e-4,
    channel_max_scaled: &[("R", 0.3), ("G", 0.3), ("B", 0.3)],
    channel_p999: &[("R", 2e-2), ("G", 2e-2), ("B", 2e-2)],
    channel_outliers: &[
        ("R", 1e-3, 1.5e-2),
        ("G", 1e-3, 1.5e-2),
        ("B", 1e-3, 1.5e-2),
    ],
    id_fraction: 0.0,
    ids_agree: None,
    why: "sector owners moved by G-buffer rounding",
};

/// GPU G-buffer → GPU SSDO against the CPU pipeline: like [`AO_PIPELINE`], a sample whose
/// depth comparison lands on the G-buffers' rounding difference flips at a few pixels.
/// Measured on lavapipe and llvmpipe GL (direct, indirect, two-layer; red-green, Cornell box,
/// courtyard): p99.9 ≤ 6.2e-6; one pixel of 15 843 above 1e-3 scaled (two-layer courtyard on
/// GL, 1.65e-2), none elsewhere. Bounds: max 0.05 (3×), at most 0.05 % of pixels above 1e-3.
pub const SSDO_PIPELINE: Tolerance = Tolerance {
    name: "ssdo_pipeline",
    coverage_fraction: 1e-4,
    channel_max_scaled: &[("R", 0.05), ("G", 0.05), ("B", 0.05)],
    channel_p999: &[("R", 1e-3), ("G", 1e-3), ("B", 1e-3)],
    channel_outliers: &[("R", 1e-3, 5e-4), ("G", 1e-3, 5e-4), ("B", 1e-3, 5e-4)],
    id_fraction: 0.0,
    ids_agree: None,
    why: "sample comparisons flipped by G-buffer rounding at a few pixels",
};

/// Shadow-map depth rendered by the GPU against the CPU rasterizer: the G-buffer's rules
/// (same snapping and fill rule), depth only.
pub const SHADOW_DEPTH: Tolerance = Tolerance {
    name: "shadow_depth",
    coverage_fraction: 1e-4,
    // NDC depth interpolated in f32 on both sides (measured below 1e-6).
    channel_max_scaled: &[("Z", 1e-5)],
    channel_p999: &[],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "f32 depth interpolation; snapping ties at silhouettes",
};

/// Shadow-mapped direct light on the GPU against the CPU, same maps and G-buffer (level 1)
/// or the GPU's own maps (level 2).
///
/// Measured on lavapipe and llvmpipe GL (Cornell box, courtyard, the mixed point/directional/
/// spot scene; CPU maps and the GPU's own): within 5.1e-7 scaled everywhere, no lit/shadowed
/// flip. Bounds 20× that: a flip (a depth comparison within rounding of the bias) would fail
/// here and be looked at.
pub const DIRECT_LIGHTS: Tolerance = Tolerance {
    name: "direct_lights",
    coverage_fraction: 1e-4,
    channel_max_scaled: &[("R", 1e-5), ("G", 1e-5), ("B", 1e-5)],
    channel_p999: &[("R", 1e-5), ("G", 1e-5), ("B", 1e-5)],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "lit/shadowed flips where a depth comparison is within rounding",
};

/// The back layer of the two-layer G-buffer: [`GBUFFER`]'s bounds, except that a fragment
/// whose depth lies within rounding of the peel threshold (front depth + ε, each side with its
/// own front depth) is kept on one side and discarded on the other, so a few more pixels see
/// another primitive. Measured: 43 of 15 798 courtyard pixels (0.27 %), 0 on the Cornell box.
pub const GBUFFER_BACK: Tolerance = Tolerance {
    name: "gbuffer_back",
    id_fraction: 5e-3,
    ..GBUFFER
};

/// RSM texels rendered by the GPU against the CPU rasterizer: the G-buffer's rules; positions
/// interpolated in f32; flux from the same texel formula (pow and normalize rounded by WGSL).
/// The flux is compared in units of the reference view's largest texel flux
/// (`tests/gpu_rsm.rs`' `images`: a spot's texels carry ~10⁻³ W, a directional light's
/// ~0.1 W), so that every Φ bound is a fraction of a texel's flux whatever the light. Texels
/// carry no primitive id; a handful (depth ties of coplanar triangles, as in GBUFFER) see
/// another surface, whose error is that of another texel. Measured on lavapipe and llvmpipe
/// GL: Cornell box within 2e-6 m and 3.6e-7 of a texel's flux everywhere (p99.9 the same, the
/// mixed lights' eight views too); courtyard p99.9 2.6e-4 m, 0 in Φ, and its 2 tied texels of
/// 7 887 (0.025 %; scaled error P 0.33, N 1.0, Φ 0.11). Bounds: Φ p99.9 2e-6 (5.6×), at most
/// 0.1 % of texels above 10⁻³ of a texel's flux (the tied ones: a light 2 % brighter moves
/// every texel past it), any texel within one texel's flux (max scaled 1: a tied texel's
/// error is at most another texel's flux); positions and normals as before.
pub const RSM: Tolerance = Tolerance {
    name: "rsm",
    coverage_fraction: 1e-4,
    channel_max_scaled: &[("P.", 1.0), ("N.", 2.0), ("Phi.", 1.0)],
    channel_p999: &[("P.", 1e-3), ("N.", 1e-6), ("Phi.", 2e-6)],
    channel_outliers: &[("P.", 1e-3, 1e-3), ("N.", 1e-3, 1e-3), ("Phi.", 1e-3, 1e-3)],
    id_fraction: 0.0,
    ids_agree: None,
    why: "f32 interpolation; WGSL pow rounding in the texel's solid angle",
};

/// [`RSM`] on a textured scene (living-room, 128² maps): each texel's flux is ρ at its surface
/// point times the light through it, ρ sampled from the base-colour map at texture coordinates
/// interpolated on each side (see [`GBUFFER_TEXTURED`]: ~1.5e-4 relative). Measured on
/// lavapipe and llvmpipe GL, in units of a view's largest texel flux: p99.9 1.4e-4 (the
/// spot's view; the lamp's six views ≤ 8e-5), 4 texels of the lamp's second view above 10⁻³
/// (max 0.30: texels at a texture seam). Bound on Φ's p99.9: 5e-4 (3.5×); the rest as RSM.
pub const RSM_TEXTURED: Tolerance = Tolerance {
    name: "rsm_textured",
    channel_p999: &[("P.", 1e-3), ("N.", 1e-6), ("Phi.", 5e-4)],
    why: "f32 interpolation of positions and texture coordinates; WGSL pow rounding",
    ..RSM
};

/// Indirect light from the CPU's RSM views, CPU G-buffer on both sides: the same loops in the
/// same order over the same f32 inputs. Measured (256² Cornell box, 256×192 courtyard, 32²
/// maps, lavapipe): Cornell box bit-identical; courtyard max scaled 4.3e-5, p99.9 4.1e-6
/// (lavapipe's LLVM contracts multiply-adds; llvmpipe GL is within 1e-7). VPL shooting
/// (128×96 courtyard, 128² map): max scaled 1.1e-4, p99.9 4.5e-6 — a VPL next to its receiver
/// (the 1/d⁴ of E_p) amplifies the rounding most. Bounds ~7× and ~5×
/// above that; the weakest mutation (one gather sample of 400 dropped) moves a pixel by
/// 2.4e-3 scaled (courtyard, radius 0.5).
pub const RSM_INDIRECT: Tolerance = Tolerance {
    name: "rsm_indirect",
    coverage_fraction: 0.0,
    channel_max_scaled: &[("R", 3e-4), ("G", 3e-4), ("B", 3e-4)],
    channel_p999: &[("R", 2e-5), ("G", 2e-5), ("B", 2e-5)],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "same inputs and operations; f32 rounding (contracted multiply-adds) in the sums",
};

/// [`RSM_INDIRECT`] with the occlusion test (`rsm::occlusion`, 8 steps): the same sums, and
/// a sample of the march whose projection falls within rounding of a pixel edge reads the
/// neighbour's depth on one side only, so a pixel light can be blocked on one side and not
/// on the other. Measured on lavapipe (128² Cornell box, 128×96 courtyard, 64² maps, gather,
/// interpolated, shooting, multires): the box bit-identical; the courtyard's gather one pixel
/// at 7.7e-4 scaled, p99.9 3.3e-6. Bounds: at most 0.5 % of pixels over RSM_INDIRECT's 3e-4,
/// none over 1e-2 (a few pixel lights of one pixel); the weakest mutation (blocked only 50 %
/// behind a surface) moves pixels by 0.28 scaled.
pub const RSM_OCCLUSION: Tolerance = Tolerance {
    name: "rsm_occlusion",
    coverage_fraction: 0.0,
    channel_max_scaled: &[("R", 1e-2), ("G", 1e-2), ("B", 1e-2)],
    channel_p999: &[("R", 2e-5), ("G", 2e-5), ("B", 2e-5)],
    channel_outliers: &[("R", 3e-4, 0.005), ("G", 3e-4, 0.005), ("B", 3e-4, 0.005)],
    id_fraction: 0.0,
    ids_agree: None,
    why: "RSM_INDIRECT's rounding, and march samples on a pixel edge reading either pixel's depth",
};

/// The whole GPU RSM pipeline (GPU G-buffer → GPU maps → GPU pass) against the whole CPU
/// pipeline: the passes' rounding ([`RSM_INDIRECT`]) on top of the G-buffers' and the maps'
/// ([`GBUFFER`], [`RSM`]); a map texel that sees another surface (a depth tie) moves the
/// receivers near it, so the maximum is loose and the 99.9th percentile is what binds.
/// Measured on lavapipe (128² Cornell box, 128×96 courtyard, 64² maps, gather, interpolated,
/// shooting and multires): max scaled 5.8e-4 (Cornell), 2.6e-3 (courtyard gather), p99.9
/// ≤ 3.2e-6 (Cornell) and ≤ 6.7e-5 (courtyard; llvmpipe GL 7.6e-5); no patch decision moved the multires image
/// further. The mutation (lights 2 % brighter) moves p99.9 by ≥ 4.0e-3. Bounds: max scaled
/// 1e-2 (4× the worst), p99.9 5e-4 (7× above the worst, 8× below the mutation).
pub const RSM_PIPELINE: Tolerance = Tolerance {
    name: "rsm_pipeline",
    coverage_fraction: 1e-4,
    channel_max_scaled: &[("R", 1e-2), ("G", 1e-2), ("B", 1e-2)],
    channel_p999: &[("R", 5e-4), ("G", 5e-4), ("B", 5e-4)],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "G-buffer and map rounding; a texel's depth tie moves nearby receivers",
};

/// The harness's own bounds can fail: nothing compared, and too many outliers.
#[test]
fn harness_fails_on_no_pixels_and_on_too_many_outliers() {
    use ssgi::reference::image::{Channel, Image};
    let image = |cover: f32, y: Vec<f32>| {
        let mut img = Image::new(y.len() as u32, 1);
        img.push(Channel::f32("A", vec![cover; y.len()]));
        img.push(Channel::f32("Y", y));
        img
    };
    let tol = Tolerance {
        name: "test",
        coverage_fraction: 1.0,
        channel_max_scaled: &[("Y", 1.0)],
        channel_p999: &[],
        channel_outliers: &[("Y", 1e-3, 0.01)],
        id_fraction: 0.0,
        ids_agree: None,
        why: "harness test",
    };
    let zeros = vec![0.0; 1000];
    // Nothing covered: nothing compared, a failure.
    let d = super::diff(&image(0.0, zeros.clone()), &image(0.0, zeros.clone()), None);
    assert!(tol.check(&d).unwrap_err().contains("no pixel was compared"));
    // 10 of 1000 pixels off by 0.01: at the 1 % bound, passes; 11 fail.
    let off = |n: usize| {
        (0..1000)
            .map(|k| if k < n { 0.01 } else { 0.0 })
            .collect::<Vec<f32>>()
    };
    let d = super::diff(&image(1.0, zeros.clone()), &image(1.0, off(10)), None);
    assert!(tol.check(&d).is_ok(), "{d}");
    let d = super::diff(&image(1.0, zeros.clone()), &image(1.0, off(11)), None);
    assert!(tol.check(&d).unwrap_err().contains("11 of 1000"), "{d}");
}

/// The lab's AO passes in Chromium's WebGPU (Dawn, on SwiftShader without a GPU) fed the
/// reference's G-buffer, against the CPU reference (`tests/lab_browser.rs`, Cornell box 64²).
/// Measured: SSAO and its hemisphere variant bit-identical, GTAO within 9.3e-5 at 0.5 m (at
/// 1 m, 9 pixels above 1e-3, the largest 2.3e-2, 1.2e-2 scaled); HBAO at 17 of
/// 4 096 pixels (0.41 %) above 1e-3, the largest 1.07e-2 (5.7e-3 scaled), p99.9 8.2e-3 — one
/// horizon step's comparison flipped at a pixel where it is marginal: Dawn's SwiftShader
/// rounds the same arithmetic differently (contracted multiply-adds and its `sin`, within
/// WGSL's accuracy rules), which lavapipe and GL do not. Bounds: max 0.05 scaled (9× the
/// worst HBAO, 4× the worst GTAO: a few directions' worth), at most 1 % of pixels above 1e-3
/// (2.4×).
pub const AO_DAWN: Tolerance = Tolerance {
    name: "ao_dawn",
    coverage_fraction: 0.0,
    channel_max_scaled: &[("Y", 0.05)],
    channel_p999: &[],
    channel_outliers: &[("Y", 1e-3, 1e-2)],
    id_fraction: 0.0,
    ids_agree: None,
    why: "Dawn/SwiftShader rounding flips a marginal horizon comparison at a few pixels",
};

/// SSDO (direct, marched, two-layer) in Dawn against the CPU reference, as [`AO_DAWN`].
/// Measured (Cornell box 64²): on the scene's camera 1–2 of 4 096 pixels above 1e-3, on the
/// 15° orbit 7 of 3 904 (0.18 %), each by 9.1e-3: exactly one of 16 samples' sky light through
/// the albedo (ρ L / N), a blocking test flipped. Bounds: max 0.05 scaled (5 samples' worth),
/// at most 0.5 % of pixels above 1e-3 (2.8×), and p99.9 within one sample's share (1e-2).
pub const SSDO_DAWN: Tolerance = Tolerance {
    name: "ssdo_dawn",
    coverage_fraction: 0.0,
    channel_max_scaled: &[("R", 0.05), ("G", 0.05), ("B", 0.05)],
    channel_p999: &[("R", 1e-2), ("G", 1e-2), ("B", 1e-2)],
    channel_outliers: &[("R", 1e-3, 5e-3), ("G", 1e-3, 5e-3), ("B", 1e-3, 5e-3)],
    id_fraction: 0.0,
    ids_agree: None,
    why: "Dawn/SwiftShader rounding flips a marginal blocking test at a pixel or two",
};

/// The RSM gather in Dawn against the CPU reference (`tests/lab_browser.rs`, Cornell box 64²,
/// 128² maps). Measured: bit-identical (the gather has no comparison a rounding could flip,
/// and E_p's arithmetic came out the same). Bounds at the level-1 SSDO's: max 1e-5 scaled,
/// p99.9 1e-6.
pub const RSM_DAWN: Tolerance = Tolerance {
    name: "rsm_dawn",
    coverage_fraction: 0.0,
    channel_max_scaled: &[("R", 1e-5), ("G", 1e-5), ("B", 1e-5)],
    channel_p999: &[("R", 1e-6), ("G", 1e-6), ("B", 1e-6)],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "same inputs and operations; a contraction of E_p's products would move it by ulps",
};

/// The reprojection pass fed the CPU's G-buffer: the same affine transforms and one
/// projective divide in f32; WGSL's matrix products may fuse or reorder the multiply-adds, a
/// few ulps of the world position (≈ 3 m), which the projection turns into ≈ 10⁻⁵ px.
pub const REPROJECTION: Tolerance = Tolerance {
    name: "reprojection",
    coverage_fraction: 0.0,
    channel_max_scaled: &[("M", 1e-4), ("D", 1e-5), ("N", 1e-5)],
    channel_p999: &[],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "same inputs; f32 matrix products in another order",
};

/// The accumulation pass fed the CPU's own image, reprojection and history: bilinear weights,
/// a 3×3 mean and variance and one blend, in f32 in the same order; its rejection compares
/// depths and cosines with thresholds, which the inputs (the same bits) decide alike.
pub const ACCUMULATE: Tolerance = Tolerance {
    name: "accumulate",
    coverage_fraction: 0.0,
    channel_max_scaled: &[
        ("Y", 1e-5),
        ("R", 1e-5),
        ("G", 1e-5),
        ("B", 1e-5),
        ("count", 1e-6),
    ],
    channel_p999: &[],
    channel_outliers: &[],
    id_fraction: 0.0,
    ids_agree: None,
    why: "same inputs; WGSL sqrt and fused multiply-adds",
};

/// The whole sequence on the GPU (G-buffer, the technique, motion vectors, accumulation, the
/// history kept on the GPU) against the whole sequence on the CPU, over five frames: the
/// technique's pipeline differences (see [`AO_PIPELINE`]) enter each frame and the history
/// carries them on with weight 1 − α, so a flipped pixel stays flipped for a few frames.
pub const TEMPORAL_PIPELINE: Tolerance = Tolerance {
    name: "temporal_pipeline",
    coverage_fraction: 1e-4,
    channel_max_scaled: &[("Y", 0.1), ("count", 0.5)],
    channel_p999: &[("Y", 2e-3)],
    channel_outliers: &[("Y", 1e-3, 3e-3)],
    id_fraction: 0.0,
    ids_agree: None,
    why: "the technique's pipeline flips, carried by the history",
};
