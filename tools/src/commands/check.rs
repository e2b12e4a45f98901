//! `ssgi check`: a user's WGSL pass (pass interface v1, `docs/pass-interface-v1.md`), or an
//! image their engine rendered, measured against the ray-traced truth of the stated definition
//! on each view of each scene (the library is `crate::check`). Prints a table or JSON (the
//! format of docs/formats.md, "check.json"), writes the images, truths and signed-error
//! heatmaps with `--out`, and with `--max-rmse` fails when a view's error exceeds it or the
//! tested image left covered pixels unwritten, not finite or out of range.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde::Serialize;
use ssgi_reference::image::exr::read_exr;
use ssgi_reference::scene::Scene;
use ssgi_reference::truth::ao::AoTruthSettings;

use crate::check::{Checker, Definition, Figures, SceneResult, VERSION, check_image, load_shader};
use crate::cli::{AoArgs, Quantity, SceneArgs};
use crate::commands::check_page::{self, PageFacts};
use crate::lab_views::lab_views;
use crate::output::write_with_preview;
use crate::scenes;
use crate::techniques::{TruthAt, lookup, names};

/// The version of check.json's format (docs/formats.md): 2 since the truth, the gate and the
/// files are fields of their own.
pub const FORMAT_VERSION: u32 = 2;

/// What is checked: a shader (run on the GPU) or an image (rendered elsewhere).
pub enum Tested<'a> {
    Shader(&'a Path),
    Image(&'a Path),
}

/// What `ssgi check` was asked.
pub struct CheckArgs<'a> {
    pub tested: Tested<'a>,
    pub scenes: &'a [String],
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub quantity: Quantity,
    pub truth: &'a AoArgs,
    pub sets: &'a [String],
    pub max_rmse: Option<f64>,
    /// Seconds before giving up.
    pub timeout: f64,
    /// Also compare with this technique's CPU reference at the same settings.
    pub like: Option<&'a str>,
    /// Also probe this pixel of each scene.
    pub probe: Option<[u32; 2]>,
    /// Views per scene: the scene's camera and its lab orbits (`None`: 2 for a shader, 1 for
    /// an image).
    pub views: Option<usize>,
    /// Run a temporal shader over this many frames of each scene ([`super::check_frames`]).
    pub frames: Option<u32>,
    /// For an image: the largest share of the scene's covered pixels whose coverage may
    /// disagree with the image's.
    pub max_coverage_mismatch: f64,
    pub json: bool,
    pub out: Option<&'a Path>,
}

/// The default `--max-coverage-mismatch`: an image of the scene's own view agrees but for a
/// few silhouette pixels (three.js's render of cornell-box at 256²: at every pixel,
/// docs/threejs.md), one turned upside down or of another view disagrees by tens of per cent.
pub const MAX_COVERAGE_MISMATCH: f64 = 0.005;

/// check.json (docs/formats.md).
#[derive(Serialize)]
struct Check {
    format: &'static str,
    version: u32,
    interface_version: u32,
    tested: TestedFacts,
    truth: TruthFacts,
    /// The shader's parameter block as run, each value typed as declared (a u32 is an
    /// integer); empty for an image.
    params: serde_json::Map<String, serde_json::Value>,
    adapter: Option<String>,
    gate: Option<Gate>,
    scenes: Vec<Figures>,
    /// Every file `--out` wrote, relative to it (empty without `--out`).
    files: Vec<String>,
}

#[derive(Serialize)]
struct TestedFacts {
    /// `shader` or `image`.
    kind: &'static str,
    path: String,
}

/// The truth's definition as fields, and in words.
#[derive(Serialize)]
struct TruthFacts {
    quantity: String,
    /// cosine | uniform (AO).
    weight: String,
    /// none | quadratic | linear | inverse-square (AO).
    falloff: String,
    /// R in metres; `null` for unbounded.
    radius_m: Option<f32>,
    /// Where R came from: `--radius`, the shader's `params.radius`, or the default (∞).
    radius_from: String,
    /// all | lights-only | environment-only (light quantities).
    sources: String,
    spp: u32,
    seed: u32,
    definition: String,
}

/// `--max-rmse`'s verdict.
#[derive(Serialize)]
struct Gate {
    /// The figure gated: `rmse_noise_removed` (the table's "RMSE−σ").
    figure: &'static str,
    max: f64,
    passed: bool,
    /// One line per failing view.
    failures: Vec<String>,
}

/// Where the truth's radius comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum RadiusFrom {
    Flag,
    Params,
    /// The `--like` technique's truths are at a fixed R (its reach is in pixels).
    Like,
    Default,
}

