//! The error over time, from `ssgi sequence`'s `sequence.json` (`docs/data/sequence-*.json`).

use anyhow::{Result, bail};

use super::data::{self, Data};
use super::format::{Format, Table};

/// `sequence-table FILE`: every row's figures over the sequence: the truth's mean, RMSE,
/// instability beside the truth's noise, the excess (absolute and relative to the truth's
/// mean), flicker, and the lag figures.
pub fn table(data: &mut Data, args: &[&str]) -> Result<String> {
    let [file] = args else {
        bail!("`sequence-table` takes FILE")
    };
    let v = data.file(file)?;
    let mut t = Table::new(&[
        "row",
        "truth mean",
        "RMSE",
        "instability",
        "truth noise",
        "excess",
        "excess / mean",
        "flicker",
        "RMSE, disoccluded < K frames",
        "RMSE, the rest",
    ]);
    for r in data::list(v, "rows")? {
        let f = data::get(r, "figures")?;
        let mean = data::num(f, "truth_mean")?;
        let excess = data::num(f, "excess_instability")?;
        t.row(vec![
            format!("`{}`", data::text(r, "name")?),
            Format::Fixed(3).write(mean),
            Format::Fixed(4).write(data::num(f, "rmse")?),
            Format::Fixed(4).write(data::num(f, "instability")?),
            Format::Fixed(4).write(data::num(f, "truth_noise")?),
            Format::Fixed(4).write(excess),
            if mean > 0.0 {
                Format::Percent(1).write(excess / mean)
            } else {
                "—".into()
            },
            Format::Fixed(4).write(data::num(f, "flicker")?),
            Format::Fixed(4).cell(data::opt_num(f, "rmse_recent")?),
            Format::Fixed(4).cell(data::opt_num(f, "rmse_settled")?),
        ])?;
    }
    Ok(t.to_string())
}

/// `sequence-convergence FILE FRAME...`: each row's RMSE at the given frame indices (a still
/// view's convergence).
pub fn convergence(data: &mut Data, args: &[&str]) -> Result<String> {
    let Some((file, frames)) = args.split_first() else {
        bail!("`sequence-convergence` takes FILE FRAME...")
    };
    let frames: Vec<usize> = frames
        .iter()
        .map(|f| {
            f.parse()
                .map_err(|_| anyhow::anyhow!("frame `{f}` is not a whole number"))
        })
        .collect::<Result<_>>()?;
    if frames.is_empty() {
        bail!("`sequence-convergence` takes FILE FRAME...");
    }
    let v = data.file(file)?;
    let head: Vec<String> = std::iter::once("row".to_string())
        .chain(frames.iter().map(|f| format!("frame {f}")))
        .collect();
    let head: Vec<&str> = head.iter().map(|s| s.as_str()).collect();
    let mut t = Table::new(&head);
    for r in data::list(v, "rows")? {
        let per_frame = data::list(r, "figures.frames")?;
        let mut cells = vec![format!("`{}`", data::text(r, "name")?)];
        for &k in &frames {
            let f = per_frame
                .get(k)
                .ok_or_else(|| anyhow::anyhow!("{file} has no frame {k}"))?;
            cells.push(Format::Fixed(4).write(data::num(f, "rmse")?));
        }
        t.row(cells)?;
    }
    Ok(t.to_string())
}
