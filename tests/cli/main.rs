//! The `ssgi` program as a user runs it, one file per command: good runs produce readable
//! files; bad input gets a clear message naming what was wrong, a non-zero exit, no panic and
//! no output file. This file holds the helpers every command's tests share.

#[path = "../common/mod.rs"]
mod common;

mod bench;
mod lab;
mod process;
mod render;
mod report;
mod scenes;
mod sequence;
mod truth;
mod tune;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{quads_obj, scene_toml, write_scene};

pub fn ssgi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args(args)
        .output()
        .expect("run ssgi")
}

/// Run, expect failure with `needle` in stderr, no panic, and `out` not created.
pub fn fails(args: &[&str], needle: &str, out: Option<&Path>) {
    let o = ssgi(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{args:?} should fail; stderr: {err}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: expected `{needle}` in: {err}"
    );
    if let Some(out) = out {
        assert!(!out.exists(), "{args:?} left {}", out.display());
        assert!(
            !out.with_extension("png").exists(),
            "{args:?} left a preview"
        );
        let leftovers: Vec<PathBuf> = std::fs::read_dir(out.parent().unwrap())
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "tmp"))
            .collect();
        assert!(leftovers.is_empty(), "{args:?} left {leftovers:?}");
    }
}

/// `ssgi gbuffer --scene scene --out out` fails naming `needle` and writes nothing.
pub fn gbuffer_fails(scene: &Path, out: &Path, needle: &str) {
    fails(
        &[
            "gbuffer",
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        needle,
        Some(out),
    );
}

pub fn ok(args: &[&str]) -> String {
    let o = ssgi(args);
    assert!(
        o.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn floor_scene(dir: &Path) -> PathBuf {
    let floor = [
        [-5.0, 0.0, 5.0],
        [5.0, 0.0, 5.0],
        [5.0, 0.0, -5.0],
        [-5.0, 0.0, -5.0],
    ];
    let wall = [
        [-5.0, 0.0, -1.0],
        [5.0, 0.0, -1.0],
        [5.0, 2.0, -1.0],
        [-5.0, 2.0, -1.0],
    ];
    write_scene(
        dir,
        "room",
        &scene_toml([0.0, 1.0, 2.0], [0.0, 0.3, 0.0], 60.0),
        &quads_obj(&[floor, wall]),
    )
}
