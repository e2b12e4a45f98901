//! The report page as a user sees it: `ssgi report` on a built-in scene, the page opened in a
//! real browser (headless Chromium), the DOM the browser built read back, and a screenshot
//! taken and checked for drawn content. Like the GPU tests, a missing browser is a failure
//! with the command that installs one, never a pass by skipping.

// The Chromium lookup is the lab test's (the harness allows its unused parts).
mod browser;
mod common;

use std::path::Path;
use std::process::Command;

use common::tmp_dir;

/// Run headless Chromium on `page` with `args`; its stdout.
fn browse(page: &Path, args: &[&str]) -> String {
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    let o = Command::new(browser::chromium())
        .args([
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
        ])
        .args(args)
        .arg(&url)
        .output()
        .expect("run chromium");
    assert!(
        o.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn the_report_page_renders_in_a_browser() {
    let dir = tmp_dir("report_browser");
    let out = dir.join("r");
    let o = Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args([
            "report",
            "--scene",
            "cornell-box",
            "--width",
            "64",
            "--height",
            "64",
        ])
        .args(["--spp", "4", "--out", out.to_str().unwrap()])
        .output()
        .expect("run ssgi");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let techniques = json["techniques"].as_array().unwrap();
    // A still scene has no sequence study, and its page no such section.
    assert!(json["sequence"].is_null());
    let page = out.join("index.html");

    // The DOM as the browser parsed it.
    let dom = browse(&page, &["--dump-dom"]);
    assert!(
        dom.contains("<title>ssgi report: cornell-box</title>"),
        "{}",
        &dom[..200]
    );
    // The techniques table: a header and one row per technique of report.json, in order.
    let table = dom
        .split("<th>matched truth</th>")
        .nth(1)
        .expect("techniques table");
    let table = &table[..table.find("</table>").unwrap()];
    assert_eq!(table.matches("<tr>").count(), techniques.len(), "{table}");
    let mut at = 0;
    for t in techniques {
        let cell = format!("<td>{}</td>", t["technique"].as_str().unwrap());
        at += table[at..]
            .find(&cell)
            .unwrap_or_else(|| panic!("{cell} in order"));
    }
    // Settings as `key = value`, never Rust's Debug text; the scene file as a user finds it.
    assert!(dom.contains("radius = 0.5, samples = 16"));
    assert!(!dom.contains("Settings {") && !dom.contains("tools/.."));
    assert!(dom.contains("scenes/cornell-box.toml"));
    // A constant sky has no prefiltered levels to study.
    assert!(json["ssdo_prefilter"].is_null() && !dom.contains("the sky prefiltered"));
    // The error against cost: its chart (a point per technique and count, the front ringed)
    // and a table row per point of report.json.
    let points = json["cost"]["points"].as_array().unwrap();
    // Every technique the registry gives a cost count, at three counts (halved, its default,
    // doubled), and no other.
    let counted: Vec<&str> = ssgi::tools::techniques::reported()
        .filter(|t| t.cost_count().is_some())
        .map(|t| t.name())
        .collect();
    assert!(!counted.is_empty());
    for t in &counted {
        let n = points.iter().filter(|p| p["technique"] == *t).count();
        assert_eq!(n, 3, "{t}: {n} cost points");
    }
    assert_eq!(
        points.len(),
        3 * counted.len(),
        "only counted techniques have points"
    );
    let cost = dom
        .split("AO: error against cost")
        .nth(1)
        .expect("the error-against-cost section");
    let cost = &cost[..cost.find("</table>").unwrap()];
    let chart = cost.split("<svg").nth(1).expect("its chart");
    assert!(chart.contains("Pareto front") && chart.contains("gtao"));
    assert_eq!(cost.matches("<tr>").count(), 1 + points.len());
    // Each row is its point: technique, count, RMSE, front flags, in report.json's order; and
    // the flags are the Pareto front's: a point is on it when no other point is at once no
    // slower and more accurate (or faster and as accurate).
    let rows: Vec<&str> = cost.split("<tr>").skip(2).collect();
    for (p, row) in points.iter().zip(&rows) {
        let cells: Vec<&str> = row
            .split("<td>")
            .skip(1)
            .map(|c| c[..c.find("</td>").unwrap()].trim())
            .collect();
        assert_eq!(cells[0], p["technique"].as_str().unwrap(), "{row}");
        assert!(cells[1].contains(p["key"].as_str().unwrap()), "{row}");
        assert_eq!(
            cells[2],
            format!("{:.4}", p["rmse"].as_f64().unwrap()),
            "{row}"
        );
        let dot = |on: bool| if on { "●" } else { "" };
        assert_eq!(cells[5], dot(p["front_cpu"] == true), "{row}");
        assert_eq!(cells[6], dot(p["front_gpu"] == true), "{row}");
    }
    let front = |ms: &str, p: &serde_json::Value| -> Option<bool> {
        let (t, e) = (p[ms].as_f64()?, p["rmse"].as_f64().unwrap());
        Some(!points.iter().any(|q| {
            let (qt, qe) = (q[ms].as_f64().unwrap(), q["rmse"].as_f64().unwrap());
            (qt <= t && qe < e) || (qt < t && qe <= e)
        }))
    };
    for p in points {
        assert_eq!(Some(p["front_cpu"] == true), front("cpu_ms", p), "{p}");
        if let Some(on) = front("gpu_ms", p) {
            assert_eq!(p["front_gpu"] == true, on, "{p}");
        }
    }
    assert!(points.iter().any(|p| p["front_cpu"] == true));
    // Every technique's three counts: the halved, the default and the doubled.
    for p in points.chunks(3) {
        let counts: Vec<u64> = p.iter().map(|p| p["count"].as_u64().unwrap()).collect();
        assert_eq!(
            [counts[0] * 2, counts[2]],
            [counts[1], counts[1] * 2],
            "{p:?}"
        );
    }
    // The RSM study's chart, drawn (bars and labels) inside the page.
    let rsm = dom
        .split("Reflective shadow maps")
        .nth(1)
        .expect("the RSM section");
    let svg = rsm.split("<svg").nth(1).expect("the error split's chart");
    assert!(svg.matches("<rect").count() >= 12, "3 parts × 4 techniques");
    assert!(svg.contains("rsm-multires") && svg.contains("missing visibility"));
    // Every image the page shows is in the folder.
    let mut images = 0;
    for part in dom.split("<img src=\"").skip(1) {
        let src = &part[..part.find('"').unwrap()];
        assert!(
            out.join(src).is_file(),
            "the page shows {src}, which is missing"
        );
        images += 1;
    }
    assert!(images > 2 * techniques.len(), "{images} images");

    // A screenshot: the browser drew the page (not blank, not an error page).
    let shot = dir.join("page.png");
    browse(
        &page,
        &[
            &format!("--screenshot={}", shot.display()),
            "--window-size=1300,2400",
        ],
    );
    let img = image::open(&shot).expect("a PNG screenshot").to_rgb8();
    let inked = img
        .pixels()
        .filter(|p| p.0.iter().any(|&c| c < 200))
        .count();
    let share = inked as f64 / (img.width() * img.height()) as f64;
    // Measured: 24 % of the top 1300 × 2400 pixels carry text or images (an error page: < 1 %).
    assert!(share > 0.05, "screenshot nearly blank: {share:.3} inked");
}

/// On a scene whose sky is a map the report has SSDO's prefilter study: its section, one table
/// row per (N, prefilter) of report.json with the same figures, and its picture.
#[test]
fn the_ssdo_prefilter_study_renders_in_a_browser() {
    let dir = tmp_dir("report_browser_ssdo");
    let out = dir.join("r");
    let o = Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args([
            "report",
            "--scene",
            "red-green",
            "--width",
            "64",
            "--height",
            "64",
        ])
        .args([
            "--spp",
            "16",
            "--radius",
            "1",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .expect("run ssgi");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let study = &json["ssdo_prefilter"];
    assert_eq!(study["map"], serde_json::json!([64, 32]));
    assert_eq!(study["levels"], 6);
    let rows = study["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6, "N = 8, 16, 32, each off and on");
    let dom = browse(&out.join("index.html"), &["--dump-dom"]);
    let section = dom
        .split("SSDO: the sky prefiltered")
        .nth(1)
        .expect("the study's section");
    let table = &section[section.find("<table>").unwrap()..section.find("</table>").unwrap()];
    assert_eq!(table.matches("<tr>").count(), 1 + rows.len(), "{table}");
    for r in rows {
        let cells = format!(
            "<td>{}</td><td>{}</td><td>{:.4}</td>",
            r["samples"],
            if r["prefilter"].as_bool().unwrap() {
                "on"
            } else {
                "off"
            },
            r["blurred"]["rmse"].as_f64().unwrap()
        );
        assert!(table.contains(&cells), "{cells} in {table}");
    }
    assert!(section.contains("<img src=\"ssdo-prefilter.png\" style="));
    assert!(out.join("ssdo-prefilter.png").is_file());
}

/// On a scene that moves the report has the sequence study: its section, one table row per
/// row of report.json with the same figures, its frames and its animation.
#[test]
fn the_sequence_study_renders_in_a_browser() {
    let dir = tmp_dir("report_browser_sequence");
    let out = dir.join("r");
    let o = Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args([
            "report", "--scene", "passing", "--width", "64", "--height", "48",
        ])
        .args(["--spp", "16", "--out", out.to_str().unwrap()])
        .output()
        .expect("run ssgi");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let study = &json["sequence"];
    assert_eq!(
        (study["width"].as_u64(), study["frames"].as_u64()),
        (Some(64), Some(25))
    );
    let rows = study["rows"].as_array().unwrap();
    assert_eq!(
        rows.len(),
        12,
        "GTAO, VB-AO, SSDO without and with the stage; six budgets"
    );
    let dom = browse(&out.join("index.html"), &["--dump-dom"]);
    let section = dom
        .split("<h2>Over time</h2>")
        .nth(1)
        .expect("the study's section");
    let table = &section[section.find("<table>").unwrap()..section.find("</table>").unwrap()];
    assert_eq!(table.matches("<tr>").count(), 1 + rows.len(), "{table}");
    for r in rows {
        let cells = format!(
            "<td><code>{}</code></td><td>{}</td><td>{:.3}</td><td>{:.4}</td>",
            r["name"].as_str().unwrap(),
            r["truth"].as_str().unwrap(),
            r["figures"]["truth_mean"].as_f64().unwrap(),
            r["figures"]["rmse"].as_f64().unwrap()
        );
        assert!(table.contains(&cells), "{cells} in {table}");
    }
    assert!(section.contains("<img src=\"sequence-frames.png\""));
    assert!(out.join("sequence-frames.png").is_file() && out.join("sequence.gif").is_file());
}

#[test]
fn the_check_page_renders_in_a_browser() {
    let dir = tmp_dir("check_browser");
    let out = dir.join("c");
    let shader = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/shaders/marched_ao.wgsl");
    let o = Command::new(env!("CARGO_BIN_EXE_ssgi"))
        .args([
            "check",
            "--shader",
            shader.to_str().unwrap(),
            "--quantity",
            "ao",
        ])
        .args([
            "--scene", "plane", "--scene", "corner", "--width", "64", "--height", "64",
        ])
        .args([
            "--radius",
            "0.5",
            "--spp",
            "16",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .expect("run ssgi");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dom = browse(&out.join("index.html"), &["--dump-dom"]);
    assert!(dom.contains("marched_ao.wgsl</code>"), "{}", &dom[..300]);
    // A header row and one row per scene and view (a shader is checked on two views by
    // default: the scene's camera and a 15° orbit); every image present.
    let table = &dom[dom.find("<table>").unwrap()..dom.find("</table>").unwrap()];
    assert_eq!(table.matches("<tr>").count(), 1 + 2 * 2, "{table}");
    assert_eq!(
        table.matches("the camera orbited 15°").count(),
        2,
        "{table}"
    );
    assert!(dom.contains("directions = 32"), "the parameters as run");
    let mut images = 0;
    for part in dom.split("<img src=\"").skip(1) {
        let src = &part[..part.find('"').unwrap()];
        assert!(
            out.join(src).is_file(),
            "the page shows {src}, which is missing"
        );
        images += 1;
    }
    assert_eq!(
        images, 12,
        "tested, truth and error for each of two scenes on two views"
    );
}
