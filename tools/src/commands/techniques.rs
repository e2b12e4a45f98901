//! `ssgi techniques`: every technique of the registry with its family, table, truths and
//! settings (key, type, unit, accepted values, default, doc), as text or JSON.

use anyhow::Result;
use serde::Serialize;

use ssgi_reference::settings::Settings;
use ssgi_reference::temporal::accumulate::TemporalSettings;

use crate::techniques::{Family, REGISTRY, TruthAt};

#[derive(Serialize)]
struct TechniqueInfo {
    name: &'static str,
    doc: &'static str,
    family: Family,
    /// The scene-file table and `--set` prefix.
    table: &'static str,
    in_report: bool,
    /// The truths at the technique's defaults (the matched one can depend on a setting).
    physical_truth: String,
    matched_truth: String,
    /// What the truths are at: `{"shared_radius": "radius"}` (that setting is R),
    /// `{"fixed_radius": 0.5}` (a reach in pixels, its truths at this R) or `"no_radius"`.
    truth_at: TruthAtInfo,
    /// Whether either truth depends on the occlusion radius at all (the bounce and the lights'
    /// light do not, whatever the technique's own radius setting).
    truths_use_radius: bool,
    /// The count the report's error-against-cost study varies.
    cost_count: Option<&'static str>,
    /// The flag that turns its blur off.
    blur: Option<&'static str>,
    /// What its probe mode records.
    probes: Vec<&'static str>,
    /// What it needs from the scene (`lights`).
    needs: Vec<&'static str>,
    settings: Vec<KeyRow>,
    /// The shared stages it can put after itself (`ssgi sequence --accumulate`), each its
    /// table and keys.
    stages: Vec<StageInfo>,
}

#[derive(Serialize)]
struct StageInfo {
    table: &'static str,
    doc: &'static str,
    settings: Vec<KeyRow>,
}

/// The shared stages: the temporal accumulation (`ssgi_reference::temporal::accumulate`).
fn stages() -> Vec<StageInfo> {
    let defaults = TemporalSettings::default();
    let values = ssgi_reference::settings::rows(&defaults).unwrap_or_default();
    vec![StageInfo {
        table: TemporalSettings::TABLE,
        doc: "temporal accumulation: the history reprojected by the motion vectors, rejected \
              where depth or normal disagree, clipped to the current 3×3 neighbourhood's mean ± γσ \
              (Salvi 2016), blended with max(1/(n + 1), α)",
        settings: TemporalSettings::KEYS
            .iter()
            .flat_map(|k| k.iter())
            .map(|k| KeyRow {
                key: k.name,
                kind: k.range.type_name(),
                unit: k.unit,
                range: k.range.text(),
                bounds: k.range.bounds(),
                default: values
                    .iter()
                    .find(|(n, _)| *n == k.name)
                    .map(|(_, v)| v.clone())
                    .unwrap_or_default(),
                fixed: None,
                doc: k.doc,
            })
            .collect(),
    }]
}

#[derive(Serialize)]
#[serde(rename_all = "snake_case")]
enum TruthAtInfo {
    SharedRadius(&'static str),
    FixedRadius(f32),
    NoRadius,
}

#[derive(Serialize)]
struct KeyRow {
    key: &'static str,
    #[serde(rename = "type")]
    kind: &'static str,
    unit: &'static str,
    /// The accepted values (`> 0`, `in 1..=256`, `in [-1, 1]`; empty for a bool).
    range: String,
    /// The closed numeric bounds, where the range has both.
    bounds: Option<(f64, f64)>,
    default: String,
    /// Why the technique pins this key, if it does.
    fixed: Option<&'static str>,
    doc: &'static str,
}

fn list() -> Vec<TechniqueInfo> {
    REGISTRY
        .iter()
        .map(|t| {
            let d = t.defaults();
            TechniqueInfo {
                name: t.name(),
                doc: t.doc(),
                family: t.family(),
                table: t.table(),
                in_report: t.in_report(),
                physical_truth: d.physical_truth().name(),
                matched_truth: d.matched_truth().name(),
                truth_at: match t.truth_at() {
                    TruthAt::SharedRadius(k) => TruthAtInfo::SharedRadius(k),
                    TruthAt::FixedRadius(r) => TruthAtInfo::FixedRadius(r),
                    TruthAt::NoRadius => TruthAtInfo::NoRadius,
                },
                truths_use_radius: d.physical_truth().uses_radius()
                    || d.matched_truth().uses_radius(),
                cost_count: t.cost_count(),
                blur: t.blur(),
                probes: t.probes().iter().map(|p| p.tag()).collect(),
                needs: if t.needs().lights {
                    vec!["lights"]
                } else {
                    vec![]
                },
                settings: t
                    .keys()
                    .into_iter()
                    .map(|k| KeyRow {
                        key: k.key.name,
                        kind: k.key.range.type_name(),
                        unit: k.key.unit,
                        range: k.key.range.text(),
                        bounds: k.key.range.bounds(),
                        default: k.default,
                        fixed: k.fixed,
                        doc: k.key.doc,
                    })
                    .collect(),
                stages: stages(),
            }
        })
        .collect()
}

pub fn run(json: bool) -> Result<()> {
    let list = list();
    if json {
        println!("{}", serde_json::to_string_pretty(&list)?);
        return Ok(());
    }
    for t in &list {
        println!("{} — {}", t.name, t.doc);
        println!(
            "  {} · table [{}] · compared with {} (physical) and {} (its definition){}",
            t.family.title(),
            t.table,
            t.physical_truth,
            t.matched_truth,
            if t.in_report {
                ""
            } else {
                " · not in the report"
            }
        );
        let at = match &t.truth_at {
            TruthAtInfo::SharedRadius(k) => format!("truths at R = its `{k}`"),
            TruthAtInfo::FixedRadius(r) => format!("truths at R = {r} m (its reach is in pixels)"),
            TruthAtInfo::NoRadius => "truths need no radius".to_string(),
        };
        let needs = if t.needs.is_empty() {
            String::new()
        } else {
            format!(" · needs {}", t.needs.join(", "))
        };
        println!("  {at}{needs}");
        let width = t.settings.iter().map(|k| k.key.len()).max().unwrap_or(0);
        for k in &t.settings {
            let unit = if k.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", k.unit)
            };
            let pinned = k
                .fixed
                .map(|w| format!(" (pinned: {w})"))
                .unwrap_or_default();
            let accepted = format!("{} {}", k.kind, k.range);
            println!(
                "    {:width$} = {}{unit}  [{}]  {}{pinned}",
                k.key,
                k.default,
                accepted.trim_end(),
                k.doc
            );
        }
        println!();
    }
    for stage in stages() {
        println!(
            "stage [{}] (any technique, `ssgi sequence --accumulate`) — {}",
            stage.table, stage.doc
        );
        for k in &stage.settings {
            let accepted = format!("{} {}", k.kind, k.range);
            println!(
                "    {:18} = {}  [{}]  {}",
                k.key,
                k.default,
                accepted.trim_end(),
                k.doc
            );
        }
        println!();
    }
    println!(
        "Set a key in the scene file's table (`[ssao] radius = 0.3`, `[temporal] alpha = 0.05`) \
         or with `--set key=value` (`--set temporal.alpha=0.05`)."
    );
    Ok(())
}
