//! The TOML scene file of DESIGN.md, parsed with serde, and its validation.
//!
//! Every value that can be wrong is kept with its span so that an error names the line it came
//! from: `scenes/x.toml:9: field image.width: must be in 1..=16384, got 0`.

use std::path::Path;

use glam::Vec3;
use serde::Deserialize;
use toml::Spanned;

use crate::camera::Camera;
use crate::error::{Error, Result};
use crate::scene::settings::{TableSchema, checks};
use crate::scene::{Environment, LatLong, Light};

/// Largest accepted image side, pixels.
pub const MAX_IMAGE_SIDE: u32 = 16384;

/// The known part of a scene file. Technique tables (`[ssao]`, …) are read separately from the
/// same text as a plain table (serde's `flatten` would lose the spans).
#[derive(Deserialize)]
pub(crate) struct SceneFile {
    pub mesh: Spanned<String>,
    pub camera: CameraFile,
    pub image: ImageFile,
    #[serde(default)]
    pub lights: Vec<LightFile>,
    pub environment: Option<EnvironmentFile>,
    pub motion: Option<super::motion_file::MotionFile>,
    #[serde(default)]
    pub objects: Vec<super::motion_file::ObjectFile>,
}

/// Keys of a scene file that are not technique tables.
const KNOWN_KEYS: [&str; 7] = [
    "mesh",
    "camera",
    "image",
    "lights",
    "environment",
    "motion",
    "objects",
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CameraFile {
    eye: Spanned<[f32; 3]>,
    target: Spanned<[f32; 3]>,
    up: Option<Spanned<[f32; 3]>>,
    fov_y_degrees: Spanned<f32>,
    near: Option<Spanned<f32>>,
    far: Option<Spanned<f32>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ImageFile {
    width: Spanned<u32>,
    height: Spanned<u32>,
}

/// A light as written: `kind` selects which of the optional fields are required.
/// (serde's internally tagged enums would lose the spans, hence the flat struct.)
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LightFile {
    kind: Spanned<String>,
    position: Option<Spanned<[f32; 3]>>,
    direction: Option<Spanned<[f32; 3]>>,
    cone_degrees: Option<Spanned<f32>>,
    intensity: Option<Spanned<[f32; 3]>>,
    /// Its motion (`[[lights.keys]]`, [`super::motion_file`]).
    #[serde(default)]
    pub keys: Vec<super::motion_file::LightKeyFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct EnvironmentFile {
    kind: Spanned<String>,
    radiance: Option<Spanned<[f32; 3]>>,
    path: Option<Spanned<String>>,
}

/// Turns a byte span into "path:line" error messages.
pub(crate) struct Located<'a> {
    pub path: &'a Path,
    pub text: &'a str,
}

impl Located<'_> {
    fn line_of(&self, span: std::ops::Range<usize>) -> usize {
        let end = span.start.min(self.text.len());
        self.text[..end].bytes().filter(|&b| b == b'\n').count() + 1
    }

    pub fn field<T>(&self, value: &Spanned<T>, field: &str, message: impl Into<String>) -> Error {
        self.field_at(value.span(), field, message)
    }

    pub fn field_at(
        &self,
        span: std::ops::Range<usize>,
        field: &str,
        message: impl Into<String>,
    ) -> Error {
        let line = self.line_of(span);
        Error::SceneField {
            path: self.path.with_file_name(format!(
                "{}:{line}",
                self.path.file_name().unwrap_or_default().to_string_lossy()
            )),
            field: field.to_string(),
            message: message.into(),
        }
    }

    pub(crate) fn vec3(&self, v: &Spanned<[f32; 3]>, field: &str) -> Result<Vec3> {
        let v3 = Vec3::from_array(*v.get_ref());
        if !v3.is_finite() {
            return Err(self.field(v, field, "must be finite"));
        }
        Ok(v3)
    }

    pub(crate) fn non_negative(&self, v: &Spanned<[f32; 3]>, field: &str) -> Result<Vec3> {
        let v3 = self.vec3(v, field)?;
        if v3.min_element() < 0.0 {
            return Err(self.field(v, field, "must be non-negative"));
        }
        Ok(v3)
    }

    pub(crate) fn direction(&self, v: &Spanned<[f32; 3]>, field: &str) -> Result<Vec3> {
        let v3 = self.vec3(v, field)?;
        v3.try_normalize()
            .ok_or_else(|| self.field(v, field, "must be a non-zero direction"))
    }
}

impl SceneFile {
    pub fn camera(&self, at: &Located) -> Result<Camera> {
        let c = &self.camera;
        let camera = Camera {
            eye: at.vec3(&c.eye, "camera.eye")?,
            target: at.vec3(&c.target, "camera.target")?,
            up: match &c.up {
                Some(up) => at.vec3(up, "camera.up")?,
                None => Vec3::Y,
            },
            fov_y_degrees: *c.fov_y_degrees.get_ref(),
            near: c.near.as_ref().map_or(0.05, |v| *v.get_ref()),
            far: c.far.as_ref().map_or(50.0, |v| *v.get_ref()),
        };
        camera.validate().map_err(|(field, message)| {
            let span = match field {
                "camera.target" => c.target.span(),
                "camera.up" => c.up.as_ref().map_or(c.eye.span(), |v| v.span()),
                "camera.fov_y_degrees" => c.fov_y_degrees.span(),
                "camera.near" => c.near.as_ref().map_or(c.eye.span(), |v| v.span()),
                "camera.far" => c.far.as_ref().map_or(c.eye.span(), |v| v.span()),
                _ => c.eye.span(),
            };
            at.field_at(span, field, message)
        })?;
        Ok(camera)
    }

    pub fn resolution(&self, at: &Located) -> Result<(u32, u32)> {
        let check = |v: &Spanned<u32>, field: &str| {
            let x = *v.get_ref();
            if x == 0 || x > MAX_IMAGE_SIDE {
                Err(at.field(
                    v,
                    field,
                    format!("must be in 1..={MAX_IMAGE_SIDE}, got {x}"),
                ))
            } else {
                Ok(x)
            }
        };
        Ok((
            check(&self.image.width, "image.width")?,
            check(&self.image.height, "image.height")?,
        ))
    }

    pub fn lights(&self, at: &Located) -> Result<Vec<Light>> {
        let mut lights = Vec::with_capacity(self.lights.len());
        for (k, light) in self.lights.iter().enumerate() {
            let f = |name: &str| format!("lights[{k}].{name}");
            let need =
                |v: &'_ Option<Spanned<[f32; 3]>>, name: &str| -> Result<Spanned<[f32; 3]>> {
                    v.clone().ok_or_else(|| {
                        at.field(&light.kind, &f(name), "is required for this kind of light")
                    })
                };
            let light = match light.kind.get_ref().as_str() {
                "spot" => {
                    let cone = light.cone_degrees.as_ref().ok_or_else(|| {
                        at.field(
                            &light.kind,
                            &f("cone_degrees"),
                            "is required for a spot light",
                        )
                    })?;
                    let c = *cone.get_ref();
                    if !(c > 0.0 && c <= 180.0) {
                        return Err(at.field(
                            cone,
                            &f("cone_degrees"),
                            format!("must be in (0, 180], got {c}"),
                        ));
                    }
                    Light::Spot {
                        position: at.vec3(&need(&light.position, "position")?, &f("position"))?,
                        direction: at
                            .direction(&need(&light.direction, "direction")?, &f("direction"))?,
                        cone_degrees: c,
                        intensity: at
                            .non_negative(&need(&light.intensity, "intensity")?, &f("intensity"))?,
                    }
                }
                "directional" => Light::Directional {
                    direction: at
                        .direction(&need(&light.direction, "direction")?, &f("direction"))?,
                    irradiance: at
                        .non_negative(&need(&light.intensity, "intensity")?, &f("intensity"))?,
                },
                "point" => Light::Point {
                    position: at.vec3(&need(&light.position, "position")?, &f("position"))?,
                    intensity: at
                        .non_negative(&need(&light.intensity, "intensity")?, &f("intensity"))?,
                },
                other => {
                    return Err(at.field(
                        &light.kind,
                        &f("kind"),
                        format!(
                            "unknown light kind `{other}` (expected spot, directional or point)"
                        ),
                    ));
                }
            };
            lights.push(light);
        }
        Ok(lights)
    }

    pub fn environment(&self, at: &Located) -> Result<Environment> {
        let Some(env) = &self.environment else {
            return Ok(Environment::Constant {
                radiance: Vec3::ZERO,
            });
        };
        match env.kind.get_ref().as_str() {
            "constant" => {
                let radiance = env.radiance.as_ref().ok_or_else(|| {
                    at.field(
                        &env.kind,
                        "environment.radiance",
                        "is required for kind = \"constant\"",
                    )
                })?;
                Ok(Environment::Constant {
                    radiance: at.non_negative(radiance, "environment.radiance")?,
                })
            }
            "latlong" => {
                let path = env.path.as_ref().ok_or_else(|| {
                    at.field(
                        &env.kind,
                        "environment.path",
                        "is required for kind = \"latlong\"",
                    )
                })?;
                let file = at
                    .path
                    .parent()
                    .unwrap_or(Path::new("."))
                    .join(path.get_ref());
                if !file.is_file() {
                    return Err(at.field(
                        path,
                        "environment.path",
                        format!("{} does not exist", file.display()),
                    ));
                }
                Ok(Environment::LatLong(LatLong::load(&file)?))
            }
            other => Err(at.field(
                &env.kind,
                "environment.kind",
                format!("unknown environment kind `{other}` (expected constant or latlong)"),
            )),
        }
    }

    /// The technique tables of the scene file. Every top-level key that is not part of the
    /// scene itself must be a table named after a technique (one of the schema's tables),
    /// and every key in it one that a technique of that table knows, with a value it can
    /// parse: anything else is most likely a typo, and an error naming its line. With
    /// [`super::settings::Unchecked`] every table is taken as it is.
    pub fn settings(at: &Located, schema: &dyn TableSchema) -> Result<toml::Table> {
        let syntax = |e: toml::de::Error| Error::SceneSyntax {
            path: at.path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        };
        let table: toml::Table = at.text.parse().map_err(syntax)?;
        // The same text with spans, for the lines of the keys.
        let spanned = toml::de::DeTable::parse(at.text).map_err(syntax)?;
        let span_of = |path: &[&str]| -> std::ops::Range<usize> {
            let mut t = spanned.get_ref();
            let mut span = 0..0;
            for (depth, name) in path.iter().enumerate() {
                let Some((k, v)) = t.iter().find(|(k, _)| k.get_ref().as_ref() == *name) else {
                    break;
                };
                span = k.span();
                match v.get_ref() {
                    toml::de::DeValue::Table(inner) if depth + 1 < path.len() => t = inner,
                    _ => break,
                }
            }
            span
        };
        let valid_tables = || {
            let mut v: Vec<String> = [
                "mesh",
                "[camera]",
                "[image]",
                "[[lights]]",
                "[environment]",
                "[motion]",
                "[[objects]]",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect();
            v.extend(schema.tables().iter().map(|t| format!("[{t}]")));
            v.join(", ")
        };
        let mut settings = toml::Table::new();
        for (key, value) in table {
            if KNOWN_KEYS.contains(&key.as_str()) {
                continue;
            }
            let toml::Value::Table(entries) = &value else {
                return Err(at.field_at(
                    span_of(&[&key]),
                    &key,
                    format!("unknown top-level key (valid: {})", valid_tables()),
                ));
            };
            if checks(schema) && !schema.tables().contains(&key.as_str()) {
                return Err(at.field_at(
                    span_of(&[&key]),
                    &format!("[{key}]"),
                    format!("unknown table (valid: {})", valid_tables()),
                ));
            }
            for (k, v) in entries {
                // Values reach the techniques as text, as `--set` gives them.
                let text = super::settings::value_text(v);
                super::settings::check(schema, &key, k, &text).map_err(|e| {
                    let message = match &e {
                        Error::Setting { message, .. } => message.clone(),
                        Error::UnknownSetting { known, .. } => {
                            format!("unknown setting (valid in [{key}]: {})", known.join(", "))
                        }
                        other => other.to_string(),
                    };
                    at.field_at(span_of(&[&key, k]), &format!("{key}.{k}"), message)
                })?;
            }
            settings.insert(key, value);
        }
        Ok(settings)
    }
}
