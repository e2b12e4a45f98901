//! OBJ + MTL loading through tobj into the triangle soup both backends draw.
//!
//! Faces are triangulated by tobj; MTL `Kd` is the albedo (linear RGB); OBJ vertex normals are
//! used when present, face normals otherwise. Degenerate triangles (zero area) are skipped and
//! counted. tobj reports a bad index without a line number, so on such an error the file is
//! scanned once more to name the offending line.

use std::cmp::Ordering;
use std::path::Path;

use glam::Vec3;

use crate::error::{Error, Result};

/// Albedo of faces without a material, or of a material without `Kd`.
pub const DEFAULT_ALBEDO: Vec3 = Vec3::splat(0.8);

/// A triangle soup: triangle `t` has vertices `3t, 3t+1, 3t+2`; its primitive id is `t`.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// World-space vertex positions, metres, three per triangle.
    pub positions: Vec<Vec3>,
    /// Unit shading normals, three per triangle (the face normal where the OBJ has none).
    pub normals: Vec<Vec3>,
    /// Linear RGB albedo, one per triangle.
    pub albedo: Vec<Vec3>,
    /// Number of zero-area triangles that were skipped.
    pub degenerate_skipped: usize,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.albedo.len()
    }

    /// The three vertices of triangle `t`.
    #[inline]
    pub fn triangle(&self, t: usize) -> [Vec3; 3] {
        [
            self.positions[3 * t],
            self.positions[3 * t + 1],
            self.positions[3 * t + 2],
        ]
    }

    /// Unit face normal of triangle `t` in world space, (p₁ − p₀) × (p₂ − p₀) normalised: the
    /// winding decides its side; the G-buffer orients it towards the camera.
    #[inline]
    pub fn face_normal(&self, t: usize) -> Vec3 {
        let [a, b, c] = self.triangle(t);
        (b - a).cross(c - a).normalize()
    }

    /// Append a triangle unless it is degenerate; `normals` of `None` means "use the face normal".
    pub fn push(&mut self, p: [Vec3; 3], normals: Option<[Vec3; 3]>, albedo: Vec3) {
        let cross = (p[1] - p[0]).cross(p[2] - p[0]);
        let scale = (p[1] - p[0]).length() * (p[2] - p[0]).length();
        // Zero area, relative to the edge lengths (a needle is degenerate too); NaN counts as
        // degenerate (it compares as nothing).
        let area_ok = cross.length().partial_cmp(&(1e-7 * scale)) == Some(Ordering::Greater);
        if !area_ok {
            self.degenerate_skipped += 1;
            return;
        }
        let face = cross.normalize();
        let n = normals
            .map(|n| n.map(|v| v.try_normalize().unwrap_or(face)))
            .unwrap_or([face; 3]);
        self.positions.extend_from_slice(&p);
        self.normals.extend_from_slice(&n);
        self.albedo.push(albedo);
    }

    /// Axis-aligned bounds of all vertices.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        )
    }
}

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
    for model in &models {
        let m = &model.mesh;
        let albedo = m
            .material_id
            .and_then(|id| materials.get(id))
            .and_then(|mat| mat.diffuse)
            .map(Vec3::from_array)
            .unwrap_or(DEFAULT_ALBEDO);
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
        for tri in m.indices.chunks_exact(3) {
            let p = [vertex(tri[0]), vertex(tri[1]), vertex(tri[2])];
            if !p.iter().all(|v| v.is_finite()) {
                return Err(mesh_err(
                    first_non_finite_vertex_line(&text),
                    "vertex position is not finite".into(),
                ));
            }
            let n = has_normals.then(|| [normal(tri[0]), normal(tri[1]), normal(tri[2])]);
            mesh.push(p, n.filter(|n| n.iter().all(|v| v.is_finite())), albedo);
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

/// The 1-based line of the first face whose position or normal index is out of range.
fn first_bad_face_line(text: &str) -> Option<usize> {
    let (mut nv, mut nn) = (0i64, 0i64);
    for (k, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => nv += 1,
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
                    let _vt = parts.next();
                    let vn = parts.next();
                    if !check(v, nv) || !check(vn, nn) {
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
    }

    #[test]
    fn degenerate_triangles_are_counted() {
        let mut m = Mesh::default();
        m.push([Vec3::ZERO, Vec3::X, Vec3::X * 2.0], None, Vec3::ONE);
        m.push([Vec3::ZERO, Vec3::X, Vec3::Y], None, Vec3::ONE);
        assert_eq!((m.triangle_count(), m.degenerate_skipped), (1, 1));
        assert!((m.normals[0] - Vec3::Z).length() < 1e-6);
    }
}
