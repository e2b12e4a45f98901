//! The browser lab as a user meets it: `ssgi lab --serve` on a built-in scene, the page
//! opened in headless Chromium (WebGPU on its SwiftShader adapter where there is no GPU), and
//! driven over the DevTools protocol: every technique run in the browser and held to its CPU
//! reference under the parity harness's level-1 tolerances (so Chrome's WebGPU, Dawn, is a
//! third checked implementation beside lavapipe and GL), the page's figures held to
//! `ssgi_reference::metrics::compare` on the same images, a pixel clicked, a slider moved, a
//! broken shader typed, and the pages a broken setup shows. A missing browser fails.

mod browser;
mod common;
mod parity;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use browser::Browser;
use common::tmp_dir;
use serde_json::Value;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::image::{Channel, Image};
use ssgi::reference::metrics::compare;
use ssgi::tools::lab_views::lab_views;
use ssgi::tools::techniques::{Family, Frame, lookup};

const SIZE: u32 = 64;

/// `ssgi lab --serve` on `scene` into `dir`, on a free port: the server and its URL.
fn serve(scene: &str, dir: &Path) -> (Child, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args([
            "lab",
            "--scene",
            scene,
            "--width",
            &SIZE.to_string(),
            "--height",
            &SIZE.to_string(),
            "--spp",
            "64",
            "--out",
            dir.to_str().unwrap(),
            "--serve",
            "--port",
            "0",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("run ssgi lab");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    assert!(
        line.starts_with("http://127.0.0.1:"),
        "ssgi lab printed {line:?}"
    );
    (child, line.trim().to_string())
}

/// The adapter the parity harness names for Chromium's WebGPU.
fn dawn() -> ssgi::gpu::AdapterDescription {
    ssgi::gpu::AdapterDescription {
        name: "Chromium WebGPU".into(),
        backend: "Dawn".into(),
        driver: String::new(),
        driver_info: String::new(),
        device_type: String::new(),
    }
}

struct Server(Child);
impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn state(b: &mut Browser) -> Value {
    let text = b.eval("document.getElementById('lab-state').textContent");
    serde_json::from_str(text.as_str().unwrap()).unwrap()
}

/// Open the lab at `query` and wait for its first run.
fn open(b: &mut Browser, url: &str, query: &str) -> Value {
    b.open(&format!("{url}{query}"));
    b.wait_for(
        "JSON.parse(document.getElementById('lab-state').textContent).done",
        Duration::from_secs(90),
    );
    state(b)
}

/// The browser's last output as an image: `Y` for AO (the lab's RGB holds it thrice), else
/// `R`, `G`, `B`, with the G-buffer's coverage.
fn browser_image(b: &mut Browser, ao: bool, g: &GBuffer) -> Image {
    let values: Vec<f32> = b
        .eval("window.labOutput()")
        .as_array()
        .expect("an output")
        .iter()
        .map(|v| v.as_f64().unwrap() as f32)
        .collect();
    let mut img = Image::new(g.width, g.height);
    img.push(Channel::coverage(&g.coverage()));
    let names: &[&str] = if ao { &["Y"] } else { &["R", "G", "B"] };
    for (c, name) in names.iter().enumerate() {
        img.push(Channel::f32(
            name,
            values.iter().skip(c).step_by(3).copied().collect(),
        ));
    }
    img
}

const PROBE_X: u32 = 40;
const PROBE_Y: u32 = 50;

/// The page's probe at (PROBE_X, PROBE_Y): the probe-mode run wrote the shown bits there, and
/// its records are the estimator's (tests/probe.rs proves the same natively): as many as the
/// technique's settings say, of its kind, and for SSAO and SSDO giving the value back.
/// Replace the editor's text with `source`, typed as a user would (the page recompiles on
/// the input events).
fn type_shader(b: &mut Browser, source: &str) {
    b.eval("(() => { const t = document.getElementById('source'); t.focus(); t.select(); })()");
    b.type_text(source);
}

fn check_probe(
    b: &mut Browser,
    name: &str,
    s: &Value,
    tested: &Image,
    reference: &Image,
    g: &GBuffer,
) {
    let p = &s["probe"];
    // The value the probe shows is the technique's at that pixel: the CPU reference's, within
    // what Dawn may differ by there (AO: a thousandth; SSDO: one sample's share; the RSM
    // gather: rounding).
    let k = (PROBE_Y * SIZE + PROBE_X) as usize;
    let want = match reference.f32_channel("Y") {
        Some(y) => y[k] as f64,
        None => {
            let c = |n: &str| reference.f32_channel(n).unwrap()[k] as f64;
            (c("R") + c("G") + c("B")) / 3.0
        }
    };
    let shown = p["value"].as_f64().unwrap();
    // By the technique's family (the registry's), so that a new technique has one.
    let family = lookup(name).unwrap().family();
    let tolerance = match family {
        Family::DirectionalOcclusion => 1e-2,
        Family::ReflectiveShadowMaps => 1e-5 * want.abs().max(1e-3),
        Family::AmbientOcclusion => 1e-3,
        other => panic!("{name}: no probe tolerance for the family {other:?}"),
    };
    assert!(
        (shown - want).abs() <= tolerance,
        "{name}: the probe shows {shown}, the CPU reference has {want} at ({PROBE_X}, {PROBE_Y})"
    );
    assert_eq!(
        p["pixel"],
        serde_json::json!([PROBE_X, PROBE_Y]),
        "{name}: {p}"
    );
    assert_eq!(p["covered"], true, "{name}: {p}");
    assert_eq!(p["agrees"], true, "{name}: {p}");
    assert_eq!(p["probe_error"], Value::Null, "{name}: {p}");
    let records = p["records"].as_array().unwrap();
    let setting = |key: &str| {
        let t = &s["settings"][key];
        t.as_f64()
            .unwrap_or_else(|| panic!("{name}: no setting {key} in {s}")) as usize
    };
    let kinds = |kind: &str| records.iter().filter(|r| r["kind"] == kind).count();
    let open = records.iter().filter(|r| r["a"][2] == 1.0).count();
    match name {
        "ssao" | "ssao-hemisphere" => {
            let n = setting("samples");
            assert_eq!(kinds("sample"), n, "{name}: {p}");
            let f = open as f32 / n as f32;
            let v = if name == "ssao" {
                (2.0 * f).min(1.0)
            } else {
                f
            };
            assert_eq!(v, tested.f32_channel("Y").unwrap()[k], "{name}: {p}");
        }
        "hbao" => assert_eq!(kinds("horizon"), setting("directions"), "{name}: {p}"),
        "gtao" => assert_eq!(kinds("horizon"), 2 * setting("slices"), "{name}: {p}"),
        "vbao" => {
            // One record per slice, and the value from them: Σ open measure / Σ whole.
            assert_eq!(kinds("sectors"), setting("slices"), "{name}: {p}");
            let (mut seen, mut whole) = (0.0f64, 0.0f64);
            for r in records {
                seen += r["b"][0].as_f64().unwrap();
                whole += r["b"][1].as_f64().unwrap();
            }
            let v = tested.f32_channel("Y").unwrap()[k] as f64;
            assert!(
                (seen / whole - v).abs() < 1e-5,
                "{name}: {} vs {v}",
                seen / whole
            );
        }
        "rsm-gather" => {
            // The gathered pixel lights (those of the pattern on the map), and the light they
            // give: L = ρ/π Σ contributions.
            let n = kinds("vpl");
            assert!(n > 0 && n <= setting("samples"), "{name}: {n} of {p}");
            let mut sum = [0.0f64; 3];
            for r in records {
                for (c, total) in sum.iter_mut().enumerate() {
                    *total += r["b"][c].as_f64().unwrap();
                }
            }
            let albedo = g.albedo[k].to_array();
            for (c, ch) in ["R", "G", "B"].iter().enumerate() {
                let v = tested.f32_channel(ch).unwrap()[k] as f64;
                let again = albedo[c] as f64 / std::f64::consts::PI * sum[c];
                assert!(
                    (again - v).abs() <= 1e-5 * v.max(1e-3),
                    "{name} {ch}: {again} vs {v}"
                );
            }
        }
        "unsharp-ao" => {
            // The taps of the Gaussian's window nearer than the pixel: some, never more than
            // the window holds.
            let r = 2 * setting("sigma");
            let n = kinds("sample");
            assert!(
                n > 0 && n <= (2 * r + 1) * (2 * r + 1),
                "{name}: {n} of {p}"
            );
        }
        "sphere-ao" => {
            // The sampled pixels with a surface; those whose sphere blocks nothing are open.
            let n = kinds("sample");
            assert!(n > 0 && n <= setting("samples"), "{name}: {n} of {p}");
            assert!(
                records
                    .iter()
                    .all(|r| (r["b"][0].as_f64().unwrap() == 0.0) == (r["a"][2] == 1.0)),
                "{name}: {p}"
            );
        }
        "starcraft-ao" => {
            // A record per sample in front of the camera, and the value from them: 1 − Σ f / N.
            let n = setting("samples");
            assert!(kinds("sample") <= n && kinds("sample") > 0, "{name}: {p}");
            let f: f64 = records.iter().map(|r| r["b"][0].as_f64().unwrap()).sum();
            let v = tested.f32_channel("Y").unwrap()[k] as f64;
            assert!(
                (1.0 - f / n as f64 - v).abs() < 1e-6,
                "{name}: {} vs {v}",
                1.0 - f / n as f64
            );
        }
        "ssdo" | "ssdo-marched" | "ssdo-two-layer" => {
            assert_eq!(kinds("light"), setting("samples"), "{name}: {p}");
            assert!(open > 0, "{name}: {p}");
        }
        other => panic!("{other}: no probe check: say what its records must be"),
    }
    // Every record is of a kind the registry says the technique's probe makes, and each of
    // those kinds is there.
    let declared: Vec<&str> = lookup(name)
        .unwrap()
        .probes()
        .iter()
        .map(|k| k.tag())
        .collect();
    for r in records {
        let kind = r["kind"].as_str().unwrap_or("");
        assert!(
            declared.contains(&kind),
            "{name}: a `{kind}` record, declared {declared:?}"
        );
    }
    for kind in &declared {
        assert!(kinds(kind) > 0, "{name}: no `{kind}` record");
    }
    // Horizons (a polar plot) and pixel lights (the map) are drawn on the probe's canvas;
    // samples on the technique's image, with the canvas hidden.
    let plotted = lookup(name).unwrap().probes().iter().any(|k| k.plotted());
    let hidden = b.eval("document.getElementById('probe-plot').hidden");
    assert_eq!(hidden, Value::Bool(!plotted), "{name}: the probe's canvas");
    assert_eq!(
        p["made"].as_u64().unwrap() as usize,
        records.len(),
        "{name}: {p}"
    );
}

#[test]
fn the_lab_runs_every_technique_in_a_browser() {
    let dir = tmp_dir("lab_browser");
    let site = dir.join("site");
    let (child, url) = serve("cornell-box", &site);
    let _server = Server(child);
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(site.join("lab.json")).unwrap()).unwrap();
    let scene0 = common::shipped("cornell-box", SIZE, SIZE);
    let adapter = dawn();
    let mut b = Browser::start(1500, 1000);
    let names: Vec<String> = manifest["techniques"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap().to_string())
        .collect();
    assert!(names.len() >= 7, "{names:?}");
    b.open(&format!("{url}?technique=gtao"));
    page_metrics_follow_the_rust_rules(&mut b);
    // Every technique on the scene's camera, and two on the orbited views (the site's views
    // are `lab_views`', rebuilt here for the CPU reference).
    let views = lab_views(&scene0, SIZE, SIZE);
    assert_eq!(manifest["views"].as_array().unwrap().len(), views.len());
    let runs = names
        .iter()
        .map(|n| (n.as_str(), 0))
        .chain([("gtao", 2), ("ssdo", 1)]);
    for (name, v) in runs {
        let scene = &views[v].0;
        let cam = scene.matrices().unwrap();
        let g = GBuffer::rasterize(&scene.mesh, &cam);
        // On the first view, the probe at a pixel on the floor by the tall box, made by the
        // page's first run.
        let query = if v == 0 {
            format!("?technique={name}&probe={PROBE_X},{PROBE_Y}")
        } else {
            format!("?technique={name}&view={v}")
        };
        let s = open(&mut b, &url, &query);
        assert_eq!(s["view"], v, "{name}: {s}");
        assert_eq!(s["message"], Value::Null, "{name}: {s}");
        assert_eq!(s["errors"], serde_json::json!([]), "{name}: {s}");
        assert!(!s["adapter"]["vendor"].as_str().unwrap().is_empty(), "{s}");
        let m = &s["metrics"];
        assert_eq!(m["unwritten"], 0, "{name}: {m}");
        assert_eq!(m["non_finite"], 0, "{name}: {m}");
        assert!(m["pixels"].as_u64().unwrap() > (SIZE * SIZE / 2) as u64);
        // Each page (before anything is asserted on it), for a person to look at.
        std::fs::write(dir.join(format!("lab-{name}-view{v}.png")), b.screenshot()).unwrap();
        // Dawn against the CPU reference at the same settings (the raw pass).
        let entry = lookup(name).unwrap();
        // The raw pass (no blur), and the RSM gather on the site's maps.
        let mut sets = Vec::new();
        if let Some(blur) = entry.blur() {
            sets.push(format!("{blur}=false"));
        }
        if name.starts_with("rsm") {
            sets.push(format!("resolution={}", manifest["rsm"]["resolution"]));
        }
        let configured = entry.configure(scene, &sets).unwrap();
        let frame = Frame {
            g: &g,
            cam: &cam,
            scene,
        };
        let reference = configured.run_cpu(&frame).unwrap().to_image();
        let ao = s["metrics"]["channel"] == "Y";
        let tested = browser_image(&mut b, ao, &g);
        let tolerance = if ao {
            &parity::tolerances::AO_DAWN
        } else if name.starts_with("rsm") {
            &parity::tolerances::RSM_DAWN
        } else {
            &parity::tolerances::SSDO_DAWN
        };
        parity::assert_parity(
            &format!("lab_{name}_view{v}"),
            &adapter,
            &reference,
            &tested,
            tolerance,
        );
        assert_a_wrong_reference_fails(name, scene, &frame, &sets, &tested, tolerance);
        if v == 0 {
            check_probe(&mut b, name, &s, &tested, &reference, &g);
        }
        // The page's figures are ssgi compare's on the same two images (the site's truth).
        let truth = site_truth(&site, &manifest, &s);
        let rust = compare(&truth, &tested).unwrap();
        for (key, value) in [
            ("rmse", rust.rmse),
            ("bias", rust.bias),
            ("ssim", rust.ssim),
            ("rmse_noise_corrected", rust.rmse_noise_corrected.unwrap()),
        ] {
            let page = m[key].as_f64().unwrap();
            assert!(
                (page - value).abs() < 1e-6,
                "{name} {key}: page {page}, compare {value}"
            );
        }
    }

    let scene = &scene0;
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    // A probe: a real click on the technique's image, at pixel (6, 60) (near a corner).
    let s = open(&mut b, &url, "?technique=gtao");
    let rect = b.eval(
        "(() => { const r = document.getElementById('tested').getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; })()",
    );
    let r: Vec<f64> = rect
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let (px, py) = (6.0, 60.0);
    b.click(
        r[0] + (px + 0.5) * r[2] / SIZE as f64,
        r[1] + (py + 0.5) * r[3] / SIZE as f64,
    );
    b.wait_for(
        "(JSON.parse(document.getElementById('lab-state').textContent).probe || {}).agrees",
        Duration::from_secs(10),
    );
    let probe = state(&mut b)["probe"].clone();
    assert_eq!(probe["pixel"], serde_json::json!([6, 60]), "{probe}");
    // GTAO's horizons are drawn as a polar plot.
    assert_eq!(
        b.eval("document.getElementById('probe-plot').hidden"),
        Value::Bool(false)
    );
    // The clicked pixel's value is GTAO's there: the CPU reference's (the raw pass), within
    // Dawn's 9.3e-5 (tests/parity/tolerances.rs' AO_DAWN).
    let reference = lookup("gtao")
        .unwrap()
        .configure(scene, &["blur=false".to_string()])
        .unwrap()
        .run_cpu(&Frame {
            g: &g,
            cam: &cam,
            scene,
        })
        .unwrap()
        .to_image();
    let k = (60 * SIZE + 6) as usize;
    let value = reference.f32_channel("Y").unwrap()[k] as f64;
    assert!(
        (probe["value"].as_f64().unwrap() - value).abs() < 1e-3,
        "{probe}: the CPU reference has {value}"
    );
    let truth = site_truth(&site, &manifest, &s);
    let t = truth.f32_channel("Y").unwrap()[k] as f64;
    assert!(
        (probe["truth"].as_f64().unwrap() - t).abs() < 1e-6,
        "{probe}"
    );
    let (lo, hi) = (
        probe["ci95"][0].as_f64().unwrap(),
        probe["ci95"][1].as_f64().unwrap(),
    );
    let var = truth.f32_channel("Y.var").unwrap()[k] as f64;
    assert!(lo <= t && t <= hi, "{probe}");
    assert!(
        ((hi - lo) - 2.0 * 1.96 * var.sqrt()).abs() < 1e-6,
        "{probe}"
    );

    // A slider moved: GTAO's radius to its third choice (1 m); the image, the truth and the
    // figures follow.
    let before = state(&mut b);
    b.eval(
        "(() => { const s = document.getElementById('setting-radius'); s.value = 2; s.dispatchEvent(new Event('input')); })()",
    );
    b.wait_for(
        &format!(
            "JSON.parse(document.getElementById('lab-state').textContent).runs > {}",
            before["runs"]
        ),
        Duration::from_secs(30),
    );
    let after = state(&mut b);
    assert_eq!(after["settings"]["radius"], 1.0, "{after}");
    assert_eq!(after["truth"]["radius"], 1.0, "{after}");
    assert_ne!(after["metrics"]["rmse"], before["metrics"]["rmse"]);
    let moved = browser_image(&mut b, true, &g);
    let configured = lookup("gtao")
        .unwrap()
        .configure(scene, &["blur=false".into(), "radius=1".into()])
        .unwrap();
    let frame = Frame {
        g: &g,
        cam: &cam,
        scene,
    };
    let reference = configured.run_cpu(&frame).unwrap().to_image();
    parity::assert_parity(
        "lab_gtao_radius_1",
        &adapter,
        &reference,
        &moved,
        &parity::tolerances::AO_DAWN,
    );
    // The mutation check: the browser's image at R = 1 m against the reference at 0.5 m fails
    // the same tolerance.
    let configured = lookup("gtao")
        .unwrap()
        .configure(scene, &["blur=false".into()])
        .unwrap();
    let stale = configured.run_cpu(&frame).unwrap().to_image();
    let d = parity::diff(&stale, &moved, None);
    assert!(
        parity::tolerances::AO_DAWN.check(&d).is_err(),
        "a radius the reference does not share must fail parity:\n{d}"
    );

    // A broken shader typed into the editor: the message names its line (3 of the user's
    // file, not the prelude's).
    let runs = state(&mut b)["runs"].as_u64().unwrap();
    type_shader(
        &mut b,
        "@compute @workgroup_size(8, 8)\nfn main(@builtin(global_invocation_id) id: vec3<u32>) {\n    let x: u32 = 1.5;\n    output[output_index(id.xy)] = 1.0;\n}\n",
    );
    b.wait_for(
        "JSON.parse(document.getElementById('lab-state').textContent).errors.length > 0",
        Duration::from_secs(30),
    );
    let s = state(&mut b);
    assert_eq!(s["errors"][0]["line"], 3, "{s}");
    assert_eq!(
        s["runs"].as_u64().unwrap(),
        runs,
        "a shader that does not compile is not run"
    );
    let shown = b.eval("document.getElementById('errors').textContent");
    assert!(shown.as_str().unwrap().contains("line 3"), "{shown}");
    // Reset brings the built-in shader back, and it runs again.
    b.eval("document.getElementById('reset').click()");
    b.wait_for(
        &format!("JSON.parse(document.getElementById('lab-state').textContent).runs > {runs}"),
        Duration::from_secs(30),
    );
    assert_eq!(state(&mut b)["errors"], serde_json::json!([]));

    // A shader of the user's own with a probe call of its own: run, and its record listed at
    // the probed pixel (still (6, 60)) under its own tag.
    let runs = state(&mut b)["runs"].as_u64().unwrap();
    type_shader(
        &mut b,
        "@compute @workgroup_size(8, 8)\nfn main(@builtin(global_invocation_id) id: vec3<u32>) {\n    if !covered(vec2<i32>(id.xy)) {\n        return;\n    }\n    probe(id.xy, 7u, vec4<f32>(f32(id.x), f32(id.y), 0.25, 1.0), vec4<f32>(0.0));\n    output[output_index(id.xy)] = 0.25;\n}\n",
    );
    b.wait_for(
        &format!("(s => s.runs > {runs} && s.probe && s.probe.agrees)(JSON.parse(document.getElementById('lab-state').textContent))"),
        Duration::from_secs(30),
    );
    let s = state(&mut b);
    assert_eq!(s["errors"], serde_json::json!([]), "{s}");
    assert_eq!(s["probe"]["value"], 0.25, "{s}");
    assert_eq!(
        s["probe"]["records"],
        serde_json::json!([{"tag": 7, "kind": "7", "a": [6, 60, 0.25, 1], "b": [0, 0, 0, 0]}]),
        "{s}"
    );
    b.eval("document.getElementById('reset').click()");
    b.wait_for(
        &format!(
            "JSON.parse(document.getElementById('lab-state').textContent).runs > {}",
            runs + 1
        ),
        Duration::from_secs(30),
    );

    let png = b.screenshot();
    std::fs::write(dir.join("lab.png"), &png).unwrap();
    let shot = image::load_from_memory(&png).unwrap().to_rgb8();
    let distinct: std::collections::HashSet<[u8; 3]> = shot.pixels().map(|p| p.0).collect();
    assert!(
        distinct.len() > 100,
        "the screenshot shows images ({} colours)",
        distinct.len()
    );

    // A folder that lacks the site's data: the page says what is missing.
    let broken = site.join("broken");
    std::fs::create_dir_all(&broken).unwrap();
    for f in ["index.html", "lab.js", "metrics.js", "lab.css"] {
        std::fs::copy(site.join(f), broken.join(f)).unwrap();
    }
    let s = open(&mut b, &format!("{url}broken/"), "");
    let message = s["message"].as_str().unwrap();
    assert!(message.contains("lab.json is missing"), "{message}");
    assert!(b.eval("document.getElementById('message').hidden") == Value::Bool(false));
    // Opened from the folder instead of the server: the page says how to open it.
    let file = format!("file://{}", site.join("index.html").display());
    let s = open(&mut b, &file, "");
    assert!(s["message"].as_str().unwrap().contains("--serve"), "{s}");

    // Last (it leaves the browser's GPU thread spinning): a shader whose loop never ends is
    // reported as hung after the timeout, here 3 s, instead of freezing the page silently.
    open(&mut b, &url, "?technique=gtao&timeout=3");
    type_shader(
        &mut b,
        "@compute @workgroup_size(8, 8)\nfn main(@builtin(global_invocation_id) id: vec3<u32>) {\n    var i = 0u;\n    loop {\n        if camera.resolution.x < 0.0 {\n            break;\n        }\n        i += 1u;\n    }\n    output[output_index(id.xy)] = f32(i);\n}\n",
    );
    b.wait_for(
        "JSON.parse(document.getElementById('lab-state').textContent).message !== null",
        Duration::from_secs(60),
    );
    let s = state(&mut b);
    let message = s["message"].as_str().unwrap();
    assert!(message.contains("did not finish within 3 s"), "{message}");
}

/// The lab on the textured living room (glTF): SSDO's direct light in Dawn, from the site's
/// G-buffer with its textured albedo, against the CPU reference.
#[test]
fn the_lab_on_a_textured_scene() {
    let dir = tmp_dir("lab_browser_textured");
    let site = dir.join("site");
    let (child, url) = serve("living-room", &site);
    let _server = Server(child);
    let scene = common::shipped("living-room", SIZE, SIZE);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let mut b = Browser::start(1500, 1000);
    let s = open(&mut b, &url, "?technique=ssdo");
    std::fs::write(dir.join("lab-ssdo-living-room.png"), b.screenshot()).unwrap();
    assert_eq!(s["message"], Value::Null, "{s}");
    assert_eq!(s["errors"], serde_json::json!([]), "{s}");
    let configured = lookup("ssdo")
        .unwrap()
        .configure(&scene, &["blur=false".to_string()])
        .unwrap();
    let frame = Frame {
        g: &g,
        cam: &cam,
        scene: &scene,
    };
    let reference = configured.run_cpu(&frame).unwrap().to_image();
    let tested = browser_image(&mut b, false, &g);
    let adapter = dawn();
    parity::assert_parity(
        "lab_ssdo_living_room",
        &adapter,
        &reference,
        &tested,
        &parity::tolerances::SSDO_DAWN,
    );
    let sets = ["blur=false".to_string()];
    let tolerance = &parity::tolerances::SSDO_DAWN;
    assert_a_wrong_reference_fails("ssdo", &scene, &frame, &sets, &tested, tolerance);
    // And the textures matter: the reference on the scene without its base-colour maps.
    let mut plain = scene.clone();
    plain.mesh.map.fill(ssgi::reference::scene::mesh::NO_MAP);
    let untextured = lookup("ssdo")
        .unwrap()
        .configure(&plain, &sets)
        .unwrap()
        .run_cpu(&Frame {
            g: &GBuffer::rasterize(&plain.mesh, &cam),
            cam: &cam,
            scene: &plain,
        })
        .unwrap()
        .to_image();
    let d = parity::diff(&untextured, &tested, None);
    assert!(
        tolerance.check(&d).is_err(),
        "the page's image must fail against the untextured reference:\n{d}"
    );
}

/// The mutation check of a lab run: the page's image against the CPU reference with the
/// technique's radius at 1.3 m (the lab runs its default), or for one without a radius its
/// entry of [`LAB_WRONG`], must fail the tolerance it passes at the page's settings.
fn assert_a_wrong_reference_fails(
    name: &str,
    scene: &ssgi::reference::scene::Scene,
    frame: &Frame,
    sets: &[String],
    tested: &Image,
    tolerance: &parity::tolerances::Tolerance,
) {
    let entry = lookup(name).unwrap();
    // The radius at 1.3 m where the technique has one; else its own wrong setting.
    let mutation = if entry.keys().iter().any(|k| k.key.name == "radius") {
        "radius=1.3"
    } else {
        LAB_WRONG
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, set)| *set)
            .unwrap_or_else(|| panic!("{name}: no radius, and no wrong setting in LAB_WRONG"))
    };
    let wrong: Vec<String> = sets.iter().cloned().chain([mutation.to_string()]).collect();
    let reference = entry
        .configure(scene, &wrong)
        .unwrap()
        .run_cpu(frame)
        .unwrap()
        .to_image();
    let d = parity::diff(&reference, tested, None);
    assert!(
        tolerance.check(&d).is_err(),
        "{name}: the page's image must fail against the reference at {mutation}:\n{d}"
    );
}

