//! SSDO's indirect bounce takes its senders from the direct pass's own blocking test, marched
//! or not (`reference::ssdo::blocker`): a pixel whose direct light sees every sample open has
//! no sender, and one whose direct light is blocked has one.

mod common;

use glam::Vec3;
use ssgi::reference::gbuffer::GBuffer;
use ssgi::reference::image::ColorImage;
use ssgi::reference::ssdo::{SsdoSettings, ssdo_indirect_raw, ssdo_raw};

/// On the corner (a floor meeting a wall, constant white sky) with every sender lit by 1,
/// a covered pixel gets bounce light exactly when its direct pass found a blocked sample:
/// the direct light is ρ · open/N, so "blocked" is direct < ρ.
#[test]
fn the_bounce_has_senders_exactly_where_the_direct_pass_is_blocked() {
    let scene = common::shipped("corner", 96, 96);
    let cam = scene.matrices().unwrap();
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    for march_steps in [0, 4, 8] {
        let s = SsdoSettings {
            march_steps,
            blur: false,
            ..Default::default()
        };
        let direct = ssdo_raw(&g, &cam, &scene.environment, &s);
        let lit = ColorImage {
            value: vec![Vec3::ONE; direct.value.len()],
            ..direct.clone()
        };
        let bounce = ssdo_indirect_raw(&g, &cam, &lit, &s);
        let n = s.samples as f32;
        let (mut blocked, mut open_with_bounce, mut blocked_without) = (0, 0, 0);
        for k in (0..g.len()).filter(|&k| g.covered(k)) {
            let all_open = g.albedo[k] * Vec3::splat(n) / n;
            let is_blocked = direct.value[k] != all_open;
            let has_bounce = bounce.value[k].max_element() > 0.0;
            blocked += is_blocked as usize;
            open_with_bounce += (!is_blocked && has_bounce) as usize;
            blocked_without += (is_blocked && !has_bounce) as usize;
        }
        eprintln!(
            "march {march_steps}: {blocked} blocked pixels; open with bounce {open_with_bounce}, \
             blocked without bounce {blocked_without}"
        );
        assert!(
            blocked > 500,
            "the wall must block the floor's samples: {blocked}"
        );
        assert_eq!(open_with_bounce, 0, "march {march_steps}");
        // A blocker behind the receiver's own plane (the floor itself at a grazing angle)
        // sends nothing by its cosines; on the corner that is rare.
        assert!(
            blocked_without * 100 < blocked,
            "march {march_steps}: {blocked_without} of {blocked}"
        );
    }
}
