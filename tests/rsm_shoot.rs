//! VPL shooting from RSMs (`reference::rsm::shoot`): without cut-off and with one VPL per
//! texel it is the exhaustive sum; the cut-off only removes light; stratified VPLs estimate
//! the exhaustive sum without bias.

mod common;

use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::metrics::compare;
use ssgi::reference::rsm::shoot::{ShootSettings, select_vpls, shoot};
use ssgi::reference::rsm::{RsmSettings, RsmView, exhaustive, generate};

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
        volume: false,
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
    let no_cutoff = ShootSettings {
        cutoff: 0.0,
        ..Default::default()
    };
    let none = shoot(&g, &cam, &views, &no_cutoff);
    // 256 VPLs (stride 8 on a 128² map) estimate the 16 384-texel sum. One draw is dominated
    // by the few VPLs next to receivers (E_p's 1/d²), so unbiasedness is checked on the mean
    // of K = 32 independent draws: K copies of the maps with Φ/K (the view index enters the
    // selection's hash, so each copy draws anew).
    const K: usize = 32;
    let averaged = shoot(&g, &cam, &common::independent_draws(&views, K), &no_cutoff);
    let one = compare(&full, &none.to_image()).unwrap();
    let c = compare(&full, &averaged.to_image()).unwrap();
    eprintln!(
        "stride 8, no cut-off vs exhaustive (mean {:.4}): one draw RMSE {:.4}, bias {:+.5}; \
         mean of {K} draws RMSE {:.4}, bias {:+.5}",
        mean(&full),
        one.rmse,
        one.bias,
        c.rmse,
        c.bias
    );
    assert!(c.bias.abs() < 0.02 * mean(&full), "{c:?}");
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

/// The GPU twin's tile masks: a VPL's bit is set in a tile exactly when its rectangle meets
/// the tile.
#[test]
fn tile_masks_hold_the_rectangles_that_meet_each_tile() {
    use ssgi::reference::rsm::shoot::{TILE, mask_words, tile_masks};
    let (w, h) = (70, 40);
    // 40 rectangles, so that the masks take two words: the first five as written, then
    // copies of the 2×2 one shifted along the image.
    let mut rects = vec![
        [0, 0, 69, 39],
        [1, 1, 0, 0],
        [15, 15, 16, 16],
        [40, 20, 40, 20],
        [33, 0, 47, 10],
    ];
    rects.extend((0..35).map(|k| [2 * k, 30, 2 * k + 1, 31]));
    let words = mask_words(rects.len()) as usize;
    assert_eq!(words, 2);
    let masks = tile_masks(&rects, w, h);
    let tw = w.div_ceil(TILE);
    assert_eq!(masks.len(), (tw * h.div_ceil(TILE)) as usize * words);
    for t in 0..masks.len() / words {
        let (tx, ty) = (t as u32 % tw, t as u32 / tw);
        let (x0, y0) = (tx * TILE, ty * TILE);
        let (x1, y1) = (x0 + TILE - 1, y0 + TILE - 1);
        let expected: Vec<usize> = rects
            .iter()
            .enumerate()
            .filter(|(_, r)| r[0] <= r[2] && r[0] <= x1 && r[2] >= x0 && r[1] <= y1 && r[3] >= y0)
            .map(|(v, _)| v)
            .collect();
        let got: Vec<usize> = (0..rects.len())
            .filter(|&v| masks[t * words + v / 32] & (1 << (v % 32)) != 0)
            .collect();
        assert_eq!(got, expected, "tile ({tx}, {ty})");
    }
    // The 2×2 rectangle at (15, 15) straddles four tiles.
    let tiles_of = |v: usize| {
        (0..masks.len() / words)
            .filter(|t| masks[t * words + v / 32] & (1 << (v % 32)) != 0)
            .count()
    };
    assert_eq!(tiles_of(2), 4);
    assert_eq!(tiles_of(1), 0, "an empty rectangle is in no tile");
}

/// `copies` copies of a map of side n (the Cornell box's spot view, its positions and
/// normals) with the flux Φ(x, y) = `flux(x, y)`: the view index enters the selection's hash,
/// so each copy is an independent draw of the stratified selection.
fn synthetic_maps(n: u32, copies: usize, flux: impl Fn(u32, u32) -> f32) -> Vec<RsmView> {
    let scene = common::shipped("cornell-box-dark", 8, 8);
    let s = RsmSettings {
        resolution: n,
        ..Default::default()
    };
    let mut view = generate(&scene.mesh, &scene.lights, &s).remove(0);
    for (k, t) in view.texels.iter_mut().enumerate() {
        t.flux = glam::Vec3::splat(flux(k as u32 % n, k as u32 / n));
    }
    vec![view; copies]
}

fn vpl_flux_sum(views: &[RsmView], stride: u32) -> f64 {
    let s = ShootSettings {
        stride,
        cutoff: 0.0,
        volume: false,
    };
    select_vpls(views, &s).iter().map(|t| t.flux.x as f64).sum()
}

