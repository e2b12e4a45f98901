//! Figures in the README and `docs/`, rendered from the JSON the tools write.
//!
//! No number in the README or the docs is typed by hand: each table, and each figure quoted in
//! prose, sits between two markers and is rendered from a JSON file in `docs/data/` that
//! `ssgi report`, `ssgi bench`, `ssgi techniques`, `scripts/accuracy-table.sh` or
//! `tools/threejs/measure.mjs`
//! wrote (`scripts/refresh-figures.sh` runs them all and copies their JSON there):
//!
//! ```text
//! <!-- figure: ao-errors report-cornell-box report-courtyard -->
//! | scene | technique | … |
//! <!-- /figure -->
//! … lowers the error to <!-- figure: value report-spots ssdo_prefilter.rows[samples=8,prefilter=true].blurred.rmse .3 -->0.069<!-- /figure --> …
//! ```
//!
//! The marker's first word names the figure ([`FIGURES`]); the rest are its arguments, most of
//! them data files named without `docs/data/` and `.json`. `docs-figures` rewrites every block
//! from its data; `docs-figures --check` (run by `tests/docs_figures.rs`) changes nothing and
//! fails, naming the file, line and figure, where a block no longer matches its JSON.

mod accuracy;
mod bench;
mod data;
mod format;
mod markers;
mod report;
mod rsm;
mod sequence;
mod ssdo;
mod techniques;
mod threejs;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

pub use data::Data;
pub use markers::{Block, blocks};

/// A figure: its name in the marker, what it shows, and how it is rendered from its
/// arguments.
pub struct Figure {
    pub name: &'static str,
    pub about: &'static str,
    pub render: fn(&mut Data, &[&str]) -> Result<String>,
}

/// Every figure a marker may name.
pub const FIGURES: &[Figure] = &[
    Figure {
        name: "value",
        about: "one number: FILE PATH FORMAT (FORMAT: .3 fixed, +.3 signed, %1 per cent, x1 ratio, ms)",
        render: format::value_figure,
    },
    Figure {
        name: "text",
        about: "one string or whole number as the JSON has it: FILE PATH",
        render: format::text_figure,
    },
    Figure {
        name: "ratio",
        about: "the ratio of two numbers: FILE PATH_A PATH_B FORMAT",
        render: format::ratio_figure,
    },
    Figure {
        name: "machine",
        about: "the machine and adapter a report or bench ran on: FILE",
        render: report::machine,
    },
    Figure {
        name: "ao-errors",
        about: "each AO technique's error against its truths, from reports: FILE...",
        render: report::ao_errors,
    },
    Figure {
        name: "light-errors",
        about: "each light technique's error against its truths and its times, from reports: FILE...",
        render: report::light_errors,
    },
    Figure {
        name: "error-summary",
        about: "the README's table: every technique's RMSE against the physical truth on each report's scene: FILE...",
        render: report::summary,
    },
    Figure {
        name: "ssdo-prefilter",
        about: "SSDO with and without the prefiltered sky, from a report of a scene whose sky is a map: FILE",
        render: ssdo::prefilter,
    },
    Figure {
        name: "rsm-split",
        about: "each RSM technique's error split into sampling, discretisation and visibility: FILE...",
        render: rsm::split,
    },
    Figure {
        name: "rsm-occlusion",
        about: "each RSM technique with and without ray-marched occlusion: FILE",
        render: rsm::occlusion,
    },
    Figure {
        name: "rsm-cutoff",
        about: "shooting's cut-off sweep with the rectangle and the 3D volume: FILE",
        render: rsm::cutoff,
    },
    Figure {
        name: "rsm-splatting",
        about: "full- against multi-resolution splatting at each VPL stride: FILE...",
        render: rsm::splatting,
    },
    Figure {
        name: "bench-scenes",
        about: "BVH build, G-buffers and ray rates per scene: FILE",
        render: bench::scenes,
    },
    Figure {
        name: "bench-techniques",
        about: "every technique's CPU and GPU time per scene: FILE",
        render: bench::techniques,
    },
    Figure {
        name: "bench-temporal",
        about: "the motion vectors, the accumulation stage and a sequence's truth per frame: FILE",
        render: bench::temporal,
    },
    Figure {
        name: "bench-volume",
        about: "shooting with the 3D volume against the rectangle: FILE",
        render: bench::volume,
    },
    Figure {
        name: "accuracy-presets",
        about: "the presets `ssgi tune` found for the accuracy table: FILE",
        render: accuracy::presets,
    },
    Figure {
        name: "accuracy-rows",
        about: "every AO technique at its defaults and tuned on every built-in scene: FILE",
        render: accuracy::rows,
    },
    Figure {
        name: "technique-list",
        about: "every technique of the registry, its family and what it computes: FILE (ssgi techniques --json)",
        render: techniques::list,
    },
    Figure {
        name: "technique-truths",
        about: "each technique's physical truth, its own definition's and what they are at: FILE",
        render: techniques::truths,
    },
    Figure {
        name: "sequence-table",
        about: "every row's error over a sequence: instability, the truth's noise, flicker, lag: FILE (ssgi sequence's sequence.json)",
        render: sequence::table,
    },
    Figure {
        name: "sequence-convergence",
        about: "each row's RMSE at the given frames of a sequence: FILE FRAME...",
        render: sequence::convergence,
    },
    Figure {
        name: "threejs",
        about: "three.js's AO passes measured by check --image: FILE",
        render: threejs::table,
    },
];

