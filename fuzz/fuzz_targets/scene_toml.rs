//! The scene loader on arbitrary scene-file text, beside a valid mesh: an error or a scene,
//! never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ssgi_reference::scene::Scene;

fuzz_target!(|data: &[u8]| {
    let dir = ssgi_fuzz_dir("scene_toml");
    let path = dir.join("scene.toml");
    std::fs::write(&path, data).expect("write the input");
    let _ = Scene::load(&path);
});

/// A per-process folder holding the input file and a small valid mesh it may name.
fn ssgi_fuzz_dir(target: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ssgi-fuzz-{target}-{}", std::process::id()));
    if !dir.join("plane.obj").is_file() {
        std::fs::create_dir_all(&dir).expect("create the fuzz folder");
        std::fs::write(
            dir.join("plane.obj"),
            "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nf 1 2 3 4\n",
        )
        .expect("write the mesh");
    }
    dir
}
