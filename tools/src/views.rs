//! PNG pictures of a G-buffer and of scalar results, for previews and the report.

use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::hash::pcg4d;
use ssgi_reference::image::png::Rgb8;

/// Named pictures of every G-buffer channel: depth (near white, far black over the covered
/// range), shading normal, geometric normal, albedo, primitive id (hashed colours).
pub fn gbuffer_views(g: &GBuffer) -> Vec<(&'static str, Rgb8)> {
    let cov: Vec<bool> = g.coverage();
    let (lo, hi) = (0..g.len())
        .filter(|&i| cov[i])
        .fold((f32::INFINITY, 0.0f32), |(lo, hi), i| {
            (lo.min(g.depth[i]), hi.max(g.depth[i]))
        });
    let (w, h) = (g.width, g.height);
    let near_is_white: Vec<f32> = g.depth.iter().map(|&d| hi + lo - d).collect();
    vec![
        ("depth", Rgb8::range(w, h, &cov, &near_is_white, lo, hi)),
        ("normal", Rgb8::normals(w, h, &cov, &g.normal)),
        ("geonormal", Rgb8::normals(w, h, &cov, &g.geo_normal)),
        ("albedo", Rgb8::color(w, h, &cov, &g.albedo)),
        (
            "primid",
            Rgb8::from_fn(w, h, &cov, |i| {
                let c = pcg4d([g.prim[i], 0, 0, 0]);
                [c[0], c[1], c[2]].map(|x| 0.25 + 0.75 * (x >> 24) as f32 / 255.0)
            }),
        ),
    ]
}
