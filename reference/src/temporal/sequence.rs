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

    /// What the motion vectors into `prev` need of the scene's motion.
    pub fn motion_to(&self, prev: &Frame) -> FrameMotion {
        let motion = self.scene.motion.as_ref();
        FrameMotion {
            // Per object, its displacement from this frame to `prev` (empty for a still scene).
            displacements: motion
                .map(|m| m.displacements_between(self.time, prev.time))
                .unwrap_or_default(),
            // Per triangle its object's index + 1 (0: static; empty for a still scene).
            object_of: motion
                .map(|m| m.object_of_triangles(self.scene.mesh.triangle_count()))
                .unwrap_or_default(),
        }
    }

    /// This frame's reprojection into `prev`.
    pub fn reproject_to(&self, prev: &Frame) -> Vec<Reprojected> {
        let motion = self.motion_to(prev);
        reproject(&self.g, &self.cam, &motion.previous(&prev.cam))
    }
}

/// The objects' motion from one frame to the one before.
pub struct FrameMotion {
    pub displacements: Vec<Mat4>,
    pub object_of: Vec<u32>,
}

impl FrameMotion {
    /// The previous frame as the motion vectors read it, seen through `cam`.
    pub fn previous<'a>(&'a self, cam: &'a CameraMatrices) -> Previous<'a> {
        Previous {
            cam,
            displacements: &self.displacements,
            object_of: &self.object_of,
        }
    }
}
