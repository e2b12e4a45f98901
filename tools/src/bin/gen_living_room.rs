//! Generates scenes/living-room/: a textured interior as glTF 2.0 (`living-room.gltf` with an
//! external `living-room.bin`) and its five textures (PNG, sRGB), all procedural.
//!
//! A 5 × 2.7 × 4 m room with a window open to the sky: a wooden plank floor, striped wallpaper, a red woven-fabric sofa with
//! cushions, a patterned rug, a coffee table in the floor's wood (turned a quarter by
//! `KHR_texture_transform`), a pixel-art painting (nearest filter), a bookshelf with books of
//! plain colours, a white ceiling. The samplers cover every wrap mode and both filters; the
//! sofa and the table hang under nodes with a TRS and a matrix transform.
//!
//! Deterministic: the only randomness is the project's hash. Run from the repository root:
//! `cargo run --release -p ssgi-tools --bin gen-living-room`. The output is original work of
//! this project, under the project's licence (MIT OR Apache-2.0).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use glam::{Mat4, Quat, Vec2, Vec3, vec3};
use serde_json::json;
use ssgi_reference::hash::{pcg4d, unit_float};

/// A material: name, linear base-colour factor, texture (index into TEXTURES) or none.
struct Material {
    name: &'static str,
    factor: [f32; 3],
    texture: Option<usize>,
    /// KHR_texture_transform (offset, rotation, scale), if any.
    transform: Option<([f32; 2], f32, [f32; 2])>,
}

const MATERIALS: [Material; 10] = [
    Material {
        name: "floor",
        factor: [1.0; 3],
        texture: Some(0),
        transform: None,
    },
    Material {
        name: "wallpaper",
        factor: [1.0; 3],
        texture: Some(1),
        transform: Some(([0.0, 0.0], 0.0, [1.5, 1.5])),
    },
    Material {
        name: "fabric",
        factor: [1.0; 3],
        texture: Some(2),
        transform: None,
    },
    Material {
        name: "rug",
        factor: [1.0; 3],
        texture: Some(3),
        transform: None,
    },
    Material {
        name: "painting",
        factor: [1.0; 3],
        texture: Some(4),
        transform: None,
    },
    Material {
        name: "table-wood",
        factor: [0.9, 0.85, 0.8],
        texture: Some(0),
        transform: Some(([0.25, 0.0], std::f32::consts::FRAC_PI_2, [0.5, 0.5])),
    },
    Material {
        name: "ceiling",
        factor: [0.85, 0.85, 0.82],
        texture: None,
        transform: None,
    },
    Material {
        name: "shelf",
        factor: [0.35, 0.22, 0.12],
        texture: None,
        transform: None,
    },
    Material {
        name: "books-blue",
        factor: [0.08, 0.15, 0.45],
        texture: None,
        transform: None,
    },
    Material {
        name: "books-green",
        factor: [0.1, 0.4, 0.15],
        texture: None,
        transform: None,
    },
];

/// Textures: file name, sampler (wrapS, wrapT, magFilter as glTF codes).
const TEXTURES: [(&str, [u32; 3]); 5] = [
    ("floor.png", [10497, 10497, 9729]),     // repeat, repeat, linear
    ("wallpaper.png", [10497, 10497, 9729]), // repeat, repeat, linear
    ("fabric.png", [33648, 33648, 9729]),    // mirrored repeat, linear
    ("rug.png", [33071, 33071, 9729]),       // clamp to edge, linear
    ("painting.png", [33071, 33071, 9728]),  // clamp to edge, nearest
];

/// One primitive's vertices and triangles.
#[derive(Default)]
struct Part {
    p: Vec<Vec3>,
    n: Vec<Vec3>,
    uv: Vec<Vec2>,
    idx: Vec<u32>,
}

impl Part {
    /// A quad a b c d (counter-clockwise seen from the side `n` points to) with texture
    /// coordinates `t` at its corners.
    fn quad(&mut self, corners: [Vec3; 4], t: [Vec2; 4]) {
        let n = (corners[1] - corners[0])
            .cross(corners[2] - corners[0])
            .normalize();
        let base = self.p.len() as u32;
        for k in 0..4 {
            self.p.push(corners[k]);
            self.n.push(n);
            self.uv.push(t[k]);
        }
        self.idx
            .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }

