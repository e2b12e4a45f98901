//! The frames of a sequence: frame k of a scene at t_k = k / fps, its camera (with the frame
//! index that turns the passes' patterns), and what its motion vectors need of frame k − 1.

use glam::Mat4;

use crate::camera::CameraMatrices;
use crate::gbuffer::GBuffer;
use crate::scene::Scene;
use crate::scene::motion::Motion;
use crate::temporal::reprojection::{Previous, Reprojected, reproject};

/// One frame: the scene at its time, its camera matrices and its G-buffer.
#[derive(Clone, Debug)]
pub struct Frame {
    pub index: u32,
    /// Seconds.
    pub time: f32,
    pub scene: Scene,
    pub cam: CameraMatrices,
    pub g: GBuffer,
}

impl Frame {
    /// Frame k of `scene` at `fps` frames per second, rasterized.
    pub fn new(scene: &Scene, k: u32, fps: f32) -> crate::Result<Frame> {
        let time = Motion::frame_time(k, fps);
        let scene = scene.at(time);
        let cam = scene.matrices()?.at_frame(k);
        let g = GBuffer::rasterize(&scene.mesh, &cam);
        Ok(Frame {
            index: k,
            time,
            scene,
            cam,
            g,
        })
    }

    /// Per object, its displacement from this frame to `prev` (empty for a still scene).
    pub fn displacements_to(&self, prev: &Frame) -> Vec<Mat4> {
        self.scene
            .motion
            .as_ref()
            .map(|m| m.displacements_between(self.time, prev.time))
            .unwrap_or_default()
    }

    /// Per triangle its object's index + 1 (0: static; empty for a still scene).
    pub fn object_of(&self) -> Vec<u32> {
        self.scene
            .motion
            .as_ref()
            .map(|m| m.object_of_triangles(self.scene.mesh.triangle_count()))
            .unwrap_or_default()
    }

    /// This frame's reprojection into `prev`.
    pub fn reproject_to(&self, prev: &Frame) -> Vec<Reprojected> {
        let displacements = self.displacements_to(prev);
        let object_of = self.object_of();
        reproject(
            &self.g,
            &self.cam,
            &Previous {
                cam: &prev.cam,
                displacements: &displacements,
                object_of: &object_of,
            },
        )
    }
}
