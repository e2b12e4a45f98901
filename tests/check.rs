//! `ssgi check` as a user runs it: the documented example shader, copied out of
//! docs/pass-interface-v1.md, is within its tolerance of the truth; the example shaders of
//! examples/shaders/ are judged right and wrong as they are; an image from elsewhere is
//! measured; bad shaders get errors naming their file and line, and broken outputs are counted.

mod common;

use ssgi::gpu::interface::OutputKind;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::tmp_dir;

fn ssgi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args(args)
        .output()
        .expect("run ssgi")
}

/// `ssgi check --json` on `shader` over `scenes` (96², AO within 0.5 m, 128 rays per pixel);
/// the per-scene figures, or the stderr of a failure.
fn check(shader: &Path, scenes: &[&str], extra: &[&str]) -> Result<serde_json::Value, String> {
    check_quantity(shader, scenes, "ao", extra)
}

/// The same for another quantity (`direct`, `onebounce`; `--radius 0.5` stays, AO's alone).
fn check_quantity(
    shader: &Path,
    scenes: &[&str],
    quantity: &str,
    extra: &[&str],
) -> Result<serde_json::Value, String> {
    let mut args = vec![
        "check",
        "--shader",
        shader.to_str().unwrap(),
        "--quantity",
        quantity,
        "--radius",
        "0.5",
        "--spp",
        "128",
        "--width",
        "96",
        "--height",
        "96",
        "--json",
    ];
    for s in scenes {
        args.extend(["--scene", s]);
    }
    // One view of each scene unless the test asks for more (the default of two is tested on
    // its own: `the_default_views_catch_a_world_space_normal`).
    if !extra.contains(&"--views") {
        args.extend(["--views", "1"]);
    }
    args.extend(extra);
    let o = ssgi(&args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    if o.status.success() {
        Ok(serde_json::from_slice(&o.stdout).expect("JSON on stdout"))
    } else {
        Err(err)
    }
}

fn figure(v: &serde_json::Value, scene: usize, key: &str) -> f64 {
    v["scenes"][scene][key].as_f64().unwrap()
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/shaders")
}

/// The ```wgsl and ```toml blocks of the interface's docs, written as my_ao.wgsl and my_ao.toml.
fn documented_example(dir: &Path) -> PathBuf {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/pass-interface-v1.md"),
    )
    .unwrap();
    let block = |lang: &str| {
        let start = doc.find(&format!("```{lang}\n")).unwrap() + lang.len() + 4;
        doc[start..start + doc[start..].find("```").unwrap()].to_string()
    };
    std::fs::write(dir.join("my_ao.wgsl"), block("wgsl")).unwrap();
    std::fs::write(dir.join("my_ao.toml"), block("toml")).unwrap();
    dir.join("my_ao.wgsl")
}

