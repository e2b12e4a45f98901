//! glTF 2.0 scenes as a user brings them: a file written by another tool from an OBJ must give
//! the OBJ's G-buffer; a textured quad's albedo must be its texture's colours decoded from
//! sRGB; bad files get errors naming the file and the element, never a panic.

mod common;

use std::io::Cursor;
use std::path::{Path, PathBuf};

use base64::Engine;
use glam::Vec3;
use serde_json::{Value, json};
use ssgi::reference::camera::{Camera, CameraMatrices};
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::scene::texture::SRGB_TO_LINEAR;
use ssgi::reference::scene::{Mesh, load_mesh};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/obj2gltf")
}

fn camera(eye: [f32; 3], target: [f32; 3], fov: f32, w: u32, h: u32) -> CameraMatrices {
    Camera {
        eye: Vec3::from_array(eye),
        target: Vec3::from_array(target),
        up: Vec3::Y,
        fov_y_degrees: fov,
        near: 0.05,
        far: 50.0,
    }
    .matrices(w, h)
    .unwrap()
}

/// Two G-buffers of the same surfaces: the same coverage, and at every pixel the same
/// position, normals and albedo (primitive ids may be numbered differently).
fn assert_same_surfaces(what: &str, a: &GBuffer, b: &GBuffer) {
    assert_eq!(a.coverage(), b.coverage(), "{what}: coverage");
    let mut worst = [0.0f32; 3];
    for k in (0..a.len()).filter(|&k| a.covered(k)) {
        worst[0] = worst[0].max((a.position[k] - b.position[k]).length());
        worst[1] = worst[1].max((a.normal[k] - b.normal[k]).length());
        worst[2] = worst[2].max((a.albedo[k] - b.albedo[k]).abs().max_element());
    }
    eprintln!(
        "{what}: max |ΔP| {:.1e} m, |ΔN| {:.1e}, |Δρ| {:.1e}",
        worst[0], worst[1], worst[2]
    );
    // The same f32 vertices, normals, texture coordinates and texels; obj2gltf numbers each
    // triangle's corners from another one, so the barycentric sums round differently:
    // measured 1.1e-6 m, 1.4e-7 and 1.8e-6 (a few ulps). Bounds ~10× that.
    assert!(
        worst[0] <= 1e-5 && worst[1] <= 1e-6 && worst[2] <= 2e-5,
        "{what}: {worst:?}"
    );
}

#[test]
fn a_gltf_written_by_obj2gltf_has_the_objs_gbuffer() {
    let obj = load_mesh(&fixtures().join("room.obj")).unwrap();
    assert_eq!((obj.images.len(), obj.maps.len()), (2, 2));
    for (i, view) in [
        ([1.5, 1.6, 3.0], [0.0, 0.5, -0.5]),
        ([-1.8, 0.4, 1.5], [0.3, 0.6, -1.0]),
    ]
    .into_iter()
    .enumerate()
    {
        let cam = camera(view.0, view.1, 55.0, 160, 120);
        let want = GBuffer::rasterize(&obj, &cam);
        // The texture shows: neighbouring pixels of one triangle differ in albedo.
        let textured = (1..want.len())
            .filter(|&k| want.covered(k) && want.prim[k] == want.prim[k - 1])
            .filter(|&k| (want.albedo[k] - want.albedo[k - 1]).abs().max_element() > 0.1)
            .count();
        assert!(textured > 100, "view {i}: {textured} texture edges");
        for file in ["room.glb", "room-embedded.gltf", "separate/room.gltf"] {
            let gltf = load_mesh(&fixtures().join(file)).unwrap();
            assert_eq!(gltf.triangle_count(), obj.triangle_count(), "{file}");
            let got = GBuffer::rasterize(&gltf, &cam);
            assert_same_surfaces(&format!("{file}, view {i}"), &want, &got);
        }
    }
}

