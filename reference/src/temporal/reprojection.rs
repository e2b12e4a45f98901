//! Motion vectors: where each pixel's surface point was in the previous frame.
//!
//! A pixel (i, j) sees the view-space point p of triangle t. In world space it is
//! x = V⁻¹ p (V the current view matrix). The triangle's object moved rigidly between the
//! frames, so the same material point was at
//!
//!   x' = D_o x,   D_o = M_o(t_prev) · M_o(t)⁻¹   (o = t's object; D = I for the static mesh),
//!
//! which the previous camera (view V', projection P') saw at clip position c' = P' V' x' and
//! at pixel position
//!
//!   q' = ((c'_x / c'_w + 1) W / 2,  (1 − c'_y / c'_w) H / 2)   (row 0 at the top).
//!
//! The motion vector is m = q' − (i + ½, j + ½), pixels: the offset to add to a pixel's centre
//! to read its history (engines store the opposite sign, current − previous, in UV units; a
//! wrong sign is one of the accumulation's mutation tests). Beside it the reprojection
//! carries what the history must agree with for that pixel to be the same surface:
//! the point's previous linear depth d' = −(V' x')_z and its previous view-space shading
//! normal n' = V' N_o V⁻¹ n (N_o = D_o's inverse transpose, renormalised). A point behind
//! the previous camera (c'_w ≤ 0) and an uncovered pixel have d' = 0: no history.
//!
//! Computed from the G-buffer's position and primitive id alone (no second raster pass), which
//! for rigid motion is the same as the vertex-shader motion vectors of engines (each vertex
//! transformed by the previous frame's matrices and interpolated): both are the previous
//! projection of the same material point, since a rigid transform is affine.

use glam::{Mat3, Mat4, Vec2, Vec3};

use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;

/// The previous frame as the motion vectors need it: its camera and each object's
/// displacement from the current frame's pose to the previous one.
#[derive(Clone, Debug)]
pub struct Previous<'a> {
    pub cam: &'a CameraMatrices,
    /// D_o per object, index o (the static mesh is object 0 and has no entry: I).
    pub displacements: &'a [Mat4],
    /// Per triangle its object's index + 1, 0 for the static mesh
    /// ([`crate::scene::motion::Motion::object_of_triangles`]); empty when nothing moves.
    pub object_of: &'a [u32],
}

/// One pixel's reprojection: the motion vector and what its history must agree with.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reprojected {
    /// m = q' − pixel centre, pixels.
    pub motion: Vec2,
    /// d', metres; 0 where there is no history (uncovered, or behind the previous camera).
    pub depth: f32,
    /// n', unit, in the previous frame's view space.
    pub normal: Vec3,
}

/// Per object index (0: the static mesh, then o + 1 for object o) its displacement D and
/// the normals' matrix N = (D's upper 3×3)⁻ᵀ, as both backends read them (the GPU twin gets
/// this table uploaded: WGSL has no matrix inverse).
pub fn object_table(prev: &Previous) -> Vec<(Mat4, Mat3)> {
    std::iter::once(Mat4::IDENTITY)
        .chain(prev.displacements.iter().copied())
        .map(|d| (d, Mat3::from_mat4(d).inverse().transpose()))
        .collect()
}

/// The reprojection of every pixel of `g` (seen through `cam`) into the previous frame.
pub fn reproject(g: &GBuffer, cam: &CameraMatrices, prev: &Previous) -> Vec<Reprojected> {
    let table = object_table(prev);
    g.map_covered(|i, j, k| {
        let prim = g.prim[k] as usize;
        let object = prev.object_of.get(prim).copied().unwrap_or(0) as usize;
        let (d, n) = table.get(object).copied().unwrap_or(table[0]);
        reproject_point(g.position[k], g.normal[k], (i, j), cam, prev.cam, (d, n))
    })
}

/// The reprojection of view-space point p with normal n seen at pixel (i, j), its object
/// displaced by D with normal matrix N.
pub fn reproject_point(
    p: Vec3,
    n: Vec3,
    (i, j): (u32, u32),
    cam: &CameraMatrices,
    prev: &CameraMatrices,
    (d, normal_matrix): (Mat4, Mat3),
) -> Reprojected {
    let x = cam.inv_view.transform_point3(p);
    let x_prev = d.transform_point3(x);
    let c = prev.view_proj * x_prev.extend(1.0);
    if c.w <= 0.0 {
        return Reprojected::default();
    }
    let (w, h) = (prev.width as f32, prev.height as f32);
    let q = Vec2::new((c.x / c.w + 1.0) * 0.5 * w, (1.0 - c.y / c.w) * 0.5 * h);
    let centre = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
    let normal_world = normal_matrix * cam.to_world_dir(n);
    let normal = prev
        .view
        .transform_vector3(normal_world)
        .normalize_or_zero();
    Reprojected {
        motion: q - centre,
        depth: -prev.view.transform_point3(x_prev).z,
        normal,
    }
}
