//! Scenes: a triangle mesh, a camera, an image size, lights and an environment, read from the
//! TOML format of DESIGN.md (see [`file`]) with the mesh from OBJ + MTL (see [`obj`]) or glTF
//! 2.0 (see [`gltf`]), textured albedo sampled by the rule of [`texture`].

pub mod environment;
pub mod environment_levels;
mod file;
pub mod gltf;
mod gltf_animation;
pub mod mesh;
pub mod motion;
mod motion_file;
pub mod obj;
pub mod settings;
pub mod texture;
pub mod texture_file;

use std::path::{Path, PathBuf};

use glam::Vec3;

use crate::camera::Camera;
use crate::error::{Error, Result};
pub use crate::scene::environment::{Environment, LatLong};
pub use crate::scene::environment_levels::EnvironmentLevels;
pub use crate::scene::file::MAX_IMAGE_SIDE;
use crate::scene::file::{Located, SceneFile};
pub use crate::scene::mesh::{DEFAULT_ALBEDO, Mesh, NO_MAP};

/// A light source. Intensities are linear RGB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// A spot light: radiant intensity `intensity` (W/sr) inside a cone of full angle
    /// `cone_degrees` around `direction` (unit).
    Spot {
        position: Vec3,
        direction: Vec3,
        cone_degrees: f32,
        intensity: Vec3,
    },
    /// A directional light travelling along `direction` (unit) with `irradiance` (W/m²) on a
    /// surface facing it.
    Directional { direction: Vec3, irradiance: Vec3 },
    /// An isotropic point light of radiant intensity `intensity` (W/sr).
    Point { position: Vec3, intensity: Vec3 },
}

impl Light {
    /// The same light with its intensity (or irradiance) multiplied by `k`.
    pub fn scaled(&self, k: f32) -> Light {
        match *self {
            Light::Spot {
                position,
                direction,
                cone_degrees,
                intensity,
            } => Light::Spot {
                position,
                direction,
                cone_degrees,
                intensity: intensity * k,
            },
            Light::Directional {
                direction,
                irradiance,
            } => Light::Directional {
                direction,
                irradiance: irradiance * k,
            },
            Light::Point {
                position,
                intensity,
            } => Light::Point {
                position,
                intensity: intensity * k,
            },
        }
    }
}

/// A loaded scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The scene's name: its file stem.
    pub name: String,
    /// The scene file it was read from.
    pub path: PathBuf,
    pub mesh: Mesh,
    pub camera: Camera,
    /// Image size, pixels.
    pub width: u32,
    pub height: u32,
    pub lights: Vec<Light>,
    pub environment: Environment,
    /// Technique tables (`[ssao]`, …) as written in the scene file.
    pub settings: toml::Table,
    /// How the camera, objects and lights move (`None`: a still scene; [`motion`]).
    pub motion: Option<motion::Motion>,
}

/// Read a mesh file: glTF 2.0 when its extension is `.gltf` or `.glb` or its content is a GLB
/// header or a JSON object, OBJ otherwise.
pub fn load_mesh(path: &Path) -> Result<Mesh> {
    Ok(load_mesh_animated(path)?.0)
}

/// [`load_mesh`], and for glTF the parts its first animation moves ([`gltf::load_gltf_animated`];
/// none for OBJ).
pub fn load_mesh_animated(path: &Path) -> Result<(Mesh, Vec<motion::Object>)> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let is_gltf = match ext.as_deref() {
        Some("gltf" | "glb") => true,
        Some("obj") => false,
        _ => {
            let mut head = [0u8; 64];
            let n = std::fs::File::open(path)
                .and_then(|mut f| std::io::Read::read(&mut f, &mut head))
                .map_err(|e| Error::io(path, e))?;
            gltf::looks_like_gltf(&head[..n])
        }
    };
    if is_gltf {
        gltf::load_gltf_animated(path)
    } else {
        Ok((obj::load_obj(path)?, Vec::new()))
    }
}

impl Scene {
    /// The same scene without its environment (black): the light reflective shadow maps
    /// carry, so that their truths (`onebounce --lights-only`) leave the sky's bounce out.
    pub fn lights_only(&self) -> Scene {
        Scene {
            environment: Environment::Constant {
                radiance: Vec3::ZERO,
            },
            ..self.clone()
        }
    }

