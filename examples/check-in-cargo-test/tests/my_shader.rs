//! A user's own test: their AO shader (here examples/shaders/marched_ao.wgsl, with its TOML
//! beside it) against ssgi's ray-traced truth on two scenes, with the error it must stay under.

use std::path::Path;

use ssgi_reference::scene::Scene;
use ssgi_tools::check::{Checker, Definition, load_shader};

#[test]
fn my_ao_shader_matches_the_truth() -> anyhow::Result<()> {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // The definition my shader estimates: cosine-weighted accessibility within 0.5 m, and the
    // truth traced with 128 rays per pixel (its noise is removed from the figure below).
    let definition = Definition::ao(0.5, 128);
    let shader = load_shader(
        &repo.join("examples/shaders/marched_ao.wgsl"),
        definition.output(),
        &["directions=32".to_string()],
    )?;
    let checker = Checker::new(shader)?;
    for (scene, bound) in [("plane", 1e-4), ("corner", 0.06)] {
        let scene =
            Scene::load(&repo.join(format!("scenes/{scene}.toml")))?.with_resolution(96, 96)?;
        let result = checker.scene(&scene, &definition)?;
        let f = &result.figures;
        assert_eq!(f.unwritten + f.non_finite, 0, "{f:?}");
        assert!(f.gated_rmse() < bound, "{}: {f:?}", scene.name);
    }
    Ok(())
}
