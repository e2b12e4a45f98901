//! OBJ + MTL loading through tobj into the triangle soup both backends draw.
//!
//! Faces are triangulated by tobj; MTL `Kd` is the albedo factor (linear RGB) and `map_Kd` a
//! base-colour map (PNG or JPEG, sRGB, path relative to the OBJ file, glTF's default sampler:
//! repeat, linear), read through the same path as glTF's `baseColorTexture`; OBJ's `vt` has v
//! upwards, so v is flipped into glTF's convention (1 − v). A material with `map_Kd` and no
//! `Kd` has the factor 1. OBJ vertex normals are used when present, face normals otherwise.
//! Degenerate triangles (zero area) are skipped and counted. tobj reports a bad index without a line number, so on such an error the file is
//! scanned once more to name the offending line.

use std::path::Path;

use glam::{Vec2, Vec3};

use crate::error::{Error, Result};
use crate::scene::mesh::NO_MAP;
pub use crate::scene::mesh::{DEFAULT_ALBEDO, Mesh};
use crate::scene::texture::AlbedoMap;
use crate::scene::texture_file;

/// Load an OBJ file (and the MTL files it names).
pub fn load_obj(path: &Path) -> Result<Mesh> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mesh_err = |line: Option<usize>, message: String| Error::Mesh {
        path: path.to_path_buf(),
        line,
        message,
    };
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, materials) = tobj::load_obj(path, &options).map_err(|e| {
        let line = match e {
            tobj::LoadError::FaceVertexOutOfBounds
            | tobj::LoadError::FaceNormalOutOfBounds
            | tobj::LoadError::FaceTexCoordOutOfBounds => first_bad_face_line(&text),
            _ => None,
        };
        mesh_err(line, format!("malformed OBJ: {e}"))
    })?;
    let materials = match materials {
        Ok(m) => m,
        Err(e) if text.lines().any(|l| l.trim_start().starts_with("mtllib")) => {
            return Err(mesh_err(
                None,
                format!("cannot load its material library: {e}"),
            ));
        }
        Err(_) => Vec::new(),
    };

    let mut mesh = Mesh::default();
    // One map per material with `map_Kd`, its image decoded once.
    let mut material_map = vec![NO_MAP; materials.len()];
    let dir = path.parent().unwrap_or(Path::new("."));
    for (id, mat) in materials.iter().enumerate() {
        let Some(file) = &mat.diffuse_texture else {
            continue;
        };
        let what = format!("material `{}`: map_Kd `{file}`", mat.name);
        if file.starts_with('-') {
            return Err(mesh_err(
                None,
                format!("{what}: map options (-s, -o, …) are not supported"),
            ));
        }
        let image_path = dir.join(file);
        let bytes = std::fs::read(&image_path).map_err(|e| {
            mesh_err(
                None,
                format!("{what}: cannot read {}: {e}", image_path.display()),
            )
        })?;
        let image = texture_file::decode(&bytes, &image_path.display().to_string(), None)
            .map_err(|e| mesh_err(None, format!("{what}: {e}")))?;
        let image = mesh
            .add_image(image)
            .map_err(|e| mesh_err(None, format!("{what}: {e}")))?;
        material_map[id] = mesh.maps.len() as u32;
        mesh.maps.push(AlbedoMap::new(image));
    }
    for model in &models {
        let m = &model.mesh;
        let material = m.material_id.and_then(|id| materials.get(id));
        let map = m
            .material_id
            .map_or(NO_MAP, |id| material_map.get(id).copied().unwrap_or(NO_MAP));
        let albedo = material
            .and_then(|mat| mat.diffuse)
            .map(Vec3::from_array)
            .unwrap_or(if map == NO_MAP {
                DEFAULT_ALBEDO
            } else {
                Vec3::ONE
            });
        if !albedo.is_finite() || albedo.min_element() < 0.0 {
            return Err(mesh_err(
                None,
                format!(
                    "material of `{}` has a negative or non-finite Kd",
                    model.name
                ),
            ));
        }
        let vertex = |i: u32| {
            let i = i as usize;
            Vec3::new(
                m.positions[3 * i],
                m.positions[3 * i + 1],
                m.positions[3 * i + 2],
            )
        };
        let normal = |i: u32| {
            let i = i as usize;
            Vec3::new(m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2])
        };
        let has_normals = m.normals.len() == m.positions.len();
        let has_texcoords = 3 * m.texcoords.len() == 2 * m.positions.len();
        if map != NO_MAP && !has_texcoords {
            return Err(mesh_err(
                None,
                format!(
                    "`{}` has a map_Kd material but no texture coordinates (vt)",
                    model.name
                ),
            ));
        }
        // OBJ's v points up the image; glTF's (and ssgi's) down.
        let texcoord = |i: u32| {
            if !has_texcoords {
                return Vec2::ZERO;
            }
            let i = i as usize;
            Vec2::new(m.texcoords[2 * i], 1.0 - m.texcoords[2 * i + 1])
        };
        for tri in m.indices.chunks_exact(3) {
            let p = [vertex(tri[0]), vertex(tri[1]), vertex(tri[2])];
            if !p.iter().all(|v| v.is_finite()) {
                return Err(mesh_err(
                    first_non_finite_vertex_line(&text),
                    "vertex position is not finite".into(),
                ));
            }
            let n = has_normals.then(|| [normal(tri[0]), normal(tri[1]), normal(tri[2])]);
            let uv = [texcoord(tri[0]), texcoord(tri[1]), texcoord(tri[2])];
            if !uv.iter().all(|t| t.is_finite()) {
                return Err(mesh_err(
                    None,
                    format!("`{}`: a texture coordinate is not finite", model.name),
                ));
            }
            let n = n.filter(|n| n.iter().all(|v| v.is_finite()));
            mesh.push_textured(p, n, uv, albedo, map);
        }
    }
    if mesh.triangle_count() == 0 {
        return Err(mesh_err(
            None,
            format!(
                "no usable triangles ({} degenerate skipped)",
                mesh.degenerate_skipped
            ),
        ));
    }
    Ok(mesh)
}

