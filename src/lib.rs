//! ssgi: a laboratory for screen-space global illumination.
//!
//! This root crate re-exports the workspace crates so that the integration tests (tests/) and
//! downstream users can name everything through one path:
//!
//! - [`reference`]: the CPU reference (G-buffer rasterizer, ray-traced ground truth, metrics, I/O);
//! - [`gpu`]: the wgpu passes that compute the same images;
//! - [`tools`]: the `ssgi` command-line program.

pub use ssgi_gpu as gpu;
pub use ssgi_reference as reference;
pub use ssgi_tools as tools;
