//! Motion: a scene's camera path, the rigid motion of its objects and of its lights, as
//! keyframes in time, and the scene at any time t.
//!
//! The interpolation (docs/scenes.md, "Motion"): between two keys at times t₀ < t₁, with
//! s = (t − t₀)/(t₁ − t₀),
//!
//!   - positions, targets, up vectors, fields of view, translations and scales are linear:
//!     x(t) = (1 − s) x₀ + s x₁;
//!   - rotations are spherical-linear (slerp) between the keys' unit quaternions, along the
//!     shorter arc; two consecutive keys more than 180° apart are refused at load (the
//!     shorter arc would turn the other way than the file says);
//!   - light directions are slerped as unit vectors (normalised linear interpolation would
//!     change their angular speed);
//!   - before the first key and after the last the value is the first and the last key's
//!     (clamped, no extrapolation).
//!
//! An object's transform is M(t) = T(t) · R(t) · S(t) applied to its mesh as its file gives it
//! (model space). The scene's own mesh ([`super::Scene::mesh`]) holds every object at its pose
//! of time 0, so a still frame of a moving scene is its frame 0; the mesh at time t is
//! M(t) M(0)⁻¹ applied to it ([`Motion::mesh_at`]).

use std::ops::Range;

use glam::{Mat3, Mat4, Quat, Vec3};

use crate::camera::Camera;
use crate::scene::{Light, Mesh};

/// Frames per second when a scene file gives no `motion.fps`.
pub const DEFAULT_FPS: f32 = 24.0;

/// Largest accepted frame rate, frames per second.
pub const MAX_FPS: f32 = 1000.0;

/// One key of the camera path. Keys without `up` or `fov_y_degrees` take the scene's camera's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraKey {
    pub time: f32,
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    pub fov_y_degrees: f32,
}

/// One key of a rigid motion: M = T · R · S.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidKey {
    pub time: f32,
    pub translation: Vec3,
    pub rotation: Quat,
    pub scale: Vec3,
}

impl RigidKey {
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

/// A rigid part of the scene: a contiguous range of the mesh's triangles that moves as one.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub name: String,
    pub triangles: Range<usize>,
    /// At least one key, times strictly increasing.
    pub keys: Vec<RigidKey>,
}

/// One key of a light's motion: where it is (spot, point) and where it points (spot,
/// directional); a key without one keeps the light's own.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightKey {
    pub time: f32,
    pub position: Vec3,
    pub direction: Vec3,
}

/// A scene's motion. Every list of keys has strictly increasing times.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// The camera path (empty: the camera stands still).
    pub camera: Vec<CameraKey>,
    pub objects: Vec<Object>,
    /// One list per scene light, in the scene's order (empty: the light stands still).
    pub lights: Vec<Vec<LightKey>>,
    /// Frames per second of a sequence (`ssgi sequence --fps` overrides it).
    pub fps: f32,
    /// Seconds: the last key's time unless the file says otherwise.
    pub duration: f32,
}

/// A scene's motion with the animated parts of its glTF mesh added (as the first objects; a
/// scene without a `[motion]` gets one at the default rate, lasting to the last key).
pub fn with_animated(
    motion: Option<Motion>,
    animated: Vec<Object>,
    lights: usize,
) -> Option<Motion> {
    if animated.is_empty() {
        return motion;
    }
    let last = animated
        .iter()
        .flat_map(|o| o.keys.iter().map(|k| k.time))
        .fold(0.0f32, f32::max);
    let mut m = motion.unwrap_or(Motion {
        camera: Vec::new(),
        objects: Vec::new(),
        lights: vec![Vec::new(); lights],
        fps: DEFAULT_FPS,
        duration: last,
    });
    m.duration = m.duration.max(last);
    let mut objects = animated;
    objects.append(&mut m.objects);
    m.objects = objects;
    Some(m)
}

/// Where `t` falls among key times: (index of the key at or before t, s in [0, 1]); clamped
/// at both ends.
fn segment(times: impl ExactSizeIterator<Item = f32> + Clone, t: f32) -> (usize, f32) {
    let n = times.len();
    let mut it = times.clone().enumerate();
    let first = times.clone().next().unwrap_or(0.0);
    if n <= 1 || t <= first {
        return (0, 0.0);
    }
    let mut prev = (0, first);
    it.next();
    for (k, tk) in it {
        if t < tk {
            let s = (t - prev.1) / (tk - prev.1);
            return (prev.0, s.clamp(0.0, 1.0));
        }
        prev = (k, tk);
    }
    (n - 1, 0.0)
}

