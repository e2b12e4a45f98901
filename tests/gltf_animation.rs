//! glTF animation channels as rigid motion (reference/src/scene/gltf_animation.rs): a node's
//! translation, a parent's rotation carrying its child, STEP samplers, and bad channels.

mod common;

use base64::Engine;
use glam::Vec3;
use serde_json::{Value, json};
use ssgi::reference::scene::Scene;

/// A document of two quads z = 0 (a static floor under node 0, an animated quad under node 2,
/// child of node 1), and channels given as (node, path, interpolation, times, values).
fn document(channels: &[(usize, &str, &str, Vec<f32>, Vec<f32>)]) -> (Value, Vec<u8>) {
    let positions: [[f32; 3]; 4] = [
        [-0.5, 0.5, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, -0.5, 0.0],
        [-0.5, -0.5, 0.0],
    ];
    let indices: [u16; 6] = [0, 3, 2, 0, 2, 1];
    let mut bin: Vec<u8> = positions
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    bin.extend([0, 0]);
    let mut views = vec![
        json!({"buffer": 0, "byteOffset": 0, "byteLength": 48}),
        json!({"buffer": 0, "byteOffset": 48, "byteLength": 12}),
    ];
    let mut accessors = vec![
        json!({"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
               "min": [-0.5, -0.5, 0.0], "max": [0.5, 0.5, 0.0]}),
        json!({"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}),
    ];
    let mut samplers = Vec::new();
    let mut chans = Vec::new();
    for (k, (node, path, interpolation, times, values)) in channels.iter().enumerate() {
        let width = match *path {
            "rotation" => 4,
            _ => 3,
        };
        for (data, kind, count) in [
            (times, "SCALAR", times.len()),
            (
                values,
                if width == 4 { "VEC4" } else { "VEC3" },
                values.len() / width,
            ),
        ] {
            let offset = bin.len();
            bin.extend(data.iter().flat_map(|v| v.to_le_bytes()));
            views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": data.len() * 4}));
            let mut a = json!({"bufferView": views.len() - 1, "componentType": 5126, "count": count, "type": kind});
            if kind == "SCALAR" {
                a["min"] = json!([data[0]]);
                a["max"] = json!([data[data.len() - 1]]);
            }
            accessors.push(a);
        }
        samplers.push(json!({"input": accessors.len() - 2, "output": accessors.len() - 1, "interpolation": interpolation}));
        chans.push(json!({"sampler": k, "target": {"node": node, "path": path}}));
    }
    let mut doc = json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"mesh": 0, "rotation": [-0.70710677, 0.0, 0.0, 0.70710677], "scale": [10.0, 10.0, 10.0]},
            {"children": [2], "translation": [0.0, 1.0, 0.0]},
            {"mesh": 0, "translation": [0.0, 0.0, 0.5]},
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": bin.len()}],
    });
    if !chans.is_empty() {
        doc["animations"] = json!([{"channels": chans, "samplers": samplers}]);
    }
    (doc, bin)
}

fn scene(
    test: &str,
    channels: &[(usize, &str, &str, Vec<f32>, Vec<f32>)],
) -> ssgi::reference::error::Result<Scene> {
    let dir = common::tmp_dir(test);
    let (mut doc, bin) = document(channels);
    let data = base64::engine::general_purpose::STANDARD.encode(&bin);
    doc["buffers"][0]["uri"] = json!(format!("data:application/octet-stream;base64,{data}"));
    std::fs::write(dir.join("anim.gltf"), serde_json::to_vec(&doc).unwrap()).unwrap();
    let toml = "mesh = \"anim.gltf\"\n[camera]\neye = [0.0, 3.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\n\
                fov_y_degrees = 50.0\n[image]\nwidth = 32\nheight = 32\n";
    std::fs::write(dir.join("anim.toml"), toml).unwrap();
    Scene::load(&dir.join("anim.toml"))
}

/// The animated quad's centre at time t.
fn centre(s: &Scene, t: f32) -> Vec3 {
    let m = s.motion.as_ref().unwrap();
    let tris = m.objects[0].triangles.clone();
    let moved = s.at(t);
    let v = &moved.mesh.positions[3 * tris.start..3 * tris.end];
    v.iter().copied().sum::<Vec3>() / v.len() as f32
}

