//! `ssgi check --frames`: a user's temporal shader (pass interface v2) over a sequence, its
//! output fed back as its history, against a truth per frame (docs/pass-interface-v2.md).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn ssgi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args(args)
        .output()
        .expect("run ssgi")
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/shaders")
        .join(name)
}

/// `check --frames 6 --json` of `shader` on the passing scene at 64×48.
fn frames(shader: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "check",
        "--shader",
        shader.to_str().unwrap(),
        "--scene",
        "passing",
        "--width",
        "64",
        "--height",
        "48",
        "--quantity",
        "ao",
        "--radius",
        "0.5",
        "--spp",
        "64",
        "--frames",
        "6",
        "--json",
    ];
    args.extend_from_slice(extra);
    let o = ssgi(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{args:?}: {err}");
    serde_json::from_slice(&o.stdout).unwrap()
}

/// The example temporal shader accumulates: over the same frames it flickers far less than
/// the same estimator without its history (the v1 example at the same directions, which runs
/// unchanged over frames), and every frame is written.
#[test]
fn the_temporal_example_is_steadier_than_its_estimator_alone() {
    let temporal = frames(&example("temporal_ao.wgsl"), &[]);
    assert_eq!(temporal["interface_version"], 2);
    let s = &temporal["scenes"][0];
    assert_eq!(
        (s["frames"].as_u64(), s["moving"].as_bool()),
        (Some(6), Some(true))
    );
    assert_eq!(
        (s["unwritten"].as_u64(), s["non_finite"].as_u64()),
        (Some(0), Some(0))
    );
    let alone = frames(&example("marched_ao.wgsl"), &["--set", "directions=4"]);
    let excess = |v: &serde_json::Value| {
        v["scenes"][0]["figures"]["excess_instability"]
            .as_f64()
            .unwrap()
    };
    println!(
        "excess instability: temporal {}, alone {}",
        excess(&temporal),
        excess(&alone)
    );
    assert!(
        excess(&temporal) < 0.6 * excess(&alone),
        "{} vs {}",
        excess(&temporal),
        excess(&alone)
    );
    assert_eq!(s["figures"]["frames"].as_array().unwrap().len(), 6);
}

/// A history read without its rejection (the shader blending whatever texel the motion lands
/// on) ghosts: its RMSE on just-disoccluded pixels rises.
#[test]
fn a_history_without_rejection_ghosts() {
    let dir = common::tmp_dir("check_frames_ghost");
    let source = std::fs::read_to_string(example("temporal_ao.wgsl")).unwrap();
    let from = "if history_agrees(id.xy, q, 0.02, 0.9) {";
    assert!(source.contains(from));
    let ghost = dir.join("ghost.wgsl");
    std::fs::write(&ghost, source.replace(from, "if all(q >= vec2<i32>(0)) && all(q < vec2<i32>(camera.resolution.xy)) && previous_depth(id.xy) > 0.0 {")).unwrap();
    std::fs::copy(example("temporal_ao.toml"), dir.join("ghost.toml")).unwrap();
    let good = frames(&example("temporal_ao.wgsl"), &[]);
    let bad = frames(&ghost, &[]);
    let lag = |v: &serde_json::Value| {
        v["scenes"][0]["figures"]["frames"][5]["rmse_recent"]
            .as_f64()
            .unwrap()
    };
    println!(
        "RMSE on recently disoccluded pixels at frame 5: {} with rejection, {} without",
        lag(&good),
        lag(&bad)
    );
    assert!(lag(&bad) > lag(&good), "{} vs {}", lag(&bad), lag(&good));
}

#[test]
fn bad_frame_checks_are_refused() {
    let shader = example("temporal_ao.wgsl");
    let s = shader.to_str().unwrap();
    let base = [
        "check",
        "--shader",
        s,
        "--scene",
        "passing",
        "--quantity",
        "ao",
    ];
    let fails = |extra: &[&str], needle: &str| {
        let args = [&base[..], extra].concat();
        let o = ssgi(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} passed");
        assert!(!err.contains("panicked"), "{err}");
        assert!(
            err.contains(needle),
            "{args:?}: expected `{needle}` in {err}"
        );
    };
    // A temporal shader checked on one frame has no frame before to read.
    fails(
        &[],
        "the shader reads `history`, but this run has no frame before",
    );
    fails(&["--frames", "0"], "--frames must be in 1..=1000, got 0");
    fails(
        &["--frames", "3", "--probe", "4,4"],
        "leave them out with --frames",
    );
    fails(&["--frames", "3", "--views", "2"], "leave --views out");
}
