//! Figures from `ssgi bench --json`: per scene, per technique, and shooting's 3D volume.
//!
//! A GPU time measured by wall clock (a software adapter, or one without timestamps) is
//! marked `(wall)`, as the bench marks it.

use anyhow::{Result, bail};
use serde_json::Value;

use super::data::{self, Data};
use super::format::{Format, Table};

fn bench<'a>(data: &'a mut Data, args: &[&str], figure: &str) -> Result<&'a Value> {
    let [file] = args else {
        bail!("`{figure}` takes FILE")
    };
    let v = data.file(file)?;
    data::list(v, "scenes")?;
    Ok(v)
}

/// A GPU time `{ms, method}` or null.
fn gpu_ms(v: &Value, path: &str) -> Result<String> {
    let t = data::get(v, path)?;
    if t.is_null() {
        return Ok(String::new());
    }
    let ms = data::num(t, "ms")?;
    let wall = data::text(t, "method")? == "wall-clock";
    Ok(format!(
        "{}{}",
        Format::Fixed(1).write(ms),
        if wall { " (wall)" } else { "" }
    ))
}

/// The rays-per-second figure of the AO truth at `radius` (null: R = ∞).
fn ao_rate(scene: &Value, radius: Option<f64>) -> Result<String> {
    for a in data::list(scene, "ao")? {
        if data::opt_num(a, "radius")? == radius {
            return Ok(Format::Millions(1).write(data::num(a, "rays_per_second")?));
        }
    }
    bail!("no AO truth at radius {radius:?} in the bench");
}

/// `bench-scenes FILE`.
pub fn scenes(data: &mut Data, args: &[&str]) -> Result<String> {
    let v = bench(data, args, "bench-scenes")?;
    let (w, h) = (data::num(v, "width")?, data::num(v, "height")?);
    let cpu_gbuffer = format!("CPU G-buffer {w}×{h} ms");
    let mut t = Table::new(&[
        "scene",
        "triangles",
        "BVH build ms",
        &cpu_gbuffer,
        "GPU G-buffer ms",
        "AO truth rays/s, R = 0.5 m",
        "AO truth rays/s, R = ∞",
        "any-hit rays/s",
        "closest-hit rays/s",
        "GPU any-hit / closest-hit rays/s",
    ]);
    let m1 = Format::Millions(1);
    let m2 = Format::Millions(2);
    for s in data::list(v, "scenes")? {
        let gpu_rays = if data::get(s, "gpu_rays")?.is_null() {
            String::new()
        } else {
            format!(
                "{} / {}",
                m2.write(data::num(s, "gpu_rays.any_hit_per_second")?),
                m2.write(data::num(s, "gpu_rays.closest_hit_per_second")?)
            )
        };
        t.row(vec![
            data::text(s, "scene")?.to_string(),
            format!("{}", data::num(s, "triangles")?),
            Format::Fixed(1).write(data::num(s, "bvh_build_ms")?),
            Format::Fixed(1).write(data::num(s, "gbuffer_cpu_ms")?),
            gpu_ms(s, "gbuffer_gpu")?,
            ao_rate(s, Some(0.5))?,
            ao_rate(s, None)?,
            m1.write(data::num(s, "rays.any_hit_per_second")?),
            m1.write(data::num(s, "rays.closest_hit_per_second")?),
            gpu_rays,
        ])?;
    }
    Ok(t.to_string())
}

/// `bench-techniques FILE`: every technique per scene, at the bench's settings (in the JSON's
/// `settings`; blur included).
pub fn techniques(data: &mut Data, args: &[&str]) -> Result<String> {
    let v = bench(data, args, "bench-techniques")?;
    let mut t = Table::new(&[
        "scene",
        "technique",
        "VPLs",
        "CPU ms",
        "GPU ms",
        "CPU / GPU",
    ]);
    for s in data::list(v, "scenes")? {
        let scene = data::text(s, "scene")?;
        for r in data::list(s, "techniques")? {
            t.row(vec![
                scene.to_string(),
                data::text(r, "technique")?.to_string(),
                data::opt_num(r, "vpls")?
                    .map(|n| format!("{n}"))
                    .unwrap_or_default(),
                Format::Fixed(0).write(data::num(r, "cpu_ms")?),
                gpu_ms(r, "gpu")?,
                Format::Fixed(2).cell(data::opt_num(r, "cpu_over_gpu")?),
            ])?;
        }
    }
    Ok(t.to_string())
}

/// `bench-volume FILE`: the (pixel, VPL) pairs shooting evaluates with the rectangle and
/// with the 3D volume, at each cut-off, on the bench's volume scene.
pub fn volume(data: &mut Data, args: &[&str]) -> Result<String> {
    let v = bench(data, args, "bench-volume")?;
    let mut t = Table::new(&[
        "scene",
        "cut-off",
        "pairs, rectangle",
        "pairs, volume",
        "saved",
    ]);
    let m1 = Format::Millions(1);
    for s in data::list(v, "scenes")? {
        for w in data::list(s, "volume_work")? {
            t.row(vec![
                data::text(s, "scene")?.to_string(),
                Format::Percent(0).write(data::num(w, "cutoff")?),
                m1.write(data::num(w, "work.rectangle")?),
                m1.write(data::num(w, "work.volume")?),
                Format::Percent(0).write(data::num(w, "saved")?),
            ])?;
        }
    }
    if t.is_empty() {
        bail!("the bench measured no volume work");
    }
    Ok(t.to_string())
}

/// `bench-temporal FILE`: per scene, the motion vectors and the accumulation stage on one frame
/// (CPU and GPU), and a sequence's truth per frame.
pub fn temporal(data: &mut Data, args: &[&str]) -> Result<String> {
    let v = bench(data, args, "bench-temporal")?;
    let mut t = Table::new(&[
        "scene",
        "motion vectors, CPU ms",
        "GPU ms",
        "accumulation, CPU ms",
        "GPU ms",
        "a sequence's truth per frame, ms (BVH build + AO truth at R = 0.5 m)",
    ]);
    for s in data::list(v, "scenes")? {
        t.row(vec![
            format!("`{}`", data::text(s, "scene")?),
            Format::Fixed(2).write(data::num(s, "temporal.reproject_cpu_ms")?),
            gpu_ms(s, "temporal.reproject_gpu")?,
            Format::Fixed(2).write(data::num(s, "temporal.accumulate_cpu_ms")?),
            gpu_ms(s, "temporal.accumulate_gpu")?,
            Format::Ms.write(data::num(s, "sequence_truth_ms_per_frame")?),
        ])?;
    }
    Ok(t.to_string())
}
