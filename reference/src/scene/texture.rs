//! Base-colour textures and the one rule by which every backend samples them.
//!
//! A texture is an 8-bit sRGB image (glTF 2.0 §3.9.2: `baseColorTexture` is sRGB-encoded;
//! OBJ's `map_Kd` is read the same way) with a sampler (wrap mode per axis, magnification
//! filter) and an affine texture-coordinate transform (`KHR_texture_transform`). The albedo
//! at a surface point is
//!
//!   ρ(x) = factor · T(M·(u, v, 1)),
//!
//! T sampled at **level of detail 0**: the G-buffer holds the albedo at the pixel centre's
//! surface point, as it holds the position and the normal there, and the truth reads the
//! texel at its ray's hit point. There are no mipmaps, so a minified texture aliases in the
//! G-buffer exactly as a point-sampled position would; the truth's many rays per pixel average
//! it. The rule, shared by the CPU ([`AlbedoMap::sample`]) and the GPU
//! (`gpu/shaders/common/texture.wgsl`):
//!
//! - (u, v) = (0, 0) is the top-left corner of the image's first row, (1, 1) the bottom-right
//!   (glTF's convention; OBJ's `vt` has v upwards and is flipped on loading);
//! - texel (i, j) has its centre at ((i + ½)/W, (j + ½)/H);
//! - nearest: the texel (⌊uW⌋, ⌊vH⌋); linear: x = uW − ½, y = vH − ½, the four texels
//!   (⌊x⌋ + {0, 1}, ⌊y⌋ + {0, 1}) weighed (1 − f, f) per axis with f = x − ⌊x⌋;
//! - each texel index is wrapped by its axis' mode: repeat (i mod W), clamp to edge
//!   (clamp(i, 0, W − 1)) or mirrored repeat (i mod 2W, reflected into 0..W);
//! - each texel's 8-bit code is decoded to linear by [`SRGB_TO_LINEAR`] (the sRGB EOTF of
//!   IEC 61966-2-1, tabulated once so that both backends read the same 256 f32 values)
//!   **before** filtering; alpha is ignored (every surface is opaque).

use glam::{Vec2, Vec3};

/// How a texture coordinate outside [0, 1] maps into the image (glTF's sampler modes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Wrap {
    #[default]
    Repeat,
    ClampToEdge,
    MirroredRepeat,
}

impl Wrap {
    /// The texel index i (any integer) wrapped into 0..n.
    #[inline]
    pub fn index(self, i: i64, n: u32) -> u32 {
        let n = n as i64;
        let k = match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::ClampToEdge => i.clamp(0, n - 1),
            Wrap::MirroredRepeat => {
                let m = i.rem_euclid(2 * n);
                if m < n { m } else { 2 * n - 1 - m }
            }
        };
        k as u32
    }

    /// The code the GPU's map records carry (gpu/shaders/common/texture.wgsl).
    pub fn code(self) -> u32 {
        match self {
            Wrap::Repeat => 0,
            Wrap::ClampToEdge => 1,
            Wrap::MirroredRepeat => 2,
        }
    }
}

/// The magnification filter (glTF's `magFilter`; its `minFilter` has nothing to choose
/// between without mipmaps beyond the same two).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Filter {
    Nearest,
    #[default]
    Linear,
}

/// An 8-bit sRGB image, row-major, row 0 at the top, four bytes per texel (alpha unused).
#[derive(Clone, Debug, PartialEq)]
pub struct TextureImage {
    /// Where it came from (a file, or `images[2]` of a glTF), for messages.
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[u8; 4]>,
}

impl TextureImage {
    /// The linear RGB of texel (i, j), both in range.
    #[inline]
    pub fn linear(&self, i: u32, j: u32) -> Vec3 {
        let t = self.texels[(j * self.width + i) as usize];
        Vec3::new(
            SRGB_TO_LINEAR[t[0] as usize],
            SRGB_TO_LINEAR[t[1] as usize],
            SRGB_TO_LINEAR[t[2] as usize],
        )
    }
}

