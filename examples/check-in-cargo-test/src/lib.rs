//! An example of checking your own shader in your own `cargo test`: see
//! `tests/my_shader.rs`. A project of yours depends on `ssgi-tools` (and `ssgi-reference` for
//! scenes) and calls `ssgi_tools::check` as this test does.
