//! Motion vectors and temporal accumulation on the CPU: the analytic answers
//! (reference/src/temporal/).

mod common;

use glam::{Mat4, Vec2, Vec3};
use ssgi::reference::ao::gtao::{GtaoSettings, gtao_raw};
use ssgi::reference::camera::{Camera, CameraMatrices};
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::scene::Mesh;
use ssgi::reference::temporal::accumulate::{History, TemporalSettings, accumulate};
use ssgi::reference::temporal::reprojection::{Previous, Reprojected, reproject};
use ssgi::reference::temporal::sequence::Frame;

/// A 40 m square ground plane y = 0.
fn ground() -> Mesh {
    let mut m = Mesh::default();
    let (a, b, c, d) = (
        Vec3::new(-20.0, 0.0, 20.0),
        Vec3::new(20.0, 0.0, 20.0),
        Vec3::new(20.0, 0.0, -20.0),
        Vec3::new(-20.0, 0.0, -20.0),
    );
    m.push([a, b, c], None, Vec3::ONE);
    m.push([a, c, d], None, Vec3::ONE);
    m
}

fn cam(eye: Vec3, target: Vec3, up: Vec3) -> CameraMatrices {
    Camera {
        eye,
        target,
        up,
        fov_y_degrees: 50.0,
        near: 0.05,
        far: 100.0,
    }
    .matrices(64, 48)
    .unwrap()
}

fn still(g: &GBuffer, now: &CameraMatrices, before: &CameraMatrices) -> Vec<Reprojected> {
    reproject(
        g,
        now,
        &Previous {
            cam: before,
            displacements: &[],
            object_of: &[],
        },
    )
}

/// A camera looking straight down from height h, translated by Δ along +x per frame: every
/// point of the plane was Δ p00 W / (2h) pixels further right in the frame before, at depth h,
/// with the normal facing the camera.
#[test]
fn a_camera_translating_over_a_plane() {
    let (h, delta) = (2.0f32, 0.05f32);
    let now = cam(
        Vec3::new(delta, h, 0.0),
        Vec3::new(delta, 0.0, 0.0),
        Vec3::NEG_Z,
    );
    let before = cam(Vec3::new(0.0, h, 0.0), Vec3::ZERO, Vec3::NEG_Z);
    let g = GBuffer::rasterize(&ground(), &now);
    let r = still(&g, &now, &before);
    let expected = delta * now.proj.x_axis.x * 64.0 / (2.0 * h);
    let mut held = 0;
    for (k, r) in r.iter().enumerate().filter(|(k, _)| g.covered(*k)) {
        assert!(
            (r.motion - Vec2::new(expected, 0.0)).length() < 2e-4,
            "{k}: {}",
            r.motion
        );
        assert!((r.depth - h).abs() < 1e-5);
        assert!((r.normal - Vec3::Z).length() < 1e-5);
        held += 1;
    }
    assert_eq!(held, 64 * 48);
    assert!(expected > 1.0, "a motion of {expected} px");
}

/// Against an independent computation: each pixel's ray cut with the plane analytically and
/// the point projected by the previous camera's own matrices, for a camera that turns and
/// moves obliquely between the frames.
#[test]
fn motion_vectors_agree_with_the_camera_matrices() {
    let now = cam(Vec3::new(0.3, 1.6, 3.0), Vec3::new(0.5, 0.0, -1.0), Vec3::Y);
    let before = cam(Vec3::new(0.0, 1.7, 3.2), Vec3::new(0.0, 0.0, -1.0), Vec3::Y);
    let g = GBuffer::rasterize(&ground(), &now);
    let r = still(&g, &now, &before);
    let mut held = 0;
    for j in 0..48u32 {
        for i in 0..64u32 {
            let k = (j * 64 + i) as usize;
            // The ray through the pixel centre, in world space, cut with y = 0.
            let d = now.to_world_dir(now.view_ray(i, j));
            let o = now.eye();
            if d.y >= -1e-3 {
                assert!(!g.covered(k) || r[k].depth > 0.0);
                continue;
            }
            let x = o + d * (-o.y / d.y);
            if x.x.abs() > 19.0 || x.z.abs() > 19.0 {
                continue;
            }
            let c = before.view_proj * x.extend(1.0);
            let q = Vec2::new((c.x / c.w + 1.0) * 32.0, (1.0 - c.y / c.w) * 24.0);
            let m = q - Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
            assert!(g.covered(k), "{i},{j}");
            assert!(
                (r[k].motion - m).length() < 2e-3,
                "{i},{j}: {} vs {m}",
                r[k].motion
            );
            held += 1;
        }
    }
    assert!(held > 2000, "{held}");
}