/// One material's base-colour map: an image of the mesh's, its sampler and its transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlbedoMap {
    /// Index into [`super::Mesh::images`].
    pub image: u32,
    pub wrap_s: Wrap,
    pub wrap_t: Wrap,
    pub filter: Filter,
    /// The affine map (u, v) ↦ (m₀u + m₁v + m₂, m₃u + m₄v + m₅), `m = transform`.
    pub transform: [f32; 6],
}

/// Texel coordinates are clamped to ±2²⁴, where f32 stops counting integers (both backends).
pub const TEXEL_LIMIT: f32 = 16_777_216.0;

/// The identity texture-coordinate transform.
pub const IDENTITY_TRANSFORM: [f32; 6] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0];

impl AlbedoMap {
    /// A map of `image` with glTF's default sampler (repeat, linear) and no transform.
    pub fn new(image: u32) -> AlbedoMap {
        AlbedoMap {
            image,
            wrap_s: Wrap::Repeat,
            wrap_t: Wrap::Repeat,
            filter: Filter::Linear,
            transform: IDENTITY_TRANSFORM,
        }
    }

    /// `KHR_texture_transform`'s matrix T · R · S: (u, v) scaled, then rotated by `rotation`
    /// radians (counter-clockwise in the image, i.e. clockwise in (u, v) with v downwards),
    /// then offset. The extension's own definition:
    ///   [1 0 ox; 0 1 oy] · [cos r  sin r; −sin r  cos r] · [sx 0; 0 sy].
    pub fn khr_transform(offset: [f32; 2], rotation: f32, scale: [f32; 2]) -> [f32; 6] {
        let (s, c) = rotation.sin_cos();
        [
            c * scale[0],
            s * scale[1],
            offset[0],
            -s * scale[0],
            c * scale[1],
            offset[1],
        ]
    }

    /// The transformed texture coordinates of `uv`.
    #[inline]
    pub fn transformed(&self, uv: Vec2) -> Vec2 {
        let m = &self.transform;
        Vec2::new(
            m[0] * uv.x + m[1] * uv.y + m[2],
            m[3] * uv.x + m[4] * uv.y + m[5],
        )
    }

    /// T(M·uv) of `image` by the module's rule: linear RGB.
    pub fn sample(&self, image: &TextureImage, uv: Vec2) -> Vec3 {
        let uv = self.transformed(uv);
        let (w, h) = (image.width, image.height);
        let texel = |i: i64, j: i64| image.linear(self.wrap_s.index(i, w), self.wrap_t.index(j, h));
        match self.filter {
            Filter::Nearest => texel(
                (uv.x * w as f32).floor().clamp(-TEXEL_LIMIT, TEXEL_LIMIT) as i64,
                (uv.y * h as f32).floor().clamp(-TEXEL_LIMIT, TEXEL_LIMIT) as i64,
            ),
            Filter::Linear => {
                // Texel centres at half-integers: x = uW − ½.
                let x = (uv.x * w as f32 - 0.5).clamp(-TEXEL_LIMIT, TEXEL_LIMIT);
                let y = (uv.y * h as f32 - 0.5).clamp(-TEXEL_LIMIT, TEXEL_LIMIT);
                let (x0, y0) = (x.floor(), y.floor());
                let (fx, fy) = (x - x0, y - y0);
                let (i, j) = (x0 as i64, y0 as i64);
                let top = texel(i, j) * (1.0 - fx) + texel(i + 1, j) * fx;
                let bottom = texel(i, j + 1) * (1.0 - fx) + texel(i + 1, j + 1) * fx;
                top * (1.0 - fy) + bottom * fy
            }
        }
    }
}

