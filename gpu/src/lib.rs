//! ssgi-gpu: the wgpu + WGSL twins of the reference passes.
//!
//! Empty for now: the headless wgpu context, the G-buffer render pass and the parity harness
//! arrive with the GPU foundation issue. Until then every `--backend gpu` request is refused by
//! the command-line program with a message that says so.

/// Whether this build has GPU passes. `false` until the GPU foundation lands.
pub const AVAILABLE: bool = false;