    /// An axis-aligned box with outward faces; texture coordinates are the face's own
    /// coordinates in metres times `s` (v downwards on vertical faces), or the whole texture
    /// on the top face where `top_whole`.
    fn cuboid(&mut self, lo: Vec3, hi: Vec3, s: f32, top_whole: bool) {
        let c = |x: f32, y: f32, z: f32| vec3(x, y, z);
        let (a, b) = (lo, hi);
        let uvs = |u0: f32, v0: f32, u1: f32, v1: f32| {
            [
                Vec2::new(u0, v0),
                Vec2::new(u1, v0),
                Vec2::new(u1, v1),
                Vec2::new(u0, v1),
            ]
        };
        // Top (+y) and bottom (−y).
        let top = if top_whole {
            uvs(0.0, 1.0, 1.0, 0.0)
        } else {
            uvs(a.x * s, b.z * s, b.x * s, a.z * s)
        };
        self.quad(
            [
                c(a.x, b.y, b.z),
                c(b.x, b.y, b.z),
                c(b.x, b.y, a.z),
                c(a.x, b.y, a.z),
            ],
            top,
        );
        self.quad(
            [
                c(a.x, a.y, a.z),
                c(b.x, a.y, a.z),
                c(b.x, a.y, b.z),
                c(a.x, a.y, b.z),
            ],
            uvs(a.x * s, a.z * s, b.x * s, b.z * s),
        );
        // Front (+z), back (−z), right (+x), left (−x); v = −y·s (down the image).
        self.quad(
            [
                c(a.x, a.y, b.z),
                c(b.x, a.y, b.z),
                c(b.x, b.y, b.z),
                c(a.x, b.y, b.z),
            ],
            uvs(a.x * s, -a.y * s, b.x * s, -b.y * s),
        );
        self.quad(
            [
                c(b.x, a.y, a.z),
                c(a.x, a.y, a.z),
                c(a.x, b.y, a.z),
                c(b.x, b.y, a.z),
            ],
            uvs(-b.x * s, -a.y * s, -a.x * s, -b.y * s),
        );
        self.quad(
            [
                c(b.x, a.y, b.z),
                c(b.x, a.y, a.z),
                c(b.x, b.y, a.z),
                c(b.x, b.y, b.z),
            ],
            uvs(b.z * s, -a.y * s, a.z * s, -b.y * s),
        );
        self.quad(
            [
                c(a.x, a.y, a.z),
                c(a.x, a.y, b.z),
                c(a.x, b.y, b.z),
                c(a.x, b.y, a.z),
            ],
            uvs(a.z * s, -a.y * s, b.z * s, -b.y * s),
        );
    }
}

/// The room's parts by material, and the sofa's and table's parts (in their nodes' frames).
struct Room {
    parts: Vec<Part>,
    sofa: Vec<Part>,
    table: Vec<Part>,
}

