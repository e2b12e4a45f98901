//! Every input a fuzzer (`fuzz/`) once failed on, read again through the same entry point in
//! the normal suite: each must give a clear error (or a value), never a panic or an
//! allocation the file does not justify. Files live in `tests/fuzz_regressions/<target>/`.

use std::path::{Path, PathBuf};

use ssgi::reference::image::exr::read_exr;
use ssgi::reference::scene::LatLong;

fn inputs(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_regressions")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files
}

/// The `exr` target: a 565-byte file whose header declares a data window of about 2³²
/// pixels made the exr crate allocate 64 GiB before reading any pixel; now the header is
/// checked first and the file refused with the size it declares.
#[test]
fn exr_inputs_that_once_failed_are_refused_with_a_message() {
    let files = inputs("exr");
    assert!(!files.is_empty());
    for f in files {
        let e = read_exr(&f).expect_err("a malformed EXR must be refused");
        eprintln!("{}: {e}", f.display());
        assert!(e.to_string().contains(&*f.to_string_lossy()), "{e}");
        assert!(LatLong::load(&f).is_err());
    }
    let e = read_exr(&inputs("exr")[0]).unwrap_err().to_string();
    assert!(e.contains("declares a"), "{e}");
}
