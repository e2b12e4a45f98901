//! Generates scenes/red-green-sky.exr: a 64×32 lat-long environment whose upper hemisphere is
//! red towards −X and green towards +X, black below the horizon — the two-coloured light of
//! the SSDO demonstration (scenes/red-green.toml). Run from the repository root:
//! `cargo run --release -p ssgi-tools --bin gen-sky`.

use std::path::Path;

use ssgi_reference::image::exr::write_exr;
use ssgi_reference::image::{Channel, Image};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (w, h) = (64u32, 32u32);
    let (mut r, mut g, mut b) = (Vec::new(), Vec::new(), Vec::new());
    for y in 0..h {
        for x in 0..w {
            // Row y < h/2 is above the horizon; column x < w/2 has φ < 0, i.e. d_x < 0.
            let sky = y < h / 2;
            let (red, green) = match (sky, x < w / 2) {
                (true, true) => (1.5, 0.0),
                (true, false) => (0.0, 1.5),
                _ => (0.0, 0.0),
            };
            r.push(red);
            g.push(green);
            b.push(0.0);
        }
    }
    let mut img = Image::new(w, h);
    img.push(Channel::f32("R", r));
    img.push(Channel::f32("G", g));
    img.push(Channel::f32("B", b));
    write_exr(Path::new("scenes/red-green-sky.exr"), &img)?;
    eprintln!("wrote scenes/red-green-sky.exr ({w}×{h})");
    Ok(())
}
