//! The EXR reader of `ssgi compare` and of lat-long environments on arbitrary bytes: an
//! error or an image, never a panic, a hang or an allocation the file's size does not justify.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ssgi_reference::image::exr::read_exr;
use ssgi_reference::scene::LatLong;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("ssgi-fuzz-exr-{}.exr", std::process::id()));
    std::fs::write(&path, data).expect("write the input");
    let _ = read_exr(&path);
    let _ = LatLong::load(&path);
});
