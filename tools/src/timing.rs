//! Medians of repeated runs: the one way `report` and `bench` time anything.

use anyhow::Result;

/// The report times a pass by its first run alone when that run exceeds this (ms): such a
/// pass varies by a few per cent from run to run (the Cornell box's RSM gather: 462, 473 and
/// 474 ms in three reports), little beside its length, and two more runs of every such pass
/// would add a sixth to the report's time on 2 cores.
pub const ONCE_OVER_MS: f64 = 250.0;

/// The median of `v` (the upper one of an even count); `v` must not be empty.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The median of `reps` measurements `f` returns (ms, or any unit), stopping after the first
/// when it exceeds `once_over`: a long pass's run-to-run spread is small beside it, and
/// repeating it would multiply a report's time.
pub fn median_of(
    reps: usize,
    once_over: Option<f64>,
    mut f: impl FnMut() -> Result<f64>,
) -> Result<f64> {
    let first = f()?;
    if once_over.is_some_and(|limit| first > limit) {
        return Ok(first);
    }
    let mut v = vec![first];
    for _ in 1..reps.max(1) {
        v.push(f()?);
    }
    Ok(median(v))
}
