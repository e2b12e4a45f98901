//! `ssgi lab`: write the browser lab's static site for a scene (`lab_site`), and with
//! `--serve` serve it from 127.0.0.1 (`lab_serve`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};

use super::lab_serve;
use super::lab_site::{LabOptions, write_site};
use crate::cli::SceneArgs;
use crate::lab_views::ORBITS;
use crate::scenes;

pub struct LabArgs<'a> {
    pub scene: &'a SceneArgs,
    pub out: &'a Path,
    pub spp: u32,
    pub radii: &'a [f32],
    pub rsm_resolution: u32,
    pub serve: bool,
    pub port: u16,
}

/// The lab's default resolution: small enough for a software adapter's interactive rates.
pub const SIZE: u32 = 128;

pub fn run(a: &LabArgs) -> Result<()> {
    if a.spp == 0 {
        bail!("--spp must be at least 1");
    }
    if !(1..=1024).contains(&a.rsm_resolution) {
        bail!(
            "--rsm-resolution {}: the maps' side is 1 to 1024 texels",
            a.rsm_resolution
        );
    }
    if let Some(r) = a.radii.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
        bail!("--radius {r}: a radius is a positive number of metres");
    }
    // Bind first, so that a taken port is reported before minutes of tracing.
    let listener = if a.serve {
        Some(lab_serve::bind(a.port)?)
    } else {
        None
    };
    let scene = scenes::load(a.scene)?;
    let options = LabOptions {
        width: a.scene.width.unwrap_or(SIZE),
        height: a.scene.height.unwrap_or(SIZE),
        spp: a.spp,
        radii: a.radii.to_vec(),
        samples: vec![4, 8, 16, 32, 64],
        rsm_resolution: a.rsm_resolution,
    };
    replaceable(a.out)?;
    // Built beside the target and moved into place whole: no partial site on failure.
    let partial = PathBuf::from(format!("{}.partial", a.out.display()));
    if partial.exists() {
        std::fs::remove_dir_all(&partial)
            .with_context(|| format!("removing {}", partial.display()))?;
    }
    let start = Instant::now();
    eprintln!(
        "lab {}: {} views (the scene's camera, plus {} orbit{}), {}×{}, truths at {} spp, radii {:?} m",
        scene.name,
        1 + ORBITS.len(),
        ORBITS.len(),
        if ORBITS.len() == 1 { "" } else { "s" },
        options.width,
        options.height,
        options.spp,
        options.radii
    );
    let bytes = match write_site(&scene, &partial, &options) {
        Ok(b) => b,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&partial);
            return Err(e);
        }
    };
    if a.out.exists() {
        std::fs::remove_dir_all(a.out)?;
    }
    std::fs::rename(&partial, a.out)
        .with_context(|| format!("moving the site to {}", a.out.display()))?;
    eprintln!(
        "lab: wrote {} ({:.1} MB) in {:.1} s",
        a.out.display(),
        bytes as f64 / 1e6,
        start.elapsed().as_secs_f64()
    );
    match listener {
        Some((listener, url)) => {
            println!("{url}");
            eprintln!("serving {} at {url} (Ctrl-C stops)", a.out.display());
            lab_serve::serve(listener, a.out.to_path_buf())
        }
        None => {
            eprintln!(
                "open it with: ssgi lab --scene {} --out {} --serve",
                a.scene.scene,
                a.out.display()
            );
            Ok(())
        }
    }
}

/// `out` may be replaced: absent, an empty folder, or an earlier lab site (it holds
/// `lab.json`). Anything else is refused rather than deleted.
fn replaceable(out: &Path) -> Result<()> {
    if !out.exists() {
        return Ok(());
    }
    if !out.is_dir() {
        bail!("--out {}: exists and is not a folder", out.display());
    }
    let empty = std::fs::read_dir(out)?.next().is_none();
    if empty || out.join("lab.json").exists() {
        return Ok(());
    }
    bail!(
        "--out {}: a folder that is not a lab site (no lab.json); give an empty or new folder",
        out.display()
    )
}
