//! The OBJ loader (and the MTL file it may name) on arbitrary bytes: an error or a mesh,
//! never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ssgi_reference::scene::obj::load_obj;

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("ssgi-fuzz-obj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create the fuzz folder");
    // The first half is the OBJ, the second its `m.mtl` (an OBJ that says `mtllib m.mtl`).
    let (obj, mtl) = data.split_at(data.len() / 2);
    std::fs::write(dir.join("m.mtl"), mtl).expect("write the MTL");
    let path = dir.join("m.obj");
    std::fs::write(&path, obj).expect("write the OBJ");
    let _ = load_obj(&path);
});