/// The 1-based line of the first face whose position, texture-coordinate or normal index is
/// out of range.
fn first_bad_face_line(text: &str) -> Option<usize> {
    let (mut nv, mut nt, mut nn) = (0i64, 0i64, 0i64);
    for (k, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => nv += 1,
            Some("vt") => nt += 1,
            Some("vn") => nn += 1,
            Some("f") => {
                for word in words {
                    let mut parts = word.split('/');
                    let check = |s: Option<&str>, count: i64| match s.filter(|s| !s.is_empty()) {
                        None => true,
                        Some(s) => match s.parse::<i64>() {
                            Ok(i) if i > 0 => i <= count,
                            Ok(i) if i < 0 => -i <= count,
                            _ => false,
                        },
                    };
                    let v = parts.next();
                    let vt = parts.next();
                    let vn = parts.next();
                    if !check(v, nv) || !check(vt, nt) || !check(vn, nn) {
                        return Some(k + 1);
                    }
                }
            }
            _ => {}
        }
    }
    None
}

/// The 1-based line of the first `v` line with a non-finite coordinate.
fn first_non_finite_vertex_line(text: &str) -> Option<usize> {
    text.lines().enumerate().find_map(|(k, line)| {
        let mut words = line.split_whitespace();
        (words.next() == Some("v")
            && words
                .take(3)
                .any(|w| !w.parse::<f32>().is_ok_and(f32::is_finite)))
        .then_some(k + 1)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_face_line_is_found() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n";
        assert_eq!(first_bad_face_line(text), Some(5));
        assert_eq!(first_bad_face_line("v 0 0 0\nf 1 -1 0\n"), Some(2));
        let uv = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf 1/1 2/2 3/1\n";
        assert_eq!(first_bad_face_line(uv), Some(6));
    }
}