/// A quad moving by Δ in front of a still camera: its pixels move by the projection of −Δ
/// (where the point was), the static plane's not at all.
#[test]
fn a_moving_object_has_motion_and_the_room_has_none() {
    let now = cam(Vec3::new(0.0, 1.0, 4.0), Vec3::new(0.0, 1.0, 0.0), Vec3::Y);
    let mut mesh = Mesh::default();
    // A wall z = 0 (static), and a quad at z = 1 (object 0), both facing +z.
    let quad = |m: &mut Mesh, z: f32, lo: f32, hi: f32| {
        let (a, b, c, d) = (
            Vec3::new(lo, lo + 1.0, z),
            Vec3::new(hi, lo + 1.0, z),
            Vec3::new(hi, hi + 1.0, z),
            Vec3::new(lo, hi + 1.0, z),
        );
        m.push([a, b, c], None, Vec3::ONE);
        m.push([a, c, d], None, Vec3::ONE);
    };
    quad(&mut mesh, 0.0, -10.0, 10.0);
    quad(&mut mesh, 1.0, -0.4, 0.4);
    let delta = Vec3::new(0.1, 0.0, 0.0);
    // From this frame's pose back to the previous one: D = translate(−Δ).
    let displacements = [Mat4::from_translation(-delta)];
    let object_of = [0, 0, 1, 1];
    let g = GBuffer::rasterize(&mesh, &now);
    let r = reproject(
        &g,
        &now,
        &Previous {
            cam: &now,
            displacements: &displacements,
            object_of: &object_of,
        },
    );
    let on_quad = -0.1 * now.proj.x_axis.x * 64.0 / (2.0 * 3.0);
    let (mut moving, mut still) = (0, 0);
    for k in 0..g.len() {
        if g.prim[k] >= 2 {
            assert!(
                (r[k].motion - Vec2::new(on_quad, 0.0)).length() < 1e-3,
                "{}",
                r[k].motion
            );
            assert!((r[k].depth - 3.0).abs() < 1e-4);
            moving += 1;
        } else {
            assert!(r[k].motion.length() < 1e-4, "{}", r[k].motion);
            still += 1;
        }
    }
    assert!(moving > 100 && still > 100, "{moving} {still}");
}

/// N frames of a static view, no clip and α_min = 0: the output is the running mean of the N
/// frames, whatever the values.
#[test]
fn accumulation_without_clip_is_the_running_mean() {
    let c = cam(Vec3::new(0.0, 1.0, 3.0), Vec3::ZERO, Vec3::Y);
    let g = GBuffer::rasterize(&ground(), &c);
    let r = still(&g, &c, &c);
    let s = TemporalSettings {
        accumulate: true,
        alpha: 0.0,
        clip: false,
        ..Default::default()
    };
    let value = |f: u32, k: usize| Vec3::splat(((k as u32 * 7 + f * 13) % 17) as f32 / 16.0);
    let mut history: Option<History> = None;
    let frames = 12;
    for f in 0..frames {
        let current: Vec<Vec3> = (0..g.len()).map(|k| value(f, k)).collect();
        history = Some(accumulate(&current, 1, &g, &r, history.as_ref(), &s));
    }
    let h = history.unwrap();
    for k in (0..g.len()).filter(|&k| g.covered(k)) {
        let mean: f32 = (0..frames).map(|f| value(f, k).x).sum::<f32>() / frames as f32;
        // To rounding, and to the reprojection's: a static view's motion vectors are zero to
        // about 10⁻⁵ px, which the bilinear read mixes in from the neighbours.
        assert!(
            (h.value[k].x - mean).abs() < 2e-4,
            "{k}: {} vs {mean}",
            h.value[k].x
        );
        assert_eq!(h.value[k].w, frames as f32);
    }
}

