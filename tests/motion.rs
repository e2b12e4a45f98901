//! Motion in scene files: the camera path, rigid objects and moving lights, their
//! interpolation, and the errors bad motion input gets (reference/src/scene/motion.rs).

mod common;

use glam::Vec3;
use ssgi::reference::scene::{Light, Scene};

/// A scene text with the plane mesh, a 32×32 image and `extra` appended.
fn with_motion(extra: &str) -> String {
    format!(
        "mesh = \"MESH\"\n[camera]\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n\
         fov_y_degrees = 50.0\n[image]\nwidth = 32\nheight = 32\n\
         [[lights]]\nkind = \"spot\"\nposition = [0.0, 2.0, 0.0]\ndirection = [0.0, -1.0, 0.0]\n\
         cone_degrees = 60.0\nintensity = [1.0, 1.0, 1.0]\n{extra}"
    )
}

const PLANE: &str = "v -1 0 1\nv 1 0 1\nv 1 0 -1\nv -1 0 -1\nf 1 2 3 4\n";

fn load(test: &str, extra: &str) -> ssgi::reference::error::Result<Scene> {
    let dir = common::tmp_dir(test);
    std::fs::write(dir.join("part.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let path = common::write_scene(&dir, "s", &with_motion(extra), PLANE);
    Scene::load(&path)
}

fn error(test: &str, extra: &str) -> String {
    match load(test, extra) {
        Ok(_) => panic!("{test}: expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_passing_scene_moves_its_box_and_camera() {
    let scene = common::shipped("passing", 32, 24);
    let m = scene.motion.as_ref().expect("passing has motion");
    assert_eq!(m.frame_count(m.fps), 25);
    assert_eq!(m.objects.len(), 1);
    let box_tris = m.objects[0].triangles.clone();
    assert_eq!(box_tris.len(), 12);
    // Frame 0 is the scene as loaded.
    let first = scene.at(0.0);
    assert_eq!(first.mesh.positions, scene.mesh.positions);
    assert_eq!(first.camera, scene.camera);
    // At t = 1 s the box is half way (x = 0) and turned 45°; the room has not moved.
    let mid = scene.at(1.0);
    let centre = |s: &Scene| {
        let v = &s.mesh.positions[3 * box_tris.start..3 * box_tris.end];
        v.iter().copied().sum::<Vec3>() / v.len() as f32
    };
    assert!((centre(&first).x + 1.6).abs() < 1e-5, "{}", centre(&first));
    assert!(centre(&mid).x.abs() < 1e-4, "{}", centre(&mid));
    assert_eq!(
        mid.mesh.positions[..3 * box_tris.start],
        scene.mesh.positions[..3 * box_tris.start]
    );
    assert!((mid.camera.eye - Vec3::new(0.0, 0.75, 1.5)).length() < 1e-6);
}

#[test]
fn objects_camera_and_lights_follow_their_keys() {
    let scene = load(
        "motion_follow",
        "[motion]\nfps = 10.0\n\
         [[motion.camera]]\ntime = 0.0\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n\
         [[motion.camera]]\ntime = 2.0\neye = [2.0, 1.0, 3.0]\ntarget = [2.0, 0.0, 0.0]\nfov_y_degrees = 70.0\n\
         [[lights.keys]]\ntime = 0.0\n[[lights.keys]]\ntime = 1.0\nposition = [1.0, 2.0, 0.0]\n\
         [[objects]]\nmesh = \"part.obj\"\n[[objects.keys]]\ntime = 0.0\ntranslation = [0.0, 0.5, 0.0]\n\
         [[objects.keys]]\ntime = 1.0\ntranslation = [1.0, 0.5, 0.0]\nscale = [2.0, 2.0, 2.0]\n",
    )
    .unwrap();
    let m = scene.motion.as_ref().unwrap();
    assert_eq!((m.fps, m.duration, m.frame_count(m.fps)), (10.0, 2.0, 21));
    // The object's time-0 pose is in the scene's mesh: its vertex (1, 0, 0) at (1, 0.5, 0).
    let t0 = m.objects[0].triangles.start;
    assert_eq!(scene.mesh.positions[3 * t0 + 1], Vec3::new(1.0, 0.5, 0.0));
    // Half way: translated by (0.5, 0.5, 0) and scaled by 1.5 about its own origin.
    let half = scene.at(0.5);
    let p = half.mesh.positions[3 * t0 + 1];
    assert!((p - Vec3::new(2.0, 0.5, 0.0)).length() < 1e-5, "{p}");
    let cam = scene.at(1.0).camera;
    assert!((cam.eye.x - 1.0).abs() < 1e-6 && (cam.fov_y_degrees - 60.0).abs() < 1e-4);
    // The light's first key keeps its own position; the second moves it.
    let Light::Spot { position, .. } = scene.at(0.5).lights[0] else {
        panic!("a spot light")
    };
    assert!((position - Vec3::new(0.5, 2.0, 0.0)).length() < 1e-6);
}

#[test]
fn bad_motion_gets_errors_naming_the_line() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "times",
            "[[motion.camera]]\ntime = 1.0\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n\
             [[motion.camera]]\ntime = 0.5\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n",
            "s.toml:20: field `motion.camera[1].time`: must be later than the key before (1), got 0.5",
        ),
        (
            "camera_key",
            "[[motion.camera]]\ntime = 0.0\neye = [0.0, 0.0, 0.0]\ntarget = [0.0, 0.0, 0.0]\n",
            "field `motion.camera[0].target`: must differ from camera.eye",
        ),
        (
            "fps",
            "[motion]\nfps = 0.0\n",
            "field `motion.fps`: must be in (0, 1000], got 0",
        ),
        (
            "duration",
            "[motion]\nduration = -1.0\n",
            "field `motion.duration`: must be positive",
        ),
        (
            "no_keys",
            "[[objects]]\nmesh = \"part.obj\"\nkeys = []\n",
            "field `objects[0].keys`: needs at least one [[objects.keys]]",
        ),
        (
            "missing_mesh",
            "[[objects]]\nmesh = \"nope.obj\"\n[[objects.keys]]\ntime = 0.0\n",
            "field `objects[0].mesh`: mesh file",
        ),
        (
            "half_turn",
            "[[objects]]\nmesh = \"part.obj\"\n[[objects.keys]]\ntime = 0.0\n\
             [[objects.keys]]\ntime = 1.0\nrotation_degrees = 270.0\n",
            "turns 270.0° from the key before; keys at most 180° apart",
        ),
        (
            "scale",
            "[[objects]]\nmesh = \"part.obj\"\n[[objects.keys]]\ntime = 0.0\nscale = [1.0, 0.0, 1.0]\n",
            "field `objects[0].keys[0].scale`: must be positive",
        ),
        (
            "axis",
            "[[objects]]\nmesh = \"part.obj\"\n[[objects.keys]]\ntime = 0.0\nrotation_axis = [0.0, 0.0, 0.0]\n",
            "field `objects[0].keys[0].rotation_axis`: must be a non-zero direction",
        ),
        (
            "unknown_key",
            "[[objects]]\nmesh = \"part.obj\"\n[[objects.keys]]\ntime = 0.0\nspin = 1.0\n",
            "unknown field `spin`",
        ),
        (
            "light_direction",
            "[[lights.keys]]\ntime = 0.0\ndirection = [0.0, -1.0, 0.0]\n\
             [[lights.keys]]\ntime = 1.0\ndirection = [0.0, 1.0, 0.0]\n",
            "field `lights[0].keys[1].direction`: is opposite to the key before",
        ),
        (
            "nan_time",
            "[[objects]]\nmesh = \"part.obj\"\n[[objects.keys]]\ntime = nan\n",
            "field `objects[0].keys[0].time`: must be finite and ≥ 0, got NaN",
        ),
    ];
    for (name, extra, expected) in cases {
        let e = error(&format!("motion_bad_{name}"), extra);
        assert!(e.contains(expected), "{name}: {e}");
    }
}