impl RadiusFrom {
    pub(super) fn describe(self) -> &'static str {
        match self {
            RadiusFrom::Flag => "--radius",
            RadiusFrom::Params => "the shader's params.radius",
            RadiusFrom::Like => "the --like technique's fixed R (its reach is in pixels)",
            RadiusFrom::Default => "the default: unbounded (no --radius, no params.radius)",
        }
    }
}

/// The truth's radius: `--radius` where given, else the shader's `params.radius` for the
/// quantities whose truth has one (AO, direct), else unbounded; a warning where the flag and
/// the block disagree.
pub(super) fn truth_radius(
    flag: Option<f32>,
    block: Option<f64>,
    quantity: Quantity,
) -> (f32, RadiusFrom) {
    let uses_radius = matches!(quantity, Quantity::Ao | Quantity::Direct);
    match (flag, block.filter(|_| uses_radius)) {
        (Some(r), Some(b)) => {
            if (r as f64 - b).abs() > 1e-6 * b.abs().max(1e-6) {
                eprintln!(
                    "warning: --radius {r} differs from the shader's params.radius = {b}: the truth \
                     is at R = {r} m while the shader gathers within {b} m (leave --radius out to \
                     measure against the shader's own radius)"
                );
            }
            (r, RadiusFrom::Flag)
        }
        (Some(r), None) => (r, RadiusFrom::Flag),
        (None, Some(b)) => (b as f32, RadiusFrom::Params),
        (None, None) => (f32::INFINITY, RadiusFrom::Default),
    }
}