/// Spherical-linear interpolation of unit vectors a → b (a when they are opposite: no arc is
/// preferred; the loader refuses such keys).
fn slerp_dir(a: Vec3, b: Vec3, s: f32) -> Vec3 {
    let q = Quat::from_rotation_arc(a, b);
    Quat::IDENTITY.slerp(q, s) * a
}

impl Motion {
    /// Whether anything moves.
    pub fn is_static(&self) -> bool {
        self.camera.len() <= 1
            && self.objects.iter().all(|o| o.keys.len() <= 1)
            && self.lights.iter().all(|l| l.len() <= 1)
    }

    /// The time of frame `k` at `fps` frames per second: k / fps.
    pub fn frame_time(k: u32, fps: f32) -> f32 {
        k as f32 / fps
    }

    /// The frames of the whole motion at `fps`: ⌊duration · fps⌋ + 1 (frame 0 at t = 0, the
    /// last at or just before the duration).
    pub fn frame_count(&self, fps: f32) -> u32 {
        ((self.duration * fps + 1e-4).floor() as u32).saturating_add(1)
    }

    /// The camera at time t (`still` where the path is empty).
    pub fn camera_at(&self, still: &Camera, t: f32) -> Camera {
        if self.camera.is_empty() {
            return *still;
        }
        let (k, s) = segment(self.camera.iter().map(|c| c.time), t);
        let a = self.camera[k];
        let b = self.camera[(k + 1).min(self.camera.len() - 1)];
        Camera {
            eye: a.eye.lerp(b.eye, s),
            target: a.target.lerp(b.target, s),
            up: a.up.lerp(b.up, s),
            fov_y_degrees: a.fov_y_degrees + (b.fov_y_degrees - a.fov_y_degrees) * s,
            ..*still
        }
    }

    /// Object `o`'s transform from model space to the world at time t.
    pub fn object_matrix(&self, o: usize, t: f32) -> Mat4 {
        let keys = &self.objects[o].keys;
        let (k, s) = segment(keys.iter().map(|c| c.time), t);
        let a = keys[k];
        let b = keys[(k + 1).min(keys.len() - 1)];
        RigidKey {
            time: t,
            translation: a.translation.lerp(b.translation, s),
            rotation: a.rotation.slerp(b.rotation, s),
            scale: a.scale.lerp(b.scale, s),
        }
        .matrix()
    }

    /// Per object, the transform of the scene's mesh (time 0) to time t: M(t) M(0)⁻¹.
    pub fn displacements(&self, t: f32) -> Vec<Mat4> {
        (0..self.objects.len())
            .map(|o| self.object_matrix(o, t) * self.object_matrix(o, 0.0).inverse())
            .collect()
    }

    /// Per object, the displacement from its pose at time t to its pose at time `to`:
    /// D = M(to) M(t)⁻¹ (the motion vectors' D_o with `to` the previous frame's time).
    pub fn displacements_between(&self, t: f32, to: f32) -> Vec<Mat4> {
        (0..self.objects.len())
            .map(|o| self.object_matrix(o, to) * self.object_matrix(o, t).inverse())
            .collect()
    }

    /// Per triangle of a mesh of `triangles` triangles, its object's index + 1 (0: static).
    pub fn object_of_triangles(&self, triangles: usize) -> Vec<u32> {
        let mut of = vec![0u32; triangles];
        for (o, object) in self.objects.iter().enumerate() {
            for t in object.triangles.clone() {
                if let Some(slot) = of.get_mut(t) {
                    *slot = o as u32 + 1;
                }
            }
        }
        of
    }

    /// The mesh at time t: each object's triangles moved by its displacement from time 0
    /// (positions by M, shading normals by M's inverse transpose, renormalised).
    pub fn mesh_at(&self, mesh: &Mesh, t: f32) -> Mesh {
        let mut out = mesh.clone();
        for (object, m) in self.objects.iter().zip(self.displacements(t)) {
            let normal = Mat3::from_mat4(m).inverse().transpose();
            for v in 3 * object.triangles.start..3 * object.triangles.end {
                out.positions[v] = m.transform_point3(mesh.positions[v]);
                out.normals[v] = (normal * mesh.normals[v]).normalize_or_zero();
            }
        }
        out
    }

