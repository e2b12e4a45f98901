//! Writes the AO truth's rays of a scene to a file, with the scene's triangles, and times
//! ssgi's own traversal on exactly those rays: the ssgi half of a comparison with another ray
//! tracer on the same rays, triangles and cores (`tools/embree/bench_embree.cpp` is the
//! Embree half; see tools/embree/README.md).
//!
//! `cargo run --release -p ssgi-tools --bin ray-file -- SCENE SPP OUT`
//!
//! The rays are `ssgi bench`'s (`ssgi_tools::ao_rays`): from every covered pixel's surface
//! point (offset along its geometric normal), SPP cosine-distributed directions drawn with
//! pcg4d, in pixel order, a pixel's rays consecutive. File layout (little-endian): b"SSGIRAYS", u32 triangle count,
//! u32 ray count, triangles as 9 f32 each, rays as 6 f32 each (origin, unit direction).
//! Printed: rays per second of any-hit rays at t_max = 0.5 m and unbounded, and of
//! closest-hit rays unbounded, each the median of five runs over all threads.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use rayon::prelude::*;
use ssgi_reference::bvh::{STREAM, Tracer};
use ssgi_reference::gbuffer::GBuffer;

/// A ray: origin, unit direction, the primitive it leaves.
type FileRay = ([f32; 3], [f32; 3], u32);

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [scene, spp, out] = args.as_slice() else {
        bail!("usage: ray-file SCENE SPP OUT");
    };
    let spp: u32 = spp.parse().context("SPP must be a whole number")?;
    let out = PathBuf::from(out);
    // A scene file, or the name of a built-in scene.
    let path = if std::path::Path::new(scene).is_file() {
        PathBuf::from(scene)
    } else {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../scenes/{scene}.toml"))
    };
    let scene = ssgi_reference::scene::Scene::load(&path)
        .with_context(|| format!("loading {}", path.display()))?;
    let cam = scene.matrices()?;
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let rays: Vec<FileRay> = ssgi_tools::ao_rays(&g, &cam, spp)
        .into_iter()
        .map(|(o, d, prim)| (o.to_array(), d.to_array(), prim))
        .collect();
    let mesh = &scene.mesh;
    let mut bytes: Vec<u8> = b"SSGIRAYS".to_vec();
    bytes.extend((mesh.triangle_count() as u32).to_le_bytes());
    bytes.extend((rays.len() as u32).to_le_bytes());
    for p in &mesh.positions {
        bytes.extend(p.to_array().iter().flat_map(|v| v.to_le_bytes()));
    }
    for (o, d, _) in &rays {
        bytes.extend(o.iter().chain(d).flat_map(|v| v.to_le_bytes()));
    }
    std::fs::File::create(&out)
        .and_then(|mut f| f.write_all(&bytes))
        .with_context(|| format!("writing {}", out.display()))?;

    let start = Instant::now();
    let tracer = Tracer::build(mesh);
    let build = start.elapsed().as_secs_f64();
    println!(
        "ssgi: {} triangles, {} rays ({} spp), {} threads, BVH build {:.1} ms",
        mesh.triangle_count(),
        rays.len(),
        spp,
        rayon::current_num_threads(),
        build * 1e3
    );
    // Each measurement: `hits(pixel's rays)` over every pixel in parallel, five times; the
    // median's rate.
    let pixels: Vec<&[FileRay]> = rays.chunks(spp as usize).collect();
    let time = |what: &str, hits: &(dyn Fn(&[FileRay]) -> usize + Sync)| {
        let mut runs = Vec::new();
        let mut hit = 0;
        for _ in 0..5 {
            let start = Instant::now();
            hit = pixels.par_iter().map(|px| hits(px)).sum::<usize>();
            runs.push(start.elapsed().as_secs_f64());
        }
        runs.sort_by(f64::total_cmp);
        println!(
            "ssgi {what}: {:.1} Mrays/s (median of 5: {:.3} s), {:.2} % hit",
            rays.len() as f64 / runs[2] / 1e6,
            runs[2],
            100.0 * hit as f64 / rays.len() as f64
        );
    };
    let v = glam::Vec3::from_array;
    // One ray at a time, from the root.
    let tracer = &tracer;
    let single = |tmax: f32| {
        move |px: &[FileRay]| {
            px.iter()
                .filter(|&&(o, d, skip)| tracer.occluded(v(o), v(d), tmax, skip))
                .count()
        }
    };
    time("any-hit t_max 0.5", &single(0.5));
    // The same rays, each pixel's walks started from its region's node.
    time("any-hit t_max 0.5, a pixel's rays from its region", &|px| {
        let region = tracer.region(v(px[0].0), 0.5);
        px.iter()
            .filter(|&&(_, d, skip)| tracer.occluded_in(&region, v(d), 0.5, skip))
            .count()
    });
    // And as streams of up to 32 (what the AO truth traces), at t_max 0.5 and unbounded.
    for reach in [0.5f32, f32::INFINITY] {
        let what = format!("any-hit t_max {reach}, a pixel's rays in streams of 32");
        time(&what, &|px| {
            let region = tracer.region(v(px[0].0), reach);
            let mut dirs = [glam::Vec3::ZERO; STREAM];
            px.chunks(STREAM)
                .map(|c| {
                    for (d, r) in dirs.iter_mut().zip(c) {
                        *d = v(r.1);
                    }
                    let n = c.len();
                    tracer
                        .occluded_stream_in(&region, &dirs[..n], u32::MAX, reach, c[0].2)
                        .count_ones() as usize
                })
                .sum()
        });
    }
    time("any-hit unbounded", &single(f32::INFINITY));
    time("closest-hit unbounded", &|px| {
        px.iter()
            .filter(|&&(o, d, skip)| {
                tracer
                    .closest_skipping(v(o), v(d), f32::INFINITY, skip)
                    .is_some()
            })
            .count()
    });
    Ok(())
}