#[test]
fn a_parents_translation_moves_its_child() {
    // Node 1 (the parent) from (0, 1, 0) to (2, 1, 0) over a second.
    let s = scene(
        "gltf_anim_translate",
        &[(
            1,
            "translation",
            "LINEAR",
            vec![0.0, 1.0],
            vec![0.0, 1.0, 0.0, 2.0, 1.0, 0.0],
        )],
    )
    .unwrap();
    let m = s.motion.as_ref().unwrap();
    assert_eq!(m.objects.len(), 1, "only the animated mesh node moves");
    assert_eq!(m.duration, 1.0);
    // The child sits 0.5 in front of its parent.
    assert!(
        (centre(&s, 0.0) - Vec3::new(0.0, 1.0, 0.5)).length() < 1e-5,
        "{}",
        centre(&s, 0.0)
    );
    assert!(
        (centre(&s, 0.5) - Vec3::new(1.0, 1.0, 0.5)).length() < 1e-5,
        "{}",
        centre(&s, 0.5)
    );
    assert!((centre(&s, 3.0) - Vec3::new(2.0, 1.0, 0.5)).length() < 1e-5);
    // The floor (node 0) does not move.
    let floor = &s.mesh.positions[..6];
    assert_eq!(&s.at(0.7).mesh.positions[..6], floor);
}

#[test]
fn a_parents_rotation_swings_its_child_and_a_half_turn_gets_midpoints() {
    // Node 1 turns 180° about +Y over two seconds, in two keys of 90° each way.
    let q = |deg: f32| {
        let h = (deg.to_radians() * 0.5).sin_cos();
        [0.0, h.0, 0.0, h.1]
    };
    let values: Vec<f32> = [q(0.0), q(90.0), q(180.0)].concat();
    let s = scene(
        "gltf_anim_rotate",
        &[(1, "rotation", "LINEAR", vec![0.0, 1.0, 2.0], values)],
    )
    .unwrap();
    // The child at (0, 0, 0.5) from its parent swings to (0.5, 0, 0) at 90° and (0, 0, −0.5) at 180°.
    assert!(
        (centre(&s, 1.0) - Vec3::new(0.5, 1.0, 0.0)).length() < 1e-4,
        "{}",
        centre(&s, 1.0)
    );
    assert!(
        (centre(&s, 2.0) - Vec3::new(0.0, 1.0, -0.5)).length() < 1e-4,
        "{}",
        centre(&s, 2.0)
    );
    // Half way through the first key: 45°, on the circle.
    let c = centre(&s, 0.5);
    let h = std::f32::consts::FRAC_1_SQRT_2 * 0.5;
    assert!((c - Vec3::new(h, 1.0, h)).length() < 1e-4, "{c}");
}

#[test]
fn a_step_sampler_holds_until_the_next_key() {
    let s = scene(
        "gltf_anim_step",
        &[(
            2,
            "translation",
            "STEP",
            vec![0.0, 1.0],
            vec![0.0, 0.0, 0.5, 1.0, 0.0, 0.5],
        )],
    )
    .unwrap();
    assert!(
        (centre(&s, 0.9) - Vec3::new(0.0, 1.0, 0.5)).length() < 1e-5,
        "{}",
        centre(&s, 0.9)
    );
    assert!(
        (centre(&s, 1.0) - Vec3::new(1.0, 1.0, 0.5)).length() < 1e-5,
        "{}",
        centre(&s, 1.0)
    );
}

#[test]
fn bad_channels_get_errors_naming_them() {
    let cases: Vec<(&str, Vec<(usize, &str, &str, Vec<f32>, Vec<f32>)>, &str)> = vec![
        (
            "decreasing",
            vec![(1, "translation", "LINEAR", vec![1.0, 0.5], vec![0.0; 6])],
            "animations[0].channels[0]: key times must increase",
        ),
        (
            "nan",
            vec![(
                1,
                "translation",
                "LINEAR",
                vec![0.0, 1.0],
                vec![0.0, f32::NAN, 0.0, 0.0, 0.0, 0.0],
            )],
            "animations[0].channels[0]: a value is not finite",
        ),
        (
            "zero_rotation",
            vec![(1, "rotation", "LINEAR", vec![0.0, 1.0], vec![0.0; 8])],
            "animations[0].channels[0]: a rotation is not finite or is zero",
        ),
        (
            "mirror",
            vec![(
                1,
                "scale",
                "LINEAR",
                vec![0.0, 1.0],
                vec![1.0, 1.0, 1.0, -1.0, 1.0, 1.0],
            )],
            "nodes[2]: its animated world transform at t = 1 is not a rotation",
        ),
    ];
    for (name, channels, needle) in cases {
        match scene(&format!("gltf_anim_bad_{name}"), &channels) {
            Ok(_) => panic!("{name}: loaded"),
            Err(e) => assert!(e.to_string().contains(needle), "{name}: {e}"),
        }
    }
}
