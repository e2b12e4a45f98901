//! The glTF loader on arbitrary bytes, as a `.glb` and as a `.gltf` beside a buffer and an
//! image it may name (`b.bin`, `t.png`): an error or a mesh, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ssgi_reference::scene::gltf::load_gltf;

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("ssgi-fuzz-gltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create the fuzz folder");
    // The first half is the file; the second half is both the buffer and the image it may
    // refer to by those names.
    let (file, rest) = data.split_at(data.len() / 2);
    std::fs::write(dir.join("b.bin"), rest).expect("write the buffer");
    std::fs::write(dir.join("t.png"), rest).expect("write the image");
    for name in ["m.glb", "m.gltf"] {
        let path = dir.join(name);
        std::fs::write(&path, file).expect("write the file");
        let _ = load_gltf(&path);
    }
});