pub fn run(a: &CheckArgs) -> Result<()> {
    if !(a.timeout > 0.0 && a.timeout.is_finite()) {
        bail!(
            "--timeout {}: must be a positive number of seconds",
            a.timeout
        );
    }
    if let Some(limit) = a.max_rmse
        && !(limit.is_finite() && limit >= 0.0)
    {
        bail!("--max-rmse {limit}: must be a non-negative number");
    }
    if !(0.0..=1.0).contains(&a.max_coverage_mismatch) {
        bail!(
            "--max-coverage-mismatch {}: must be a fraction in [0, 1]",
            a.max_coverage_mismatch
        );
    }
    let image = matches!(a.tested, Tested::Image(_));
    let views = a.views.unwrap_or(if image { 1 } else { 2 });
    let most = 1 + crate::lab_views::ORBITS.len();
    if !(1..=most).contains(&views) {
        bail!("--views {views}: must be 1 to {most} (the scene's camera, then its lab orbits)");
    }
    if image && views != 1 {
        bail!("--views {views}: an image is one view; --image takes --views 1");
    }
    if let Some(frames) = a.frames {
        watchdog(a.timeout);
        return super::check_frames::run(a, frames);
    }
    watchdog(a.timeout);
    let load = |name: &String| {
        scenes::load(&SceneArgs {
            scene: name.clone(),
            width: a.width,
            height: a.height,
        })
    };
    let truth_for = |radius: f32| {
        let definition = Definition {
            quantity: a.quantity,
            truth: AoTruthSettings {
                spp: a.truth.spp,
                seed: a.truth.seed,
                radius,
                weight: a.truth.weight.into(),
                falloff: a.truth.falloff.into(),
            },
            sources: a.truth.sources(),
            screen: match a.truth.visibility {
                crate::cli::TruthVisibility::Physical => None,
                crate::cli::TruthVisibility::Screen(v) => Some(v),
            },
        };
        definition
            .truth
            .validate()
            .context("ground-truth settings")?;
        anyhow::Ok(definition)
    };
    // Everything is computed before anything is written.
    let (tested, params, adapter, definition, radius_from, results) = match a.tested {
        Tested::Shader(path) => {
            let shader = load_shader(path, crate::check::output_of(a.quantity), a.sets)?;
            let like = match a.like {
                Some(name) => Some(lookup(name).ok_or_else(|| {
                    anyhow::anyhow!(
                        "--like {name}: not a technique (known: {})",
                        names().collect::<Vec<_>>().join(", ")
                    )
                })?),
                None => None,
            };
            let (mut radius, mut from) =
                truth_radius(a.truth.radius, shader.params.value("radius"), a.quantity);
            // A technique whose reach is in pixels has its truths at the registry's fixed R.
            if from == RadiusFrom::Default
                && let Some(TruthAt::FixedRadius(r)) = like.map(|t| t.truth_at())
            {
                (radius, from) = (r, RadiusFrom::Like);
            }
            let definition = truth_for(radius)?;
            let params = typed_params(&shader.params);
            let checker = Checker::new(shader)?;
            let mut results = Vec::new();
            for name in a.scenes {
                let scene = load(name)?;
                for (view, line) in lab_views(&scene, scene.width, scene.height)
                    .into_iter()
                    .take(views)
                {
                    let mut r = checker.scene(&view, &definition)?;
                    r.figures.view = line;
                    if let Some(t) = like {
                        r.figures.like = Some(checker.like(&r, &view, t)?);
                    }
                    if let Some(pixel) = a.probe {
                        r.figures.probe = Some(
                            checker
                                .probe(&view, &r, pixel)
                                .with_context(|| format!("--probe on {}", view.name))?,
                        );
                    }
                    results.push(r);
                }
            }
            (
                path,
                params,
                Some(checker.adapter()),
                definition,
                from,
                results,
            )
        }
        Tested::Image(path) => {
            if !a.sets.is_empty() || a.like.is_some() || a.probe.is_some() {
                bail!("--set, --like and --probe apply to a shader, not to --image");
            }
            if a.scenes.len() != 1 {
                bail!("--image is one view of one scene: give exactly one --scene");
            }
            let (radius, from) = truth_radius(a.truth.radius, None, a.quantity);
            if from == RadiusFrom::Default && a.quantity == Quantity::Ao {
                eprintln!(
                    "note: no --radius: the truth is at R = ∞ (an image has no parameter block \
                     to take its radius from); give --radius for the radius your pass gathers in"
                );
            }
            let definition = truth_for(radius)?;
            let image = read_exr(path).with_context(|| format!("reading {}", path.display()))?;
            let scene: Scene = load(&a.scenes[0])?;
            let result = check_image(&image, &scene, &definition)
                .with_context(|| path.display().to_string())?;
            if let Some(c) = &result.figures.coverage
                && c.mismatch > a.max_coverage_mismatch
            {
                bail!(
                    "{}: its coverage disagrees with the scene's G-buffer at {} of the scene's {} \
                     covered pixels ({:.2} %; --max-coverage-mismatch {}): {} covered only in the \
                     scene, {} only in the image{}. An image of another view, of another \
                     resolution's crop or turned upside down (EXR row 0 is the top row) \
                     disagrees so; check the camera (`ssgi gbuffer` writes it as \
                     <out>.camera.json), or give --max-coverage-mismatch to measure it anyway",
                    path.display(),
                    c.only_in_scene + c.only_in_image,
                    c.scene_covered,
                    100.0 * c.mismatch,
                    a.max_coverage_mismatch,
                    c.only_in_scene,
                    c.only_in_image,
                    if c.has_channel {
                        " (by its `A` channel)"
                    } else {
                        " (it has no `A` channel: every pixel counts as covered)"
                    }
                );
            }
            (
                path,
                serde_json::Map::new(),
                None,
                definition,
                from,
                vec![result],
            )
        }
    };
    let t = &definition.truth;
    let truth = TruthFacts {
        quantity: format!("{:?}", a.quantity).to_lowercase(),
        weight: format!("{:?}", t.weight).to_lowercase(),
        falloff: t.falloff.name().to_string(),
        radius_m: t.radius.is_finite().then_some(t.radius),
        radius_from: radius_from.describe().to_string(),
        sources: match a.truth.sources() {
            ssgi_reference::truth::direct::DirectSources::All => "all",
            ssgi_reference::truth::direct::DirectSources::LightsOnly => "lights-only",
            ssgi_reference::truth::direct::DirectSources::EnvironmentOnly => "environment-only",
        }
        .to_string(),
        spp: t.spp,
        seed: t.seed,
        definition: definition.name(),
    };
    let figures: Vec<Figures> = results.iter().map(|r| r.figures.clone()).collect();
    let gate = a.max_rmse.map(|limit| gate(limit, &figures));
    let stems = stems(&figures);
    let mut check = Check {
        format: "ssgi-check",
        version: FORMAT_VERSION,
        interface_version: VERSION,
        tested: TestedFacts {
            kind: if image { "image" } else { "shader" },
            path: tested.display().to_string(),
        },
        truth,
        params,
        adapter,
        gate,
        scenes: figures,
        files: Vec::new(),
    };
    if let Some(dir) = a.out {
        check.files = files(&stems);
        let text = serde_json::to_string_pretty(&check)?;
        let facts = PageFacts {
            tested: &check.tested.path,
            image,
            interface_version: check.interface_version,
            truth: &check.truth.definition,
            radius_from: &check.truth.radius_from,
            spp: check.truth.spp,
            adapter: check.adapter.as_deref(),
            params: &check.params,
        };
        let page = check_page::page(&facts, &check.scenes, &stems);
        write_files(dir, &results, &stems, &text, &page)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&check)?);
    } else {
        print_table(&check, image);
    }
    if let Some(g) = &check.gate
        && !g.passed
    {
        bail!("--max-rmse {} exceeded: {}", g.max, g.failures.join("; "));
    }
    Ok(())
}

