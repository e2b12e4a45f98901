//! `ssgi gbuffer`, `ssgi truth` and `ssgi compare`: the files they write, their options, and bad input.

use crate::common::tmp_dir;
use crate::{fails, floor_scene, ok};
use ssgi::reference::image::exr::read_exr;

#[test]
fn gbuffer_truth_compare_round_trip() {
    let dir = tmp_dir("cli_round_trip");
    let scene = floor_scene(&dir);
    let s = scene.to_str().unwrap();
    let g = dir.join("g.exr");
    ok(&["gbuffer", "--scene", s, "--out", g.to_str().unwrap()]);
    let img = read_exr(&g).unwrap();
    for name in [
        "A", "P.X", "P.Y", "P.Z", "Z", "N.X", "Ng.Z", "albedo.R", "primid",
    ] {
        assert!(img.channel(name).is_some(), "G-buffer EXR lacks {name}");
    }
    assert!(dir.join("g.png").is_file(), "preview beside the EXR");

    let (a, b) = (dir.join("a.exr"), dir.join("b.exr"));
    for (out, seed) in [(&a, "1"), (&b, "2")] {
        ok(&[
            "truth",
            "--scene",
            s,
            "--quantity",
            "ao",
            "--spp",
            "64",
            "--seed",
            seed,
            "--radius",
            "0.5",
            "--width",
            "48",
            "--height",
            "32",
            "--out",
            out.to_str().unwrap(),
        ]);
    }
    let truth = read_exr(&a).unwrap();
    assert_eq!((truth.width, truth.height), (48, 32));
    assert!(truth.f32_channel("Y.var").is_some());

    let heat = dir.join("heat.png");
    let json = ok(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--json",
        "--heatmap",
        heat.to_str().unwrap(),
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).expect("compare --json is JSON");
    let rmse = v["rmse"].as_f64().unwrap();
    assert!(
        rmse > 0.0 && rmse < 0.2,
        "two 64-spp estimates differ by noise only: {rmse}"
    );
    assert!(v["psnr"].as_f64().unwrap() > 10.0);
    assert!(v["reference_variance"].as_f64().unwrap() > 0.0);
    assert!(heat.is_file());
    // An image against itself: zero error.
    let same = ok(&[
        "compare",
        a.to_str().unwrap(),
        a.to_str().unwrap(),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&same).unwrap();
    assert_eq!(v["rmse"].as_f64(), Some(0.0));
}

#[test]
fn zero_samples_and_bad_radius() {
    let dir = tmp_dir("cli_samples");
    let scene = floor_scene(&dir);
    let s = scene.to_str().unwrap();
    let out = dir.join("ao.exr");
    let o = out.to_str().unwrap();
    fails(
        &[
            "truth",
            "--scene",
            s,
            "--quantity",
            "ao",
            "--spp",
            "0",
            "--out",
            o,
        ],
        "spp",
        Some(&out),
    );
    fails(
        &[
            "truth",
            "--scene",
            s,
            "--quantity",
            "ao",
            "--spp",
            "99999999",
            "--out",
            o,
        ],
        "spp",
        Some(&out),
    );
    fails(
        &[
            "truth",
            "--scene",
            s,
            "--quantity",
            "ao",
            "--radius",
            "0",
            "--out",
            o,
        ],
        "radius",
        Some(&out),
    );
    fails(
        &[
            "truth",
            "--scene",
            s,
            "--quantity",
            "ao",
            "--radius",
            "-1",
            "--out",
            o,
        ],
        "radius",
        Some(&out),
    );
    fails(
        &[
            "truth",
            "--scene",
            s,
            "--quantity",
            "ao",
            "--radius",
            "nan",
            "--out",
            o,
        ],
        "radius",
        Some(&out),
    );
    fails(
        &["truth", "--scene", s, "--quantity", "radiosity", "--out", o],
        "invalid value",
        Some(&out),
    );
    fails(
        &[
            "truth",
            "--scene",
            s,
            "--quantity",
            "ao",
            "--out",
            dir.join("ao.txt").to_str().unwrap(),
        ],
        ".exr",
        None,
    );
    fails(
        &[
            "truth",
            "--scene",
            s,
            "--quantity",
            "ao",
            "--out",
            dir.join("no/dir/ao.exr").to_str().unwrap(),
        ],
        "does not exist",
        None,
    );
}

#[test]
fn compare_rejects_images_of_different_sizes() {
    let dir = tmp_dir("cli_compare_sizes");
    let scene = floor_scene(&dir);
    let s = scene.to_str().unwrap();
    let (a, b) = (dir.join("a.exr"), dir.join("b.exr"));
    ok(&[
        "truth",
        "--scene",
        s,
        "--quantity",
        "ao",
        "--spp",
        "4",
        "--out",
        a.to_str().unwrap(),
    ]);
    ok(&[
        "truth",
        "--scene",
        s,
        "--quantity",
        "ao",
        "--spp",
        "4",
        "--width",
        "32",
        "--out",
        b.to_str().unwrap(),
    ]);
    let heat = dir.join("h.png");
    fails(
        &[
            "compare",
            a.to_str().unwrap(),
            b.to_str().unwrap(),
            "--heatmap",
            heat.to_str().unwrap(),
        ],
        "sizes differ",
        None,
    );
    assert!(!heat.exists());
    fails(
        &[
            "compare",
            a.to_str().unwrap(),
            dir.join("none.exr").to_str().unwrap(),
        ],
        "no such file",
        None,
    );
    let junk = dir.join("junk.exr");
    std::fs::write(&junk, "not an exr").unwrap();
    fails(
        &["compare", a.to_str().unwrap(), junk.to_str().unwrap()],
        "not a readable EXR",
        None,
    );
}

#[test]
fn gpu_and_cpu_gbuffers_have_the_same_layout_and_pixels() {
    let dir = tmp_dir("cli_gpu");
    let (c, g) = (dir.join("cpu.exr"), dir.join("gpu.exr"));
    ok(&[
        "gbuffer",
        "--scene",
        "cornell-box",
        "--width",
        "96",
        "--height",
        "64",
        "--out",
        c.to_str().unwrap(),
    ]);
    ok(&[
        "gbuffer",
        "--scene",
        "cornell-box",
        "--width",
        "96",
        "--height",
        "64",
        "--backend",
        "gpu",
        "--out",
        g.to_str().unwrap(),
    ]);
    let (cpu, gpu) = (read_exr(&c).unwrap(), read_exr(&g).unwrap());
    let names = |i: &ssgi::reference::image::Image| {
        i.channels
            .iter()
            .map(|c| c.name.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(names(&cpu), names(&gpu));
    assert_eq!(
        cpu.channel("primid"),
        gpu.channel("primid"),
        "same primitive in every pixel"
    );
    assert!(dir.join("gpu.png").is_file());
}

#[test]
fn truth_weight_and_falloff() {
    let dir = tmp_dir("cli_truth_weights");
    let scene = floor_scene(&dir);
    let s = scene.to_str().unwrap();
    let out = dir.join("ao.exr");
    let o = out.to_str().unwrap();
    ok(&[
        "truth",
        "--scene",
        s,
        "--quantity",
        "ao",
        "--spp",
        "8",
        "--radius",
        "0.5",
        "--weight",
        "uniform",
        "--falloff",
        "quadratic",
        "--out",
        o,
    ]);
    assert!(out.is_file());
    std::fs::remove_file(&out).unwrap();
    std::fs::remove_file(out.with_extension("png")).unwrap();
    fails(
        &[
            "truth",
            "--scene",
            s,
            "--quantity",
            "ao",
            "--falloff",
            "quadratic",
            "--out",
            o,
        ],
        "quadratic falloff needs a finite radius",
        Some(&out),
    );
    fails(
        &[
            "truth",
            "--scene",
            s,
            "--quantity",
            "ao",
            "--weight",
            "cos",
            "--out",
            o,
        ],
        "invalid value 'cos'",
        Some(&out),
    );
}

#[test]
fn truth_on_the_gpu_equals_the_truth_on_the_cpu() {
    // As a user checks it: `ssgi truth --backend gpu` against `--backend cpu` through
    // `ssgi compare` (the ray-for-ray bounds are in tests/gpu_truth.rs).
    let dir = tmp_dir("cli_truth_gpu");
    let path = |b: &str| dir.join(format!("ao-{b}.exr"));
    for b in ["cpu", "gpu"] {
        ok(&[
            "truth",
            "--scene",
            "courtyard",
            "--width",
            "48",
            "--height",
            "36",
            "--quantity",
            "ao",
            "--spp",
            "16",
            "--radius",
            "0.5",
            "--backend",
            b,
            "--out",
            path(b).to_str().unwrap(),
        ]);
    }
    let json = ok(&[
        "compare",
        path("cpu").to_str().unwrap(),
        path("gpu").to_str().unwrap(),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["coverage_mismatch"], 0, "{v}");
    // Measured: 0 (no ray decided differently); a bound of one ray in one pixel.
    assert!(v["max_abs"].as_f64().unwrap() <= 1.0 / 16.0, "{v}");
    // The direct light too: the lights alone (exact on both sides), the environment alone
    // and both (the environment by the same samples).
    for (what, flags, bound) in [
        ("lights", &["--lights-only"][..], 1e-5),
        ("environment", &["--environment-only"][..], 1e-4),
        ("both", &[][..], 1e-4),
    ] {
        for b in ["cpu", "gpu"] {
            let out = dir.join(format!("direct-{what}-{b}.exr"));
            let mut args = vec![
                "truth",
                "--scene",
                "cornell-box",
                "--width",
                "48",
                "--height",
                "36",
                "--quantity",
                "direct",
                "--spp",
                "16",
                "--backend",
                b,
                "--out",
                out.to_str().unwrap(),
            ];
            args.extend(flags);
            ok(&args);
        }
        let json = ok(&[
            "compare",
            dir.join(format!("direct-{what}-cpu.exr")).to_str().unwrap(),
            dir.join(format!("direct-{what}-gpu.exr")).to_str().unwrap(),
            "--json",
        ]);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert!(v["max_abs"].as_f64().unwrap() <= bound, "{what}: {v}");
    }
    // The one-bounce light, with and without visibility, on the courtyard (a sun and a sky).
    for q in ["onebounce", "onebounce-novis"] {
        for b in ["cpu", "gpu"] {
            let out = dir.join(format!("{q}-{b}.exr"));
            ok(&[
                "truth",
                "--scene",
                "courtyard",
                "--width",
                "48",
                "--height",
                "36",
                "--quantity",
                q,
                "--spp",
                "16",
                "--backend",
                b,
                "--out",
                out.to_str().unwrap(),
            ]);
        }
        let json = ok(&[
            "compare",
            dir.join(format!("{q}-cpu.exr")).to_str().unwrap(),
            dir.join(format!("{q}-gpu.exr")).to_str().unwrap(),
            "--json",
        ]);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(v["coverage_mismatch"], 0, "{q}: {v}");
        // Measured: max |Δ| 1e-5 or less (f32 sums); one sample of 16 decided differently
        // would move its pixel by a sixteenth of a bounce's radiance.
        assert!(v["max_abs"].as_f64().unwrap() <= 1e-4, "{q}: {v}");
        // A picture, not two black images.
        assert!(v["reference_variance"].as_f64().unwrap() > 0.0, "{q}: {v}");
    }
}

#[test]
fn truth_direct_and_one_bounce() {
    let dir = tmp_dir("cli_truth_light");
    let out = dir.join("l.exr");
    for q in ["direct", "onebounce", "onebounce-novis"] {
        ok(&[
            "truth",
            "--scene",
            "cornell-box",
            "--quantity",
            q,
            "--spp",
            "4",
            "--width",
            "32",
            "--height",
            "32",
            "--out",
            out.to_str().unwrap(),
        ]);
        let img = read_exr(&out).unwrap();
        for c in ["A", "R", "G", "B", "R.var", "G.var", "B.var"] {
            assert!(img.f32_channel(c).is_some(), "{q} lacks {c}");
        }
        let r = img.f32_channel("R").unwrap();
        assert!(r.iter().any(|&v| v > 0.0), "{q}: all black");
    }
}

#[test]
fn lights_only_bounce_is_the_scene_without_its_environment() {
    let dir = tmp_dir("cli_lights_only");
    let run = |scene: &str, extra: &[&str], name: &str| -> Vec<f32> {
        let out = dir.join(name);
        let mut args = vec![
            "truth",
            "--scene",
            scene,
            "--width",
            "16",
            "--height",
            "16",
            "--quantity",
            "onebounce-novis",
            "--spp",
            "4",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        ok(&args);
        read_exr(&out).unwrap().f32_channel("R").unwrap().to_vec()
    };
    let lit = run("cornell-box", &[], "sky.exr");
    let lights = run("cornell-box", &["--lights-only"], "lights.exr");
    let dark = run("cornell-box-dark", &[], "dark.exr");
    assert_eq!(lights, dark);
    // The sky's bounce is really left out.
    assert!(lights.iter().sum::<f32>() < lit.iter().sum::<f32>());
    fails(
        &[
            "truth",
            "--scene",
            "cornell-box",
            "--quantity",
            "onebounce",
            "--environment-only",
            "--out",
            dir.join("x.exr").to_str().unwrap(),
        ],
        "--environment-only applies to --quantity direct only",
        Some(&dir.join("x.exr")),
    );
}

/// `--visibility`: the screen-space AO truths on the command line (the open plane is open for
/// every kind of slab), and the cases they do not cover refused.
#[test]
fn screen_space_truths_on_the_command_line() {
    let dir = tmp_dir("cli_truth_screen");
    for visibility in ["screen", "screen-thick=0.1", "two-layer"] {
        let out = dir.join(format!("{visibility}.exr"));
        ok(&[
            "truth",
            "--scene",
            "plane",
            "--width",
            "32",
            "--height",
            "32",
            "--quantity",
            "ao",
            "--radius",
            "0.5",
            "--spp",
            "16",
            "--visibility",
            visibility,
            "--out",
            out.to_str().unwrap(),
        ]);
        let img = read_exr(&out).unwrap();
        let (y, a) = (img.f32_channel("Y").unwrap(), img.f32_channel("A").unwrap());
        assert!(a.iter().any(|&c| c > 0.0));
        for (v, c) in y.iter().zip(a) {
            assert!(*c == 0.0 || *v == 1.0, "{visibility}: {v}");
        }
        assert!(img.f32_channel("Y.var").is_some());
    }
    let out = dir.join("bad.exr");
    let o = out.to_str().unwrap();
    let base = ["truth", "--scene", "plane", "--out", o];
    let with = |extra: &[&'static str]| [&base[..], extra].concat();
    fails(
        &with(&["--quantity", "ao", "--visibility", "screen-thick=-1"]),
        "expected physical, screen",
        Some(&out),
    );
    fails(
        &with(&["--quantity", "ao", "--visibility", "sideways"]),
        "expected physical, screen",
        Some(&out),
    );
    fails(
        &with(&["--quantity", "direct", "--visibility", "screen"]),
        "the screen-space truths are AO's on the CPU so far",
        Some(&out),
    );
    fails(
        &with(&[
            "--quantity",
            "ao",
            "--visibility",
            "screen",
            "--backend",
            "gpu",
        ]),
        "the screen-space truths are AO's on the CPU so far",
        Some(&out),
    );
}