/// The Markdown files whose figures are rendered: the README and every page of `docs/`.
pub fn documents(root: &Path) -> Result<Vec<PathBuf>> {
    let mut files = vec![root.join("README.md")];
    let docs = root.join("docs");
    let mut pages: Vec<PathBuf> = std::fs::read_dir(&docs)
        .with_context(|| format!("cannot read {}", docs.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    pages.sort();
    files.extend(pages);
    Ok(files)
}

/// One block whose text is not what its data renders.
#[derive(Debug)]
pub struct Stale {
    pub file: PathBuf,
    pub line: usize,
    pub figure: String,
}

/// Render every figure of `text` (the file `name`) from `data`: the new text and the blocks
/// that changed.
pub fn render_document(name: &Path, text: &str, data: &mut Data) -> Result<(String, Vec<Stale>)> {
    let mut out = String::with_capacity(text.len());
    let mut stale = Vec::new();
    let mut at = 0;
    for block in blocks(text).with_context(|| format!("{}", name.display()))? {
        let words: Vec<&str> = block.spec.split_whitespace().collect();
        let Some((&figure_name, args)) = words.split_first() else {
            bail!(
                "{}:{}: a figure marker names no figure",
                name.display(),
                block.line
            );
        };
        let figure = FIGURES
            .iter()
            .find(|f| f.name == figure_name)
            .ok_or_else(|| {
                let names: Vec<&str> = FIGURES.iter().map(|f| f.name).collect();
                anyhow::anyhow!(
                    "{}:{}: no figure `{figure_name}` (figures: {})",
                    name.display(),
                    block.line,
                    names.join(", ")
                )
            })?;
        let rendered = (figure.render)(data, args).with_context(|| {
            format!("{}:{}: figure `{}`", name.display(), block.line, block.spec)
        })?;
        // A block on its own lines holds its table between newlines; an inline one holds the
        // bare value.
        let body = if block.inline {
            rendered.trim_end().to_string()
        } else {
            format!("\n{}\n", rendered.trim_end())
        };
        if text[block.body.clone()] != body {
            stale.push(Stale {
                file: name.to_path_buf(),
                line: block.line,
                figure: block.spec.clone(),
            });
        }
        out.push_str(&text[at..block.body.start]);
        out.push_str(&body);
        at = block.body.end;
    }
    out.push_str(&text[at..]);
    Ok((out, stale))
}

/// Render every document under `root`; with `write`, rewrite those that changed. Returns the
/// stale blocks and the number of figures rendered.
pub fn run(root: &Path, write: bool) -> Result<(Vec<Stale>, usize)> {
    let mut data = Data::new(root.join("docs/data"));
    let mut stale = Vec::new();
    let mut count = 0;
    for file in documents(root)? {
        let text = std::fs::read_to_string(&file)
            .with_context(|| format!("cannot read {}", file.display()))?;
        let relative = file.strip_prefix(root).unwrap_or(&file).to_path_buf();
        count += blocks(&text)
            .with_context(|| format!("{}", relative.display()))?
            .len();
        let (new, changed) = render_document(&relative, &text, &mut data)?;
        if write && !changed.is_empty() {
            std::fs::write(&file, new)
                .with_context(|| format!("cannot write {}", file.display()))?;
        }
        stale.extend(changed);
    }
    Ok((stale, count))
}