/// The wrong setting of the lab's mutation check for a technique without a radius.
const LAB_WRONG: &[(&str, &str)] = &[("unsharp-ao", "gain=3")];

/// The page's metrics worker (`metrics.js`) against `ssgi_reference::metrics::compare` on an
/// all-black colour truth (SSIM's L is then 1, as in Rust: 1 for a black test, below 1 for a
/// grey one) and on a colour truth whose `RGB.var` is zero where the channels' bound is not
/// (the correction uses the truth's own quantity variance).
fn page_metrics_follow_the_rust_rules(b: &mut Browser) {
    use ssgi::reference::metrics::{QUANTITY_VARIANCE, compare};
    let (w, h) = (12usize, 12usize);
    let n = w * h;
    for (truth, tested) in [(0.0f32, 0.0f32), (0.0, 0.1), (0.5, 0.6)] {
        let expression = format!(
            "new Promise((resolve) => {{
               const n = {n};
               const worker = new Worker('metrics.js');
               const bits = new Uint32Array(new Float32Array(n * 3).fill({tested}).buffer);
               worker.onmessage = (e) => resolve(e.data.metrics);
               worker.postMessage({{ id: 1, bits, comps: 3,
                 truthMean: new Float32Array(n * 3).fill({truth}),
                 truthQVar: new Float32Array(n).fill(0), channels: 3,
                 covered: new Uint8Array(n).fill(1), width: {w}, height: {h} }});
             }})"
        );
        let page = b.eval(&expression);
        let image = |v: f32| {
            let mut i = Image::new(w as u32, h as u32);
            i.push(Channel::coverage(&vec![true; n]));
            for c in ["R", "G", "B"] {
                i.push(Channel::f32(c, vec![v; n]));
                // A channel bound that would remove some error, where the quantity has none.
                i.push(Channel::f32(&format!("{c}.var"), vec![1e-4; n]));
            }
            i.push(Channel::f32(QUANTITY_VARIANCE, vec![0.0; n]));
            i
        };
        let rust = compare(&image(truth), &image(tested)).unwrap();
        let what = format!("truth {truth}, tested {tested}: page {page}");
        let ssim = page["ssim"].as_f64().unwrap();
        assert!(
            (ssim - rust.ssim).abs() < 1e-9,
            "{what}; Rust SSIM {}",
            rust.ssim
        );
        let corrected = page["rmse_noise_corrected"].as_f64().unwrap();
        let want = rust.rmse_noise_corrected.unwrap();
        assert!((corrected - want).abs() < 1e-6, "{what}; Rust {want}");
    }
}

