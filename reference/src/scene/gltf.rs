//! glTF 2.0 loading (`.gltf` with external or embedded buffers, and `.glb`) through the `gltf`
//! crate into the triangle soup both backends draw, following the specification
//! (Khronos, glTF 2.0, §3.5–3.9):
//!
//! - the default scene (else the first) and its node hierarchy; each node's local transform
//!   (`matrix`, or T·R·S) is applied after its parent's, normals by the inverse transpose;
//! - every primitive in triangle mode (`mode` 4); the other modes (points, lines, strips and
//!   fans) are skipped and counted in the mesh's notes;
//! - `indices` or none (vertices taken three by three), `POSITION`, `NORMAL` (flat normals
//!   where absent, as §3.7.2.1 requires), `TEXCOORD_n` as float or normalised integers;
//! - the material's `baseColorFactor` (linear) and `baseColorTexture` with its texcoord set,
//!   its sampler's wrap modes and magnification filter, and `KHR_texture_transform`; sampled by
//!   the rule of [`super::texture`]. Alpha is ignored (surfaces are opaque), as are emission
//!   (`KHR_materials_emissive_strength` included), metallic-roughness, normal and occlusion
//!   maps, cameras and lights: the scene file gives the camera and lights;
//! - the first animation's translation, rotation and scale channels, as the rigid motion of
//!   the mesh nodes they move ([`super::gltf_animation`]).
//!
//! ssgi reads buffers and images itself rather than through `gltf::import`, so that every
//! range is checked before it is read and every error names the element it is about, e.g.
//! `meshes[3].primitives[0].indices: index 812 is out of range (300 vertices)`.

use std::collections::HashMap;
use std::path::Path;

use base64::Engine;
use glam::{Mat3, Mat4, Vec2, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::json::validation::Validate;
use gltf::mesh::Mode;
use gltf::texture::{MagFilter, WrappingMode};

use crate::error::{Error, Result};
use crate::scene::mesh::{Mesh, NO_MAP};
use crate::scene::texture::{AlbedoMap, Filter, IDENTITY_TRANSFORM, Wrap};
use crate::scene::texture_file;

/// The extensions a file may require: the only one that changes what ssgi draws.
pub const SUPPORTED_EXTENSIONS: [&str; 1] = ["KHR_texture_transform"];

/// Whether `bytes` look like glTF: a GLB header or a JSON object.
pub fn looks_like_gltf(bytes: &[u8]) -> bool {
    bytes.starts_with(b"glTF")
        || bytes
            .iter()
            .find(|b| !b.is_ascii_whitespace())
            .is_some_and(|&b| b == b'{')
}

/// The checks of a GLB's 12-byte header and its chunk headers that the `gltf` crate (1.4)
/// makes only after arithmetic that overflows on them (a declared length under 12 subtracts
/// past zero, a panic in a debug build): the header whole, its length at least the header's
/// and the JSON chunk header's 20 bytes and at most the file's, each chunk's length within
/// what the header declares (Khronos, glTF 2.0, §4.4).
fn check_glb_header(bytes: &[u8]) -> std::result::Result<(), String> {
    let word = |at: usize| {
        bytes
            .get(at..at + 4)
            .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]) as u64)
    };
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(format!(
            "{} bytes: a GLB header is 12 (magic, version, length)",
            bytes.len()
        ));
    };
    if version != 2 {
        return Err(format!("version {version}: only glTF 2 is read"));
    }
    if length < 20 || length > bytes.len() as u64 {
        return Err(format!(
            "the header declares {length} bytes; the file has {} and a GLB needs at least 20 \
             (its header and the JSON chunk's)",
            bytes.len()
        ));
    }
    let mut at = 12u64;
    while at < length {
        let Some(chunk) = word(at as usize) else {
            return Err(format!("a chunk header at byte {at} runs past the file"));
        };
        let end = at + 8 + chunk;
        if end > length {
            return Err(format!(
                "the chunk at byte {at} declares {chunk} bytes, past the {length} the header \
                 declares"
            ));
        }
        at = end;
    }
    Ok(())
}

/// Load the default scene of a glTF 2.0 file into one mesh.
pub fn load_gltf(path: &Path) -> Result<Mesh> {
    Ok(load_gltf_animated(path)?.0)
}

