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
    /// Per integer channel: largest fraction of compared pixels that may differ.
    pub id_fraction: f64,
    /// Compare float channels only where this integer channel agrees.
    pub ids_agree: Option<&'static str>,
    /// What sets these bounds.
    pub why: &'static str,
}

impl Tolerance {
    pub fn check(&self, d: &Diff) -> Result<(), String> {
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
    // The same primitive wherever coverage agrees, except depth ties between coplanar
    // overlapping triangles, which f32 rounding of the interpolated depth decides (the test
    // checks that every differing pixel is such a tie).
    id_fraction: 5e-4,
    ids_agree: Some("primid"),
    why: "f32 interpolation on both sides; depth ties of coplanar triangles",
};