/// The parameter block's members as JSON, each typed as declared.
fn typed_params(
    block: &ssgi_gpu::interface::ParamBlock,
) -> serde_json::Map<String, serde_json::Value> {
    use ssgi_gpu::interface::ParamType;
    block
        .params
        .iter()
        .map(|p| {
            let v = match p.ty {
                ParamType::U32 | ParamType::I32 => serde_json::Value::from(p.value as i64),
                ParamType::F32 => serde_json::Value::from(p.value as f32 as f64),
            };
            (p.name.clone(), v)
        })
        .collect()
}

/// `--max-rmse limit` on every view: the RMSE with the truth's noise removed, and the covered
/// pixels unwritten, not finite or out of range.
fn gate(limit: f64, views: &[Figures]) -> Gate {
    let failures: Vec<String> = views
        .iter()
        .filter_map(|s| {
            let broken = s.broken();
            (s.gated_rmse() > limit || broken > 0).then(|| {
                let mut faults = Vec::new();
                if let Some(n) = s.unwritten.filter(|&n| n > 0) {
                    faults.push(format!("{n} unwritten"));
                }
                if s.non_finite > 0 {
                    faults.push(format!("{} NaN or ±∞", s.non_finite));
                }
                if s.out_of_range > 0 {
                    faults.push(format!("{} out of range", s.out_of_range));
                }
                let extra = if faults.is_empty() {
                    String::new()
                } else {
                    format!(", covered pixels {}", faults.join(", "))
                };
                format!(
                    "{} ({}): RMSE−σ (the RMSE with the truth's noise removed) {:.4}{extra}",
                    s.scene,
                    s.view,
                    s.gated_rmse()
                )
            })
        })
        .collect();
    Gate {
        figure: "rmse_noise_removed",
        max: limit,
        passed: failures.is_empty(),
        failures,
    }
}

/// End the process with an error after `seconds`: GPU work cannot be cancelled, so a shader
/// that never finishes (a loop without end) would otherwise hang the check. Files are written
/// only after every scene ran, so nothing partial is left.
fn watchdog(seconds: f64) {
    std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_secs_f64(seconds));
        eprintln!(
            "error: ssgi check ran past --timeout {seconds} s (does the shader's loop end?); \
             nothing was written"
        );
        std::process::exit(3);
    });
}

/// Each view's file stem: `<scene>` for a scene's only view, `<scene>-view<k>` where a scene
/// has several.
fn stems(views: &[Figures]) -> Vec<String> {
    let mut out = Vec::new();
    let mut k = 0;
    for (i, f) in views.iter().enumerate() {
        let same = |j: usize| views.get(j).is_some_and(|g: &Figures| g.scene == f.scene);
        if i == 0 || !same(i - 1) {
            k = 0;
        }
        let several = (i > 0 && same(i - 1)) || same(i + 1);
        out.push(if several {
            format!("{}-view{k}", f.scene)
        } else {
            f.scene.clone()
        });
        k += 1;
    }
    out
}

/// Every file [`write_files`] writes, relative to the folder.
fn files(stems: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    for stem in stems {
        for f in [
            "tested.exr",
            "tested.png",
            "truth.exr",
            "truth.png",
            "error.png",
        ] {
            out.push(format!("{stem}-{f}"));
        }
    }
    out.extend(["check.json".to_string(), "index.html".to_string()]);
    out
}

/// Per view `<stem>-tested.exr`, `<stem>-truth.exr` (each with a PNG), `<stem>-error.png`;
/// `check.json` and `index.html`.
fn write_files(
    dir: &Path,
    results: &[SceneResult],
    stems: &[String],
    json: &str,
    page: &str,
) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    for (r, stem) in results.iter().zip(stems) {
        let truth_preview = ssgi_reference::image::png::Rgb8::preview(&r.truth)
            .ok_or_else(|| anyhow::anyhow!("the truth has neither Y nor RGB"))?;
        write_with_preview(
            &dir.join(format!("{stem}-tested.exr")),
            &r.tested,
            &r.tested_preview,
        )?;
        write_with_preview(
            &dir.join(format!("{stem}-truth.exr")),
            &r.truth,
            &truth_preview,
        )?;
        let heat: PathBuf = dir.join(format!("{stem}-error.png"));
        r.heatmap
            .write_png(&heat)
            .with_context(|| format!("writing {}", heat.display()))?;
    }
    std::fs::write(dir.join("check.json"), json).context("writing check.json")?;
    std::fs::write(dir.join("index.html"), page).context("writing index.html")
}