#[test]
fn the_documented_example_is_within_its_tolerance() {
    let dir = tmp_dir("check_doc_example");
    let shader = documented_example(&dir);
    let out = dir.join("out");
    let v = check(
        &shader,
        &["plane", "corner"],
        &["--max-rmse", "0.08", "--out", out.to_str().unwrap()],
    )
    .unwrap();
    assert_eq!(v["interface_version"], 2);
    // Measured (lavapipe and llvmpipe): plane exactly 1 everywhere (RMSE 0), corner RMSE 0.055
    // with the truth's noise removed, bias +0.010 (screen space misses nothing here but
    // samples the corner's walls coarsely with 16 directions).
    assert!(figure(&v, 0, "rmse") < 1e-6, "{v}");
    let corner = figure(&v, 1, "rmse_noise_removed");
    assert!(corner > 0.01 && corner < 0.08, "{v}");
    for f in [
        "plane-tested.exr",
        "plane-truth.png",
        "corner-error.png",
        "check.json",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // Its parameter block is the TOML's, and --set reaches it.
    // typed as declared: `directions` is a u32, so an integer in the JSON.
    assert_eq!(v["params"]["directions"], 16, "{v}");
    let fewer = check(&shader, &["corner"], &["--set", "directions=4"]).unwrap();
    assert_eq!(fewer["params"]["directions"], 4);
    assert!(
        figure(&fewer, 0, "rmse") > figure(&v, 1, "rmse"),
        "fewer directions, more noise"
    );
}

#[test]
fn example_shaders_are_judged_right_and_wrong() {
    let good = examples().join("marched_ao.wgsl");
    let v = check(&good, &["plane", "corner"], &["--max-rmse", "0.06"]).unwrap();
    // Measured: plane 0, corner 0.042 (noise removed).
    assert!(
        figure(&v, 0, "rmse") < 1e-6 && figure(&v, 1, "rmse_noise_removed") < 0.06,
        "{v}"
    );
    // The y-flipped projection reads the mirrored rows: measured RMSE 0.23 on the plane and
    // 0.37 in the corner, bias −0.08 and −0.25. The gate at 0.1 names both scenes.
    let flipped = examples().join("marched_ao_yflip.wgsl");
    let e = check(&flipped, &["plane", "corner"], &["--max-rmse", "0.1"]).unwrap_err();
    assert!(
        e.contains("--max-rmse 0.1 exceeded: plane (the scene's camera): RMSE−σ (the RMSE with the truth's noise removed) 0.2")
            && e.contains("corner (the scene's camera): RMSE−σ (the RMSE with the truth's noise removed) 0.3"),
        "{e}"
    );
}

#[test]
fn an_image_from_elsewhere_is_measured() {
    let dir = tmp_dir("check_image");
    let img = dir.join("gtao.exr");
    let o = ssgi(&[
        "render",
        "--scene",
        "corner",
        "--width",
        "64",
        "--height",
        "64",
        "--technique",
        "gtao",
        "--out",
        img.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let base = [
        "check",
        "--image",
        img.to_str().unwrap(),
        "--scene",
        "corner",
        "--quantity",
    ];
    let o = ssgi(
        &[
            &base[..],
            &["ao", "--radius", "0.5", "--spp", "64", "--width", "64"],
        ]
        .concat(),
    );
    assert!(
        !o.status.success(),
        "a height left at the scene's 256 must be refused"
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("the image is 64×64, the scene renders 64×256"),
        "{err}"
    );
    let o = ssgi(
        &[
            &base[..],
            &[
                "ao", "--radius", "0.5", "--spp", "64", "--width", "64", "--height", "64", "--json",
            ],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // GTAO against its own definition's truth (cosine, no falloff): measured 0.026.
    assert!(figure(&v, 0, "rmse_noise_removed") < 0.05, "{v}");
    assert!(v["scenes"][0]["gpu_ms"].is_null());
    // A light quantity wants R, G, B.
    let o = ssgi(&[&base[..], &["direct", "--width", "64", "--height", "64"]].concat());
    assert!(String::from_utf8_lossy(&o.stderr).contains("needs `R`, `G` and `B` channels"));
    // The view an engine needs, beside the G-buffer.
    let g = dir.join("view.exr");
    let o = ssgi(&["gbuffer", "--scene", "corner", "--out", g.to_str().unwrap()]);
    assert!(o.status.success());
    let cam: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("view.camera.json")).unwrap())
            .unwrap();
    assert_eq!(cam["width"], 256);
    assert_eq!(cam["view"].as_array().unwrap().len(), 16);
    assert!(
        cam["conventions"]
            .as_str()
            .unwrap()
            .contains("NDC z in [0, 1]")
    );
}

/// `img` with its `Y` channel changed by `f(pixel, value)`, written to `dir/name.exr`.
fn edited_image(img: &Path, dir: &Path, name: &str, f: impl Fn(usize, f32) -> f32) -> PathBuf {
    use ssgi::reference::image::Samples;
    use ssgi::reference::image::exr::{read_exr, write_exr};
    let mut image = read_exr(img).unwrap();
    for c in &mut image.channels {
        if c.name == "Y"
            && let Samples::F32(v) = &mut c.samples
        {
            for (k, x) in v.iter_mut().enumerate() {
                *x = f(k, *x);
            }
        }
    }
    let path = dir.join(format!("{name}.exr"));
    write_exr(&path, &image).unwrap();
    path
}

/// NaN in 100 covered pixels of an image: `check` counts them (NaN/inf 100, compared as 0),
/// no figure is NaN or hides one, and `--max-rmse` fails naming them; `compare` counts them,
/// leaves them out of its figures and prints a finite PSNR.
#[test]
fn nan_in_an_image_is_counted_and_fails_the_gate() {
    let dir = tmp_dir("check_image_nan");
    let img = dir.join("gtao.exr");
    let size = ["--width", "64", "--height", "64"];
    let o = ssgi(
        &[
            &[
                "render",
                "--scene",
                "corner",
                "--technique",
                "gtao",
                "--out",
                img.to_str().unwrap(),
            ][..],
            &size,
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let nan = edited_image(&img, &dir, "nan", |k, v| {
        if (1000..1100).contains(&k) {
            f32::NAN
        } else {
            v
        }
    });
    let run = |extra: &[&str]| {
        ssgi(
            &[
                &[
                    "check",
                    "--image",
                    nan.to_str().unwrap(),
                    "--scene",
                    "corner",
                    "--quantity",
                    "ao",
                    "--radius",
                    "0.5",
                    "--spp",
                    "64",
                ][..],
                &size,
                extra,
            ]
            .concat(),
        )
    };
    let o = run(&["--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["scenes"][0]["non_finite"], 100, "{v}");
    for key in ["rmse", "rmse_noise_removed", "bias", "ssim", "flip"] {
        assert!(figure(&v, 0, key).is_finite(), "{key}: {v}");
    }
    // The 100 pixels compared as 0 raise the error well above the image's own.
    assert!(figure(&v, 0, "rmse") > 0.1, "{v}");
    let o = run(&["--max-rmse", "0.5"]);
    assert!(!o.status.success(), "NaN passed the gate");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("covered pixels 100 NaN or ±∞"), "{err}");
    // compare: counted and left out, the figures those of the other pixels.
    let o = ssgi(&[
        "compare",
        img.to_str().unwrap(),
        nan.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(c["non_finite"], 100, "{c}");
    assert_eq!(c["rmse"], 0.0, "{c}");
    assert_eq!(
        c["psnr"],
        serde_json::Value::Null,
        "an infinite PSNR is JSON null: {c}"
    );
    let o = ssgi(&["compare", img.to_str().unwrap(), nan.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("non-finite 100 pixels"), "{out}");
}

/// An engine's image as users get it wrong: turned upside down, AO scaled by 100, half of it
/// left out by its own coverage channel. The first and last disagree with the scene's
/// G-buffer and are refused, saying how (and measured when told to); the scaled one is
/// measured with its out-of-range pixels named, and fails a gate. Columns that do not apply
/// to an image are empty, and a missing channel lists those there are.
#[test]
fn an_image_that_is_not_the_scenes_view_is_refused_or_named() {
    use ssgi::reference::image::Samples;
    use ssgi::reference::image::exr::{read_exr, write_exr};
    let dir = tmp_dir("check_image_faults");
    let img = dir.join("gtao.exr");
    let size = ["--width", "64", "--height", "64"];
    let scene = ["--scene", "courtyard"];
    let o = ssgi(
        &[
            &[
                "render",
                "--technique",
                "gtao",
                "--out",
                img.to_str().unwrap(),
            ][..],
            &scene,
            &size,
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let original = read_exr(&img).unwrap();
    let edited = |name: &str, f: &dyn Fn(&str, &[f32]) -> Vec<f32>| {
        let mut image = original.clone();
        for c in &mut image.channels {
            if let Samples::F32(v) = &mut c.samples {
                *v = f(&c.name, v);
            }
        }
        let path = dir.join(format!("{name}.exr"));
        write_exr(&path, &image).unwrap();
        path
    };
    let flip = |_: &str, v: &[f32]| -> Vec<f32> { v.chunks(64).rev().flatten().copied().collect() };
    let upside_down = edited("upside-down", &flip);
    let scaled = edited("scaled", &|c, v| {
        if c == "Y" {
            v.iter().map(|x| x * 100.0).collect()
        } else {
            v.to_vec()
        }
    });
    let half = edited("half", &|c, v| {
        if c == "A" {
            v.iter()
                .enumerate()
                .map(|(k, &a)| if k % 64 < 32 { 0.0 } else { a })
                .collect()
        } else {
            v.to_vec()
        }
    });
    let run = |path: &Path, extra: &[&str]| {
        ssgi(
            &[
                &[
                    "check",
                    "--image",
                    path.to_str().unwrap(),
                    "--quantity",
                    "ao",
                    "--radius",
                    "0.5",
                    "--spp",
                    "64",
                    "--json",
                ][..],
                &scene,
                &size,
                extra,
            ]
            .concat(),
        )
    };
    for (path, what) in [(&upside_down, "upside down"), (&half, "half covered")] {
        let o = run(path, &[]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{what}: accepted");
        assert!(
            err.contains("its coverage disagrees with the scene's G-buffer")
                && err.contains("--max-coverage-mismatch"),
            "{what}: {err}"
        );
        // Told to, it is measured, the disagreement in the JSON.
        let o = run(path, &["--max-coverage-mismatch", "1"]);
        assert!(
            o.status.success(),
            "{what}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let c = &v["scenes"][0]["coverage"];
        assert!(c["mismatch"].as_f64().unwrap() > 0.005, "{what}: {c}");
        if what == "half covered" {
            assert_eq!(c["only_in_image"], 0, "{c}");
            assert!(c["only_in_scene"].as_u64().unwrap() > 1000, "{c}");
        }
    }
    // The original agrees; what does not apply to an image is null.
    let o = run(&img, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let s = &v["scenes"][0];
    assert_eq!(s["coverage"]["mismatch"], 0.0, "{s}");
    for key in ["unwritten", "written_uncovered", "gpu_ms"] {
        assert!(s[key].is_null(), "{key}: {s}");
    }
    assert_eq!(v["tested"]["kind"], "image");
    assert_eq!(s["out_of_range"], 0, "{s}");
    let table = ssgi(
        &[
            &[
                "check",
                "--image",
                img.to_str().unwrap(),
                "--quantity",
                "ao",
                "--radius",
                "0.5",
                "--spp",
                "64",
            ][..],
            &scene,
            &size,
        ]
        .concat(),
    );
    let out = String::from_utf8_lossy(&table.stdout);
    assert!(
        out.contains("(an image)") && !out.contains("pass interface"),
        "{out}"
    );
    // Scaled by 100: measured, its out-of-range pixels named, and the gate fails on them.
    let o = run(&scaled, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let s = &v["scenes"][0];
    assert!(s["out_of_range"].as_u64().unwrap() > 1000, "{s}");
    assert_eq!(s["out_of_range_at"].as_array().unwrap().len(), 8, "{s}");
    let o = run(&scaled, &["--max-rmse", "10"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("out of range"));
    // A missing channel lists those there are.
    let o = ssgi(
        &[
            &[
                "check",
                "--image",
                img.to_str().unwrap(),
                "--quantity",
                "direct",
                "--spp",
                "16",
            ][..],
            &scene,
            &size,
        ]
        .concat(),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("needs `R`, `G` and `B` channels; it has A, Y"),
        "{err}"
    );
    // Without --radius the truth is at R = ∞, and a note says so.
    let o = ssgi(
        &[
            &[
                "check",
                "--image",
                img.to_str().unwrap(),
                "--quantity",
                "ao",
                "--spp",
                "16",
            ][..],
            &scene,
            &size,
        ]
        .concat(),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("note: no --radius: the truth is at R = ∞"),
        "{err}"
    );
}

/// Write `name.wgsl` with `body` into `dir`.
fn shader(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(format!("{name}.wgsl"));
    std::fs::write(&p, body).unwrap();
    p
}

const HEAD: &str =
    "@compute @workgroup_size(8, 8)\nfn main(@builtin(global_invocation_id) id: vec3<u32>) {\n";

#[test]
fn bad_shaders_get_errors_naming_their_line() {
    let dir = tmp_dir("check_bad");
    let fails = |name: &str, body: &str, needle: &str| {
        let p = shader(&dir, name, body);
        let e = check(&p, &["plane"], &[]).unwrap_err();
        let at = p.display().to_string();
        assert!(
            e.contains(&at) && e.contains(needle),
            "{name}: expected `{needle}` in: {e}"
        );
    };
    // A syntax error and a type error, at the user's own line and column (not the prelude's).
    fails(
        "syntax",
        &format!("{HEAD}    let x = ;\n}}\n"),
        "syntax.wgsl:3:13: ",
    );
    fails(
        "types",
        &format!("{HEAD}    let x: u32 = 1.5;\n    output[0] = 1.0;\n}}\n"),
        "types.wgsl:3:9: the type of `x` is expected to be `u32`",
    );
    fails(
        "binding",
        &format!("@group(0) @binding(7) var<uniform> mine: vec4<f32>;\n{HEAD}}}\n"),
        "binding.wgsl:1:1: declares a binding; the interface binds everything itself",
    );
    fails("no_main", "fn helper() {}\n", "no entry point `main`");
    // An AO shader writing a colour: the wrong format for `output`, at the user's line.
    fails(
        "format",
        &format!("{HEAD}    output[output_index(id.xy)] = vec4<f32>(1.0);\n}}\n"),
        "note: `output` holds one `f32` per pixel for this quantity",
    );
    fails(
        "workgroup",
        "@compute @workgroup_size(16, 16)\nfn main(@builtin(global_invocation_id) id: vec3<u32>) {\n    output[0] = 1.0;\n}\n",
        "must be `@compute @workgroup_size(8, 8)`",
    );
    fails(
        "no_output",
        &format!("{HEAD}    let x = 1.0;\n}}\n"),
        "never writes `output`",
    );
    // A parameter the block does not have, and a missing file.
    let ok = shader(
        &dir,
        "fine",
        &format!("{HEAD}    output[output_index(id.xy)] = 1.0;\n}}\n"),
    );
    let e = check(&ok, &["plane"], &["--set", "radius=1"]).unwrap_err();
    assert!(
        e.contains("params.radius: not in the shader's parameter block"),
        "{e}"
    );
    for bad in ["-1", "nan"] {
        let e = check(&ok, &["plane"], &["--max-rmse", bad]).unwrap_err();
        assert!(e.contains("must be a non-negative number"), "{e}");
    }
    let e = check(&ok, &["plane"], &["--timeout", "0"]).unwrap_err();
    assert!(
        e.contains("--timeout 0: must be a positive number of seconds"),
        "{e}"
    );
    let e = check(&dir.join("absent.wgsl"), &["plane"], &[]).unwrap_err();
    assert!(e.contains("absent.wgsl"), "{e}");
    // `params.x` with no TOML beside the shader: naga's "invalid field accessor", and which
    // file was looked for; with a TOML that lacks the member, the members it declares.
    let reads_x = format!("{HEAD}    output[output_index(id.xy)] = params.x;\n}}\n");
    fails(
        "no_toml",
        &reads_x,
        "note: `params` holds no member from no file: ",
    );
    let e = check(&shader(&dir, "no_toml", &reads_x), &["plane"], &[]).unwrap_err();
    assert!(e.contains("no_toml.toml was looked for"), "{e}");
    let lacking = shader(&dir, "lacking", &reads_x);
    std::fs::write(
        lacking.with_extension("toml"),
        "[params]\nradius = { type = \"f32\", default = 0.5 }\nsamples = { type = \"u32\", default = 8 }\n",
    )
    .unwrap();
    let e = check(&lacking, &["plane"], &[]).unwrap_err();
    assert!(
        e.contains("`params` holds the members radius (f32), samples (u32) from")
            && e.contains("lacking.toml"),
        "{e}"
    );
    // A validation error carries its cause, down to the operand types.
    fails(
        "mixed",
        &format!(
            "{HEAD}    let a = 1.0;\n    let b = 2u;\n    output[output_index(id.xy)] = a / b;\n}}\n"
        ),
        "mixed.wgsl:5:",
    );
    let e = check(
        &shader(
            &dir,
            "mixed",
            &format!(
                "{HEAD}    let a = 1.0;\n    let b = 2u;\n    output[output_index(id.xy)] = a / b;\n}}\n"
            ),
        ),
        &["plane"],
        &[],
    )
    .unwrap_err();
    assert!(
        e.contains("Operation Divide can't work with [1] (of type f32) and [2] (of type u32)"),
        "{e}"
    );
    // TOML errors name their line and never print Rust's `Some("uint")`.
    let typed = shader(&dir, "typed", &reads_x);
    std::fs::write(
        typed.with_extension("toml"),
        "# my parameters\n[params]\nradius = { type = \"f32\", default = 0.5 }\nx = { type = \"uint\", default = 1 }\n",
    )
    .unwrap();
    let e = check(&typed, &["plane"], &[]).unwrap_err();
    assert!(
        e.contains(
            "typed.toml: line 4: params.x: type must be \"f32\", \"u32\" or \"i32\", got \"uint\""
        ) && !e.contains("Some("),
        "{e}"
    );
    std::fs::write(
        typed.with_extension("toml"),
        "[params]\nx = { type = \"f32\", default = }\n",
    )
    .unwrap();
    let e = check(&typed, &["plane"], &[]).unwrap_err();
    assert!(e.contains("line 2"), "{e}");
}

#[test]
fn broken_outputs_are_counted_and_fail_the_gate() {
    let dir = tmp_dir("check_broken");
    // NaN everywhere: every covered pixel counted; the gate fails on it.
    let nan = shader(
        &dir,
        "nan",
        &format!(
            "{HEAD}    let zero = f32(id.x) * 0.0;\n    output[output_index(id.xy)] = zero / zero;\n}}\n"
        ),
    );
    let v = check(&nan, &["plane"], &[]).unwrap();
    assert_eq!(figure(&v, 0, "non_finite"), 96.0 * 96.0, "{v}");
    let e = check(&nan, &["plane"], &["--max-rmse", "1"]).unwrap_err();
    assert!(e.contains("covered pixels 9216 NaN or ±∞"), "{e}");
    // The left half only: the right half's covered pixels are unwritten.
    let half = shader(
        &dir,
        "half",
        &format!(
            "{HEAD}    if id.x < 48u && id.y < 96u {{\n        output[output_index(id.xy)] = 1.0;\n    }}\n}}\n"
        ),
    );
    let v = check(&half, &["plane"], &[]).unwrap();
    assert_eq!(figure(&v, 0, "unwritten"), 48.0 * 96.0, "{v}");
    // The first few, to point --probe at: the right half of the top row.
    let at: Vec<(u64, u64)> = v["scenes"][0]["unwritten_at"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_u64().unwrap(), p[1].as_u64().unwrap()))
        .collect();
    assert_eq!(at, (48..56).map(|x| (x, 0)).collect::<Vec<_>>(), "{v}");
    let e = check(&half, &["plane"], &["--max-rmse", "1"]).unwrap_err();
    assert!(e.contains("covered pixels 4608 unwritten"), "{e}");
    // Writing where no surface is seen is counted (and ignored): the slab shows some sky.
    let all = shader(
        &dir,
        "all",
        &format!(
            "{HEAD}    if id.x < 96u && id.y < 96u {{\n        output[output_index(id.xy)] = 1.0;\n    }}\n}}\n"
        ),
    );
    let v = check(&all, &["slab"], &[]).unwrap();
    assert!(figure(&v, 0, "written_uncovered") > 0.0, "{v}");
    assert_eq!(figure(&v, 0, "unwritten"), 0.0);
}

/// A built-in pass written against the interface, composed from its file on disk as a user's
/// shader, against the technique's own GPU pass on the same (the reference's) G-buffer: the
/// covered pixels whose bits differ, and the unwritten or non-finite ones.
fn builtin_as_user(
    name: &str,
    params: ssgi::gpu::interface::ParamBlock,
    own: impl Fn(
        &ssgi::gpu::GpuContext,
        &ssgi::gpu::gpu_gbuffer::GpuGBuffer,
        &ssgi::reference::camera::CameraMatrices,
    ) -> Vec<f32>,
) -> (usize, usize) {
    let own_values = |ctx: &_, front: &_, _: Option<&_>, cam: &_, _: &_| {
        own(ctx, front, cam).into_iter().map(|v| [v; 3]).collect()
    };
    let file = format!("gpu/shaders/ao/{name}.wgsl");
    builtin_pass_as_user(
        &file,
        "corner",
        params,
        false,
        OutputKind::Scalar,
        own_values,
    )
}

/// The same for any built-in interface pass (`file` relative to the repository) on `scene` at
/// 96²: with `layers`, the CPU's depth-peeled back layer is the pass's as the shader's, and
/// the scene's environment is given to both. Values compared as RGB (AO: three times its value).
fn builtin_pass_as_user(
    file: &str,
    scene: &str,
    params: ssgi::gpu::interface::ParamBlock,
    layers: bool,
    output: OutputKind,
    own: impl Fn(
        &ssgi::gpu::GpuContext,
        &ssgi::gpu::gpu_gbuffer::GpuGBuffer,
        Option<&ssgi::gpu::gpu_gbuffer::GpuGBuffer>,
        &ssgi::reference::camera::CameraMatrices,
        &ssgi::reference::scene::Environment,
    ) -> Vec<[f32; 3]>,
) -> (usize, usize) {
    use ssgi::gpu::GpuContext;
    use ssgi::gpu::gpu_gbuffer::GpuGBuffer;
    use ssgi::gpu::interface::{Inputs, InterfacePass, UserShader};
    use ssgi::reference::gbuffer::GBuffer;

    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let scene = common::shipped(scene, 96, 96);
    let cam = scene.matrices().unwrap();
    // The shader is given the back layer whether or not it reads it (SSDO's binding is static,
    // its use dynamic: params.layers), the pass only with `layers`.
    let (g, back) = GBuffer::rasterize_layers(&scene.mesh, &cam);
    let back = Some(back);
    let ctx = GpuContext::new().unwrap_or_else(|e| panic!("needs an adapter: {e}"));
    let user = InterfacePass::new(
        &ctx,
        UserShader {
            path: path.display().to_string(),
            source: std::fs::read_to_string(&path).unwrap(),
            params,
            output,
        },
    )
    .unwrap();
    let inputs = Inputs {
        environment: Some(&scene.environment),
        back: back.as_ref(),
        ..Inputs::new(&g, &cam)
    };
    let as_user = user.run(&ctx, &inputs).unwrap();
    let back_gb = back
        .as_ref()
        .filter(|_| layers)
        .map(|b| GpuGBuffer::upload(&ctx, b));
    let own = own(
        &ctx,
        &GpuGBuffer::upload(&ctx, &g),
        back_gb.as_ref(),
        &cam,
        &scene.environment,
    );
    let bits = |v: [f32; 3]| v.map(f32::to_bits);
    let differ = (0..g.len())
        .filter(|&k| g.covered(k) && bits(as_user.values[k]) != bits(own[k]))
        .count();
    (differ, as_user.unwritten + as_user.non_finite)
}

#[test]
fn the_builtin_ssao_runs_as_a_users_shader() {
    use ssgi::gpu::ao::ssao::{SsaoPass, params};
    use ssgi::gpu::compute::Run;
    use ssgi::reference::ao::ssao::SsaoSettings;

    // Both variants: the sphere kernel and the hemisphere, the patterns asked for by name in
    // ssao.toml and computed by the reference for the user's shader as for the pass.
    for hemisphere in [false, true] {
        let s = SsaoSettings {
            hemisphere,
            ..Default::default()
        };
        let (differ, broken) = builtin_as_user("ssao", params(&s), |ctx, gb, cam| {
            SsaoPass::new(ctx)
                .unwrap()
                .run(ctx, gb, cam, &s, Run::RAW)
                .unwrap()
                .image
                .value
        });
        assert_eq!(
            (differ, broken),
            (0, 0),
            "hemisphere {hemisphere}: the same bits"
        );
    }
    // Against SSAO's CPU reference: measured bit-identical (max 0), the level-1 SSAO parity.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("gpu/shaders/ao/ssao.wgsl");
    for (set, technique) in [
        ("hemisphere=0", "ssao"),
        ("hemisphere=1", "ssao-hemisphere"),
    ] {
        let v = check(&path, &["corner"], &["--like", technique, "--set", set]).unwrap();
        let like = &v["scenes"][0]["like"];
        assert_eq!(
            like["max_abs"].as_f64().unwrap(),
            0.0,
            "{technique}: {like}"
        );
    }
    // Checked against the other variant's reference, the difference shows.
    let v = check(
        &path,
        &["corner"],
        &["--like", "ssao-hemisphere", "--set", "hemisphere=0"],
    );
    let like = &v.unwrap()["scenes"][0]["like"];
    assert!(
        like["settings"]
            .as_str()
            .unwrap()
            .contains("hemisphere = false"),
        "the reference follows the shader's parameters: {like}"
    );
}

#[test]
fn the_builtin_hbao_runs_as_a_users_shader() {
    use ssgi::gpu::ao::hbao::{HbaoPass, params};
    use ssgi::gpu::compute::Run;
    use ssgi::reference::ao::hbao::HbaoSettings;

    let s = HbaoSettings::default();
    let (differ, broken) = builtin_as_user("hbao", params(&s), |ctx, gb, cam| {
        HbaoPass::new(ctx)
            .unwrap()
            .run(ctx, gb, cam, &s, Run::RAW)
            .unwrap()
            .image
            .value
    });
    assert_eq!(
        (differ, broken),
        (0, 0),
        "the same source on the same G-buffer, the same bits"
    );
    // Against HBAO's CPU reference at the shader's settings (attenuation 1 → true): measured
    // max 0 on lavapipe (corner, 96²; the level-1 HBAO parity allows 6e-7); bound 1e-5. The
    // angle-bias mutation below measures 4.7e-2.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("gpu/shaders/ao/hbao.wgsl");
    let v = check(&path, &["corner"], &["--like", "hbao"]).unwrap();
    let like = &v["scenes"][0]["like"];
    assert!(
        like["settings"]
            .as_str()
            .unwrap()
            .contains("attenuation = true"),
        "{like}"
    );
    assert!(like["max_abs"].as_f64().unwrap() < 1e-5, "{like}");
    let v = check(
        &path,
        &["corner"],
        &["--like", "hbao", "--set", "attenuation=0"],
    )
    .unwrap();
    let like = &v["scenes"][0]["like"];
    assert!(
        like["settings"]
            .as_str()
            .unwrap()
            .contains("attenuation = false"),
        "{like}"
    );
    assert!(
        like["max_abs"].as_f64().unwrap() < 1e-5,
        "the reference follows: {like}"
    );
    // A shader whose angle bias is half again as large is caught.
    let dir = tmp_dir("check_hbao_mutation");
    let source = std::fs::read_to_string(&path).unwrap();
    let mutated = source.replace("sin(params.angle_bias)", "sin(params.angle_bias * 1.5)");
    assert_ne!(mutated, source);
    std::fs::write(dir.join("hbao.wgsl"), mutated).unwrap();
    std::fs::copy(path.with_extension("toml"), dir.join("hbao.toml")).unwrap();
    let v = check(&dir.join("hbao.wgsl"), &["corner"], &["--like", "hbao"]).unwrap();
    let off = &v["scenes"][0]["like"];
    assert!(
        off["max_abs"].as_f64().unwrap() > 1e-2,
        "a larger angle bias must be caught: {off}"
    );
}

#[test]
fn the_builtin_gtao_runs_as_a_users_shader() {
    use ssgi::gpu::ao::gtao::{GtaoPass, params};
    use ssgi::gpu::compute::Run;
    use ssgi::reference::ao::gtao::GtaoSettings;

    // The file on disk, composed as a user's shader (its gtao.toml read as theirs), gives the
    // same bits as the technique's own GPU pass on the same (the reference's) G-buffer.
    let s = GtaoSettings::default();
    let (differ, broken) = builtin_as_user("gtao", params(&s), |ctx, gb, cam| {
        GtaoPass::new(ctx)
            .unwrap()
            .run(ctx, gb, cam, &s, Run::RAW)
            .unwrap()
            .image
            .value
    });
    assert_eq!(
        (differ, broken),
        (0, 0),
        "the same source on the same G-buffer, the same bits"
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("gpu/shaders/ao/gtao.wgsl");

    // Through the command, against GTAO's CPU reference at the same settings: measured max
    // 2.6e-4, mean 2.2e-5 (the level-1 GTAO parity of tests/gpu_ao.rs: WGSL's acos/asin);
    // bound 1e-3 as there. A shader whose slices are rotated by a quarter step is caught.
    let like = |extra: &[&str]| {
        let v = check(&path, &["corner"], &[&["--like", "gtao"], extra].concat()).unwrap();
        v["scenes"][0]["like"].clone()
    };
    let same = like(&[]);
    assert_eq!(same["technique"], "gtao");
    assert!(
        same["settings"]
            .as_str()
            .unwrap()
            .contains("slices = 2, steps = 8, blur = false")
    );
    assert!(same["max_abs"].as_f64().unwrap() < 1e-3, "{same}");
    let e = ssgi(&[
        "check",
        "--shader",
        path.to_str().unwrap(),
        "--scene",
        "corner",
        "--quantity",
        "ao",
        "--like",
        "gtoa",
    ]);
    assert!(String::from_utf8_lossy(&e.stderr).contains("invalid value 'gtoa'"));
    // The reference follows the shader's parameters: a mismatch needs a shader that disagrees.
    let dir = tmp_dir("check_gtao_mutation");
    let mutated = dir.join("gtao.wgsl");
    let source = std::fs::read_to_string(&path).unwrap();
    let rotated = source.replace(
        "let phi = ao_march_phi(m, k, params.slices);",
        "let phi = ao_march_phi(m, k, params.slices) + 0.785398 / f32(params.slices);",
    );
    assert_ne!(rotated, source, "the mutation must change the shader");
    std::fs::write(&mutated, rotated).unwrap();
    std::fs::copy(path.with_extension("toml"), dir.join("gtao.toml")).unwrap();
    let v = check(&mutated, &["corner"], &["--like", "gtao"]).unwrap();
    let off = &v["scenes"][0]["like"];
    assert!(
        off["max_abs"].as_f64().unwrap() > 1e-2,
        "a rotated slice must be caught: {off}"
    );
}

#[test]
fn a_light_shader_writes_rgb_and_is_measured_against_the_direct_truth() {
    // On the open plane under a constant white sky, the direct light a Lambertian surface
    // sends is L = ρ/π · π L_env = ρ (unoccluded): a shader writing the albedo is right.
    let dir = tmp_dir("check_light");
    let right = shader(
        &dir,
        "sky",
        &format!(
            "{HEAD}    let pixel = vec2<i32>(id.xy);\n    if covered(pixel) {{\n        output[output_index(id.xy)] = vec4<f32>(gbuffer(gbuffer_albedo, pixel).xyz, 0.0);\n    }}\n}}\n"
        ),
    );
    let args = |s: &Path, extra: &[&str]| {
        let mut a = vec![
            "check",
            "--shader",
            s.to_str().unwrap(),
            "--scene",
            "plane",
            "--quantity",
            "direct",
            "--spp",
            "64",
            "--width",
            "64",
            "--height",
            "64",
            "--json",
        ];
        a.extend_from_slice(extra);
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let run = |a: Vec<String>| {
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let o = ssgi(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let v = run(args(&right, &[]));
    assert_eq!(v["truth"]["quantity"], "direct");
    // Measured: RMSE 0 with the truth's noise removed (the open sky is exact), bias 0.
    assert!(figure(&v, 0, "rmse_noise_removed") < 1e-3, "{v}");
    // Half the light is caught: the bias is −ρ/2 on the channel mean, −0.4 for the plane's
    // albedo 0.8 (measured −0.4000).
    let half = shader(
        &dir,
        "half_sky",
        &format!(
            "{HEAD}    let pixel = vec2<i32>(id.xy);\n    if covered(pixel) {{\n        output[output_index(id.xy)] = vec4<f32>(0.5 * gbuffer(gbuffer_albedo, pixel).xyz, 0.0);\n    }}\n}}\n"
        ),
    );
    let v = run(args(&half, &[]));
    let bias = figure(&v, 0, "bias");
    assert!((bias + 0.4).abs() < 1e-3, "{v}");
}

#[test]
fn the_builtin_ssdo_runs_as_a_users_shader() {
    use ssgi::gpu::compute::Run;
    use ssgi::gpu::ssdo::{Layers, SsdoPass, params};
    use ssgi::reference::ssdo::SsdoSettings;

    // The paper's SSDO, the ray-marched fix and the two-layer fix, each from the one file on
    // disk with the interface's optional inputs (the lat-long sky of red-green, the CPU's
    // depth-peeled back layer): the same bits as SsdoPass on the same G-buffers.
    for (march_steps, layers) in [(0, false), (8, false), (0, true)] {
        let s = SsdoSettings {
            march_steps,
            ..Default::default()
        };
        let block = params(&s, if layers { 2 } else { 1 });
        let own = |ctx: &_, front: &_, back: Option<&_>, cam: &_, env: &_| {
            let layers = Layers { front, back };
            let pass = SsdoPass::new(ctx).unwrap();
            let run = pass
                .run_layers(ctx, layers, cam, env, &s, Run::RAW)
                .unwrap();
            run.image.value.iter().map(|v| v.to_array()).collect()
        };
        let file = "gpu/shaders/ssdo/ssdo.wgsl";
        let (differ, broken) =
            builtin_pass_as_user(file, "red-green", block, layers, OutputKind::Rgb, own);
        assert_eq!(
            (differ, broken),
            (0, 0),
            "march_steps {march_steps}, two layers {layers}: the same bits"
        );
    }
}

#[test]
fn the_builtin_ssdo_is_checked_like_its_reference() {
    // Through the command against each SSDO variant's CPU reference at the shader's settings:
    // with the map read at its nearest texel (`prefilter=0`) measured max 0 (lavapipe and
    // llvmpipe; the level-1 SSDO parity) on red-green's lat-long sky and the courtyard's thin
    // walls, bound 1e-5; with its prefiltered levels (the default) measured max 5.8e-5 on
    // red-green (the GPU's log2 and atan2 in the level and bilinear weights; SSDO_PREFILTER in
    // tests/parity/tolerances.rs), bound 5e-4.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("gpu/shaders/ssdo/ssdo.wgsl");
    let like = |file: &Path, scene: &str, extra: &[&str]| {
        let v = check_quantity(file, &[scene], "direct", extra).unwrap();
        v["scenes"][0]["like"].clone()
    };
    for (scene, extra, bound) in [
        ("red-green", &["--like", "ssdo"][..], 5e-4),
        (
            "red-green",
            &["--like", "ssdo", "--set", "prefilter=0"][..],
            1e-5,
        ),
        (
            "red-green",
            &[
                "--like",
                "ssdo-marched",
                "--set",
                "march_steps=8",
                "--set",
                "prefilter=0",
            ],
            1e-5,
        ),
        (
            "courtyard",
            &["--like", "ssdo-two-layer", "--set", "layers=2"],
            1e-5,
        ),
    ] {
        let same = like(&path, scene, extra);
        assert!(
            same["max_abs"].as_f64().unwrap() < bound,
            "{extra:?}: {same}"
        );
    }
    // One layer against the two-layer reference: the light behind the courtyard's thin walls
    // is missing (measured max 0.36, mean 0.016).
    let one = like(&path, "courtyard", &["--like", "ssdo-two-layer"]);
    assert!(one["max_abs"].as_f64().unwrap() > 0.1, "{one}");
    // A shader that looks the sky up in view space instead of world space is caught.
    let dir = tmp_dir("check_ssdo_mutation");
    let source = std::fs::read_to_string(&path).unwrap();
    // (Both lookups: the map's nearest texel and the prefiltered levels.)
    let mutated = source
        .replace(
            "environment_radiance(to_world(w))",
            "environment_radiance(w)",
        )
        .replace(
            "environment_radiance_lod(to_world(w), lod)",
            "environment_radiance_lod(w, lod)",
        );
    assert_ne!(mutated, source);
    std::fs::write(dir.join("ssdo.wgsl"), mutated).unwrap();
    std::fs::copy(path.with_extension("toml"), dir.join("ssdo.toml")).unwrap();
    let off = like(&dir.join("ssdo.wgsl"), "red-green", &["--like", "ssdo"]);
    assert!(
        off["max_abs"].as_f64().unwrap() > 1e-2,
        "the sky in view space must be caught: {off}"
    );
}

#[test]
fn gtao_through_check_is_gtao_through_render() {
    use ssgi::reference::image::exr::read_exr;

    // The issue's statement, from the command line: the built-in GTAO shader run by `ssgi
    // check` and `ssgi render --technique gtao --backend gpu` on the same (the reference's)
    // G-buffer write the same bits, except where the render clamps its unblurred raw value to
    // [0, 1] (the reference's gtao without blur clamps; a shader's output is its raw value).
    let dir = tmp_dir("check_gtao_render");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("gpu/shaders/ao/gtao.wgsl");
    let out = dir.join("check");
    check(&path, &["corner"], &["--out", out.to_str().unwrap()]).unwrap();
    let rendered = dir.join("gtao.exr");
    let o = ssgi(&[
        "render",
        "--scene",
        "corner",
        "--width",
        "96",
        "--height",
        "96",
        "--technique",
        "gtao",
        "--backend",
        "gpu",
        "--gbuffer",
        "reference",
        "--set",
        "blur=false",
        "--out",
        rendered.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let checked = read_exr(&out.join("corner-tested.exr")).unwrap();
    let rendered = read_exr(&rendered).unwrap();
    let (a, b) = (
        checked.f32_channel("Y").unwrap(),
        rendered.f32_channel("Y").unwrap(),
    );
    let covered = rendered.f32_channel("A").unwrap();
    let mut compared = 0;
    for k in (0..a.len()).filter(|&k| covered[k] > 0.5) {
        assert_eq!(
            a[k].clamp(0.0, 1.0).to_bits(),
            b[k].to_bits(),
            "pixel {k}: check {} render {}",
            a[k],
            b[k]
        );
        compared += 1;
    }
    assert!(compared > 96 * 96 / 2, "{compared} pixels compared");
    // The CPU backend always reads the reference's G-buffer: the flag is refused there.
    let e = ssgi(&[
        "render",
        "--scene",
        "corner",
        "--technique",
        "gtao",
        "--gbuffer",
        "reference",
        "--out",
        dir.join("cpu.exr").to_str().unwrap(),
    ]);
    assert!(!e.status.success());
    assert!(
        String::from_utf8_lossy(&e.stderr).contains("--gbuffer reference is for --backend gpu")
    );
}

#[test]
fn check_probes_a_pixel_with_the_shaders_own_records() {
    // SSAO's kernel samples at a covered pixel of the Cornell box: as many as `samples`, and
    // their open fraction is the value the shader wrote (tests/probe.rs for every pass).
    let ssao = Path::new(env!("CARGO_MANIFEST_DIR")).join("gpu/shaders/ao/ssao.wgsl");
    // (45, 80): on the floor in front of the short box, where a sample is occluded.
    let out = check(
        &ssao,
        &["cornell-box"],
        &["--set", "hemisphere=1", "--probe", "45,80"],
    )
    .unwrap();
    let p = &out["scenes"][0]["probe"];
    assert_eq!(p["pixel"], serde_json::json!([45, 80]), "{p}");
    assert_eq!(p["covered"], true, "{p}");
    let records = p["records"].as_array().unwrap();
    assert_eq!(records.len(), 16, "{p}");
    assert!(records.iter().all(|r| r["kind"] == "sample"), "{p}");
    let open = records.iter().filter(|r| r["a"][2] == 1.0).count();
    let value = p["value"][0].as_f64().unwrap();
    assert!(open < 16, "{p}");
    assert_eq!(value, open as f64 / 16.0, "{p}");
    // The truth beside it, with a confidence interval from its variance.
    assert!(p["truth"][0].as_f64().unwrap() > 0.0 && p["ci95"][0].as_f64().unwrap() > 0.0);
    // The table names the records too.
    let at = |tested: &str, path: &Path, pixel: &str| {
        ssgi(&[
            "check",
            tested,
            path.to_str().unwrap(),
            "--scene",
            "cornell-box",
            "--width",
            "64",
            "--height",
            "64",
            "--quantity",
            "ao",
            "--spp",
            "4",
            "--probe",
            pixel,
        ])
    };
    let o = at("--shader", &ssao, "40,50");
    assert!(o.status.success());
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("probe (40, 50): shader") && table.contains(" sample "),
        "{table}"
    );
    // Bad pixels: malformed, outside the image; and an image has no probe.
    for (tested, arg, says) in [
        ("--shader", "40", "expected X,Y"),
        ("--shader", "64,3", "outside the 64×64 image"),
        (
            "--image",
            "40,50",
            "--probe apply to a shader, not to --image",
        ),
    ] {
        let path = if tested == "--image" {
            ssao.with_extension("exr")
        } else {
            ssao.clone()
        };
        let o = at(tested, &path, arg);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(says), "{arg}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn the_builtin_rsm_gather_is_checked_like_its_reference() {
    // The RSM gather through the command (its `rsm` inputs the CPU's maps at the block's
    // resolution) against rsm-gather's CPU reference, and the lights-only no-visibility truth
    // it converges to. Measured max 0 on lavapipe, 4.5e-8 on llvmpipe GL at 96², 64² maps;
    // bound 1e-5.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("gpu/shaders/rsm/gather.wgsl");
    let run = |file: &Path, extra: &[&str]| {
        let mut args = vec![
            "--like",
            "rsm-gather",
            "--lights-only",
            "--set",
            "resolution=64",
        ];
        args.extend(extra);
        check_quantity(file, &["cornell-box"], "onebounce-novis", &args).unwrap()
    };
    let v = run(&path, &[]);
    let same = &v["scenes"][0]["like"];
    assert!(same["max_abs"].as_f64().unwrap() < 1e-5, "{same}");
    assert!(
        v["truth"]["definition"]
            .as_str()
            .unwrap()
            .contains("the lights alone"),
        "{v}"
    );
    // Its own error against the truth it converges to: the gather's sampling error alone
    // (measured RMSE with the truth's noise removed 0.021 at 96², 128 spp; the mutation
    // below 0.064, max 0.23 against the reference).
    let rmse = figure(&v, 0, "rmse_noise_removed");
    assert!(rmse > 0.0 && rmse < 0.03, "{v}");
    // A shader that gathers around the receiver's view-space point instead of its world
    // point is caught by both.
    let dir = tmp_dir("check_rsm_mutation");
    let source = std::fs::read_to_string(&path).unwrap();
    let mutated = source.replace("gather_at(id.xy, to_world_point(p),", "gather_at(id.xy, p,");
    assert_ne!(mutated, source);
    std::fs::write(dir.join("gather.wgsl"), mutated).unwrap();
    std::fs::copy(path.with_extension("toml"), dir.join("gather.toml")).unwrap();
    let off = run(&dir.join("gather.wgsl"), &[]);
    let wrong = &off["scenes"][0]["like"];
    assert!(wrong["max_abs"].as_f64().unwrap() > 1e-2, "{wrong}");
    assert!(figure(&off, 0, "rmse_noise_removed") > 2.0 * rmse, "{off}");
    // Without a light the maps are empty and the gather writes black, not garbage.
    let dark = check_quantity(
        &path,
        &["corner"],
        "onebounce-novis",
        &["--lights-only", "--set", "resolution=16"],
    )
    .unwrap();
    assert_eq!(dark["scenes"][0]["non_finite"], 0, "{dark}");
}

/// A shader that takes the world-space normal for the view-space one (a bug this project's
/// users made): on cornell-box, whose camera looks straight down −Z, world and view normals
/// agree and the bug gives the same bits as the right shader; the default second view, the
/// scene's camera orbited 15°, shows it.
#[test]
fn the_default_views_catch_a_world_space_normal() {
    let dir = tmp_dir("check_world_normal");
    let right = examples().join("marched_ao.wgsl");
    let source = std::fs::read_to_string(&right).unwrap();
    let from = "let n = gbuffer(gbuffer_normal, pixel).xyz;";
    assert!(source.contains(from));
    let world = dir.join("world_normal.wgsl");
    std::fs::write(
        &world,
        source.replace(
            from,
            "let n = (camera.inv_view * vec4<f32>(gbuffer(gbuffer_normal, pixel).xyz, 0.0)).xyz;",
        ),
    )
    .unwrap();
    std::fs::copy(right.with_extension("toml"), world.with_extension("toml")).unwrap();
    // The two views as --views 2 gives them.
    let views = |file: &Path| {
        let v = check(file, &["cornell-box"], &["--views", "2"]).unwrap();
        let scenes = v["scenes"].as_array().unwrap().clone();
        assert_eq!(scenes.len(), 2, "{v}");
        assert!(scenes[1]["view"].as_str().unwrap().contains("15°"), "{v}");
        scenes
            .iter()
            .map(|s| s["rmse_noise_removed"].as_f64().unwrap())
            .collect::<Vec<f64>>()
    };
    let (good, bad) = (views(&right), views(&world));
    eprintln!("view-space normal {good:?}, world-space normal {bad:?}");
    assert_eq!(good[0], bad[0], "the scene's camera cannot tell them apart");
    assert!(
        bad[1] > good[1] + 0.01,
        "the orbit must show the bug: {good:?} {bad:?}"
    );
    // And the default is those two views: the same figures without --views.
    let mut args = vec![
        "check",
        "--shader",
        world.to_str().unwrap(),
        "--scene",
        "cornell-box",
        "--quantity",
        "ao",
        "--spp",
        "128",
        "--width",
        "96",
        "--height",
        "96",
        "--json",
    ];
    let o = ssgi(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["scenes"].as_array().unwrap().len(), 2, "{v}");
    // No --radius: the truth's R is the shader's params.radius, and says so.
    assert_eq!(v["truth"]["radius_m"], 0.5, "{v}");
    assert_eq!(
        v["truth"]["radius_from"], "the shader's params.radius",
        "{v}"
    );
    // A --radius that differs from params.radius is used, with a warning.
    args.extend(["--radius", "1"]);
    let o = ssgi(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning: --radius 1 differs from the shader's params.radius = 0.5"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["truth"]["radius_m"], 1.0, "{v}");
    assert_eq!(v["truth"]["radius_from"], "--radius", "{v}");
}

/// The helpers table of docs/pass-interface-v1.md states each helper by its WGSL signature:
/// every signature there is one the prelude declares (whitespace aside), so the page cannot
/// drift from what a shader can call.
#[test]
fn the_documented_helper_signatures_are_the_preludes() {
    use ssgi::gpu::interface::{ParamBlock, prelude};
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/pass-interface-v1.md"),
    )
    .unwrap();
    let squash = |s: &str| s.split_whitespace().collect::<String>();
    let prelude = squash(&prelude(&ParamBlock::default(), OutputKind::Scalar)).replace(",)", ")");
    let mut checked = 0;
    for row in doc.lines().filter(|l| l.starts_with("| `fn ")) {
        let signatures = row.split('|').nth(1).unwrap();
        for sig in signatures.split('`').filter(|s| s.starts_with("fn ")) {
            let wanted = squash(sig);
            assert!(
                prelude.contains(&wanted),
                "documented but not in the prelude: {sig}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 40, "{checked} signatures checked");
}

/// check.json's keys are the ones docs/formats.md lists, at the top and per view, no more and
/// no fewer.
#[test]
fn check_json_has_the_documented_keys() {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/formats.md"))
            .unwrap();
    let section = &doc[doc.find("## `check.json`").unwrap()..];
    let tables: Vec<&str> = section.split("| key | meaning |").skip(1).collect();
    assert_eq!(tables.len(), 2, "a table for the top and one per view");
    let keys = |table: &str| -> Vec<String> {
        let mut out: Vec<String> = table
            .lines()
            .filter(|l| l.starts_with("| `"))
            .flat_map(|l| {
                let cell = l.split('|').nth(1).unwrap();
                cell.split('`')
                    .skip(1)
                    .step_by(2)
                    .map(str::to_string)
                    .collect::<Vec<_>>()
            })
            .collect();
        out.sort();
        out
    };
    let dir = tmp_dir("check_json_keys");
    let right = examples().join("marched_ao.wgsl");
    let v = check(
        &right,
        &["plane"],
        &["--out", dir.to_str().unwrap(), "--max-rmse", "1"],
    )
    .unwrap();
    let sorted = |o: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = o.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(sorted(&v), keys(tables[0]), "{v}");
    assert_eq!(sorted(&v["scenes"][0]), keys(tables[1]), "{v}");
    assert_eq!(v["format"], "ssgi-check");
    assert_eq!(v["version"], 2);
    // `files` is what --out wrote.
    let mut written: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    written.sort();
    let mut listed: Vec<String> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_string())
        .collect();
    listed.sort();
    assert_eq!(written, listed);
    assert_eq!(v["gate"]["passed"], true);
    assert_eq!(v["gate"]["figure"], "rmse_noise_removed");
}

/// `check --visibility screen`: a shader measured against the screen-space truth (what a
/// perfect method could compute from the G-buffer), so that its estimator's error is told from
/// what the screen lacks; the truth's definition says so (a light quantity is refused by
/// `ssgi truth`'s test, `tests/cli/truth.rs`).
#[test]
fn a_shader_against_the_screen_space_truth() {
    let shader = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/shaders/marched_ao.wgsl");
    let physical = check(&shader, &["cornell-box"], &["--views", "1"]).unwrap();
    let screen = check(
        &shader,
        &["cornell-box"],
        &["--views", "1", "--visibility", "screen"],
    )
    .unwrap();
    let definition = screen["truth"]["definition"].as_str().unwrap();
    assert!(
        definition.contains("visibility by the G-buffer alone"),
        "{definition}"
    );
    let (p, s) = (figure(&physical, 0, "rmse"), figure(&screen, 0, "rmse"));
    println!(
        "marched_ao on the Cornell box: RMSE {p:.4} against the physical truth, {s:.4} against the screen-space one"
    );
    // The flag reaches the truth: on the Cornell box the screen-space truth is another image
    // (a height field over-occludes behind the boxes), and the example, which misses thin
    // occluders with its coarse steps, is nearer the physical one: its errors and the
    // screen's partly cancel (the split of issue 32 will say how much of each).
    assert!((s - p).abs() > 0.005, "{s} vs {p}");
}