    /// A settings file (`ssgi tune` writes one; `ssgi render --settings`, `ssgi report
    /// --settings` read it): technique tables only (`[vbao] thickness = 0.4`), each key checked
    /// against `schema` as a scene file's are, errors naming the file and the line.
    pub fn settings_file(path: &Path, schema: &dyn settings::TableSchema) -> Result<toml::Table> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let at = Located { path, text: &text };
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| Error::SceneSyntax {
                path: path.to_path_buf(),
                message: e.to_string().trim_end().to_string(),
            })?;
        let tables = schema.tables();
        if let Some(key) = table
            .keys()
            .find(|k| settings::checks(schema) && !tables.contains(&k.as_str()))
        {
            return Err(Error::SceneSyntax {
                path: path.to_path_buf(),
                message: format!(
                    "`{key}`: a settings file holds technique tables only (valid: {})",
                    tables
                        .iter()
                        .map(|t| format!("[{t}]"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        }
        SceneFile::settings(&at, schema)
    }

    /// The scene with the tables of a settings file over its own: each key of `file`
    /// replaces the scene file's (between the scene file and `--set`).
    pub fn with_settings(mut self, file: &toml::Table) -> Scene {
        for (table, entries) in file {
            let toml::Value::Table(entries) = entries else {
                continue;
            };
            let mine = self
                .settings
                .entry(table.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            if let toml::Value::Table(mine) = mine {
                mine.extend(entries.clone());
            }
        }
        self
    }

    /// Read a scene file and the mesh it names (relative to the scene file), its technique
    /// tables taken as written ([`settings::Unchecked`]; ssgi's tools load with
    /// [`Scene::load_checked`] and their registry's schema).
    pub fn load(path: &Path) -> Result<Scene> {
        Scene::load_checked(path, &settings::Unchecked)
    }

    /// Read a scene file and the mesh it names, every technique table and key checked against
    /// `schema` (an unknown table or key, or a value that does not parse, is an error naming
    /// the file and its line).
    pub fn load_checked(path: &Path, schema: &dyn settings::TableSchema) -> Result<Scene> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let at = Located { path, text: &text };
        // The tables first: a misspelt `[camra]` is named as such, not as a missing [camera].
        let settings = SceneFile::settings(&at, schema)?;
        let parsed: SceneFile = toml::from_str(&text).map_err(|e| Error::SceneSyntax {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let camera = parsed.camera(&at)?;
        let (width, height) = parsed.resolution(&at)?;
        let lights = parsed.lights(&at)?;
        let environment = parsed.environment(&at)?;
        let mesh_name = parsed.mesh.get_ref();
        if mesh_name.trim().is_empty() {
            return Err(at.field(
                &parsed.mesh,
                "mesh",
                "must name an OBJ or glTF (.gltf, .glb) file",
            ));
        }
        let mesh_path = path.parent().unwrap_or(Path::new(".")).join(mesh_name);
        if !mesh_path.is_file() {
            return Err(at.field(
                &parsed.mesh,
                "mesh",
                format!("mesh file {} does not exist", mesh_path.display()),
            ));
        }
        let (mut mesh, animated) = load_mesh_animated(&mesh_path)?;
        let motion = motion_file::motion(
            &at,
            parsed.motion.as_ref(),
            &parsed.objects,
            &parsed.lights,
            &camera,
            &lights,
            &mut mesh,
        )?;
        let motion = motion::with_animated(motion, animated, lights.len());
        Ok(Scene {
            name: path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            path: path.to_path_buf(),
            mesh,
            camera,
            width,
            height,
            lights,
            environment,
            settings,
            motion,
        })
    }

    /// The scene at time t, seconds: its mesh, camera and lights moved by its motion (the
    /// scene itself where it has none). Its `motion` is kept, so that the frame before can
    /// be asked of it too.
    pub fn at(&self, t: f32) -> Scene {
        let Some(m) = &self.motion else {
            return self.clone();
        };
        Scene {
            mesh: m.mesh_at(&self.mesh, t),
            camera: m.camera_at(&self.camera, t),
            lights: m.lights_at(&self.lights, t),
            ..self.clone()
        }
    }

    /// The same scene rendered at another resolution.
    pub fn with_resolution(mut self, width: u32, height: u32) -> Result<Scene> {
        for (name, v) in [("width", width), ("height", height)] {
            if v == 0 || v > MAX_IMAGE_SIDE {
                return Err(Error::setting(
                    name,
                    format!("must be in 1..={MAX_IMAGE_SIDE}, got {v}"),
                ));
            }
        }
        self.width = width;
        self.height = height;
        Ok(self)
    }

    /// The camera matrices at the scene's resolution.
    pub fn matrices(&self) -> Result<crate::camera::CameraMatrices> {
        self.camera.matrices(self.width, self.height)
    }
}
