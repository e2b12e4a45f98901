//! Writing results: an EXR and its PNG preview beside it, checked before any work starts.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use ssgi_reference::image::Image;
use ssgi_reference::image::exr::write_exr;
use ssgi_reference::image::png::Rgb8;

/// Check an output path up front: `.exr` extension, an existing parent folder, not a folder.
pub fn check_exr_path(path: &Path) -> Result<()> {
    if path
        .extension()
        .is_none_or(|e| !e.eq_ignore_ascii_case("exr"))
    {
        bail!("--out {}: the output must be an .exr file", path.display());
    }
    check_parent(path)
}

/// Check that a file can be created at `path`: its folder exists and it is not a folder.
pub fn check_parent(path: &Path) -> Result<()> {
    if path.is_dir() {
        bail!("{} is a directory, expected a file name", path.display());
    }
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!(
            "{}: folder {} does not exist",
            path.display(),
            parent.display()
        );
    }
    Ok(())
}

/// The preview path beside an EXR: same name, `.png`.
pub fn preview_path(exr: &Path) -> PathBuf {
    exr.with_extension("png")
}

/// Write the EXR and its preview.
pub fn write_with_preview(path: &Path, image: &Image, preview: &Rgb8) -> Result<()> {
    write_exr(path, image).with_context(|| format!("writing {}", path.display()))?;
    let png = preview_path(path);
    preview
        .write_png(&png)
        .with_context(|| format!("writing {}", png.display()))?;
    Ok(())
}