/// The site's truth file for the state's truth kind and radius, as an image.
fn site_truth(site: &Path, manifest: &Value, s: &Value) -> Image {
    let view = &manifest["views"][s["view"].as_u64().unwrap() as usize];
    let by_radius = &view["truths"][s["truth"]["kind"].as_str().unwrap()];
    // A truth that does not depend on the occlusion radius is keyed `any`.
    let files = match s["truth"]["radius"].as_f64() {
        Some(r) => &by_radius[(r as f32).to_string()],
        None => &by_radius["any"],
    };
    let read = |key: &str| -> Vec<f32> {
        let bytes = std::fs::read(site.join(files[key].as_str().unwrap())).unwrap();
        bytes
            .chunks(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    };
    let (mean, quantity_var) = (read("mean"), read("quantity_var"));
    let channels = files["channels"].as_u64().unwrap() as usize;
    let position =
        std::fs::read(site.join(view["gbuffer"]["gbuffer_position"].as_str().unwrap())).unwrap();
    let covered: Vec<bool> = position
        .chunks(16)
        .map(|c| f32::from_le_bytes([c[12], c[13], c[14], c[15]]) > 0.0)
        .collect();
    let mut img = Image::new(SIZE, SIZE);
    img.push(Channel::coverage(&covered));
    let names: &[&str] = if channels == 1 {
        &["Y"]
    } else {
        &["R", "G", "B"]
    };
    for (c, name) in names.iter().enumerate() {
        let pick = |v: &[f32]| v.iter().skip(c).step_by(channels).copied().collect();
        img.push(Channel::f32(name, pick(&mean)));
    }
    let var_name = if channels == 1 { "Y.var" } else { "RGB.var" };
    img.push(Channel::f32(var_name, quantity_var));
    img
}

/// The lab plays the passing scene's motion: GTAO stepped through six frames in Chromium's
/// WebGPU, with the accumulation stage's own WGSL and its history on the GPU, has per frame
/// the RMSE and over the frames the instability that `ssgi sequence` measures for the same
/// frames on the CPU (the same truths: seed k at frame k).
#[test]
fn the_lab_plays_a_sequence() {
    let dir = tmp_dir("lab_browser_sequence");
    let site = dir.join("site");
    let (child, url) = serve("passing", &site);
    let _server = Server(child);
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(site.join("lab.json")).unwrap()).unwrap();
    assert_eq!(manifest["sequence"]["frames"].as_array().unwrap().len(), 12);
    let cli = dir.join("cli");
    let o = Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args([
            "sequence", "--scene", "passing", "--width", "64", "--height", "64",
        ])
        .args([
            "--frames",
            "6",
            "--spp",
            "64",
            "--variant",
            "gtao:blur=false",
            "--accumulate",
        ])
        .args(["--out", cli.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(cli.join("sequence.json")).unwrap()).unwrap();
    let mut b = Browser::start(1500, 1000);
    for (accumulate, row) in [(false, 0), (true, 1)] {
        let query = format!(
            "?technique=gtao{}",
            if accumulate { "&accumulate=1" } else { "" }
        );
        let s = open(&mut b, &url, &query);
        assert_eq!(s["message"], Value::Null, "{s}");
        for k in 0..6 {
            b.eval("document.getElementById('seq-step').click()");
            b.wait_for(
                &format!(
                    "(() => {{ const s = JSON.parse(document.getElementById('lab-state').textContent); \
                     return s.done && s.sequence && s.sequence.frame === {k}; }})()"
                ),
                Duration::from_secs(60),
            );
        }
        let s = state(&mut b);
        assert_eq!(s["message"], Value::Null, "{s}");
        let q = &s["sequence"];
        let want = &reference["rows"][row]["figures"];
        assert_eq!(reference["rows"][row]["accumulated"], accumulate);
        for k in 0..6 {
            let (lab, cli) = (
                q["figures"][k]["rmse"].as_f64().unwrap(),
                want["frames"][k]["rmse"].as_f64().unwrap(),
            );
            assert!(
                (lab - cli).abs() < 1e-4,
                "accumulate {accumulate} frame {k}: lab {lab}, cli {cli}"
            );
        }
        let (lab, cli) = (
            q["instability"].as_f64().unwrap(),
            want["instability"].as_f64().unwrap(),
        );
        eprintln!(
            "accumulate {accumulate}: instability lab {lab}, cli {cli}; frames {}",
            q["figures"]
        );
        // The stage did run: the accumulated frames are not the raw pass's.
        let raw = reference["rows"][0]["figures"]["frames"][5]["rmse"]
            .as_f64()
            .unwrap();
        let here = q["figures"][5]["rmse"].as_f64().unwrap();
        assert_eq!(
            (here - raw).abs() > 1e-3,
            accumulate,
            "frame 5: {here} against the raw {raw}"
        );
        assert!(
            (lab - cli).abs() < 1e-4,
            "accumulate {accumulate}: instability lab {lab}, cli {cli}"
        );
        let (lab, cli) = (
            q["truth_noise"].as_f64().unwrap(),
            want["truth_noise"].as_f64().unwrap(),
        );
        assert!(
            (lab - cli).abs() < 1e-4 * cli.max(1.0),
            "truth noise lab {lab}, cli {cli}"
        );
        std::fs::write(
            dir.join(format!("lab-sequence-{accumulate}.png")),
            b.screenshot(),
        )
        .unwrap();
    }
}
