//! `ssgi sequence`: the files a sequence writes, the figures in sequence.json, and bad input.

use std::path::Path;

use super::{common, fails, ok};
use ssgi::reference::image::exr::read_exr;

fn run(out: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "sequence",
        "--scene",
        "passing",
        "--width",
        "48",
        "--height",
        "36",
        "--frames",
        "4",
        "--spp",
        "8",
        "--technique",
        "gtao",
        "--accumulate",
        "--out",
    ];
    args.push(out.to_str().unwrap());
    args.extend_from_slice(extra);
    let stdout = ok(&args);
    assert!(stdout.contains("gtao+accumulate"), "{stdout}");
    let text = std::fs::read_to_string(out.join("sequence.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn a_sequence_writes_its_frames_figures_and_preview() {
    let out = common::tmp_dir("cli_sequence").join("seq");
    let json = run(&out, &[]);
    assert_eq!(json["frames"], 4);
    assert_eq!(json["still"], false);
    let rows = json["rows"].as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["gtao", "gtao+accumulate"]);
    for r in rows {
        let f = &r["figures"];
        assert_eq!(f["frames"].as_array().unwrap().len(), 4);
        for key in [
            "rmse",
            "instability",
            "truth_noise",
            "excess_instability",
            "flicker",
        ] {
            let v = f[key].as_f64().unwrap_or_else(|| panic!("{key}"));
            assert!(v.is_finite() && v >= 0.0, "{key} = {v}");
        }
        assert_eq!(r["truth"], "cosine-none");
    }
    assert_eq!(json["preview_order"][0], "truth cosine-none");
    for k in 0..4 {
        let dir = out.join(format!("frames/{k:04}"));
        for file in [
            "gbuffer.exr",
            "gtao.exr",
            "gtao+accumulate.exr",
            "truth-cosine-none.exr",
        ] {
            assert!(dir.join(file).is_file(), "{}/{file}", dir.display());
        }
    }
    // Frame 2's G-buffer carries the motion into frame 1: the camera moves, so it is not 0.
    let g = read_exr(&out.join("frames/0002/gbuffer.exr")).unwrap();
    let mx = g.f32_channel("M.X").unwrap();
    assert!(mx.iter().any(|&m| m.abs() > 0.05), "no motion");
    // The preview is a GIF of four frames.
    let file = std::fs::File::open(out.join("preview.gif")).unwrap();
    let decoder = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(file)).unwrap();
    let frames = image::AnimationDecoder::into_frames(decoder)
        .collect_frames()
        .unwrap();
    assert_eq!(frames.len(), 4);
}

/// `--still` holds the scene at frame 0: no motion anywhere, every pixel paired.
#[test]
fn a_still_sequence_has_no_motion() {
    let out = common::tmp_dir("cli_sequence_still").join("seq");
    let json = run(&out, &["--still", "--recent", "2"]);
    assert_eq!(json["still"], true);
    let g = read_exr(&out.join("frames/0003/gbuffer.exr")).unwrap();
    assert!(
        g.f32_channel("M.X")
            .unwrap()
            .iter()
            .all(|&m| m.abs() < 1e-3)
    );
    let fig = &json["rows"][1]["figures"]["frames"][3];
    assert_eq!(fig["recent"], 0, "no pixel is disoccluded on a still view");
}

#[test]
fn bad_sequences_are_refused() {
    let dir = common::tmp_dir("cli_sequence_bad");
    let out = dir.join("seq");
    let o = out.to_str().unwrap();
    let base = [
        "sequence",
        "--scene",
        "passing",
        "--technique",
        "gtao",
        "--out",
        o,
    ];
    fn with<'a>(base: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
        [base, extra].concat()
    }
    fails(
        &with(&base, &["--frames", "0"]),
        "--frames must be in 1..=2000, got 0",
        Some(&out),
    );
    fails(
        &with(&base, &["--fps", "0"]),
        "--fps must be in (0, 1000]",
        Some(&out),
    );
    fails(
        &with(&base, &["--spp", "0"]),
        "--spp must be in",
        Some(&out),
    );
    fails(
        &with(&base, &["--set", "temporal.alpha=2"]),
        "temporal.alpha",
        Some(&out),
    );
    fails(
        &with(&base, &["--set", "temporal.speed=1"]),
        "temporal.speed",
        Some(&out),
    );
    fails(
        &with(&base, &["--set", "temporal.alpha"]),
        "expected temporal.key=value",
        Some(&out),
    );
    // A variant: a technique, a colon and key=value settings it has.
    for (variant, needle) in [
        ("gtao", "--variant gtao: expected T:key=value"),
        ("gtao:slices", "--variant gtao:slices: expected T:key=value"),
        ("nope:slices=1", "unknown technique `nope`"),
        ("gtao:slices=0", "slices"),
    ] {
        let args = [
            "sequence",
            "--scene",
            "passing",
            "--variant",
            variant,
            "--out",
            o,
        ];
        fails(&args, needle, Some(&out));
    }
    fails(
        &with(&base, &["--recent", "0"]),
        "--recent must be at least 1 frame",
        Some(&out),
    );
    fails(
        &[
            "sequence",
            "--scene",
            "plane",
            "--technique",
            "rsm-gather",
            "--out",
            o,
        ],
        "the scene has no lights",
        Some(&out),
    );
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    fails(
        &[
            "sequence",
            "--scene",
            "passing",
            "--technique",
            "gtao",
            "--out",
            file.to_str().unwrap(),
        ],
        "is a file; give a directory",
        None,
    );
}

/// The same sequence with the techniques, motion vectors and accumulation on the GPU: every
/// row's figures within 1e-4 of the CPU's (measured: at most 6e-6; the truths are the CPU's).
#[test]
fn a_gpu_sequence_has_the_cpus_figures() {
    let dir = common::tmp_dir("cli_sequence_gpu");
    let cpu = run(&dir.join("cpu"), &[]);
    let gpu = run(&dir.join("gpu"), &["--backend", "gpu"]);
    assert_eq!(gpu["backend"], "gpu");
    assert!(gpu["adapter"].is_string());
    for (c, g) in cpu["rows"]
        .as_array()
        .unwrap()
        .iter()
        .zip(gpu["rows"].as_array().unwrap())
    {
        for key in ["rmse", "instability", "flicker"] {
            let (a, b) = (
                c["figures"][key].as_f64().unwrap(),
                g["figures"][key].as_f64().unwrap(),
            );
            assert!((a - b).abs() < 1e-4, "{} {key}: cpu {a} gpu {b}", c["name"]);
        }
    }
}
