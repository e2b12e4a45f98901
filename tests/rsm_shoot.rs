//! VPL shooting from RSMs (`reference::rsm_shoot`): without cut-off and with one VPL per
//! texel it is the exhaustive sum; the cut-off only removes light; stratified VPLs estimate
//! the exhaustive sum without bias.

mod common;

use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::metrics::compare;
use ssgi::reference::rsm::{RsmSettings, exhaustive, generate};
use ssgi::reference::rsm_shoot::{ShootSettings, shoot};

fn mean(img: &ssgi::reference::image::Image) -> f64 {
    let r = img.f32_channel("R").unwrap();
    r.iter().map(|&x| x as f64).sum::<f64>() / r.len() as f64
}

#[test]
fn every_texel_without_cutoff_is_the_exhaustive_sum() {
    let scene = common::shipped("cornell-box-dark", 40, 40);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let s = RsmSettings {
        resolution: 32,
        ..Default::default()
    };
    let views = generate(&scene.mesh, &scene.lights, &s);
    let all = ShootSettings {
        stride: 1,
        cutoff: 0.0,
    };
    assert_eq!(
        shoot(&g, &cam, &views, &all).value,
        exhaustive(&g, &cam, &views).value
    );
}

#[test]
fn the_cutoff_removes_light_and_strided_vpls_are_unbiased() {
    let scene = common::shipped("courtyard", 96, 72);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let s = RsmSettings {
        resolution: 128,
        ..Default::default()
    };
    let views = generate(&scene.mesh, &scene.lights, &s);
    let full = exhaustive(&g, &cam, &views).to_image();
    let none = shoot(
        &g,
        &cam,
        &views,
        &ShootSettings {
            cutoff: 0.0,
            ..Default::default()
        },
    );
    // 256 VPLs (stride 8 on a 128² map) estimate the 16 384-texel sum.
    let c = compare(&full, &none.to_image()).unwrap();
    eprintln!(
        "stride 8, no cut-off vs exhaustive: RMSE {:.4}, bias {:+.5}, mean {:.4}",
        c.rmse,
        c.bias,
        mean(&full)
    );
    assert!(c.bias.abs() < 0.05 * mean(&full), "{c:?}");
    let mut previous = mean(&none.to_image());
    for cutoff in [0.01, 0.05, 0.07, 0.5] {
        let cut = shoot(
            &g,
            &cam,
            &views,
            &ShootSettings {
                cutoff,
                ..Default::default()
            },
        );
        // A subset of non-negative terms summed in the same order: never more, pixel by pixel.
        for (a, b) in cut.value.iter().zip(&none.value) {
            assert!(a.cmple(*b).all(), "cut-off {cutoff} added light: {a} > {b}");
        }
        let m = mean(&cut.to_image());
        eprintln!(
            "cut-off {cutoff}: mean {m:.5} (no cut-off {:.5})",
            mean(&none.to_image())
        );
        assert!(m <= previous);
        previous = m;
    }
    // At c = 0.5 (r = 1.4 m) the courtyard's long-range bounce is visibly cut.
    assert!(previous < 0.95 * mean(&none.to_image()), "{previous}");
}

/// The GPU twin's tile lists: a VPL is listed in a tile exactly when its rectangle meets the
/// tile, in index order.
#[test]
fn tile_lists_hold_the_rectangles_that_meet_each_tile() {
    use ssgi::reference::rsm_shoot::{TILE, tile_lists};
    let (w, h) = (70, 40);
    let rects = [
        [0, 0, 69, 39],
        [1, 1, 0, 0],
        [15, 15, 16, 16],
        [40, 20, 40, 20],
        [33, 0, 47, 10],
    ];
    let (ranges, entries) = tile_lists(&rects, w, h);
    let tw = w.div_ceil(TILE);
    assert_eq!(ranges.len() as u32, tw * h.div_ceil(TILE));
    for (t, [first, count]) in ranges.iter().enumerate() {
        let (tx, ty) = (t as u32 % tw, t as u32 / tw);
        let (x0, y0) = (tx * TILE, ty * TILE);
        let (x1, y1) = (x0 + TILE - 1, y0 + TILE - 1);
        let expected: Vec<u32> = rects
            .iter()
            .enumerate()
            .filter(|(_, r)| r[0] <= r[2] && r[0] <= x1 && r[2] >= x0 && r[1] <= y1 && r[3] >= y0)
            .map(|(v, _)| v as u32)
            .collect();
        let got = &entries[*first as usize..(*first + *count) as usize];
        assert_eq!(got, &expected[..], "tile ({tx}, {ty})");
    }
    // The 2×2 rectangle at (15, 15) straddles four tiles.
    assert_eq!(entries.iter().filter(|&&v| v == 2).count(), 4);
}