/// Side 250 and stride 8 leave a last row and column of blocks 2 texels wide: each VPL there
/// stands for 2·8 or 2·2 texels, not 64. With Φ = 1 the sum is exact; with a ramp in x and y
/// the mean over 256 independent draws is the exhaustive sum within 4 standard errors (the old
/// selection, weight stride² and a clamped pick, was 7 % high).
#[test]
fn vpls_estimate_the_exhaustive_sum_when_the_side_is_not_a_multiple_of_the_stride() {
    let n = 250;
    let ones = synthetic_maps(n, 3, |_, _| 1.0);
    assert_eq!(vpl_flux_sum(&ones, 8), 3.0 * (n * n) as f64);
    assert_eq!(vpl_flux_sum(&ones, 7), 3.0 * (n * n) as f64);

    let ramp = |x: u32, y: u32| (x + y + 1) as f32;
    let exact: f64 = (0..n * n).map(|k| ramp(k % n, k / n) as f64).sum();
    // Draw c is view c's sum: the selection of views 0..c is the same in both prefixes.
    let views = synthetic_maps(n, 256, ramp);
    let prefix: Vec<f64> = (0..=views.len())
        .map(|c| vpl_flux_sum(&views[..c], 8))
        .collect();
    let draws: Vec<f64> = prefix.windows(2).map(|w| w[1] - w[0]).collect();
    let m = draws.iter().sum::<f64>() / draws.len() as f64;
    let var = draws.iter().map(|d| (d - m).powi(2)).sum::<f64>() / (draws.len() - 1) as f64;
    let se = (var / draws.len() as f64).sqrt();
    eprintln!("side 250, stride 8: mean VPL sum {m:.0}, exhaustive {exact:.0}, s.e. {se:.0}");
    assert!(
        (m - exact).abs() < 4.0 * se.max(1e-6 * exact),
        "{m} vs {exact} ± {se}"
    );
}

/// The 3D bounding volume: a pixel gets a VPL exactly where the rectangle covers it and its
/// surface lies within the cut-off radius — the brute-force sum over every VPL, bit for bit
/// (the same terms in the same order) —, never more light than the rectangle alone, and
/// `splat_work` counts those pairs.
#[test]
fn the_volume_splats_inside_the_cutoff_sphere_only() {
    use ssgi::reference::rsm::pixel_light;
    use ssgi::reference::rsm::shoot::{splat_rects, splat_work};
    let scene = common::shipped("courtyard", 64, 48);
    let cam = scene.matrices().unwrap();
    let g = ssgi::reference::gbuffer::GBuffer::rasterize(&scene.mesh, &cam);
    let s = RsmSettings {
        resolution: 32,
        ..Default::default()
    };
    let views = generate(&scene.mesh, &scene.lights, &s);
    for cutoff in [0.05, 0.5] {
        let rect = ShootSettings {
            stride: 2,
            cutoff,
            volume: false,
        };
        let vol = ShootSettings {
            volume: true,
            ..rect
        };
        let (a, b) = (
            shoot(&g, &cam, &views, &rect),
            shoot(&g, &cam, &views, &vol),
        );
        let vpls = select_vpls(&views, &vol);
        let rects = splat_rects(&vpls, &cam, &vol);
        let r = vol.radius();
        let (mut pairs, mut inside) = (0u64, 0u64);
        for k in (0..g.len()).filter(|&k| g.covered(k)) {
            let (i, j) = (k as u32 % g.width, k as u32 / g.width);
            let x = cam.to_world_point(g.position[k]);
            let n = cam.to_world_dir(g.normal[k]).normalize();
            let mut e = glam::Vec3::ZERO;
            for (t, q) in vpls.iter().zip(&rects) {
                if i < q[0] || i > q[2] || j < q[1] || j > q[3] {
                    continue;
                }
                pairs += 1;
                if (x - t.position).length_squared() <= r * r {
                    inside += 1;
                    e += pixel_light(t, x, n);
                }
            }
            let expected = g.albedo[k] * std::f32::consts::FRAC_1_PI * e;
            assert_eq!(b.value[k], expected, "c = {cutoff}, pixel ({i}, {j})");
            // A subset of the same non-negative terms, added in the same order.
            assert!(
                b.value[k].cmple(a.value[k]).all(),
                "c = {cutoff}, pixel ({i}, {j})"
            );
        }
        let work = splat_work(&g, &cam, &views, &vol);
        assert_eq!(
            (work.rectangle, work.volume),
            (pairs, inside),
            "c = {cutoff}"
        );
        eprintln!("c = {cutoff}: {inside} of {pairs} pairs inside the sphere");
        if cutoff == 0.5 {
            // r = 1.4 m cuts into the rectangles: light and work both drop.
            assert!(inside < pairs && work.saved() > 0.1, "{work:?}");
            let sum = |c: &ssgi::reference::image::ColorImage| -> f64 {
                c.value.iter().map(|v| v.x as f64).sum()
            };
            assert!(sum(&b) < sum(&a));
        }
    }
    // Without a cut-off the volume is everything.
    let none = ShootSettings {
        stride: 2,
        cutoff: 0.0,
        volume: true,
    };
    let work = splat_work(&g, &cam, &views, &none);
    assert_eq!(work.volume, work.rectangle);
}
