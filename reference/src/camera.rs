//! The pinhole camera and the one place where view and projection matrices are built.
//!
//! Conventions (DESIGN.md): right-handed world, +Y up; view space looks down −Z; perspective
//! projection with a vertical field of view into wgpu clip space (NDC x, y in [−1, 1] with +y
//! up, z in [0, 1]); image row 0 is the top row and pixel (i, j) has its centre at
//! (i + 0.5, j + 0.5). Both backends receive the matrices built here.

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::error::{Error, Result};

/// A look-at pinhole camera, as written in a scene file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Position of the centre of projection, metres.
    pub eye: Vec3,
    /// A point the camera looks at, metres.
    pub target: Vec3,
    /// Approximate up direction; only its component orthogonal to the view direction is used.
    pub up: Vec3,
    /// Vertical field of view, degrees, in (0, 180).
    pub fov_y_degrees: f32,
    /// Near clipping distance, metres (default 0.05).
    pub near: f32,
    /// Far clipping distance, metres (default 50).
    pub far: f32,
}

/// The matrices of a camera for one image size, shared by every pass on every backend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraMatrices {
    pub width: u32,
    pub height: u32,
    /// World → view.
    pub view: Mat4,
    /// View → wgpu clip space.
    pub proj: Mat4,
    /// World → clip.
    pub view_proj: Mat4,
    /// View → world.
    pub inv_view: Mat4,
    /// tan(fov_y / 2) · aspect and tan(fov_y / 2): the view-space half extents at depth 1.
    pub tan_half: Vec2,
    pub near: f32,
    pub far: f32,
    /// The frame index of a sequence (0 for a still image): the passes' per-pixel noise
    /// changes with it (the rule is `ao::frame_tile`'s), as an engine's view uniform carries its
    /// frame number. Set with [`CameraMatrices::at_frame`].
    pub frame: u32,
}

impl Camera {
    /// Check that the camera is usable: distinct eye and target, an up vector not parallel to
    /// the view direction, a field of view in (0°, 180°) and 0 < near < far.
    pub fn validate(&self) -> std::result::Result<(), (&'static str, String)> {
        let finite = [self.eye, self.target, self.up]
            .iter()
            .all(|v| v.is_finite());
        if !finite {
            return Err(("camera", "eye, target and up must be finite".into()));
        }
        let forward = self.target - self.eye;
        if forward.length() <= 1e-6 {
            return Err(("camera.target", "must differ from camera.eye".into()));
        }
        if self.up.length() <= 1e-6
            || forward.normalize().cross(self.up.normalize()).length() < 1e-4
        {
            return Err((
                "camera.up",
                "must be non-zero and not parallel to the view direction".into(),
            ));
        }
        if !(self.fov_y_degrees > 0.0 && self.fov_y_degrees < 180.0) {
            return Err((
                "camera.fov_y_degrees",
                format!("must be in (0, 180), got {}", self.fov_y_degrees),
            ));
        }
        if !(self.near > 0.0 && self.near.is_finite()) {
            return Err((
                "camera.near",
                format!("must be positive, got {}", self.near),
            ));
        }
        if !(self.far > self.near && self.far.is_finite()) {
            return Err((
                "camera.far",
                format!(
                    "must be finite and greater than near ({}), got {}",
                    self.near, self.far
                ),
            ));
        }
        Ok(())
    }

    /// Build the matrices for a `width × height` image.
    pub fn matrices(&self, width: u32, height: u32) -> Result<CameraMatrices> {
        self.validate()
            .map_err(|(field, message)| Error::setting(field, message))?;
        if width == 0 || height == 0 {
            return Err(Error::setting("image", "width and height must be positive"));
        }
        let aspect = width as f32 / height as f32;
        let fov = self.fov_y_degrees.to_radians();
        let view = glam::camera::rh::view::look_at_mat4(self.eye, self.target, self.up);
        // wgpu's clip space is DirectX's: NDC y up, view depth [near, far] → NDC z [0, 1].
        let proj = glam::camera::rh::proj::directx::perspective(fov, aspect, self.near, self.far);
        let tan_y = (fov * 0.5).tan();
        Ok(CameraMatrices {
            width,
            height,
            view,
            proj,
            view_proj: proj * view,
            inv_view: view.inverse(),
            tan_half: Vec2::new(tan_y * aspect, tan_y),
            near: self.near,
            far: self.far,
            frame: 0,
        })
    }
}