/// A 4×4 texture of distinct sRGB codes.
fn texels() -> Vec<[u8; 3]> {
    (0..16u8)
        .map(|k| [16 * k + 3, 255 - 13 * k, 40 + 9 * k])
        .collect()
}

fn png(width: u32, height: u32, px: &[[u8; 3]]) -> Vec<u8> {
    let img = image::RgbImage::from_fn(width, height, |x, y| {
        image::Rgb(px[(y * width + x) as usize])
    });
    let mut bytes = Vec::new();
    img.write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Png)
        .unwrap();
    bytes
}

/// A glTF document of one quad z = 0 spanning [−a, a]², facing +z, texture coordinates (0, 0)
/// at its top-left (−a, a) and (1, 1) at its bottom-right, with `image` as its base-colour
/// texture and `sampler`; the image travels in the binary buffer after the geometry.
fn quad_document(a: f32, image: &[u8], sampler: Value) -> (Value, Vec<u8>) {
    let positions = [[-a, a, 0.0], [a, a, 0.0], [a, -a, 0.0], [-a, -a, 0.0]];
    let uvs = [[0.0f32, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let indices: [u16; 6] = [0, 3, 2, 0, 2, 1];
    let mut bin: Vec<u8> = positions
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    bin.extend(uvs.iter().flatten().flat_map(|v| v.to_le_bytes()));
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    bin.extend([0, 0]); // 4-byte alignment
    let image_offset = bin.len();
    bin.extend_from_slice(image);
    let doc = json!({
        "asset": {"version": "2.0", "generator": "ssgi tests"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [sampler],
        "images": [{"bufferView": 3, "mimeType": "image/png"}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [-a, -a, 0.0], "max": [a, a, 0.0]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 48},
            {"buffer": 0, "byteOffset": 48, "byteLength": 32},
            {"buffer": 0, "byteOffset": 80, "byteLength": 12},
            {"buffer": 0, "byteOffset": image_offset, "byteLength": image.len()},
        ],
        "buffers": [{"byteLength": bin.len()}],
    });
    (doc, bin)
}

/// `doc` with its buffer as a base64 `data:` URI, written as `dir/name`.
fn write_embedded(dir: &Path, name: &str, mut doc: Value, bin: &[u8]) -> PathBuf {
    let data = base64::engine::general_purpose::STANDARD.encode(bin);
    doc["buffers"][0]["uri"] = json!(format!("data:application/octet-stream;base64,{data}"));
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
    path
}

/// `doc` and its buffer as a GLB (§4.4: header, JSON chunk padded with spaces, BIN chunk).
fn write_glb(dir: &Path, name: &str, doc: &Value, bin: &[u8]) -> PathBuf {
    let mut json = serde_json::to_vec(doc).unwrap();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(&json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(&bin);
    let path = dir.join(name);
    std::fs::write(&path, out).unwrap();
    path
}

/// The n×n G-buffer of a quad that fills the view exactly: pixel (i, j) sees texture
/// coordinates ((i + ½)/n, (j + ½)/n), in texel (4i/n, 4j/n) of a 4×4 map (its centre when
/// n = 4).
fn quad_view(mesh: &Mesh, n: u32) -> GBuffer {
    let fov = 60.0f32;
    // At distance d, the view spans ±d·tan(30°) = ±a.
    let d = 1.0 / (fov / 2.0).to_radians().tan();
    GBuffer::rasterize(mesh, &camera([0.0, 0.0, d], [0.0; 3], fov, n, n))
}

#[test]
fn a_textured_quads_albedo_is_its_texture_decoded_from_srgb() {
    let dir = common::tmp_dir("gltf_textured_quad");
    let px = texels();
    let image = png(4, 4, &px);
    // The decoded texel under pixel (i, j) of an n×n view.
    let decoded = |i: usize, j: usize, n: usize| {
        let t = px[j * 4 / n * 4 + i * 4 / n];
        Vec3::new(
            SRGB_TO_LINEAR[t[0] as usize],
            SRGB_TO_LINEAR[t[1] as usize],
            SRGB_TO_LINEAR[t[2] as usize],
        )
    };
    // Nearest at 8×8 (two pixels a texel), linear at 4×4 (pixel centres on texel centres,
    // where the weights are one texel's but for rounding).
    for (filter, n, bound) in [(9728, 8usize, 0.0), (9729, 4, 1e-5)] {
        let (doc, bin) = quad_document(1.0, &image, json!({"magFilter": filter}));
        for path in [
            write_embedded(&dir, &format!("quad-{filter}.gltf"), doc.clone(), &bin),
            write_glb(&dir, &format!("quad-{filter}.glb"), &doc, &bin),
        ] {
            let mesh = load_mesh(&path).unwrap();
            let g = quad_view(&mesh, n as u32);
            assert_eq!(g.coverage_count(), n * n, "{}", path.display());
            for j in 0..n {
                for i in 0..n {
                    let (got, want) = (g.albedo[j * n + i], decoded(i, j, n));
                    assert!(
                        (got - want).abs().max_element() <= bound,
                        "{} pixel ({i}, {j}): {got} != {want}",
                        path.display()
                    );
                }
            }
            // Not the codes / 255: mid codes decode well below their fraction.
            let t = px[5];
            assert!(decoded(2, 2, 8).x < t[0] as f32 / 255.0 - 0.05);
        }
    }

    // The same quad from OBJ + MTL map_Kd (v upwards in OBJ): the same albedo.
    std::fs::write(dir.join("quad.png"), &image).unwrap();
    std::fs::write(dir.join("quad.mtl"), "newmtl q\nmap_Kd quad.png\n").unwrap();
    std::fs::write(
        dir.join("quad.obj"),
        "mtllib quad.mtl\nv -1 1 0\nv 1 1 0\nv 1 -1 0\nv -1 -1 0\n\
         vt 0 1\nvt 1 1\nvt 1 0\nvt 0 0\nusemtl q\nf 1/1 4/4 3/3 2/2\n",
    )
    .unwrap();
    let g = quad_view(&load_mesh(&dir.join("quad.obj")).unwrap(), 4);
    for j in 0..4 {
        for i in 0..4 {
            let (got, want) = (g.albedo[j * 4 + i], decoded(i, j, 4));
            assert!(
                (got - want).abs().max_element() <= 1e-5,
                "OBJ pixel ({i}, {j}): {got} != {want}"
            );
        }
    }
}

#[test]
fn nodes_transform_points_and_normals() {
    // The quad under a parent (translation) and a child (scale 2 then a quarter turn about y):
    // it must come out at x = 3, facing +x, twice as large.
    let dir = common::tmp_dir("gltf_nodes");
    let (mut doc, bin) = quad_document(1.0, &png(4, 4, &texels()), json!({}));
    let turn = std::f32::consts::FRAC_1_SQRT_2;
    doc["scenes"][0]["nodes"] = json!([1]);
    doc["nodes"] = json!([
        {"mesh": 0, "rotation": [0.0, turn, 0.0, turn], "scale": [2.0, 2.0, 2.0]},
        {"translation": [3.0, 0.0, 0.0], "children": [0]},
    ]);
    let mesh = load_mesh(&write_embedded(&dir, "nodes.gltf", doc, &bin)).unwrap();
    let (lo, hi) = mesh.bounds();
    assert!((lo - Vec3::new(3.0, -2.0, -2.0)).length() < 1e-5, "{lo}");
    assert!((hi - Vec3::new(3.0, 2.0, 2.0)).length() < 1e-5, "{hi}");
    // No NORMAL attribute: flat normals, here ±x.
    assert!(
        mesh.normals.iter().all(|n| n.x.abs() > 0.9999),
        "{:?}",
        &mesh.normals[..3]
    );
}

/// Load `doc` (written with its buffer embedded) and expect an error containing every needle.
fn load_fails(dir: &Path, name: &str, doc: Value, bin: &[u8], needles: &[&str]) {
    let path = write_embedded(dir, name, doc, bin);
    let e = load_mesh(&path).expect_err(name).to_string();
    for needle in needles {
        assert!(e.contains(needle), "{name}: expected `{needle}` in: {e}");
    }
    assert!(e.contains(name), "{name}: the file is not named in: {e}");
}

#[test]
fn bad_gltf_files_get_errors_naming_the_element() {
    let dir = common::tmp_dir("gltf_errors");
    let image = png(4, 4, &texels());
    let (doc, bin) = quad_document(1.0, &image, json!({}));
    // Sanity: the unmodified document loads.
    load_mesh(&write_embedded(&dir, "good.gltf", doc.clone(), &bin)).unwrap();

    let malformed = dir.join("malformed.gltf");
    std::fs::write(
        &malformed,
        b"{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [",
    )
    .unwrap();
    let e = load_mesh(&malformed).unwrap_err().to_string();
    assert!(
        e.contains("malformed.gltf") && e.contains("malformed glTF"),
        "{e}"
    );

    let mut d = doc.clone();
    d["buffers"][0]["uri"] = json!("gone.bin");
    let path = dir.join("missing-buffer.gltf");
    std::fs::write(&path, serde_json::to_vec(&d).unwrap()).unwrap();
    let e = load_mesh(&path).unwrap_err().to_string();
    assert!(
        e.contains("buffers[0]: cannot read") && e.contains("gone.bin"),
        "{e}"
    );

    let mut d = doc.clone();
    d["images"][0] = json!({"uri": "gone.png"});
    load_fails(
        &dir,
        "missing-image.gltf",
        d,
        &bin,
        &["images[0]", "gone.png", "cannot read"],
    );

    let mut d = doc.clone();
    d["images"][0]["mimeType"] = json!("image/webp");
    load_fails(
        &dir,
        "webp.gltf",
        d,
        &bin,
        &["images[0]", "image/webp", "image/png and image/jpeg"],
    );

    // A BMP where the file says nothing of its type.
    let mut bmp = b"BM".to_vec();
    bmp.extend([0u8; 60]);
    std::fs::write(dir.join("tex.bmp"), &bmp).unwrap();
    let mut d = doc.clone();
    d["images"][0] = json!({"uri": "tex.bmp"});
    load_fails(
        &dir,
        "bmp.gltf",
        d,
        &bin,
        &["images[0] (`tex.bmp`)", "unsupported image format"],
    );

    let huge = png(9000, 1, &vec![[1, 2, 3]; 9000]);
    let (d, b) = quad_document(1.0, &huge, json!({}));
    load_fails(
        &dir,
        "huge.gltf",
        d,
        &b,
        &["images[0]", "9000×1", "1 to 8192"],
    );

    // An index past the vertex count (4 vertices): the last index of the quad set to 7.
    let mut b = bin.clone();
    b[90..92].copy_from_slice(&7u16.to_le_bytes());
    load_fails(
        &dir,
        "index.gltf",
        doc.clone(),
        &b,
        &[
            "meshes[0].primitives[0].indices",
            "index 7 is out of range (4 vertices)",
        ],
    );

    let mut d = doc.clone();
    d["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
    d["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
    load_fails(
        &dir,
        "draco.gltf",
        d,
        &bin,
        &[
            "extensionsRequired",
            "`KHR_draco_mesh_compression` not supported",
        ],
    );

    let mut d = doc.clone();
    d["accessors"][0]["count"] = json!(5);
    load_fails(
        &dir,
        "accessor.gltf",
        d,
        &bin,
        &[
            "meshes[0].primitives[0].attributes.POSITION (accessors[0])",
            "5 elements",
            "do not fit in bufferViews[0]",
        ],
    );

    let mut d = doc.clone();
    d["buffers"][0]["byteLength"] = json!(bin.len() + 100);
    load_fails(&dir, "short.gltf", d, &bin, &["buffers[0]", "byteLength"]);

    let mut d = doc.clone();
    d["nodes"][0]["mesh"] = json!(4);
    load_fails(
        &dir,
        "dangling.gltf",
        d,
        &bin,
        &["invalid glTF", "nodes[0].mesh"],
    );

    let mut d = doc.clone();
    d["accessors"][1]["componentType"] = json!(5121);
    load_fails(
        &dir,
        "texcoord-type.gltf",
        d,
        &bin,
        &["TEXCOORD_0 (accessors[1])", "expected Vec2"],
    );

    let mut d = doc.clone();
    d["nodes"] = json!([{"mesh": 0, "children": [1]}, {"children": [0]}]);
    load_fails(&dir, "cycle.gltf", d, &bin, &["nodes[0]", "reached twice"]);

    let mut d = doc.clone();
    d["meshes"][0]["primitives"][0]["attributes"] = json!({"TEXCOORD_0": 1});
    load_fails(&dir, "no-position.gltf", d, &bin, &["POSITION"]);

    // Only lines: nothing to draw, said as such.
    let mut d = doc.clone();
    d["meshes"][0]["primitives"][0]["mode"] = json!(1);
    load_fails(&dir, "lines.gltf", d, &bin, &["no usable triangles"]);
}

#[test]
fn what_is_not_drawn_is_noted() {
    let dir = common::tmp_dir("gltf_notes");
    let (mut d, bin) = quad_document(1.0, &png(4, 4, &texels()), json!({}));
    let mut lines = d["meshes"][0]["primitives"][0].clone();
    lines["mode"] = json!(1);
    d["meshes"][0]["primitives"]
        .as_array_mut()
        .unwrap()
        .push(lines);
    d["extensionsUsed"] = json!(["KHR_materials_emissive_strength"]);
    d["materials"][0]["alphaMode"] = json!("MASK");
    let mesh = load_mesh(&write_embedded(&dir, "notes.gltf", d, &bin)).unwrap();
    let notes = mesh.notes.join("\n");
    for needle in [
        "1 primitive(s) in mode Lines skipped",
        "KHR_materials_emissive_strength ignored",
        "alphaMode",
    ] {
        assert!(notes.contains(needle), "expected `{needle}` in:\n{notes}");
    }
    assert_eq!(mesh.triangle_count(), 2);
}

#[test]
fn a_damaged_glb_is_an_error_never_a_panic() {
    let dir = common::tmp_dir("gltf_damage");
    let (doc, bin) = quad_document(1.0, &png(4, 4, &texels()), json!({}));
    let good = std::fs::read(write_glb(&dir, "good.glb", &doc, &bin)).unwrap();
    let path = dir.join("damaged.glb");
    let mut outcomes = [0usize; 2];
    let mut try_bytes = |bytes: &[u8]| {
        std::fs::write(&path, bytes).unwrap();
        let r = std::panic::catch_unwind(|| load_mesh(&path).is_ok());
        match r {
            Ok(ok) => outcomes[ok as usize] += 1,
            Err(_) => panic!("loading a damaged GLB panicked"),
        }
    };
    // Truncated at every length, and every byte of the header, the JSON and the buffer set to
    // three other values in turn.
    for n in 0..good.len() {
        try_bytes(&good[..n]);
    }
    for k in 0..good.len() {
        for v in [0u8, 0xff, good[k] ^ 0x20] {
            let mut b = good.clone();
            b[k] = v;
            try_bytes(&b);
        }
    }
    eprintln!(
        "damaged GLBs: {} refused, {} loaded",
        outcomes[0], outcomes[1]
    );
    assert!(outcomes[0] > good.len(), "most damage must be refused");
}

#[test]
fn bad_obj_textures_are_named() {
    let dir = common::tmp_dir("obj_map_kd_errors");
    let quad = "v -1 1 0\nv 1 1 0\nv 1 -1 0\nv -1 -1 0\nvt 0 1\nvt 1 1\nvt 1 0\nvt 0 0\n";
    let cases = [
        (
            "gone",
            "newmtl q\nmap_Kd gone.png\n",
            "f 1/1 4/4 3/3 2/2\n",
            "material `q`: map_Kd `gone.png`: cannot read",
        ),
        (
            "options",
            "newmtl q\nmap_Kd -s 2 2 1 quad.png\n",
            "f 1/1 4/4 3/3 2/2\n",
            "map options",
        ),
        (
            "no-vt",
            "newmtl q\nmap_Kd quad.png\n",
            "f 1 4 3 2\n",
            "no texture coordinates (vt)",
        ),
        (
            "not-png",
            "newmtl q\nmap_Kd quad.obj\n",
            "f 1/1 4/4 3/3 2/2\n",
            "not a PNG or JPEG",
        ),
        (
            "bad-vt",
            "newmtl q\nmap_Kd quad.png\n",
            "f 1/1 4/4 3/9 2/2\n",
            "bad-vt.obj:11",
        ),
    ];
    std::fs::write(dir.join("quad.png"), png(4, 4, &texels())).unwrap();
    std::fs::write(dir.join("quad.obj"), "v 0 0 0\n").unwrap();
    for (name, mtl, face, needle) in cases {
        std::fs::write(dir.join(format!("{name}.mtl")), mtl).unwrap();
        let obj = dir.join(format!("{name}.obj"));
        std::fs::write(&obj, format!("mtllib {name}.mtl\n{quad}usemtl q\n{face}")).unwrap();
        let e = load_mesh(&obj).expect_err(name).to_string();
        assert!(
            e.contains(needle) && e.contains(&format!("{name}.obj")),
            "{name}: expected `{needle}` in: {e}"
        );
    }
}

#[test]
fn jpeg_textures_and_integer_texture_coordinates_are_read() {
    let dir = common::tmp_dir("gltf_jpeg_u16");
    let px = texels();
    // The quad's texture coordinates as normalised u16 (0 and 65535 are exactly 0 and 1).
    let (mut doc, bin) = quad_document(1.0, &png(4, 4, &px), json!({"magFilter": 9728}));
    let floats = load_mesh(&write_embedded(&dir, "f32.gltf", doc.clone(), &bin)).unwrap();
    let mut b = bin.clone();
    let uv16: Vec<u8> = [0u16, 0, 65535, 0, 65535, 65535, 0, 65535]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    b[48..64].copy_from_slice(&uv16);
    doc["accessors"][1]["componentType"] = json!(5123);
    doc["accessors"][1]["normalized"] = json!(true);
    doc["bufferViews"][1]["byteLength"] = json!(16);
    let ints = load_mesh(&write_embedded(&dir, "u16.gltf", doc.clone(), &b)).unwrap();
    assert_eq!(ints.texcoords, floats.texcoords);

    // A JPEG base-colour texture (lossy: the albedo within the codec's error of the PNG's).
    let mut jpeg = Vec::new();
    let img = image::RgbImage::from_fn(4, 4, |x, y| image::Rgb(px[(y * 4 + x) as usize]));
    image::DynamicImage::ImageRgb8(img)
        .write_to(&mut Cursor::new(&mut jpeg), image::ImageFormat::Jpeg)
        .unwrap();
    let (mut doc, bin) = quad_document(1.0, &jpeg, json!({"magFilter": 9728}));
    doc["images"][0]["mimeType"] = json!("image/jpeg");
    let mesh = load_mesh(&write_embedded(&dir, "jpeg.gltf", doc, &bin)).unwrap();
    assert_eq!((mesh.images[0].width, mesh.images[0].height), (4, 4));
    let (a, b) = (quad_view(&mesh, 8), quad_view(&floats, 8));
    let worst = (0..64)
        .map(|k| (a.albedo[k] - b.albedo[k]).abs().max_element())
        .fold(0.0f32, f32::max);
    assert!(worst < 0.25, "JPEG albedo off by {worst}");
}
