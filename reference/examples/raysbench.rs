use glam::{Vec3, Vec3A};
use obvhs::ray::Ray;
use obvhs::rt_triangle::RtTriangle;
use obvhs::triangle::Triangle;
use rayon::prelude::*;
use ssgi_reference::bvh::{Tracer, offset_origin};
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::hash::{pcg4d, unit_float};
use ssgi_reference::sampling::{cosine_hemisphere, orthonormal_basis};
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let mut scene = ssgi_reference::scene::Scene::load(std::path::Path::new(&path)).unwrap();
    scene.width = 256;
    scene.height = 192;
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let tracer = Tracer::build(&scene.mesh);
    let mesh = &scene.mesh;
    let tris: Vec<Triangle> = (0..mesh.triangle_count())
        .map(|t| {
            let [v0, v1, v2] = mesh.triangle(t).map(Vec3A::from);
            Triangle { v0, v1, v2 }
        })
        .collect();
    let bvh = obvhs::cwbvh::builder::build_cwbvh_from_tris(
        &tris,
        obvhs::BvhBuildParams::medium_build(),
        &mut Default::default(),
    );
    let prim_of = bvh.primitive_indices.clone();
    let rt: Vec<RtTriangle> = prim_of
        .iter()
        .map(|&i| RtTriangle::from(&tris[i as usize]))
        .collect();
    let spp = 32;
    let rays: Vec<(Vec3, Vec3, u32)> = (0..g.len())
        .filter(|&k| g.covered(k))
        .flat_map(|k| {
            let p = cam.to_world_point(g.position[k]);
            let n = cam.to_world_dir(g.geo_normal[k]).normalize();
            let (t, b) = orthonormal_basis(n);
            let origin = offset_origin(p, n);
            let (x, y) = (k as u32 % g.width, k as u32 / g.width);
            let prim = g.prim[k];
            (0..spp).map(move |s| {
                let h = pcg4d([x, y, s, 7]);
                let d = cosine_hemisphere(unit_float(h[0]), unit_float(h[1]));
                (origin, (t * d.x + b * d.y + n * d.z).normalize(), prim)
            })
        })
        .collect();
    let tmax: f32 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(f32::INFINITY);
    let rate = |f: &(dyn Fn(&(Vec3, Vec3, u32)) -> bool + Sync)| {
        let mut v: Vec<f64> = (0..5)
            .map(|_| {
                let s = std::time::Instant::now();
                let h = rays.par_iter().filter(|r| f(r)).count();
                std::hint::black_box(h);
                rays.len() as f64 / s.elapsed().as_secs_f64() / 1e6
            })
            .collect();
        v.sort_by(f64::total_cmp);
        v[2]
    };
    let new_any = rate(&|&(o, d, s)| tracer.occluded(o, d, tmax, s));
    let new_cl = rate(&|&(o, d, s)| tracer.closest_skipping(o, d, tmax, s).is_some());
    let old_any = rate(&|&(o, d, s)| {
        !bvh.ray_traverse_miss(Ray::new(o.into(), d.into(), 0.0, tmax), |r, id| {
            if prim_of[id] == s {
                f32::INFINITY
            } else {
                rt[id].intersect(r)
            }
        })
    });
    let old_cl = rate(&|&(o, d, s)| {
        let mut hit = obvhs::ray::RayHit::none();
        bvh.ray_traverse(
            Ray::new(o.into(), d.into(), 0.0, tmax),
            &mut hit,
            |r, id| {
                if prim_of[id] == s {
                    f32::INFINITY
                } else {
                    rt[id].intersect(r)
                }
            },
        )
    });
    println!(
        "{} tris, {} rays, tmax {tmax}: any new {new_any:.2} old {old_any:.2} ({:.2}x)  closest new {new_cl:.2} old {old_cl:.2} ({:.2}x)  nodes {} leaves {} depth {}",
        tris.len(),
        rays.len(),
        new_any / old_any,
        new_cl / old_cl,
        tracer.wide().nodes.len(),
        tracer.wide().leaves.len(),
        tracer.wide().depth
    );
}