impl CameraMatrices {
    /// The view-space direction (not normalised, z = −1) through the centre of pixel (i, j):
    /// NDC x = 2 (i + ½) / W − 1, NDC y = 1 − 2 (j + ½) / H.
    pub fn view_ray(&self, i: u32, j: u32) -> Vec3 {
        let ndc_x = 2.0 * (i as f32 + 0.5) / self.width as f32 - 1.0;
        let ndc_y = 1.0 - 2.0 * (j as f32 + 0.5) / self.height as f32;
        Vec3::new(ndc_x * self.tan_half.x, ndc_y * self.tan_half.y, -1.0)
    }

    /// The same matrices for frame `frame` of a sequence.
    pub fn at_frame(self, frame: u32) -> CameraMatrices {
        CameraMatrices { frame, ..self }
    }

    /// Eye position in world space.
    pub fn eye(&self) -> Vec3 {
        self.inv_view.w_axis.truncate()
    }

    /// The depth test's resolution at linear depth d, metres along the view ray: how far
    /// apart two surfaces must be for the G-buffer's depth test (NDC z = f (d − n)/(d (f − n))
    /// in an f32 in [0, 1], interpolated in screen space, [`crate::raster`]) to tell which is
    /// in front. An f32 below 1 has an ulp of at most 2⁻²⁴; the interpolation rounds a few
    /// times; so `DEPTH_TEST_ULPS` of them, divided by dz/dd = f n / ((f − n) d²):
    ///
    ///   δ(d) = 4 · 2⁻²⁴ · (f − n) d² / (f n).
    ///
    /// (2.76 m into the Cornell box, n = 0.05 m, f = 50 m: 3.6·10⁻⁵ m.)
    pub fn depth_resolution(&self, d: f32) -> f32 {
        const DEPTH_TEST_ULPS: f32 = 4.0;
        let scale =
            DEPTH_TEST_ULPS * f32::EPSILON * 0.5 * (self.far - self.near) / (self.far * self.near);
        scale * d * d
    }

    /// View-space point → world-space point.
    pub fn to_world_point(&self, p: Vec3) -> Vec3 {
        self.inv_view.transform_point3(p)
    }

    /// View-space direction → world-space direction (the view matrix is a rigid motion).
    pub fn to_world_dir(&self, d: Vec3) -> Vec3 {
        self.inv_view.transform_vector3(d)
    }

    /// World-space point → clip space.
    pub fn to_clip(&self, p: Vec3) -> Vec4 {
        self.view_proj * p.extend(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Camera {
        Camera {
            eye: Vec3::new(0.0, 1.0, 3.0),
            target: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            fov_y_degrees: 60.0,
            near: 0.1,
            far: 20.0,
        }
    }

    #[test]
    fn depth_range_is_zero_to_one() {
        let m = cam().matrices(64, 32).unwrap();
        let near = m.proj * Vec4::new(0.0, 0.0, -0.1, 1.0);
        let far = m.proj * Vec4::new(0.0, 0.0, -20.0, 1.0);
        assert!((near.z / near.w).abs() < 1e-6);
        assert!((far.z / far.w - 1.0).abs() < 1e-6);
    }

    #[test]
    fn pixel_ray_projects_to_its_pixel_centre() {
        let m = cam().matrices(64, 32).unwrap();
        let d = m.view_ray(10, 5) * 2.5;
        let c = m.proj * d.extend(1.0);
        let (x, y) = (c.x / c.w, c.y / c.w);
        let px = (x * 0.5 + 0.5) * 64.0;
        let py = (0.5 - y * 0.5) * 32.0;
        assert!(
            (px - 10.5).abs() < 1e-4 && (py - 5.5).abs() < 1e-4,
            "{px} {py}"
        );
    }

    #[test]
    fn degenerate_cameras_are_rejected() {
        let mut c = cam();
        c.target = c.eye;
        assert!(c.validate().is_err());
        let mut c = cam();
        c.up = Vec3::Z;
        assert!(c.validate().is_err());
        let mut c = cam();
        c.fov_y_degrees = 180.0;
        assert!(c.validate().is_err());
        assert!(cam().matrices(0, 10).is_err());
    }
}
