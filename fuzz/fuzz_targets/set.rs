//! `--set` arguments and scene-table values on arbitrary text: split as the command line
//! splits them, then checked by every technique table, as `ssgi render --set` and a scene's
//! `[table]` apply them. An error or a setting, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ssgi_reference::scene::settings::{TABLES, check, split_set};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for table in TABLES {
        if let Ok((key, value)) = split_set(table, text) {
            let _ = check(table, key, value);
        }
    }
});
