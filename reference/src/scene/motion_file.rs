//! The motion tables of a scene file (`[motion]`, `[[motion.camera]]`, `[[objects]]` with
//! their `[[objects.keys]]`, `[[lights.keys]]`; docs/formats.md) and their validation, every
//! error naming its line.

use std::path::Path;

use glam::{Quat, Vec3};
use serde::Deserialize;
use toml::Spanned;

use crate::camera::Camera;
use crate::error::Result;
use crate::scene::file::{LightFile, Located};
use crate::scene::motion::{CameraKey, DEFAULT_FPS, LightKey, MAX_FPS, Motion, Object, RigidKey};
use crate::scene::{Light, Mesh};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MotionFile {
    fps: Option<Spanned<f32>>,
    duration: Option<Spanned<f32>>,
    #[serde(default)]
    camera: Vec<CameraKeyFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CameraKeyFile {
    time: Spanned<f32>,
    eye: Spanned<[f32; 3]>,
    target: Spanned<[f32; 3]>,
    up: Option<Spanned<[f32; 3]>>,
    fov_y_degrees: Option<Spanned<f32>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ObjectFile {
    name: Option<String>,
    mesh: Spanned<String>,
    keys: Vec<RigidKeyFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RigidKeyFile {
    time: Spanned<f32>,
    translation: Option<Spanned<[f32; 3]>>,
    rotation_axis: Option<Spanned<[f32; 3]>>,
    rotation_degrees: Option<Spanned<f32>>,
    scale: Option<Spanned<[f32; 3]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LightKeyFile {
    time: Spanned<f32>,
    position: Option<Spanned<[f32; 3]>>,
    direction: Option<Spanned<[f32; 3]>>,
}

/// Each key's time finite and not negative, and strictly after the one before.
fn check_times<'a>(
    at: &Located,
    times: impl Iterator<Item = &'a Spanned<f32>>,
    field: &str,
) -> Result<Vec<f32>> {
    let mut out: Vec<f32> = Vec::new();
    for (k, t) in times.enumerate() {
        let v = *t.get_ref();
        let name = format!("{field}[{k}].time");
        if !(v.is_finite() && v >= 0.0) {
            return Err(at.field(t, &name, format!("must be finite and ≥ 0, got {v}")));
        }
        if let Some(&prev) = out.last()
            && v <= prev
        {
            return Err(at.field(
                t,
                &name,
                format!("must be later than the key before ({prev}), got {v}"),
            ));
        }
        out.push(v);
    }
    Ok(out)
}

/// Read the motion tables; `mesh` gains every object's triangles (at its pose of time 0).
/// `None` when the file has no motion at all.
pub(crate) fn motion(
    at: &Located,
    file: Option<&MotionFile>,
    objects: &[ObjectFile],
    light_files: &[LightFile],
    camera: &Camera,
    lights: &[Light],
    mesh: &mut Mesh,
) -> Result<Option<Motion>> {
    let light_keys: Vec<&[LightKeyFile]> = light_files.iter().map(|l| l.keys.as_slice()).collect();
    if file.is_none() && objects.is_empty() && light_keys.iter().all(|k| k.is_empty()) {
        return Ok(None);
    }
    let mut last_time: f32 = 0.0;

    // The camera path.
    let mut path = Vec::new();
    if let Some(file) = file {
        let times = check_times(at, file.camera.iter().map(|c| &c.time), "motion.camera")?;
        for (k, (c, time)) in file.camera.iter().zip(times).enumerate() {
            let f = |name: &str| format!("motion.camera[{k}].{name}");
            let key = Camera {
                eye: at.vec3(&c.eye, &f("eye"))?,
                target: at.vec3(&c.target, &f("target"))?,
                up: match &c.up {
                    Some(up) => at.vec3(up, &f("up"))?,
                    None => camera.up,
                },
                fov_y_degrees: c
                    .fov_y_degrees
                    .as_ref()
                    .map_or(camera.fov_y_degrees, |v| *v.get_ref()),
                ..*camera
            };
            key.validate().map_err(|(field, message)| {
                let field = field.trim_start_matches("camera.");
                at.field(&c.time, &f(field), message)
            })?;
            path.push(CameraKey {
                time,
                eye: key.eye,
                target: key.target,
                up: key.up,
                fov_y_degrees: key.fov_y_degrees,
            });
            last_time = last_time.max(time);
        }
    }

    // Rigid objects: each its own mesh file, appended to the scene's mesh.
    let mut moving = Vec::new();
    for (k, o) in objects.iter().enumerate() {
        let f = |name: &str| format!("objects[{k}].{name}");
        if o.keys.is_empty() {
            return Err(at.field(&o.mesh, &f("keys"), "needs at least one [[objects.keys]]"));
        }
        let times = check_times(at, o.keys.iter().map(|c| &c.time), &f("keys"))?;
        let mut keys: Vec<RigidKey> = Vec::with_capacity(times.len());
        for (j, (key, time)) in o.keys.iter().zip(times).enumerate() {
            let g = |name: &str| format!("objects[{k}].keys[{j}].{name}");
            let translation = match &key.translation {
                Some(v) => at.vec3(v, &g("translation"))?,
                None => Vec3::ZERO,
            };
            let axis = match &key.rotation_axis {
                Some(v) => at.direction(v, &g("rotation_axis"))?,
                None => Vec3::Y,
            };
            let degrees = key.rotation_degrees.as_ref().map_or(0.0, |v| *v.get_ref());
            if !degrees.is_finite() {
                let span = key
                    .rotation_degrees
                    .as_ref()
                    .map_or(key.time.span(), |v| v.span());
                return Err(at.field_at(span, &g("rotation_degrees"), "must be finite"));
            }
            let scale = match &key.scale {
                Some(v) => {
                    let s = at.vec3(v, &g("scale"))?;
                    if s.min_element() <= 0.0 {
                        return Err(at.field(v, &g("scale"), "must be positive in x, y and z"));
                    }
                    s
                }
                None => Vec3::ONE,
            };
            let rotation = Quat::from_axis_angle(axis, degrees.to_radians());
            if let Some(prev) = keys.last() {
                // The slerp takes the shorter arc: more than 180° would turn the other way.
                // Written as axis and angle, the quaternions keep their sign: their dot
                // product is cos(turn / 2), negative past half a turn.
                let turn = 2.0
                    * prev
                        .rotation
                        .dot(rotation)
                        .clamp(-1.0, 1.0)
                        .acos()
                        .to_degrees();
                if turn > 179.9 {
                    return Err(at.field(
                        &key.time,
                        &g("rotation_degrees"),
                        format!(
                            "turns {turn:.1}° from the key before; keys at most 180° apart \
                             (add a key in between)"
                        ),
                    ));
                }
            }
            keys.push(RigidKey {
                time,
                translation,
                rotation,
                scale,
            });
            last_time = last_time.max(time);
        }
        let file = at
            .path
            .parent()
            .unwrap_or(Path::new("."))
            .join(o.mesh.get_ref());
        if !file.is_file() {
            return Err(at.field(
                &o.mesh,
                &f("mesh"),
                format!("mesh file {} does not exist", file.display()),
            ));
        }
        let mut part = super::load_mesh(&file)?;
        if part.triangle_count() == 0 {
            return Err(at.field(
                &o.mesh,
                &f("mesh"),
                format!("{} has no triangles", file.display()),
            ));
        }
        // Model space → its pose at time 0.
        let pose = keys[0].matrix();
        let normal = glam::Mat3::from_mat4(pose).inverse().transpose();
        for p in &mut part.positions {
            *p = pose.transform_point3(*p);
        }
        for n in &mut part.normals {
            *n = (normal * *n).normalize_or_zero();
        }
        let start = mesh.triangle_count();
        mesh.append(part)
            .map_err(|e| at.field(&o.mesh, &f("mesh"), e))?;
        moving.push(Object {
            name: o.name.clone().unwrap_or_else(|| format!("objects[{k}]")),
            triangles: start..mesh.triangle_count(),
            keys,
        });
    }

    // Lights: keys give a position (spot, point) or a direction (spot, directional).
    let mut light_paths = Vec::with_capacity(lights.len());
    for (k, (light, keys)) in lights.iter().zip(&light_keys).enumerate() {
        let times = check_times(
            at,
            keys.iter().map(|c| &c.time),
            &format!("lights[{k}].keys"),
        )?;
        let (own_position, own_direction) = match *light {
            Light::Spot {
                position,
                direction,
                ..
            } => (position, direction),
            Light::Directional { direction, .. } => (Vec3::ZERO, direction),
            Light::Point { position, .. } => (position, Vec3::NEG_Y),
        };
        let mut path: Vec<LightKey> = Vec::new();
        for (j, (key, time)) in keys.iter().zip(times).enumerate() {
            let g = |name: &str| format!("lights[{k}].keys[{j}].{name}");
            let position = match &key.position {
                Some(_) if matches!(light, Light::Directional { .. }) => {
                    return Err(at.field(
                        &key.time,
                        &g("position"),
                        "a directional light has no position",
                    ));
                }
                Some(v) => at.vec3(v, &g("position"))?,
                None => own_position,
            };
            let direction = match &key.direction {
                Some(_) if matches!(light, Light::Point { .. }) => {
                    return Err(at.field(
                        &key.time,
                        &g("direction"),
                        "a point light has no direction",
                    ));
                }
                Some(v) => at.direction(v, &g("direction"))?,
                None => own_direction,
            };
            if let Some(prev) = path.last()
                && prev.direction.dot(direction) < -0.9999
            {
                return Err(at.field(
                    &key.time,
                    &g("direction"),
                    "is opposite to the key before: no arc between them is preferred (add a key in between)",
                ));
            }
            path.push(LightKey {
                time,
                position,
                direction,
            });
            last_time = last_time.max(time);
        }
        light_paths.push(path);
    }

    let fps = match file.and_then(|f| f.fps.as_ref()) {
        Some(v) => {
            let x = *v.get_ref();
            if !(x > 0.0 && x <= MAX_FPS) {
                return Err(at.field(
                    v,
                    "motion.fps",
                    format!("must be in (0, {MAX_FPS}], got {x}"),
                ));
            }
            x
        }
        None => DEFAULT_FPS,
    };
    let duration = match file.and_then(|f| f.duration.as_ref()) {
        Some(v) => {
            let x = *v.get_ref();
            if !(x > 0.0 && x.is_finite()) {
                return Err(at.field(
                    v,
                    "motion.duration",
                    format!("must be positive and finite, got {x}"),
                ));
            }
            x
        }
        None => last_time,
    };
    Ok(Some(Motion {
        camera: path,
        objects: moving,
        lights: light_paths,
        fps,
        duration,
    }))
}
