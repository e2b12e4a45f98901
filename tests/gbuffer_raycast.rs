//! The rasterizer against a G-buffer ray-cast through the same pixel centres with the BVH.
//!
//! Bounds: coverage differs on at most 0.1 % of pixels, and only at silhouettes (a mismatching
//! pixel has a 4-neighbour whose rasterized primitive differs); where both see the same
//! primitive, both points lie on its plane (1e-5 of the depth), and the rasterized point
//! projects back to the pixel centre within 1/64 pixel. That bound, not a depth tolerance, is
//! what the rasterizer promises: its barycentrics come from the unsnapped screen positions, so
//! the point it interpolates is the pixel centre's up to f32 rounding — measured 3e-5 pixel on
//! the Cornell box and courtyard, 1.3e-2 pixel where a 1 km triangle is cut by the far plane
//! (clipped vertices carry the rounding of a huge triangle); at grazing angles even that is a
//! visible change of depth. Shading normals may differ by what the displacement means in
//! barycentrics (bound derived below).

mod common;

use ssgi::reference::bvh::Tracer;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::scene::Scene;
use ssgi::reference::truth::primary::raycast_gbuffer;

fn check(scene: &Scene) {
    let cam = scene.matrices().unwrap();
    let r = GBuffer::rasterize(&scene.mesh, &cam);
    let t = raycast_gbuffer(&scene.mesh, &Tracer::build(&scene.mesh), &cam);
    let (w, h) = (r.width as usize, r.height as usize);
    let n = w * h;
    let mut coverage_mismatch = 0;
    let mut same_prim = 0;
    let mut max_offset = 0.0f32;
    for k in 0..n {
        if r.covered(k) != t.covered(k) {
            coverage_mismatch += 1;
            let (i, j) = (k % w, k / w);
            let neighbours = [
                (i > 0).then(|| k - 1),
                (i + 1 < w).then(|| k + 1),
                (j > 0).then(|| k - w),
                (j + 1 < h).then(|| k + w),
            ];
            let silhouette = neighbours.iter().flatten().any(|&q| r.prim[q] != r.prim[k]);
            assert!(
                silhouette,
                "{}: coverage mismatch at ({i}, {j}) away from any edge",
                scene.name
            );
        } else if r.covered(k) && r.prim[k] == t.prim[k] {
            same_prim += 1;
            let (i, j) = ((k % w) as f32 + 0.5, (k / w) as f32 + 0.5);
            let c = cam.proj * r.position[k].extend(1.0);
            let sx = (c.x / c.w * 0.5 + 0.5) * w as f32;
            let sy = (0.5 - c.y / c.w * 0.5) * h as f32;
            let off = (sx - i).abs().max((sy - j).abs());
            max_offset = max_offset.max(off);
            assert!(
                off < 1.0 / 64.0,
                "{}: pixel {k} sees a point {off} px from its centre",
                scene.name
            );
            // Both points lie on the triangle's plane, up to the rounding of interpolating
            // vertices of magnitude M in f32 (a few ε·M) and of the projection (1e-5 of depth).
            let prim = r.prim[k] as usize;
            let v = scene.mesh.triangle(prim);
            let magnitude = v
                .iter()
                .map(|p| cam.view.transform_point3(*p).length())
                .fold(0.0, f32::max);
            let dp = r.position[k] - t.position[k];
            let off_plane = dp.dot(t.geo_normal[k]).abs();
            let plane_tol = 1e-5 * t.depth[k] + 8.0 * f32::EPSILON * magnitude;
            assert!(
                off_plane <= plane_tol,
                "{}: pixel {k} is {off_plane} m off the plane",
                scene.name
            );
            assert!(
                1.0 - r.geo_normal[k].dot(t.geo_normal[k]) < 1e-5,
                "{}: geometric normals differ at {k}",
                scene.name
            );
            // Shading normals are linear in the barycentrics, which differ by at most
            // |Δp| / (the triangle's smallest altitude): |Δn| ≤ 2 · spread · |Δp| / h_min.
            let nv = &scene.mesh.normals[3 * prim..3 * prim + 3];
            let spread = (nv[0] - nv[1])
                .length()
                .max((nv[1] - nv[2]).length())
                .max((nv[2] - nv[0]).length());
            let longest = (v[0] - v[1])
                .length()
                .max((v[1] - v[2]).length())
                .max((v[2] - v[0]).length());
            let h_min = (v[1] - v[0]).cross(v[2] - v[0]).length() / longest;
            let allowed = 1e-4 + 2.0 * spread * dp.length() / h_min;
            let dn = (r.normal[k] - t.normal[k]).length();
            assert!(
                dn <= allowed,
                "{}: shading normals differ by {dn} (allowed {allowed}) at pixel {k}",
                scene.name
            );
            assert_eq!(r.albedo[k], t.albedo[k]);
        }
    }
    let covered = r.coverage_count();
    eprintln!(
        "{}: {coverage_mismatch} coverage mismatches, {} of {covered} same primitive, \
         max offset {max_offset:.2e} px",
        scene.name, same_prim
    );
    assert!(covered > n / 4, "{}: scene barely visible", scene.name);
    assert!(
        coverage_mismatch as f64 <= 1e-3 * n as f64,
        "{}: {coverage_mismatch} of {n} pixels differ in coverage",
        scene.name
    );
    // Same primitive almost everywhere: different ones only on shared edges.
    assert!(
        same_prim as f64 >= 0.99 * covered as f64,
        "{}: only {same_prim} of {covered} covered pixels see the same primitive",
        scene.name
    );
}

#[test]
fn cornell_box() {
    check(&common::shipped("cornell-box", 256, 256));
}

#[test]
fn courtyard() {
    check(&common::shipped("courtyard", 320, 240));
}

#[test]
fn analytic_scenes() {
    for name in ["plane", "slab", "corner"] {
        check(&common::shipped(name, 128, 96));
    }
}