/// Root-mean-square difference over the covered pixels of `target`.
fn rmse_to(v: &[f32], target: &[f32], coverage: &[bool]) -> f64 {
    let (mut sum, mut n) = (0.0f64, 0usize);
    for k in (0..v.len()).filter(|&k| coverage[k]) {
        sum += ((v[k] - target[k]) as f64).powi(2);
        n += 1;
    }
    (sum / n as f64).sqrt()
}

/// `frames` frames of a static view through `technique` (its image per frame index),
/// accumulated with `s`.
fn accumulated(
    g: &GBuffer,
    c0: &CameraMatrices,
    frames: u32,
    s: &TemporalSettings,
    technique: impl Fn(&CameraMatrices) -> Vec<f32>,
) -> Vec<f32> {
    let r = still(g, c0, c0);
    let mut history: Option<History> = None;
    for f in 0..frames {
        let current: Vec<Vec3> = technique(&c0.at_frame(f))
            .iter()
            .map(|&v| Vec3::new(v, 0.0, 0.0))
            .collect();
        history = Some(accumulate(&current, 1, g, &r, history.as_ref(), s));
    }
    history.unwrap().channel(0)
}

const RUNNING_MEAN: TemporalSettings = TemporalSettings {
    accumulate: true,
    alpha: 0.0,
    clip: false,
    gamma: 1.0,
    depth_tolerance: 0.02,
    normal_threshold: 0.9,
};

/// On a static view, 16 frames of a 1-slice GTAO accumulated converge towards the 16-slice
/// GTAO of the same settings (the frame index turns each pixel's slice through all 16
/// patterns): from 0.19 RMSE for one frame to 0.040, where it stays (32 frames are no closer).
/// The floor is GTAO's default normalisation, not the accumulation: it divides the slices'
/// summed visibility by their summed open value (gtao.rs), and a mean of per-frame ratios is
/// not the ratio of the sums; the accumulation itself is the frames' exact mean (above).
/// GTAO with `per_slice = true` is linear in its slices and gets as close as HBAO. HBAO,
/// whose directions are averaged linearly, accumulates to within 0.010 of its 16-direction
/// image (the residue of the directions' offsets and step jitter, which differ between the
/// two).
#[test]
fn accumulated_one_slice_gtao_converges_to_many_slices() {
    use ssgi::reference::ao::hbao::{HbaoSettings, hbao_raw};
    let scene = common::shipped("cornell-box", 96, 96);
    let c0 = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &c0);
    let one = GtaoSettings {
        slices: 1,
        blur: false,
        ..Default::default()
    };
    let many = gtao_raw(
        &g,
        &c0,
        &GtaoSettings {
            slices: 16,
            ..one.clone()
        },
    );
    let gtao = |c: &CameraMatrices| gtao_raw(&g, c, &one).value;
    let rmse = |v: &[f32]| rmse_to(v, &many.value, &many.coverage);
    let single = rmse(&gtao(&c0));
    let at16 = rmse(&accumulated(&g, &c0, 16, &RUNNING_MEAN, gtao));
    let at32 = rmse(&accumulated(&g, &c0, 32, &RUNNING_MEAN, gtao));
    let shipped = rmse(&accumulated(
        &g,
        &c0,
        16,
        &TemporalSettings::default(),
        gtao,
    ));
    let hbao_one = HbaoSettings {
        directions: 1,
        blur: false,
        ..Default::default()
    };
    let hbao_many = hbao_raw(
        &g,
        &c0,
        &HbaoSettings {
            directions: 16,
            ..hbao_one.clone()
        },
    );
    let hbao = |c: &CameraMatrices| hbao_raw(&g, c, &hbao_one).value;
    let hbao_single = rmse_to(&hbao(&c0), &hbao_many.value, &hbao_many.coverage);
    let hbao_at16 = rmse_to(
        &accumulated(&g, &c0, 16, &RUNNING_MEAN, hbao),
        &hbao_many.value,
        &hbao_many.coverage,
    );
    println!(
        "RMSE to 16 slices: GTAO one frame {single:.4}, 16 frames {at16:.4}, 32 frames {at32:.4}, \
         shipped settings {shipped:.4}; HBAO one frame {hbao_single:.4}, 16 frames {hbao_at16:.4}"
    );
    // With each slice normalised by its own open value (per_slice), GTAO is linear in its
    // slices and the accumulation reaches its 16-slice image as closely as HBAO's does, up to
    // the steps' jitter (one per pattern: the 16-slice image has its pixel's one, the 16
    // frames all 16): at 8 steps 0.025, at 32 steps 0.011.
    let linear = GtaoSettings {
        per_slice: true,
        steps: 32,
        ..one.clone()
    };
    let linear_many = gtao_raw(
        &g,
        &c0,
        &GtaoSettings {
            slices: 16,
            ..linear.clone()
        },
    );
    let gtao_linear = |c: &CameraMatrices| gtao_raw(&g, c, &linear).value;
    let linear_single = rmse_to(&gtao_linear(&c0), &linear_many.value, &linear_many.coverage);
    let linear_at16 = rmse_to(
        &accumulated(&g, &c0, 16, &RUNNING_MEAN, gtao_linear),
        &linear_many.value,
        &linear_many.coverage,
    );
    println!("per_slice GTAO: one frame {linear_single:.4}, 16 frames {linear_at16:.4}");
    assert!(
        linear_at16 < 0.1 * linear_single && linear_at16 < 0.015,
        "{linear_at16} vs {linear_single}"
    );
    assert!(at16 < 0.25 * single, "{at16} vs {single}");
    assert!(
        (at32 - at16).abs() < 0.1 * at16,
        "the floor: {at32} vs {at16}"
    );
    assert!(shipped < 0.3 * single, "{shipped} vs {single}");
    assert!(
        hbao_at16 < 0.1 * hbao_single && hbao_at16 < 0.015,
        "{hbao_at16} vs {hbao_single}"
    );
}

