//! The browser lab's fixed views of a scene: the scene's own camera, then the eye orbited about
//! its target around world +Y by each angle of [`ORBITS`] (docs/lab.md): small enough that a
//! camera looking into a room (the Cornell box) stays in front of its opening. Public so that the
//! lab's tests rebuild exactly the views the site was written for.

use glam::Mat3;
use ssgi_reference::scene::Scene;

/// The extra views besides the scene's camera: orbits about the target, degrees.
pub const ORBITS: [f32; 2] = [15.0, -15.0];

/// The scene's camera, then each orbit, at `width`×`height`, with a line saying which it is.
pub fn lab_views(scene: &Scene, width: u32, height: u32) -> Vec<(Scene, String)> {
    let first = Scene {
        width,
        height,
        ..scene.clone()
    };
    let mut out = vec![(first.clone(), "the scene's camera".to_string())];
    for degrees in ORBITS {
        let mut s = first.clone();
        let c = &mut s.camera;
        // eye' = target + R_y(θ) (eye − target); up turns with it.
        let turn = Mat3::from_rotation_y(degrees.to_radians());
        c.eye = c.target + turn * (c.eye - c.target);
        c.up = turn * c.up;
        out.push((
            s,
            format!("the camera orbited {degrees}° about its target around +Y"),
        ));
    }
    out
}