fn room() -> Room {
    let mut parts: Vec<Part> = (0..MATERIALS.len()).map(|_| Part::default()).collect();
    let (x0, x1, z0, z1, h) = (-2.5f32, 2.5f32, -2.0f32, 2.0f32, 2.7f32);
    let c = |x: f32, y: f32, z: f32| vec3(x, y, z);
    let uv = |p: [f32; 8]| {
        [
            Vec2::new(p[0], p[1]),
            Vec2::new(p[2], p[3]),
            Vec2::new(p[4], p[5]),
            Vec2::new(p[6], p[7]),
        ]
    };
    // Floor (facing up), one texture repeat per metre.
    parts[0].quad(
        [
            c(x0, 0.0, z1),
            c(x1, 0.0, z1),
            c(x1, 0.0, z0),
            c(x0, 0.0, z0),
        ],
        uv([x0, z1, x1, z1, x1, z0, x0, z0]),
    );
    // Ceiling (facing down).
    parts[6].quad(
        [c(x0, h, z0), c(x1, h, z0), c(x1, h, z1), c(x0, h, z1)],
        [Vec2::ZERO; 4],
    );
    // Walls facing in; u along the wall, v down from the ceiling, in metres.
    let wall = &mut parts[1];
    wall.quad(
        [c(x0, 0.0, z0), c(x1, 0.0, z0), c(x1, h, z0), c(x0, h, z0)],
        uv([0.0, h, 5.0, h, 5.0, 0.0, 0.0, 0.0]),
    );
    wall.quad(
        [c(x1, 0.0, z1), c(x0, 0.0, z1), c(x0, h, z1), c(x1, h, z1)],
        uv([0.0, h, 5.0, h, 5.0, 0.0, 0.0, 0.0]),
    );
    // The left wall around a window (z in [−1, 0.4], y in [0.9, 2.2]) open to the sky:
    // u = z₁ − z, v = h − y, as on the other walls.
    let (wz0, wz1, wy0, wy1) = (-1.0f32, 0.4f32, 0.9f32, 2.2f32);
    for (za, zb, ya, yb) in [
        (z1, z0, 0.0, wy0),
        (z1, z0, wy1, h),
        (z1, wz1, wy0, wy1),
        (wz0, z0, wy0, wy1),
    ] {
        wall.quad(
            [c(x0, ya, za), c(x0, ya, zb), c(x0, yb, zb), c(x0, yb, za)],
            uv([
                z1 - za,
                h - ya,
                z1 - zb,
                h - ya,
                z1 - zb,
                h - yb,
                z1 - za,
                h - yb,
            ]),
        );
    }
    wall.quad(
        [c(x1, 0.0, z0), c(x1, 0.0, z1), c(x1, h, z1), c(x1, h, z0)],
        uv([0.0, h, 4.0, h, 4.0, 0.0, 0.0, 0.0]),
    );
    // Rug: a thin slab, the whole texture on top.
    parts[3].cuboid(vec3(-1.3, 0.0, -0.9), vec3(1.3, 0.012, 0.9), 1.0, true);
    // Painting above the sofa, on the back wall.
    parts[4].cuboid(vec3(-0.6, 1.35, z0), vec3(0.6, 2.05, z0 + 0.03), 1.0, false);
    let p = &mut parts[4];
    // Its front face (the third quad of the cuboid) shows the whole picture.
    let front = 2 * 4;
    for (k, t) in [
        Vec2::new(0.0, 1.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.0, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        p.uv[front + k] = t;
    }
    // Bookshelf on the right wall, books on its shelves.
    let (sx0, sx1, sz0, sz1) = (2.15f32, 2.5f32, -1.7f32, -0.5f32);
    let shelf = &mut parts[7];
    shelf.cuboid(vec3(sx0, 0.0, sz0), vec3(sx1, 1.9, sz0 + 0.03), 1.0, false);
    shelf.cuboid(vec3(sx0, 0.0, sz1 - 0.03), vec3(sx1, 1.9, sz1), 1.0, false);
    for k in 0..5 {
        let y = 0.05 + 0.45 * k as f32;
        shelf.cuboid(vec3(sx0, y - 0.03, sz0), vec3(sx1, y, sz1), 1.0, false);
    }
    for k in 0..4 {
        let y = 0.05 + 0.45 * k as f32;
        let mut z = sz0 + 0.05;
        let mut i = 0u32;
        while z < sz1 - 0.1 {
            let h = pcg4d([k, i, 1, 7]);
            let width = 0.03 + 0.04 * unit_float(h[0]);
            let height = 0.22 + 0.15 * unit_float(h[1]);
            let depth = 0.18 + 0.1 * unit_float(h[2]);
            let m = 8 + (h[3] % 2) as usize;
            parts[m].cuboid(
                vec3(sx1 - depth, y, z),
                vec3(sx1 - 0.01, y + height, z + width),
                1.0,
                false,
            );
            z += width + 0.004;
            i += 1;
        }
    }
    // The sofa in its node's frame: centred on the origin, facing −z (its node turns it).
    let mut fabric = Part::default();
    fabric.cuboid(vec3(-1.0, 0.1, -0.45), vec3(1.0, 0.45, 0.45), 1.0, false); // seat
    fabric.cuboid(vec3(-1.0, 0.1, 0.25), vec3(1.0, 0.95, 0.45), 1.0, false); // back
    fabric.cuboid(vec3(-1.2, 0.1, -0.45), vec3(-1.0, 0.65, 0.45), 1.0, false); // arms
    fabric.cuboid(vec3(1.0, 0.1, -0.45), vec3(1.2, 0.65, 0.45), 1.0, false);
    fabric.cuboid(vec3(-0.95, 0.45, -0.4), vec3(-0.02, 0.6, 0.25), 1.0, false); // cushions
    fabric.cuboid(vec3(0.02, 0.45, -0.4), vec3(0.95, 0.6, 0.25), 1.0, false);
    let mut legs = Part::default();
    for (x, z) in [(-1.1, -0.4), (1.1, -0.4), (-1.1, 0.4), (1.1, 0.4)] {
        legs.cuboid(
            vec3(x - 0.04, 0.0, z - 0.04),
            vec3(x + 0.04, 0.1, z + 0.04),
            1.0,
            false,
        );
    }
    // The table in its node's frame.
    let mut top = Part::default();
    top.cuboid(vec3(-0.55, 0.38, -0.32), vec3(0.55, 0.43, 0.32), 1.0, false);
    for (x, z) in [(-0.5, -0.27), (0.5, -0.27), (-0.5, 0.27), (0.5, 0.27)] {
        top.cuboid(
            vec3(x - 0.025, 0.0, z - 0.025),
            vec3(x + 0.025, 0.38, z + 0.025),
            1.0,
            false,
        );
    }
    Room {
        parts,
        sofa: vec![fabric, legs],
        table: vec![top],
    }
}

/// Texture images (sRGB bytes), procedural.
fn texture(name: &str) -> image::RgbImage {
    let noise = |x: u32, y: u32, k: u32| unit_float(pcg4d([x, y, k, 0x51])[0]);
    match name {
        // Planks 0.25 m wide (128 texels) in 0.5 m runs per row, staggered; grain along x.
        "floor.png" => image::RgbImage::from_fn(512, 512, |x, y| {
            let row = y / 128;
            let offset = (row * 173) % 256;
            let plank = (x + offset) / 256;
            let tone = unit_float(pcg4d([row, plank, 3, 9])[0]);
            let grain =
                ((y as f32 * 0.35 + 6.0 * (x as f32 * 0.013 + tone * 9.0).sin()).sin() * 0.5 + 0.5)
                    * 0.18;
            let joint = (y % 128 < 2) || ((x + offset) % 256 < 2);
            let n = noise(x, y, 1) * 0.06;
            let base = [150.0 + 50.0 * tone, 98.0 + 30.0 * tone, 58.0 + 16.0 * tone];
            let k = if joint { 0.35 } else { 1.0 - grain - n };
            image::Rgb(base.map(|c| (c * k).clamp(0.0, 255.0) as u8))
        }),
        // Cream and sage stripes with a small diamond in every cream stripe.
        "wallpaper.png" => image::RgbImage::from_fn(256, 256, |x, y| {
            let stripe = (x / 32) % 2;
            let (cx, cy) = ((x % 64) as i32 - 16, (y % 64) as i32 - 32);
            let diamond = stripe == 0 && cx.abs() + cy.abs() < 7;
            let n = noise(x, y, 2) * 6.0;
            let c = if diamond {
                [176.0, 140.0, 96.0]
            } else if stripe == 0 {
                [232.0, 222.0, 196.0]
            } else {
                [168.0, 186.0, 160.0]
            };
            image::Rgb(c.map(|v| (v - n) as u8))
        }),
        // A red twill: threads crossing in a 4-texel diagonal weave.
        "fabric.png" => image::RgbImage::from_fn(128, 128, |x, y| {
            let over = ((x + y) / 2) % 2 == 0;
            let n = noise(x, y, 3);
            let k = if over { 1.0 } else { 0.72 } - 0.12 * n;
            image::Rgb([(200.0 * k) as u8, (46.0 * k) as u8, (38.0 * k) as u8])
        }),
        // A rug: a gold border, a blue field and a red medallion, with a fringe of noise.
        "rug.png" => image::RgbImage::from_fn(256, 256, |x, y| {
            let (u, v) = (x as f32 / 255.0 - 0.5, y as f32 / 255.0 - 0.5);
            let edge = 0.5 - u.abs().max(v.abs());
            let r = (u * u * 1.6 + v * v * 3.2).sqrt();
            let n = noise(x, y, 4) * 14.0;
            let c = if edge < 0.03 {
                [120.0, 40.0, 30.0]
            } else if edge < 0.08 {
                [206.0, 160.0, 60.0]
            } else if r < 0.16 + 0.03 * (8.0 * v.atan2(u)).cos() {
                [170.0, 30.0, 40.0]
            } else if r < 0.2 {
                [230.0, 200.0, 120.0]
            } else {
                [36.0, 56.0, 120.0]
            };
            image::Rgb(c.map(|v| (v - n).clamp(0.0, 255.0) as u8))
        }),
        // Pixel art: sky, sun, two hills and a lake, 48 × 28 texels.
        "painting.png" => image::RgbImage::from_fn(48, 28, |x, y| {
            let (xf, yf) = (x as f32, y as f32);
            let hill1 = 16.0 + 5.0 * ((xf - 10.0) / 9.0).cos();
            let hill2 = 18.0 + 3.0 * ((xf - 34.0) / 7.0).cos();
            let c = if (xf - 36.0).powi(2) + (yf - 6.0).powi(2) < 12.0 {
                [250, 214, 70]
            } else if yf > 23.0 {
                [60, 110, 170]
            } else if yf > hill1.min(hill2) {
                if yf > hill1 {
                    [60, 130, 60]
                } else {
                    [90, 160, 70]
                }
            } else {
                [140, 190, 235]
            };
            image::Rgb(c)
        }),
        _ => unreachable!("no texture {name}"),
    }
}

/// Appends `data` to the buffer (4-byte aligned) and returns (offset, length).
fn append(bin: &mut Vec<u8>, data: &[u8]) -> (usize, usize) {
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let offset = bin.len();
    bin.extend_from_slice(data);
    (offset, data.len())
}

struct Writer {
    bin: Vec<u8>,
    views: Vec<serde_json::Value>,
    accessors: Vec<serde_json::Value>,
}

impl Writer {
    fn accessor(
        &mut self,
        bytes: &[u8],
        count: usize,
        kind: &str,
        component: u32,
        extra: serde_json::Value,
    ) -> usize {
        let (offset, len) = append(&mut self.bin, bytes);
        self.views
            .push(json!({"buffer": 0, "byteOffset": offset, "byteLength": len}));
        let mut a = json!({"bufferView": self.views.len() - 1, "componentType": component, "count": count, "type": kind});
        if let (Some(a), Some(e)) = (a.as_object_mut(), extra.as_object()) {
            a.extend(e.clone());
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    fn primitive(&mut self, part: &Part, material: usize) -> serde_json::Value {
        let f32s = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        let (lo, hi) = part.p.iter().fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(l, h), &p| (l.min(p), h.max(p)),
        );
        let pos: Vec<f32> = part.p.iter().flat_map(|v| v.to_array()).collect();
        let nor: Vec<f32> = part.n.iter().flat_map(|v| v.to_array()).collect();
        let uv: Vec<f32> = part.uv.iter().flat_map(|v| v.to_array()).collect();
        let idx: Vec<u8> = part.idx.iter().flat_map(|i| i.to_le_bytes()).collect();
        let n = part.p.len();
        let p = self.accessor(
            &f32s(&pos),
            n,
            "VEC3",
            5126,
            json!({"min": lo.to_array(), "max": hi.to_array()}),
        );
        let nn = self.accessor(&f32s(&nor), n, "VEC3", 5126, json!({}));
        let t = self.accessor(&f32s(&uv), n, "VEC2", 5126, json!({}));
        let i = self.accessor(&idx, part.idx.len(), "SCALAR", 5125, json!({}));
        json!({"attributes": {"POSITION": p, "NORMAL": nn, "TEXCOORD_0": t}, "indices": i, "material": material})
    }
}

fn main() -> Result<()> {
    let dir = PathBuf::from("scenes/living-room");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let room = room();
    let mut w = Writer {
        bin: Vec::new(),
        views: Vec::new(),
        accessors: Vec::new(),
    };
    let room_prims: Vec<_> = room
        .parts
        .iter()
        .enumerate()
        .filter(|(_, p)| !p.idx.is_empty())
        .map(|(m, p)| w.primitive(p, m))
        .collect();
    let sofa_prims = vec![w.primitive(&room.sofa[0], 2), w.primitive(&room.sofa[1], 7)];
    let table_prims = vec![w.primitive(&room.table[0], 5)];
    let materials: Vec<_> = MATERIALS
        .iter()
        .map(|m| {
            let mut pbr = json!({"baseColorFactor": [m.factor[0], m.factor[1], m.factor[2], 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0});
            if let Some(t) = m.texture {
                let mut info = json!({"index": t});
                if let Some((offset, rotation, scale)) = m.transform {
                    info["extensions"] = json!({"KHR_texture_transform": {"offset": offset, "rotation": rotation, "scale": scale}});
                }
                pbr["baseColorTexture"] = info;
            }
            json!({"name": m.name, "pbrMetallicRoughness": pbr})
        })
        .collect();
    let textures: Vec<_> = (0..TEXTURES.len())
        .map(|k| json!({"source": k, "sampler": k}))
        .collect();
    let samplers: Vec<_> = TEXTURES
        .iter()
        .map(|(_, [s, t, mag])| json!({"wrapS": s, "wrapT": t, "magFilter": mag}))
        .collect();
    let images: Vec<_> = TEXTURES
        .iter()
        .map(|(f, _)| json!({"uri": f, "mimeType": "image/png"}))
        .collect();
    // The sofa against the back wall (TRS: a half turn about y and a translation); the table
    // by a matrix, turned 15° about y.
    let sofa_rotation = Quat::from_rotation_y(std::f32::consts::PI);
    let table =
        Mat4::from_translation(vec3(0.1, 0.012, 0.0)) * Mat4::from_rotation_y(15f32.to_radians());
    let doc = json!({
        "asset": {"version": "2.0", "generator": "ssgi gen-living-room"},
        "extensionsUsed": ["KHR_texture_transform"],
        "scene": 0,
        "scenes": [{"name": "living-room", "nodes": [0]}],
        "nodes": [
            {"name": "room", "mesh": 0, "children": [1, 2]},
            {"name": "sofa", "mesh": 1, "translation": [0.0, 0.0, -1.5], "rotation": sofa_rotation.to_array()},
            {"name": "table", "mesh": 2, "matrix": table.to_cols_array()},
        ],
        "meshes": [
            {"name": "room", "primitives": room_prims},
            {"name": "sofa", "primitives": sofa_prims},
            {"name": "table", "primitives": table_prims},
        ],
        "materials": materials,
        "textures": textures,
        "samplers": samplers,
        "images": images,
        "accessors": w.accessors,
        "bufferViews": w.views,
        "buffers": [{"uri": "living-room.bin", "byteLength": w.bin.len()}],
    });
    let write = |name: &str, bytes: &[u8]| -> Result<()> {
        let path: PathBuf = Path::new(&dir).join(name);
        std::fs::write(&path, bytes).with_context(|| format!("writing {}", path.display()))
    };
    write("living-room.bin", &w.bin)?;
    write(
        "living-room.gltf",
        serde_json::to_string_pretty(&doc)?.as_bytes(),
    )?;
    for (name, _) in TEXTURES {
        let path = dir.join(name);
        texture(name)
            .save(&path)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    println!("wrote {} ({} bytes of buffer)", dir.display(), w.bin.len());
    Ok(())
}