/// sRGB EOTF of the 8-bit code c: s = c/255; s/12.92 for s ≤ 0.04045, ((s + 0.055)/1.055)^2.4
/// above (IEC 61966-2-1), computed in f64 and rounded once to f32. The GPU receives this table
/// (gpu/src/texture.rs), so both backends decode a code to the same bits.
pub static SRGB_TO_LINEAR: std::sync::LazyLock<[f32; 256]> = std::sync::LazyLock::new(|| {
    std::array::from_fn(|c| {
        let s = c as f64 / 255.0;
        (if s <= 0.04045 {
            s / 12.92
        } else {
            ((s + 0.055) / 1.055).powf(2.4)
        }) as f32
    })
});

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_table_is_the_eotf() {
        // Spot values of the standard's curve (to 5 digits) and its ends.
        for (c, want) in [(10u8, 0.0030353), (64, 0.051269), (200, 0.57758)] {
            assert!((SRGB_TO_LINEAR[c as usize] - want).abs() < 2e-6, "code {c}");
        }
        assert!(SRGB_TO_LINEAR.windows(2).all(|w| w[0] < w[1]), "increasing");
        assert_eq!(SRGB_TO_LINEAR[0], 0.0);
        assert_eq!(SRGB_TO_LINEAR[255], 1.0);
        // Mid-grey code 128 is about 21.6 % linear, not 50 %.
        assert!((SRGB_TO_LINEAR[128] - 0.2159).abs() < 1e-4);
    }

    #[test]
    fn wrap_modes() {
        let r: Vec<u32> = (-5..7).map(|i| Wrap::Repeat.index(i, 3)).collect();
        assert_eq!(r, [1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0]);
        let c: Vec<u32> = (-2..5).map(|i| Wrap::ClampToEdge.index(i, 3)).collect();
        assert_eq!(c, [0, 0, 0, 1, 2, 2, 2]);
        let m: Vec<u32> = (-4..8).map(|i| Wrap::MirroredRepeat.index(i, 3)).collect();
        // The image and its mirror image alternate: texel −1 is texel 0, texel 3 is texel 2.
        assert_eq!(m, [2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0, 1]);
    }

    fn two_by_one() -> TextureImage {
        TextureImage {
            name: "test".into(),
            width: 2,
            height: 1,
            texels: vec![[0, 0, 0, 255], [255, 128, 255, 255]],
        }
    }

    #[test]
    fn linear_filter_weighs_texel_centres() {
        let img = two_by_one();
        let mut map = AlbedoMap::new(0);
        map.wrap_s = Wrap::ClampToEdge;
        // At a texel centre, that texel exactly.
        assert_eq!(map.sample(&img, Vec2::new(0.25, 0.5)), Vec3::ZERO);
        assert_eq!(map.sample(&img, Vec2::new(0.75, 0.5)), img.linear(1, 0));
        // Halfway between the centres, the mean of the two decoded values (not the decoded
        // mean of the codes).
        let mid = map.sample(&img, Vec2::new(0.5, 0.5));
        assert!((mid - img.linear(1, 0) * 0.5).length() < 1e-6);
        // Repeat wraps the left edge onto the last texel.
        map.wrap_s = Wrap::Repeat;
        let edge = map.sample(&img, Vec2::new(0.0, 0.5));
        assert!((edge - img.linear(1, 0) * 0.5).length() < 1e-6);
    }

    #[test]
    fn nearest_filter_and_transform() {
        let img = two_by_one();
        let mut map = AlbedoMap::new(0);
        map.filter = Filter::Nearest;
        assert_eq!(map.sample(&img, Vec2::new(0.49, 0.0)), Vec3::ZERO);
        assert_eq!(map.sample(&img, Vec2::new(0.51, 0.0)), img.linear(1, 0));
        // Offset by half the image: the texels swap.
        map.transform = AlbedoMap::khr_transform([0.5, 0.0], 0.0, [1.0, 1.0]);
        assert_eq!(map.sample(&img, Vec2::new(0.1, 0.0)), img.linear(1, 0));
        // A quarter turn maps (1, 0) to (0, -1) and (0, 1) to (1, 0).
        let m = AlbedoMap {
            transform: AlbedoMap::khr_transform(
                [0.0, 0.0],
                std::f32::consts::FRAC_PI_2,
                [1.0, 1.0],
            ),
            ..map
        };
        let a = m.transformed(Vec2::X);
        let b = m.transformed(Vec2::Y);
        assert!((a - Vec2::new(0.0, -1.0)).length() < 1e-6, "{a}");
        assert!((b - Vec2::new(1.0, 0.0)).length() < 1e-6, "{b}");
    }
}