/// The mesh and its animated parts: each mesh node that its file's first animation moves (it
/// or an ancestor), its triangles in the mesh at the pose of time 0 and its keys
/// ([`super::gltf_animation`]).
pub fn load_gltf_animated(path: &Path) -> Result<(Mesh, Vec<super::motion::Object>)> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let err = |message: String| Error::Mesh {
        path: path.to_path_buf(),
        line: None,
        message,
    };
    if bytes.starts_with(b"glTF") {
        check_glb_header(&bytes).map_err(|e| err(format!("malformed GLB: {e}")))?;
    }
    let gltf = gltf::Gltf::from_slice_without_validation(&bytes)
        .map_err(|e| err(format!("malformed glTF: {e}")))?;
    let doc = &gltf.document;
    let json = doc.as_json();
    let unsupported: Vec<&str> = json
        .extensions_required
        .iter()
        .map(String::as_str)
        .filter(|e| !SUPPORTED_EXTENSIONS.contains(e))
        .collect();
    if !unsupported.is_empty() {
        return Err(err(format!(
            "extensionsRequired: {} not supported (ssgi supports {})",
            unsupported
                .iter()
                .map(|e| format!("`{e}`"))
                .collect::<Vec<_>>()
                .join(", "),
            SUPPORTED_EXTENSIONS.join(", ")
        )));
    }
    // gltf-json's own validation reads each POSITION accessor without checking its index.
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = gltf::json::validation::Checked::Valid(gltf::Semantic::Positions);
            if let Some(a) = primitive.attributes.get(&position)
                && a.value() >= json.accessors.len()
            {
                return Err(err(format!(
                    "meshes[{m}].primitives[{p}].attributes.POSITION: accessor {} does not exist ({} accessors)",
                    a.value(),
                    json.accessors.len()
                )));
            }
        }
    }
    let mut invalid = Vec::new();
    json.validate(json, gltf::json::Path::new, &mut |p, e| {
        invalid.push(format!("{}: {e}", p()))
    });
    if !invalid.is_empty() {
        let shown = invalid
            .iter()
            .take(5)
            .cloned()
            .collect::<Vec<_>>()
            .join("; ");
        let more = invalid.len().saturating_sub(5);
        return Err(err(format!(
            "invalid glTF: {shown}{}",
            if more > 0 {
                format!(" (and {more} more)")
            } else {
                String::new()
            }
        )));
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let buffers = load_buffers(doc, gltf.blob.as_deref(), dir).map_err(err)?;
    let mut animation_notes = Vec::new();
    let tracks = super::gltf_animation::read(doc, &buffers, &mut animation_notes).map_err(err)?;
    let mut loader = Loader {
        doc,
        dir,
        buffers: &buffers,
        mesh: Mesh::default(),
        images: HashMap::new(),
        maps: HashMap::new(),
        skipped_modes: HashMap::new(),
        parts: Vec::new(),
    };
    loader.scene().map_err(err)?;
    let parts = std::mem::take(&mut loader.parts);
    let mut mesh = loader.finish();
    mesh.notes.extend(animation_notes);
    let mut objects = Vec::new();
    for part in parts {
        if !super::gltf_animation::moves(&part.chain, &tracks) || part.triangles.is_empty() {
            continue;
        }
        let at = format!("nodes[{}]", part.node);
        let keys = super::gltf_animation::keys(&part.chain, &tracks, &at).map_err(err)?;
        // The loader placed the node at its rest transform; the scene's mesh holds it at its
        // pose of time 0.
        let to_first = keys[0].matrix() * part.rest.inverse();
        let normals = Mat3::from_mat4(to_first).inverse().transpose();
        for v in 3 * part.triangles.start..3 * part.triangles.end {
            mesh.positions[v] = to_first.transform_point3(mesh.positions[v]);
            mesh.normals[v] = (normals * mesh.normals[v]).normalize_or_zero();
        }
        objects.push(super::motion::Object {
            name: part.name,
            triangles: part.triangles,
            keys,
        });
    }
    if mesh.triangle_count() == 0 {
        return Err(err(format!(
            "no usable triangles in the default scene ({} degenerate skipped)",
            mesh.degenerate_skipped
        )));
    }
    notes(doc, &mut mesh);
    Ok((mesh, objects))
}

/// What the file holds that ssgi does not draw, said once per kind.
fn notes(doc: &gltf::Document, mesh: &mut Mesh) {
    let used: Vec<&str> = doc.extensions_used().collect();
    if used.contains(&"KHR_materials_emissive_strength") {
        mesh.notes
            .push("KHR_materials_emissive_strength ignored (ssgi's surfaces do not emit)".into());
    }
    if doc
        .materials()
        .any(|m| m.alpha_mode() != gltf::material::AlphaMode::Opaque)
    {
        mesh.notes
            .push("alphaMode MASK/BLEND ignored: every surface is drawn opaque".into());
    }
    if doc.cameras().len() > 0 || used.contains(&"KHR_lights_punctual") {
        mesh.notes
            .push("the file's cameras and lights are ignored: the scene file gives them".into());
    }
}

