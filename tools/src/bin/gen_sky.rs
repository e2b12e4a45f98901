//! Generates the lat-long skies of the built-in scenes. Run from the repository root:
//! `cargo run --release -p ssgi-tools --bin gen-sky`.
//!
//! - `scenes/red-green-sky.exr`: 64×32, the upper hemisphere red towards −X and green towards
//!   +X, black below the horizon — the two-coloured light of the SSDO demonstration
//!   (`scenes/red-green.toml`).
//! - `scenes/spots-sky.exr`: 128×64, a dim blue sky over a dark ground with five small bright
//!   discs ([`SPOTS`], 8° in radius, about 0.06 sr each) that carry most of its light — the
//!   sky on which reading one texel per SSDO sample is at its noisiest (`scenes/spots.toml`).

use std::path::Path;

use ssgi_reference::image::exr::write_exr;
use ssgi_reference::image::{Channel, Image};

/// A disc of the spots sky: elevation above the horizon and azimuth φ = atan2(d_x, −d_z), in
/// degrees, and its radiance.
struct Spot {
    elevation: f32,
    azimuth: f32,
    radiance: [f32; 3],
}

/// The discs' angular radius, degrees.
const SPOT_RADIUS_DEGREES: f32 = 8.0;

const SPOTS: [Spot; 5] = [
    Spot {
        elevation: 25.0,
        azimuth: -60.0,
        radiance: [24.0, 18.0, 12.0],
    },
    Spot {
        elevation: 50.0,
        azimuth: 40.0,
        radiance: [12.0, 16.0, 24.0],
    },
    Spot {
        elevation: 12.0,
        azimuth: 120.0,
        radiance: [30.0, 26.0, 20.0],
    },
    Spot {
        elevation: 70.0,
        azimuth: -150.0,
        radiance: [16.0, 16.0, 16.0],
    },
    Spot {
        elevation: 35.0,
        azimuth: 170.0,
        radiance: [8.0, 24.0, 8.0],
    },
];

/// A sky of `w × h` texels, each RGB given by `texel(x, y)`, written to `path`.
fn write_sky(
    path: &str,
    w: u32,
    h: u32,
    texel: impl Fn(u32, u32) -> [f32; 3],
) -> Result<(), Box<dyn std::error::Error>> {
    let (mut r, mut g, mut b) = (Vec::new(), Vec::new(), Vec::new());
    for y in 0..h {
        for x in 0..w {
            let [tr, tg, tb] = texel(x, y);
            r.push(tr);
            g.push(tg);
            b.push(tb);
        }
    }
    let mut img = Image::new(w, h);
    img.push(Channel::f32("R", r));
    img.push(Channel::f32("G", g));
    img.push(Channel::f32("B", b));
    write_exr(Path::new(path), &img)?;
    eprintln!("wrote {path} ({w}×{h})");
    Ok(())
}

/// The unit direction of elevation `e` and azimuth `phi` (radians), in the lat-long convention
/// of `ssgi_reference::scene::environment` (φ = atan2(d_x, −d_z), θ = π/2 − e from +Y).
fn direction(e: f32, phi: f32) -> [f32; 3] {
    let theta = std::f32::consts::FRAC_PI_2 - e;
    [
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    ]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Row y < h/2 is above the horizon; column x < w/2 has φ < 0, i.e. d_x < 0.
    write_sky("scenes/red-green-sky.exr", 64, 32, |x, y| {
        match (y < 16, x < 32) {
            (true, true) => [1.5, 0.0, 0.0],
            (true, false) => [0.0, 1.5, 0.0],
            _ => [0.0, 0.0, 0.0],
        }
    })?;
    let (w, h) = (128u32, 64u32);
    let cos_radius = SPOT_RADIUS_DEGREES.to_radians().cos();
    write_sky("scenes/spots-sky.exr", w, h, |x, y| {
        // The texel's centre direction.
        let phi = ((x as f32 + 0.5) / w as f32 - 0.5) * std::f32::consts::TAU;
        let theta = (y as f32 + 0.5) / h as f32 * std::f32::consts::PI;
        let d = direction(std::f32::consts::FRAC_PI_2 - theta, phi);
        for s in &SPOTS {
            let c = direction(s.elevation.to_radians(), s.azimuth.to_radians());
            if d[0] * c[0] + d[1] * c[1] + d[2] * c[2] >= cos_radius {
                return s.radiance;
            }
        }
        if y < h / 2 {
            [0.12, 0.16, 0.25]
        } else {
            [0.04, 0.04, 0.04]
        }
    })?;
    Ok(())
}