/// The passing scene: pixels of the wall that the box covered in the frame before have no
/// history (count 1); pixels seen in both frames keep theirs.
#[test]
fn disoccluded_pixels_start_over() {
    let scene = common::shipped("passing", 96, 72);
    let fps = scene.motion.as_ref().unwrap().fps;
    let s = TemporalSettings {
        accumulate: true,
        ..Default::default()
    };
    let mut history: Option<History> = None;
    let mut prev: Option<Frame> = None;
    for k in 0..6 {
        let f = Frame::new(&scene, k, fps).unwrap();
        let r = match &prev {
            Some(p) => f.reproject_to(p),
            None => vec![Reprojected::default(); f.g.len()],
        };
        let current = vec![Vec3::X; f.g.len()];
        let h = accumulate(&current, 1, &f.g, &r, history.as_ref(), &s);
        if let Some(p) = &prev {
            let box_tris = scene.motion.as_ref().unwrap().objects[0].triangles.clone();
            let on_box = |g: &GBuffer, k: usize| box_tris.contains(&(g.prim[k] as usize));
            let mut revealed = 0;
            for i in 0..f.g.len() {
                if !f.g.covered(i) || on_box(&f.g, i) {
                    continue;
                }
                // Where this wall or floor point was in the frame before, and the four texels
                // the stage reads there: all of them the box's, no history can survive.
                let q = Vec2::new((i % 96) as f32 + 0.5, (i / 96) as f32 + 0.5) + r[i].motion;
                let t = (q - Vec2::splat(0.5)).floor();
                let (x, y) = (t.x as i64, t.y as i64);
                if x < 0 || y < 0 || x + 1 >= 96 || y + 1 >= 72 {
                    continue;
                }
                let before = (y * 96 + x) as usize;
                let taps = [before, before + 1, before + 96, before + 97];
                if taps.iter().all(|&n| on_box(&p.g, n)) {
                    assert_eq!(h.value[i].w, 1.0, "pixel {i} was behind the box");
                    revealed += 1;
                }
            }
            assert!(revealed > 0, "frame {k}: nothing revealed");
        }
        history = Some(h);
        prev = Some(f);
    }
}
