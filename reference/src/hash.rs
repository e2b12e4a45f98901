//! The integer hash every random number comes from (DESIGN.md, "Determinism").
//!
//! `pcg4d` of Jarzynski and Olano, "Hash Functions for GPU Rendering", JCGT 9(3), 2020: four
//! 32-bit inputs (pixel x, pixel y, sample index, seed) to four well-mixed 32-bit outputs. Only
//! wrapping u32 multiplications, additions, shifts and xors, so the WGSL twin gives the same
//! bits.

/// pcg4d: v = v·1664525 + 1013904223, then two rounds of cross-multiplication around one
/// xor-shift by 16.
#[inline(always)]
pub fn pcg4d(v: [u32; 4]) -> [u32; 4] {
    let mut v = v.map(|x| x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223));
    mix(&mut v);
    for x in &mut v {
        *x ^= *x >> 16;
    }
    mix(&mut v);
    v
}

#[inline(always)]
fn mix(v: &mut [u32; 4]) {
    v[0] = v[0].wrapping_add(v[1].wrapping_mul(v[3]));
    v[1] = v[1].wrapping_add(v[2].wrapping_mul(v[0]));
    v[2] = v[2].wrapping_add(v[0].wrapping_mul(v[1]));
    v[3] = v[3].wrapping_add(v[1].wrapping_mul(v[2]));
}

/// A u32 to a float uniformly distributed in [0, 1): the top 24 bits times 2⁻²⁴, exact in f32.
#[inline(always)]
pub fn unit_float(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / 16_777_216.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const PINNED_0: [u32; 4] = [251852841, 760645481, 850445371, 3542436074];
    const PINNED_1234: [u32; 4] = [908250390, 4044648920, 3775961919, 45698095];

    #[test]
    fn known_values() {
        // Pinned outputs (checked against an independent transcription of the paper's code):
        // if these change, every stored truth image and the WGSL twin disagree.
        assert_eq!(pcg4d([0, 0, 0, 0]), PINNED_0);
        assert_eq!(pcg4d([1, 2, 3, 4]), PINNED_1234);
    }

    #[test]
    fn outputs_are_uniform() {
        // Bucket 2¹⁶ consecutive sample indices into 16 bins: each bin within 5 % of its share.
        let mut bins = [0u32; 16];
        for s in 0..65536u32 {
            bins[(pcg4d([7, 3, s, 1])[0] >> 28) as usize] += 1;
        }
        for b in bins {
            assert!((b as f32 - 4096.0).abs() < 205.0, "{bins:?}");
        }
        assert!(unit_float(u32::MAX) < 1.0);
    }
}