fn print_table(c: &Check, image: bool) {
    let what = if image {
        "(an image)".to_string()
    } else {
        format!("(pass interface v{})", c.interface_version)
    };
    println!(
        "{} {what} against the truth: {}, {} spp{}",
        c.tested.path,
        c.truth.definition,
        c.truth.spp,
        c.adapter
            .as_ref()
            .map(|a| format!("; on {a}"))
            .unwrap_or_default()
    );
    if matches!(c.truth.quantity.as_str(), "ao" | "direct") {
        println!("R from {}", c.truth.radius_from);
    }
    let dash = || "–".to_string();
    let opt = |v: Option<f64>, p: usize| v.map_or_else(dash, |v| format!("{v:.p$}"));
    let count = |v: Option<usize>| v.map_or_else(dash, |v| v.to_string());
    println!(
        "{:<30} {:>8} {:>8} {:>9} {:>8} {:>6} {:>6} {:>9} {:>8} {:>8} {:>8} {:>8}",
        "scene (view)",
        "pixels",
        "RMSE",
        "RMSE−σ",
        "bias",
        "SSIM",
        "FLIP",
        "unwritten",
        "NaN/inf",
        "range",
        "outside",
        "GPU ms"
    );
    for s in &c.scenes {
        let view = if s.view == "the scene's camera" {
            s.scene.clone()
        } else {
            let degrees = s
                .view
                .split_whitespace()
                .find(|w| w.ends_with('°'))
                .unwrap_or("?");
            format!("{} (orbit {degrees})", s.scene)
        };
        println!(
            "{:<30} {:>8} {:>8.4} {:>9} {:>+8.4} {:>6.3} {:>6.3} {:>9} {:>8} {:>8} {:>8} {:>8}",
            view,
            s.pixels,
            s.rmse,
            opt(s.rmse_noise_removed, 4),
            s.bias,
            s.ssim,
            s.flip,
            count(s.unwritten),
            s.non_finite,
            s.out_of_range,
            count(s.written_uncovered),
            opt(s.gpu_ms, 1)
        );
        for (what, at) in [
            ("unwritten", &s.unwritten_at),
            ("NaN/inf", &s.non_finite_at),
            ("out of range", &s.out_of_range_at),
        ] {
            if !at.is_empty() {
                let list: Vec<String> = at.iter().map(|[x, y]| format!("{x},{y}")).collect();
                println!(
                    "{:<30} {what} at {} (--probe X,Y shows what the shader did there)",
                    "",
                    list.join(" ")
                );
            }
        }
        if let Some(cov) = &s.coverage {
            println!(
                "{:<30} coverage: the scene's G-buffer {} pixels, the image {}{}; {} only in the \
                 scene, {} only in the image ({:.3} %)",
                "",
                cov.scene_covered,
                cov.image_covered,
                if cov.has_channel {
                    " (its A channel)"
                } else {
                    " (no A channel: all)"
                },
                cov.only_in_scene,
                cov.only_in_image,
                100.0 * cov.mismatch
            );
        }
        if let Some(p) = &s.like {
            println!(
                "{:<30} against {}'s CPU reference ({}): max {:.2e}, mean {:.2e}, p99.9 {:.2e}",
                "", p.technique, p.settings, p.max_abs, p.mean_abs, p.p999
            );
        }
        if let Some(p) = &s.probe {
            print_probe(p);
        }
    }
    if let Some(g) = &c.gate {
        println!(
            "gate: RMSE−σ ≤ {} and no broken pixel: {}",
            g.max,
            if g.passed { "passed" } else { "FAILED" }
        );
    }
}

fn print_probe(p: &crate::check::PixelProbe) {
    let [x, y] = p.pixel;
    if !p.covered {
        println!("  probe ({x}, {y}): no surface seen there");
        return;
    }
    let list = |v: &[f32]| {
        v.iter()
            .map(|x| format!("{x:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!(
        "  probe ({x}, {y}): shader {}, truth {} ± {} (95%), {} records",
        list(&p.value),
        list(&p.truth),
        list(&p.ci95),
        p.made
    );
    for (i, r) in p.records.iter().enumerate() {
        let f = |v: [f32; 4]| v.map(|x| format!("{x:9.4}")).join(" ");
        println!("  {i:>4} {:<8} a {}   b {}", r.kind, f(r.a), f(r.b));
    }
}