/// Every buffer's bytes: the GLB binary chunk, a `data:` URI or a file beside the glTF, at
/// least as long as its `byteLength`.
fn load_buffers(
    doc: &gltf::Document,
    blob: Option<&[u8]>,
    dir: &Path,
) -> std::result::Result<Vec<Vec<u8>>, String> {
    let mut out = Vec::new();
    for buffer in doc.buffers() {
        let at = format!("buffers[{}]", buffer.index());
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .ok_or_else(|| format!("{at}: refers to the GLB binary chunk, but there is none"))?
                .to_vec(),
            gltf::buffer::Source::Uri(uri) => {
                read_uri(uri, dir).map_err(|e| format!("{at}: {e}"))?.0
            }
        };
        if data.len() < buffer.length() {
            return Err(format!(
                "{at}: holds {} bytes, but its byteLength is {}",
                data.len(),
                buffer.length()
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// The bytes of a `data:` URI (base64) or of a file named by a relative URI, and the URI's
/// media type where it gives one.
fn read_uri(uri: &str, dir: &Path) -> std::result::Result<(Vec<u8>, Option<String>), String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (head, payload) = rest
            .split_once(',')
            .ok_or("a data: URI without a comma".to_string())?;
        let Some(mime) = head.strip_suffix(";base64") else {
            return Err("a data: URI that is not base64-encoded".into());
        };
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(payload)
            .map_err(|e| format!("a data: URI with bad base64: {e}"))?;
        return Ok((bytes, (!mime.is_empty()).then(|| mime.to_string())));
    }
    if uri.contains("://") {
        return Err(format!(
            "`{uri}`: only relative file URIs and data: URIs are read"
        ));
    }
    let name = urlencoding::decode(uri).map_err(|e| format!("`{uri}`: {e}"))?;
    let file = dir.join(name.as_ref());
    let bytes = std::fs::read(&file).map_err(|e| format!("cannot read {}: {e}", file.display()))?;
    Ok((bytes, None))
}

/// The bytes of buffer view `view`, checked against its buffer.
fn view_bytes<'b>(
    view: &gltf::buffer::View,
    buffers: &'b [Vec<u8>],
) -> std::result::Result<&'b [u8], String> {
    let data = &buffers[view.buffer().index()];
    let end = view.offset().checked_add(view.length());
    end.and_then(|end| data.get(view.offset()..end))
        .ok_or_else(|| {
            format!(
                "bufferViews[{}]: bytes {}..+{} lie outside buffers[{}] ({} bytes)",
                view.index(),
                view.offset(),
                view.length(),
                view.buffer().index(),
                data.len()
            )
        })
}

/// Check that accessor `a` (named `at`) has one of the `types`, at least one element, and lies
/// inside its view and buffer, so that the crate's reader reads exactly what it declares.
fn check_accessor(
    a: &gltf::Accessor,
    at: &str,
    buffers: &[Vec<u8>],
    dims: Dimensions,
    types: &[(DataType, bool)],
) -> std::result::Result<(), String> {
    let named = format!("{at} (accessors[{}])", a.index());
    if a.dimensions() != dims || !types.contains(&(a.data_type(), a.normalized())) {
        return Err(format!(
            "{named}: is {:?} {:?}{}, expected {dims:?} of {}",
            a.dimensions(),
            a.data_type(),
            if a.normalized() { " normalized" } else { "" },
            types
                .iter()
                .map(|(t, n)| format!("{t:?}{}", if *n { " normalized" } else { "" }))
                .collect::<Vec<_>>()
                .join(" or ")
        ));
    }
    if a.sparse().is_some() {
        return Err(format!("{named}: sparse accessors are not supported"));
    }
    if a.count() == 0 {
        return Err(format!("{named}: has no elements"));
    }
    let Some(view) = a.view() else {
        return Err(format!("{named}: has no bufferView (an all-zero accessor)"));
    };
    let bytes = view_bytes(&view, buffers)?;
    let size = a.size();
    let stride = view.stride().unwrap_or(size);
    if stride < size {
        return Err(format!(
            "{named}: byteStride {stride} is less than an element ({size} bytes)"
        ));
    }
    let end = (a.count() - 1)
        .checked_mul(stride)
        .and_then(|x| x.checked_add(a.offset()))
        .and_then(|x| x.checked_add(size));
    if end.is_none_or(|end| end > bytes.len()) {
        return Err(format!(
            "{named}: {} elements from byte {} do not fit in bufferViews[{}] ({} bytes)",
            a.count(),
            a.offset(),
            view.index(),
            bytes.len()
        ));
    }
    Ok(())
}

