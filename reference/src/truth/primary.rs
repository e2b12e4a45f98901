//! A G-buffer by ray casting: one ray from the eye through each pixel centre, closest hit in
//! the view depth range [near, far]. It shares no code with the rasterizer except the camera
//! and the attribute interpolation, so agreement between the two checks the rasterizer's
//! coverage, depth and barycentrics.

use glam::Vec3;
use rayon::prelude::*;

use crate::bvh::Tracer;
use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::raster::{Fragments, NO_PRIMITIVE};
use crate::scene::Mesh;

/// Ray-cast the G-buffer of `mesh` through `cam`.
pub fn raycast_gbuffer(mesh: &Mesh, tracer: &Tracer, cam: &CameraMatrices) -> GBuffer {
    let (w, h) = (cam.width as usize, cam.height as usize);
    let eye = cam.eye();
    let hits: Vec<(u32, Vec3)> = (0..w * h)
        .into_par_iter()
        .map(|k| {
            let (i, j) = ((k % w) as u32, (k / w) as u32);
            let v = cam.view_ray(i, j);
            // View depth = t / |v| along the unit direction v / |v|.
            let len = v.length();
            let dir = cam.to_world_dir(v / len);
            match tracer.closest(eye, dir, cam.near * len, cam.far * len) {
                Some(hit) => {
                    let b = barycentrics(mesh.triangle(hit.prim as usize), eye + dir * hit.t);
                    (hit.prim, b)
                }
                None => (NO_PRIMITIVE, Vec3::ZERO),
            }
        })
        .collect();
    let fragments = Fragments {
        width: cam.width,
        height: cam.height,
        prim: hits.iter().map(|h| h.0).collect(),
        bary: hits.iter().map(|h| h.1).collect(),
        depth: vec![0.0; w * h],
    };
    GBuffer::from_fragments(mesh, cam, &fragments)
}

/// Barycentric coordinates of point p (on the triangle's plane) from sub-triangle areas.
pub(crate) fn barycentrics(t: [Vec3; 3], p: Vec3) -> Vec3 {
    let n = (t[1] - t[0]).cross(t[2] - t[0]);
    let inv = 1.0 / n.length_squared();
    let b1 = (p - t[0]).cross(t[2] - t[0]).dot(n) * inv;
    let b2 = (t[1] - t[0]).cross(p - t[0]).dot(n) * inv;
    Vec3::new(1.0 - b1 - b2, b1, b2)
}
