//! The G-buffer: per pixel, what the camera sees at the pixel centre.
//!
//! Built from the rasterizer's fragments (primitive id + perspective-correct barycentrics) by
//! interpolating the triangle's view-space attributes. Both normals are oriented towards the
//! camera: the geometric normal is flipped when the triangle is seen from its back, and the
//! shading normal is flipped into the geometric normal's hemisphere, so that every estimator
//! can integrate over "the hemisphere the camera sees" whatever the mesh's winding.

use glam::Vec3;
use rayon::prelude::*;

use crate::camera::CameraMatrices;
use crate::image::{Channel, Image};
use crate::raster::{Fragments, NO_PRIMITIVE, rasterize};
use crate::scene::Mesh;

/// Relative linear depth by which a second layer must lie behind the first (0.3 mm at 3 m;
/// see [`GBuffer::rasterize_layers`]).
pub const PEEL_EPSILON: f32 = 1e-4;

/// Per-pixel surface data, row-major, row 0 at the top.
#[derive(Clone, Debug)]
pub struct GBuffer {
    pub width: u32,
    pub height: u32,
    /// View-space position, metres (zero where uncovered).
    pub position: Vec<Vec3>,
    /// Linear view depth −z, metres, positive (zero where uncovered).
    pub depth: Vec<f32>,
    /// Unit view-space shading normal facing the camera's side of the surface.
    pub normal: Vec<Vec3>,
    /// Unit view-space geometric (face) normal facing the camera.
    pub geo_normal: Vec<Vec3>,
    /// Linear RGB albedo: the triangle's factor times its base-colour map at the pixel
    /// centre's texture coordinates ([`Mesh::albedo_at`]).
    pub albedo: Vec<Vec3>,
    /// Primitive (triangle) id, [`NO_PRIMITIVE`] where uncovered.
    pub prim: Vec<u32>,
}

impl GBuffer {
    /// Rasterize `mesh` through `cam` and resolve the G-buffer.
    pub fn rasterize(mesh: &Mesh, cam: &CameraMatrices) -> GBuffer {
        Self::from_fragments(mesh, cam, &rasterize(mesh, cam))
    }

    /// Interpolate the attributes of the visible primitive in every pixel.
    pub fn from_fragments(mesh: &Mesh, cam: &CameraMatrices, f: &Fragments) -> GBuffer {
        let mut g = GBuffer::empty();
        g.resolve(mesh, cam, f);
        g
    }

    /// A two-layer G-buffer: the visible surface and, by depth peeling, the nearest surface
    /// whose linear depth exceeds it by more than the fraction [`PEEL_EPSILON`] in each pixel
    /// (the back layer of SSDO's limitations section; uncovered where there is none).
    pub fn rasterize_layers(mesh: &Mesh, cam: &CameraMatrices) -> (GBuffer, GBuffer) {
        let front = Self::from_fragments(mesh, cam, &rasterize(mesh, cam));
        let back = crate::raster::rasterize_behind(mesh, cam, &front.depth, PEEL_EPSILON);
        let back = Self::from_fragments(mesh, cam, &back);
        (front, back)
    }

    /// A 0×0 G-buffer, to be filled by [`GBuffer::rasterize_into`].
    pub fn empty() -> GBuffer {
        GBuffer {
            width: 0,
            height: 0,
            position: Vec::new(),
            depth: Vec::new(),
            normal: Vec::new(),
            geo_normal: Vec::new(),
            albedo: Vec::new(),
            prim: Vec::new(),
        }
    }

    /// Rasterize into existing buffers: no allocation when the size is unchanged (for
    /// repeated frames and benchmarks).
    pub fn rasterize_into(&mut self, mesh: &Mesh, cam: &CameraMatrices, fragments: &mut Fragments) {
        crate::raster::rasterize_into(mesh, cam, fragments);
        self.resolve(mesh, cam, fragments);
    }

    fn resolve(&mut self, mesh: &Mesh, cam: &CameraMatrices, f: &Fragments) {
        let n = (f.width * f.height) as usize;
        let g = self;
        g.width = f.width;
        g.height = f.height;
        g.prim.clear();
        g.prim.extend_from_slice(&f.prim);
        for v in [
            &mut g.position,
            &mut g.normal,
            &mut g.geo_normal,
            &mut g.albedo,
        ] {
            v.resize(n, Vec3::ZERO);
        }
        g.depth.resize(n, 0.0);
        g.position
            .par_iter_mut()
            .zip(g.depth.par_iter_mut())
            .zip(g.normal.par_iter_mut())
            .zip(g.geo_normal.par_iter_mut())
            .zip(g.albedo.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((((pos, depth), normal), geo), albedo))| {
                let prim = f.prim[i];
                if prim == NO_PRIMITIVE {
                    (*pos, *depth, *normal, *geo, *albedo) =
                        (Vec3::ZERO, 0.0, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
                    return;
                }
                let s = surface(mesh, cam, prim as usize, f.bary[i]);
                *pos = s.position;
                *depth = -s.position.z;
                *normal = s.normal;
                *geo = s.geo_normal;
                *albedo = mesh.albedo_at(prim as usize, f.bary[i]);
            });
    }

    pub fn len(&self) -> usize {
        self.prim.len()
    }