/// The walk over the default scene, with the images and maps decoded so far.
struct Loader<'a> {
    doc: &'a gltf::Document,
    dir: &'a Path,
    buffers: &'a [Vec<u8>],
    mesh: Mesh,
    /// glTF image index → index into `mesh.images`.
    images: HashMap<usize, u32>,
    /// (texture, texcoord set, transform bits) → index into `mesh.maps`.
    maps: HashMap<(usize, [u32; 6]), u32>,
    skipped_modes: HashMap<String, usize>,
    /// Every mesh node met: its triangles, its chain from the root and its rest transform.
    parts: Vec<Part>,
}

/// A mesh node's place in the walk.
struct Part {
    node: usize,
    name: String,
    triangles: std::ops::Range<usize>,
    chain: Vec<super::gltf_animation::ChainNode>,
    rest: Mat4,
}

impl Loader<'_> {
    fn scene(&mut self) -> std::result::Result<(), String> {
        let scene = self
            .doc
            .default_scene()
            .or_else(|| self.doc.scenes().next())
            .ok_or("the file has no scene")?;
        if self.doc.scenes().len() > 1 {
            self.mesh.notes.push(format!(
                "drawing scenes[{}] of {} scenes",
                scene.index(),
                self.doc.scenes().len()
            ));
        }
        // Depth-first, parents before children; a node met twice is a cycle or a node with
        // two parents, which §3.5.2 forbids.
        let mut seen = vec![false; self.doc.nodes().len()];
        type Chain = Vec<super::gltf_animation::ChainNode>;
        let mut stack: Vec<(gltf::Node, Mat4, Chain)> = scene
            .nodes()
            .map(|n| (n, Mat4::IDENTITY, Vec::new()))
            .collect();
        stack.reverse();
        while let Some((node, parent, mut chain)) = stack.pop() {
            let at = format!("nodes[{}]", node.index());
            if std::mem::replace(&mut seen[node.index()], true) {
                return Err(format!(
                    "{at}: reached twice in the node hierarchy (a cycle or a second parent)"
                ));
            }
            let local = Mat4::from_cols_array_2d(&node.transform().matrix());
            if !local.is_finite() {
                return Err(format!("{at}: its transform is not finite"));
            }
            let world = parent * local;
            let (translation, rotation, scale) = node.transform().decomposed();
            chain.push(super::gltf_animation::ChainNode {
                index: node.index(),
                translation: Vec3::from_array(translation),
                rotation: glam::Quat::from_array(rotation).normalize(),
                scale: Vec3::from_array(scale),
                matrix: match node.transform() {
                    gltf::scene::Transform::Matrix { .. } => Some(local),
                    gltf::scene::Transform::Decomposed { .. } => None,
                },
            });
            if let Some(mesh) = node.mesh() {
                let start = self.mesh.triangle_count();
                for primitive in mesh.primitives() {
                    self.primitive(&mesh, &primitive, world)?;
                }
                self.parts.push(Part {
                    node: node.index(),
                    name: at.clone(),
                    triangles: start..self.mesh.triangle_count(),
                    chain: chain.clone(),
                    rest: world,
                });
            }
            let children: Vec<_> = node.children().collect();
            for child in children.into_iter().rev() {
                stack.push((child, world, chain.clone()));
            }
        }
        Ok(())
    }

    fn primitive(
        &mut self,
        mesh: &gltf::Mesh,
        primitive: &gltf::Primitive,
        world: Mat4,
    ) -> std::result::Result<(), String> {
        let at = format!("meshes[{}].primitives[{}]", mesh.index(), primitive.index());
        if primitive.mode() != Mode::Triangles {
            *self
                .skipped_modes
                .entry(format!("{:?}", primitive.mode()))
                .or_default() += 1;
            return Ok(());
        }
        let buffers = self.buffers;
        let f32_only = [(DataType::F32, false)];
        let position = primitive
            .get(&gltf::Semantic::Positions)
            .ok_or_else(|| format!("{at}.attributes.POSITION: missing"))?;
        check_accessor(
            &position,
            &format!("{at}.attributes.POSITION"),
            buffers,
            Dimensions::Vec3,
            &f32_only,
        )?;
        let count = position.count();
        let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
        let positions: Vec<Vec3> = reader
            .read_positions()
            .ok_or_else(|| format!("{at}.attributes.POSITION: unreadable"))?
            .map(Vec3::from_array)
            .collect();
        if let Some(k) = positions.iter().position(|p| !p.is_finite()) {
            return Err(format!(
                "{at}.attributes.POSITION: element {k} is not finite"
            ));
        }
        let normals: Option<Vec<Vec3>> = match primitive.get(&gltf::Semantic::Normals) {
            None => None,
            Some(a) => {
                let name = format!("{at}.attributes.NORMAL");
                check_accessor(&a, &name, buffers, Dimensions::Vec3, &f32_only)?;
                if a.count() != count {
                    return Err(format!(
                        "{name}: {} elements, POSITION has {count}",
                        a.count()
                    ));
                }
                reader
                    .read_normals()
                    .map(|n| n.map(Vec3::from_array).collect())
            }
        };
        let material = primitive.material();
        let pbr = material.pbr_metallic_roughness();
        let material_at = match material.index() {
            Some(m) => format!("materials[{m}]"),
            None => "the default material".to_string(),
        };
        let [r, g, b, _alpha] = pbr.base_color_factor();
        let factor = Vec3::new(r, g, b);
        if !factor.is_finite() || factor.min_element() < 0.0 {
            return Err(format!(
                "{material_at}.pbrMetallicRoughness.baseColorFactor: must be finite and non-negative, got {factor}"
            ));
        }
        let (map, set) = match pbr.base_color_texture() {
            None => (NO_MAP, None),
            Some(info) => {
                let map_at = format!("{material_at}.pbrMetallicRoughness.baseColorTexture");
                let (map, set) = self.map(&info, &map_at)?;
                (map, Some(set))
            }
        };
        let texcoords: Option<Vec<Vec2>> = match set {
            None => None,
            Some(set) => {
                let name = format!("{at}.attributes.TEXCOORD_{set}");
                let a = primitive
                    .get(&gltf::Semantic::TexCoords(set))
                    .ok_or_else(|| {
                        format!("{name}: missing, but {material_at}'s base-colour texture reads it")
                    })?;
                let types = [
                    (DataType::F32, false),
                    (DataType::U8, true),
                    (DataType::U16, true),
                ];
                check_accessor(&a, &name, buffers, Dimensions::Vec2, &types)?;
                if a.count() != count {
                    return Err(format!(
                        "{name}: {} elements, POSITION has {count}",
                        a.count()
                    ));
                }
                let uv: Vec<Vec2> = reader
                    .read_tex_coords(set)
                    .ok_or_else(|| format!("{name}: unreadable"))?
                    .into_f32()
                    .map(Vec2::from_array)
                    .collect();
                if let Some(k) = uv.iter().position(|t| !t.is_finite()) {
                    return Err(format!("{name}: element {k} is not finite"));
                }
                Some(uv)
            }
        };
        let indices: Vec<u32> = match primitive.indices() {
            None => (0..count as u32).collect(),
            Some(a) => {
                let name = format!("{at}.indices");
                let types = [
                    (DataType::U8, false),
                    (DataType::U16, false),
                    (DataType::U32, false),
                ];
                check_accessor(&a, &name, buffers, Dimensions::Scalar, &types)?;
                let indices: Vec<u32> = reader
                    .read_indices()
                    .ok_or_else(|| format!("{name}: unreadable"))?
                    .into_u32()
                    .collect();
                if let Some(&i) = indices.iter().find(|&&i| i as usize >= count) {
                    return Err(format!(
                        "{name}: index {i} is out of range ({count} vertices)"
                    ));
                }
                indices
            }
        };
        if !indices.len().is_multiple_of(3) {
            return Err(format!(
                "{at}: {} vertices in triangle mode is not a multiple of 3",
                indices.len()
            ));
        }
        // Points by the node's matrix, normals by the inverse transpose of its linear part.
        let linear = Mat3::from_mat4(world);
        let normal_matrix = (linear.determinant() != 0.0).then(|| linear.inverse().transpose());
        for tri in indices.chunks_exact(3) {
            let p = [0, 1, 2].map(|c| world.transform_point3(positions[tri[c] as usize]));
            let n = match (&normals, normal_matrix) {
                (Some(n), Some(m)) => Some([0, 1, 2].map(|c| m * n[tri[c] as usize])),
                _ => None,
            };
            let n = n.filter(|n| n.iter().all(|v| v.is_finite()));
            let uv = match &texcoords {
                Some(t) => [0, 1, 2].map(|c| t[tri[c] as usize]),
                None => [Vec2::ZERO; 3],
            };
            self.mesh.push_textured(p, n, uv, factor, map);
        }
        Ok(())
    }

    /// The mesh's map for a base-colour texture reference, and the texcoord set it reads.
    fn map(
        &mut self,
        info: &gltf::texture::Info,
        at: &str,
    ) -> std::result::Result<(u32, u32), String> {
        let texture = info.texture();
        let (transform, set) = match info.texture_transform() {
            Some(t) => (
                AlbedoMap::khr_transform(t.offset(), t.rotation(), t.scale()),
                t.tex_coord().unwrap_or(info.tex_coord()),
            ),
            None => (IDENTITY_TRANSFORM, info.tex_coord()),
        };
        if !transform.iter().all(|v| v.is_finite()) {
            return Err(format!("{at}.extensions.KHR_texture_transform: not finite"));
        }
        let key = (texture.index(), transform.map(f32::to_bits));
        if let Some(&m) = self.maps.get(&key) {
            return Ok((m, set));
        }
        let image = self.image(&texture.source())?;
        let sampler = texture.sampler();
        let wrap = |w: WrappingMode| match w {
            WrappingMode::ClampToEdge => Wrap::ClampToEdge,
            WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
            WrappingMode::Repeat => Wrap::Repeat,
        };
        let map = AlbedoMap {
            image,
            wrap_s: wrap(sampler.wrap_s()),
            wrap_t: wrap(sampler.wrap_t()),
            filter: match sampler.mag_filter() {
                Some(MagFilter::Nearest) => Filter::Nearest,
                Some(MagFilter::Linear) | None => Filter::Linear,
            },
            transform,
        };
        let m = self.mesh.maps.len() as u32;
        self.mesh.maps.push(map);
        self.maps.insert(key, m);
        Ok((m, set))
    }

    /// The mesh's image for glTF image `image`, decoded once.
    fn image(&mut self, image: &gltf::Image) -> std::result::Result<u32, String> {
        if let Some(&i) = self.images.get(&image.index()) {
            return Ok(i);
        }
        let at = format!("images[{}]", image.index());
        // Read from the JSON, not through `Image::source`, which unwraps what §5.17 requires
        // (a mimeType beside a bufferView; a uri or a bufferView).
        let json = &self.doc.as_json().images[image.index()];
        let mime_type = json.mime_type.as_ref().map(|m| m.0.as_str());
        let (bytes, mime, name) = match (&json.buffer_view, &json.uri) {
            (Some(view), _) => {
                let view =
                    self.doc.views().nth(view.value()).ok_or_else(|| {
                        format!("{at}.bufferView: no bufferViews[{}]", view.value())
                    })?;
                let mime = mime_type
                    .ok_or_else(|| format!("{at}: a bufferView image needs a mimeType"))?;
                (
                    view_bytes(&view, self.buffers)
                        .map_err(|e| format!("{at}: {e}"))?
                        .to_vec(),
                    Some(mime.to_string()),
                    format!("{at} (bufferViews[{}])", view.index()),
                )
            }
            (None, Some(uri)) => {
                let (bytes, uri_mime) =
                    read_uri(uri, self.dir).map_err(|e| format!("{at}: {e}"))?;
                let shown = if uri.starts_with("data:") {
                    "data: URI"
                } else {
                    uri
                };
                (
                    bytes,
                    mime_type.map(str::to_string).or(uri_mime),
                    format!("{at} (`{shown}`)"),
                )
            }
            (None, None) => return Err(format!("{at}: has neither a uri nor a bufferView")),
        };
        let decoded = texture_file::decode(&bytes, &name, mime.as_deref())
            .map_err(|e| format!("{name}: {e}"))?;
        let i = self
            .mesh
            .add_image(decoded)
            .map_err(|e| format!("{name}: {e}"))?;
        self.images.insert(image.index(), i);
        Ok(i)
    }

    fn finish(mut self) -> Mesh {
        let mut modes: Vec<_> = self.skipped_modes.into_iter().collect();
        modes.sort();
        for (mode, n) in modes {
            self.mesh.notes.push(format!(
                "{n} primitive(s) in mode {mode} skipped (ssgi draws triangles)"
            ));
        }
        self.mesh
    }
}
