//! `ssgi check`: a user's WGSL pass (pass interface v1, `docs/pass-interface-v1.md`), or an
//! image their engine rendered, measured against the ray-traced truth of the stated definition
//! on each scene (the library is `crate::check`). Prints a table or JSON, writes the images,
//! truths and signed-error heatmaps with `--out`, and with `--max-rmse` fails when a scene's
//! error exceeds it or the shader left covered pixels unwritten or not finite.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde::Serialize;
use ssgi_reference::image::exr::read_exr;
use ssgi_reference::truth::ao::AoTruthSettings;

use crate::check::{Checker, Definition, Figures, SceneResult, VERSION, check_image, load_shader};
use crate::cli::{AoArgs, Quantity, SceneArgs};
use crate::commands::check_page::{self, PageFacts};
use crate::output::write_with_preview;
use crate::scenes;
use crate::techniques::{lookup, names};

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
    pub json: bool,
    pub out: Option<&'a Path>,
}

#[derive(Serialize)]
struct Check {
    interface_version: u32,
    /// The shader or image checked.
    tested: String,
    quantity: String,
    /// The truth's definition.
    truth: String,
    spp: u32,
    /// The shader's parameter block as run.
    params: Vec<(String, f64)>,
    adapter: Option<String>,
    scenes: Vec<Figures>,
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
    watchdog(a.timeout);
    let definition = Definition {
        quantity: a.quantity,
        truth: AoTruthSettings {
            spp: a.truth.spp,
            seed: a.truth.seed,
            radius: a.truth.radius,
            weight: a.truth.weight.into(),
            falloff: a.truth.falloff.into(),
        },
        sources: a.truth.sources(),
    };
    definition
        .truth
        .validate()
        .context("ground-truth settings")?;
    let load = |name: &String| {
        scenes::load(&SceneArgs {
            scene: name.clone(),
            width: a.width,
            height: a.height,
        })
    };
    // Everything is computed before anything is written.
    let (tested, params, adapter, results) = match a.tested {
        Tested::Shader(path) => {
            let shader = load_shader(path, definition.output(), a.sets)?;
            let params = shader
                .params
                .params
                .iter()
                .map(|p| (p.name.clone(), p.value))
                .collect();
            let like = match a.like {
                Some(name) => Some(lookup(name).ok_or_else(|| {
                    anyhow::anyhow!(
                        "--like {name}: not a technique (known: {})",
                        names().collect::<Vec<_>>().join(", ")
                    )
                })?),
                None => None,
            };
            let checker = Checker::new(shader)?;
            let mut results = Vec::new();
            for name in a.scenes {
                let scene = load(name)?;
                let mut r = checker.scene(&scene, &definition)?;
                if let Some(t) = like {
                    r.figures.like = Some(checker.like(&r, &scene, t)?);
                }
                if let Some(pixel) = a.probe {
                    r.figures.probe = Some(
                        checker
                            .probe(&scene, &r, pixel)
                            .with_context(|| format!("--probe on {}", scene.name))?,
                    );
                }
                results.push(r);
            }
            (path, params, Some(checker.adapter()), results)
        }
        Tested::Image(path) => {
            if !a.sets.is_empty() || a.like.is_some() || a.probe.is_some() {
                bail!("--set, --like and --probe apply to a shader, not to --image");
            }
            if a.scenes.len() != 1 {
                bail!("--image is one view of one scene: give exactly one --scene");
            }
            let image = read_exr(path).with_context(|| format!("reading {}", path.display()))?;
            let result = check_image(&image, &load(&a.scenes[0])?, &definition)
                .with_context(|| path.display().to_string())?;
            (path, vec![], None, vec![result])
        }
    };
    let check = Check {
        interface_version: VERSION,
        tested: tested.display().to_string(),
        quantity: format!("{:?}", a.quantity).to_lowercase(),
        truth: definition.name(),
        spp: a.truth.spp,
        params,
        adapter,
        scenes: results.iter().map(|r| r.figures.clone()).collect(),
    };
    let text = serde_json::to_string_pretty(&check)?;
    if let Some(dir) = a.out {
        let facts = PageFacts {
            tested: &check.tested,
            interface_version: check.interface_version,
            truth: &check.truth,
            spp: check.spp,
            adapter: check.adapter.as_deref(),
            params: &check.params,
        };
        let page = check_page::page(&facts, &check.scenes);
        write_files(dir, &results, &text, &page)?;
    }
    if a.json {
        println!("{text}");
    } else {
        print_table(&check);
    }
    if let Some(limit) = a.max_rmse {
        let failing: Vec<String> = check
            .scenes
            .iter()
            .filter_map(|s| {
                let broken = s.unwritten + s.non_finite;
                (s.gated_rmse() > limit || broken > 0).then(|| {
                    let extra = if broken > 0 {
                        format!(", {broken} covered pixels unwritten or not finite")
                    } else {
                        String::new()
                    };
                    format!("{}: RMSE {:.4}{extra}", s.scene, s.gated_rmse())
                })
            })
            .collect();
        if !failing.is_empty() {
            bail!("--max-rmse {limit} exceeded: {}", failing.join("; "));
        }
    }
    Ok(())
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

/// Per scene `<scene>-tested.exr`, `<scene>-truth.exr` (each with a PNG), `<scene>-error.png`;
/// `check.json` and `index.html`.
fn write_files(dir: &Path, results: &[SceneResult], json: &str, page: &str) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    for r in results {
        let stem = &r.figures.scene;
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

fn print_table(c: &Check) {
    println!(
        "{} (pass interface v{}) against the truth: {}, {} spp{}",
        c.tested,
        c.interface_version,
        c.truth,
        c.spp,
        c.adapter
            .as_ref()
            .map(|a| format!("; on {a}"))
            .unwrap_or_default()
    );
    println!(
        "{:<18} {:>8} {:>8} {:>9} {:>8} {:>6} {:>6} {:>9} {:>8} {:>8} {:>8}",
        "scene",
        "pixels",
        "RMSE",
        "RMSE−σ",
        "bias",
        "SSIM",
        "FLIP",
        "unwritten",
        "NaN/inf",
        "outside",
        "GPU ms"
    );
    for s in &c.scenes {
        let opt = |v: Option<f64>, p: usize| v.map_or("–".to_string(), |v| format!("{v:.p$}"));
        println!(
            "{:<18} {:>8} {:>8.4} {:>9} {:>+8.4} {:>6.3} {:>6.3} {:>9} {:>8} {:>8} {:>8}",
            s.scene,
            s.pixels,
            s.rmse,
            opt(s.rmse_noise_removed, 4),
            s.bias,
            s.ssim,
            s.flip,
            s.unwritten,
            s.non_finite,
            s.written_uncovered,
            opt(s.gpu_ms, 1)
        );
        if let Some(p) = &s.like {
            println!(
                "{:<18} against {}'s CPU reference ({}): max {:.2e}, mean {:.2e}, p99.9 {:.2e}",
                "", p.technique, p.settings, p.max_abs, p.mean_abs, p.p999
            );
        }
        if let Some(p) = &s.probe {
            print_probe(p);
        }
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