    pub fn is_empty(&self) -> bool {
        self.prim.is_empty()
    }

    /// The coverage mask, one flag per pixel.
    pub fn coverage(&self) -> Vec<bool> {
        (0..self.len()).map(|k| self.covered(k)).collect()
    }

    /// `f(i, j, k)` at every covered pixel (rows in parallel), `T::default()` elsewhere.
    pub fn map_covered<T: Copy + Default + Send>(
        &self,
        f: impl Fn(u32, u32, usize) -> T + Sync,
    ) -> Vec<T> {
        let w = self.width as usize;
        let mut value = vec![T::default(); self.len()];
        value.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
            for (i, v) in row.iter_mut().enumerate() {
                let k = j * w + i;
                if self.covered(k) {
                    *v = f(i as u32, j as u32, k);
                }
            }
        });
        value
    }

    #[inline]
    pub fn covered(&self, i: usize) -> bool {
        self.prim[i] != NO_PRIMITIVE
    }

    /// Number of covered pixels.
    pub fn coverage_count(&self) -> usize {
        self.prim.iter().filter(|&&p| p != NO_PRIMITIVE).count()
    }

    /// The EXR layout of `ssgi gbuffer`: `A` coverage, `P.{X,Y,Z}` view position, `Z` linear
    /// depth, `N.{X,Y,Z}` shading normal, `Ng.{X,Y,Z}` geometric normal, `albedo.{R,G,B}`,
    /// `primid` (u32, 2³²−1 where uncovered).
    pub fn to_image(&self) -> Image {
        let mut img = Image::new(self.width, self.height);
        let coverage = (0..self.len())
            .map(|i| if self.covered(i) { 1.0 } else { 0.0 })
            .collect();
        img.push(Channel::f32("A", coverage));
        img.push_vec3("P", ["X", "Y", "Z"], &self.position);
        img.push(Channel::f32("Z", self.depth.clone()));
        img.push_vec3("N", ["X", "Y", "Z"], &self.normal);
        img.push_vec3("Ng", ["X", "Y", "Z"], &self.geo_normal);
        img.push_vec3("albedo", ["R", "G", "B"], &self.albedo);
        img.push(Channel::u32("primid", self.prim.clone()));
        img
    }
}

/// A point on a triangle in view space.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    pub position: Vec3,
    pub normal: Vec3,
    pub geo_normal: Vec3,
}

/// Interpolate triangle `prim` at barycentrics `b`, in view space, normals facing the camera.
pub fn surface(mesh: &Mesh, cam: &CameraMatrices, prim: usize, b: Vec3) -> SurfacePoint {
    let p = mesh.triangle(prim).map(|v| cam.view.transform_point3(v));
    let position = p[0] * b.x + p[1] * b.y + p[2] * b.z;
    let n = &mesh.normals[3 * prim..3 * prim + 3];
    let shading = cam
        .view
        .transform_vector3(n[0] * b.x + n[1] * b.y + n[2] * b.z)
        .normalize_or_zero();
    // The world-space face normal rotated into view space (what the GPU twin receives).
    let mut geo = cam
        .view
        .transform_vector3(mesh.face_normal(prim))
        .normalize();
    // Face the camera (at the view-space origin): n_g · (0 − x) ≥ 0.
    if geo.dot(-position) < 0.0 {
        geo = -geo;
    }
    let normal = if shading.dot(geo) < 0.0 {
        -shading
    } else {
        shading
    };
    SurfacePoint {
        position,
        normal,
        geo_normal: geo,
    }
}

/// How two G-buffers of the same size differ (e.g. GPU against CPU), for reports.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct GBufferDifference {
    /// Pixels covered in exactly one of the two.
    pub coverage_mismatch: usize,
    /// Pixels covered in both that see different primitives.
    pub primitive_mismatch: usize,
    /// Over pixels that see the same primitive: largest |Δ position| (metres) and largest
    /// |Δ shading normal|, and the largest |Δ albedo| of any channel.
    pub max_position_error: f32,
    pub max_normal_error: f32,
    pub max_albedo_error: f32,
}

impl GBuffer {
    /// Compare with another G-buffer of the same size.
    pub fn difference(&self, other: &GBuffer) -> GBufferDifference {
        assert_eq!((self.width, self.height), (other.width, other.height));
        let mut d = GBufferDifference {
            coverage_mismatch: 0,
            primitive_mismatch: 0,
            max_position_error: 0.0,
            max_normal_error: 0.0,
            max_albedo_error: 0.0,
        };
        for i in 0..self.len() {
            match (self.covered(i), other.covered(i)) {
                (true, true) if self.prim[i] != other.prim[i] => d.primitive_mismatch += 1,
                (true, true) => {
                    d.max_position_error = d
                        .max_position_error
                        .max((self.position[i] - other.position[i]).length());
                    d.max_normal_error = d
                        .max_normal_error
                        .max((self.normal[i] - other.normal[i]).length());
                    d.max_albedo_error = d
                        .max_albedo_error
                        .max((self.albedo[i] - other.albedo[i]).abs().max_element());
                }
                (false, false) => {}
                _ => d.coverage_mismatch += 1,
            }
        }
        d
    }
}
