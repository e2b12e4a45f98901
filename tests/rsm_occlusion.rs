//! Occlusion for RSM indirect light by ray marching in the camera's depth buffer
//! (`rsm::occlusion`, setting `occlusion_steps`): the rule on segments placed in front of and
//! behind the stored surfaces; 0 steps is the original to the bit; the test only ever
//! removes pixel lights (the same terms in the same order, fewer of them); and on the
//! Cornell box it removes light in every RSM technique that reads it.

mod common;

use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::rsm::multires::{MultiresSettings, multires, multires_occluded};
use ssgi::reference::rsm::occlusion::Occlusion;
use ssgi::reference::rsm::shoot::{ShootSettings, shoot, shoot_occluded};
use ssgi::reference::rsm::{RsmSettings, gather, generate};

#[test]
fn a_segment_behind_the_stored_surfaces_is_blocked_and_one_in_front_is_not() {
    let scene = common::shipped("cornell-box", 64, 48);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let occlusion = Occlusion::new(&g, &cam, 8).unwrap();
    assert!(Occlusion::new(&g, &cam, 0).is_none(), "0 steps: no test");
    let eye = cam.eye();
    let (mut behind, mut front) = (0, 0);
    for k in (0..g.len()).filter(|&k| g.covered(k)).step_by(7) {
        let surface = cam.to_world_point(g.position[k]);
        let ray = surface - eye;
        let next = cam.to_world_point(g.position[(k + 1).min(g.len() - 1)]) - eye;
        // Both ends (and so every point between) well behind the surface seen at k, and at
        // k + 1: every sample projects near those pixels, behind what they store.
        let (x, p) = (eye + ray * 1.5, eye + next * 1.5);
        // Both ends halfway to the surface: in front of everything the camera sees there.
        let (a, b) = (eye + ray * 0.5, eye + next * 0.5);
        if g.covered((k + 1).min(g.len() - 1)) {
            behind += occlusion.blocked(x, p) as u32;
            front += occlusion.blocked(a, b) as u32;
        }
    }
    assert!(behind > 100, "{behind} blocked behind the surfaces");
    assert_eq!(
        front, 0,
        "{front} segments in front of every surface blocked"
    );
}

#[test]
fn occlusion_only_removes_pixel_lights_and_zero_steps_is_the_original() {
    let scene = common::shipped("cornell-box-dark", 64, 64);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let s = RsmSettings {
        resolution: 32,
        ..Default::default()
    };
    let views = generate(&scene.mesh, &scene.lights, &s);
    let sh = ShootSettings {
        stride: 2,
        cutoff: 0.0,
        ..Default::default()
    };
    let m = MultiresSettings::default();
    let occluded = RsmSettings {
        occlusion_steps: 8,
        ..s
    };
    let pairs = [
        (
            "gather",
            gather(&g, &cam, &views, &s),
            gather(&g, &cam, &views, &occluded),
        ),
        (
            "shoot",
            shoot(&g, &cam, &views, &sh),
            shoot_occluded(&g, &cam, &views, &sh, 8),
        ),
        (
            "multires",
            multires(&g, &cam, &views, &sh, &m).0,
            multires_occluded(&g, &cam, &views, &sh, &m, 8).0,
        ),
    ];
    assert_eq!(
        shoot_occluded(&g, &cam, &views, &sh, 0).value,
        pairs[1].1.value
    );
    assert_eq!(
        multires_occluded(&g, &cam, &views, &sh, &m, 0).0.value,
        pairs[2].1.value
    );
    for (what, open, blocked) in &pairs {
        let (mut darker, mut sum_open, mut sum_blocked) = (0, 0.0f64, 0.0f64);
        for k in (0..g.len()).filter(|&k| g.covered(k)) {
            // A subset of the same non-negative terms, added in the same order.
            assert!(
                blocked.value[k].cmple(open.value[k]).all(),
                "{what}: pixel {k} brighter with occlusion"
            );
            darker += (blocked.value[k] != open.value[k]) as usize;
            sum_open += open.value[k].x as f64;
            sum_blocked += blocked.value[k].x as f64;
        }
        eprintln!(
            "{what}: {darker} pixels darker; mean red {:.4} → {:.4}",
            sum_open / g.coverage_count() as f64,
            sum_blocked / g.coverage_count() as f64
        );
        // The box's two blocks hide parts of the walls and floor from one another.
        assert!(
            darker * 10 > g.coverage_count(),
            "{what}: {darker} pixels darker"
        );
    }
}
