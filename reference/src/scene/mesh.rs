//! The triangle soup both backends draw and the truth traces, whatever file it came from
//! (OBJ + MTL through [`super::obj`], glTF 2.0 through [`super::gltf`]).
//!
//! Triangle t has vertices 3t, 3t+1, 3t+2 and primitive id t. Its albedo is a constant factor
//! times, where it has one, a base-colour map sampled at the interpolated texture coordinates
//! by the rule of [`super::texture`]:
//!
//!   ρ(t, b) = `albedo[t]` · T_map(t)(b₀ uv₀ + b₁ uv₁ + b₂ uv₂), map(t) = `map[t]`.

use std::cmp::Ordering;

use glam::{Vec2, Vec3};

use crate::scene::texture::{AlbedoMap, TextureImage};
use crate::scene::texture_file::MAX_TEXELS;

/// Albedo of faces without a material, or of a material without `Kd`.
pub const DEFAULT_ALBEDO: Vec3 = Vec3::splat(0.8);

/// `map[t]` of a triangle without a base-colour map.
pub const NO_MAP: u32 = u32::MAX;

/// A triangle soup: triangle `t` has vertices `3t, 3t+1, 3t+2`; its primitive id is `t`.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// World-space vertex positions, metres, three per triangle.
    pub positions: Vec<Vec3>,
    /// Unit shading normals, three per triangle (the face normal where the file has none).
    pub normals: Vec<Vec3>,
    /// Texture coordinates, three per triangle ((0, 0) where the file has none).
    pub texcoords: Vec<Vec2>,
    /// Linear RGB albedo factor, one per triangle.
    pub albedo: Vec<Vec3>,
    /// The base-colour map of each triangle: an index into `maps`, or [`NO_MAP`].
    pub map: Vec<u32>,
    /// Base-colour maps (image, sampler, transform).
    pub maps: Vec<AlbedoMap>,
    /// The images the maps read.
    pub images: Vec<TextureImage>,
    /// Number of zero-area triangles that were skipped.
    pub degenerate_skipped: usize,
    /// What the loader skipped or ignored (primitive modes, alpha, …), one line each, for the
    /// command line to show.
    pub notes: Vec<String>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.albedo.len()
    }

    /// The three vertices of triangle `t`.
    #[inline]
    pub fn triangle(&self, t: usize) -> [Vec3; 3] {
        [
            self.positions[3 * t],
            self.positions[3 * t + 1],
            self.positions[3 * t + 2],
        ]
    }

    /// Unit face normal of triangle `t` in world space, (p₁ − p₀) × (p₂ − p₀) normalised: the
    /// winding decides its side; the G-buffer orients it towards the camera.
    #[inline]
    pub fn face_normal(&self, t: usize) -> Vec3 {
        let [a, b, c] = self.triangle(t);
        (b - a).cross(c - a).normalize()
    }

    /// Append a texture image and return its index, unless the mesh's images would then hold
    /// more than [`MAX_TEXELS`] texels in all (a message saying so).
    pub fn add_image(&mut self, image: TextureImage) -> Result<u32, String> {
        let held: u64 = self
            .images
            .iter()
            .map(|i| i.width as u64 * i.height as u64)
            .sum();
        if held + image.width as u64 * image.height as u64 > MAX_TEXELS {
            return Err(format!(
                "the textures hold more than {MAX_TEXELS} texels in all"
            ));
        }
        self.images.push(image);
        Ok(self.images.len() as u32 - 1)
    }

    /// Whether any triangle has a base-colour map.
    pub fn is_textured(&self) -> bool {
        !self.maps.is_empty()
    }

    /// The albedo ρ(t, b) of triangle `t` at barycentrics `b` (see the module docs). A
    /// triangle without a map returns its factor, untouched by `b`.
    #[inline]
    pub fn albedo_at(&self, t: usize, b: Vec3) -> Vec3 {
        let factor = self.albedo[t];
        let Some(map) = self.maps.get(self.map[t] as usize) else {
            return factor;
        };
        let uv = &self.texcoords[3 * t..3 * t + 3];
        let uv = uv[0] * b.x + uv[1] * b.y + uv[2] * b.z;
        factor * map.sample(&self.images[map.image as usize], uv)
    }

    /// Append an untextured triangle unless it is degenerate; `normals` of `None` means "use
    /// the face normal".
    pub fn push(&mut self, p: [Vec3; 3], normals: Option<[Vec3; 3]>, albedo: Vec3) {
        self.push_textured(p, normals, [Vec2::ZERO; 3], albedo, NO_MAP);
    }

    /// Append a triangle with texture coordinates `uv` and base-colour map `map` (an index
    /// into `maps`, or [`NO_MAP`]) unless it is degenerate.
    pub fn push_textured(
        &mut self,
        p: [Vec3; 3],
        normals: Option<[Vec3; 3]>,
        uv: [Vec2; 3],
        albedo: Vec3,
        map: u32,
    ) {
        let cross = (p[1] - p[0]).cross(p[2] - p[0]);
        let scale = (p[1] - p[0]).length() * (p[2] - p[0]).length();
        // Zero area, relative to the edge lengths (a needle is degenerate too); NaN counts as
        // degenerate (it compares as nothing).
        let area_ok = cross.length().partial_cmp(&(1e-7 * scale)) == Some(Ordering::Greater);
        if !area_ok {
            self.degenerate_skipped += 1;
            return;
        }
        let face = cross.normalize();
        let n = normals
            .map(|n| n.map(|v| v.try_normalize().unwrap_or(face)))
            .unwrap_or([face; 3]);
        self.positions.extend_from_slice(&p);
        self.normals.extend_from_slice(&n);
        self.texcoords.extend_from_slice(&uv);
        self.albedo.push(albedo);
        self.map.push(map);
    }

    /// Append `other`'s triangles, its maps and images (its map indices shifted past this
    /// mesh's), unless the images would then hold more texels than [`MAX_TEXELS`].
    pub fn append(&mut self, other: Mesh) -> Result<(), String> {
        let (maps, images) = (self.maps.len() as u32, self.images.len() as u32);
        for image in other.images {
            self.add_image(image)?;
        }
        self.maps.extend(other.maps.into_iter().map(|mut m| {
            m.image += images;
            m
        }));
        self.positions.extend(other.positions);
        self.normals.extend(other.normals);
        self.texcoords.extend(other.texcoords);
        self.albedo.extend(other.albedo);
        self.map.extend(
            other
                .map
                .into_iter()
                .map(|m| if m == NO_MAP { NO_MAP } else { m + maps }),
        );
        self.degenerate_skipped += other.degenerate_skipped;
        self.notes.extend(other.notes);
        Ok(())
    }

    /// Axis-aligned bounds of all vertices.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::texture::Filter;

    #[test]
    fn degenerate_triangles_are_counted() {
        let mut m = Mesh::default();
        m.push([Vec3::ZERO, Vec3::X, Vec3::X * 2.0], None, Vec3::ONE);
        m.push([Vec3::ZERO, Vec3::X, Vec3::Y], None, Vec3::ONE);
        assert_eq!((m.triangle_count(), m.degenerate_skipped), (1, 1));
        assert!((m.normals[0] - Vec3::Z).length() < 1e-6);
        assert_eq!((m.texcoords.len(), m.map[0]), (3, NO_MAP));
    }

    #[test]
    fn the_texel_budget_is_per_mesh() {
        // Only the sides count (no texels are allocated here).
        let image = |w, h| TextureImage {
            name: "big".into(),
            width: w,
            height: h,
            texels: Vec::new(),
        };
        let mut m = Mesh::default();
        assert_eq!(m.add_image(image(8192, 2048)), Ok(0));
        assert_eq!(m.add_image(image(8192, 1792)), Ok(1));
        // 16 Mi + 14 Mi = 30 Mi texels held: one more is refused, and not added.
        let e = m.add_image(image(1, 1)).unwrap_err();
        assert!(e.contains("31457280 texels"), "{e}");
        assert_eq!(m.images.len(), 2);
    }

    #[test]
    fn albedo_is_the_factor_times_the_decoded_texel() {
        let mut m = Mesh::default();
        m.images.push(TextureImage {
            name: "2x2".into(),
            width: 2,
            height: 2,
            texels: vec![
                [255, 0, 0, 255],
                [0, 255, 0, 255],
                [0, 0, 255, 255],
                [128; 4],
            ],
        });
        let mut map = AlbedoMap::new(0);
        map.filter = Filter::Nearest;
        m.maps.push(map);
        let uv = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ];
        m.push_textured(
            [Vec3::ZERO, Vec3::X, Vec3::Y],
            None,
            uv,
            Vec3::splat(0.5),
            0,
        );
        // Near corner 0: uv ≈ (0, 0), the red texel.
        let a = m.albedo_at(0, Vec3::new(0.9, 0.05, 0.05));
        assert_eq!(a, Vec3::new(0.5, 0.0, 0.0));
        // Near corner 2: uv ≈ (0, 1), the blue texel (row 1).
        let a = m.albedo_at(0, Vec3::new(0.05, 0.05, 0.9));
        assert_eq!(a, Vec3::new(0.0, 0.0, 0.5));
        // The grey texel decodes to ≈ 0.216, not 0.5.
        let a = m.albedo_at(0, Vec3::new(-0.4, 0.7, 0.7));
        assert!((a.x - 0.5 * 0.2158605).abs() < 1e-6, "{a}");
    }
}