    /// The lights at time t.
    pub fn lights_at(&self, lights: &[Light], t: f32) -> Vec<Light> {
        lights
            .iter()
            .zip(self.lights.iter().chain(std::iter::repeat(&Vec::new())))
            .map(|(light, keys)| {
                if keys.is_empty() {
                    return *light;
                }
                let (k, s) = segment(keys.iter().map(|c| c.time), t);
                let (a, b) = (keys[k], keys[(k + 1).min(keys.len() - 1)]);
                let position = a.position.lerp(b.position, s);
                let direction = slerp_dir(a.direction, b.direction, s);
                match *light {
                    Light::Spot {
                        cone_degrees,
                        intensity,
                        ..
                    } => Light::Spot {
                        position,
                        direction,
                        cone_degrees,
                        intensity,
                    },
                    Light::Directional { irradiance, .. } => Light::Directional {
                        direction,
                        irradiance,
                    },
                    Light::Point { intensity, .. } => Light::Point {
                        position,
                        intensity,
                    },
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(time: f32, x: f32, degrees: f32) -> RigidKey {
        RigidKey {
            time,
            translation: Vec3::new(x, 0.0, 0.0),
            rotation: Quat::from_rotation_y(degrees.to_radians()),
            scale: Vec3::ONE,
        }
    }

    fn motion(keys: Vec<RigidKey>) -> Motion {
        Motion {
            camera: vec![],
            objects: vec![Object {
                name: "o".into(),
                triangles: 0..1,
                keys,
            }],
            lights: vec![],
            fps: DEFAULT_FPS,
            duration: 2.0,
        }
    }

    #[test]
    fn keys_interpolate_linearly_and_clamp() {
        let m = motion(vec![
            key(0.0, 0.0, 0.0),
            key(1.0, 2.0, 90.0),
            key(2.0, 2.0, 90.0),
        ]);
        let at = |t: f32| m.object_matrix(0, t).transform_point3(Vec3::X);
        // t = ½: translated by 1, turned 45° about +Y (x → (cos 45°, 0, −sin 45°)).
        let h = std::f32::consts::FRAC_1_SQRT_2;
        assert!(
            (at(0.5) - Vec3::new(1.0 + h, 0.0, -h)).length() < 1e-5,
            "{}",
            at(0.5)
        );
        assert!((at(-1.0) - Vec3::X).length() < 1e-6);
        assert!((at(5.0) - Vec3::new(2.0, 0.0, -1.0)).length() < 1e-5);
        // The second segment holds still.
        assert!((at(1.5) - at(1.0)).length() < 1e-5);
    }

    #[test]
    fn the_mesh_at_time_zero_is_the_scenes() {
        let mut mesh = Mesh::default();
        mesh.push([Vec3::ZERO, Vec3::X, Vec3::Y], None, Vec3::ONE);
        let m = motion(vec![key(0.0, 3.0, 30.0), key(1.0, 5.0, 60.0)]);
        let same = m.mesh_at(&mesh, 0.0);
        for (a, b) in same.positions.iter().zip(&mesh.positions) {
            assert!((*a - *b).length() < 1e-6);
        }
        // At t = 1 every vertex moved by T(2) R(30°) about the object's origin.
        let moved = m.mesh_at(&mesh, 1.0);
        let d = m.displacements(1.0)[0];
        assert!((moved.positions[1] - d.transform_point3(Vec3::X)).length() < 1e-6);
        assert!((moved.normals[0].length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn frame_counts_cover_the_duration() {
        let m = motion(vec![key(0.0, 0.0, 0.0)]);
        assert_eq!(m.frame_count(12.0), 25);
        assert_eq!(Motion::frame_time(6, 12.0), 0.5);
        assert!(m.is_static());
    }

    #[test]
    fn light_directions_turn_at_constant_speed() {
        let mut m = motion(vec![key(0.0, 0.0, 0.0)]);
        let d0 = Vec3::new(0.0, -1.0, 0.0);
        let d1 = Vec3::new(1.0, 0.0, 0.0);
        m.lights = vec![vec![
            LightKey {
                time: 0.0,
                position: Vec3::ZERO,
                direction: d0,
            },
            LightKey {
                time: 1.0,
                position: Vec3::ZERO,
                direction: d1,
            },
        ]];
        let light = Light::Directional {
            direction: d0,
            irradiance: Vec3::ONE,
        };
        let Light::Directional { direction, .. } = m.lights_at(&[light], 0.25)[0] else {
            unreachable!()
        };
        let angle = direction.angle_between(d0).to_degrees();
        assert!((angle - 22.5).abs() < 1e-3, "{angle}");
    }
}
