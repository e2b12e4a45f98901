//! ssgi-gpu: the wgpu + WGSL twins of the reference passes.
//!
//! - [`context`]: the headless device, chosen by `WGPU_BACKEND` / `WGPU_ADAPTER_NAME`;
//! - [`readback`] and [`upload`]: the one way data goes to and comes back from the GPU;
//! - [`gbuffer`]: the G-buffer render pass (twin of `ssgi_reference::gbuffer`);
//! - [`ao`]: SSAO, HBAO, GTAO and their blur (twins of `ssgi_reference::ao`);
//! - [`rsm`] (and [`rsm::multires`]): reflective shadow maps and what is computed from them;
//! - [`hash`]: the WGSL `pcg4d` (twin of `ssgi_reference::hash`), evaluated by a compute pass;
//! - [`shaders`]: the WGSL sources, assembled from `shaders/`;
//! - [`passes`]: compiled passes by type, created on first use;
//! - [`temporal`]: motion vectors and the temporal accumulation stage;
//! - [`submission`] and [`timing`]: a technique's passes in one submission, and its time.

pub mod ao;
pub mod compute;
pub mod context;
pub mod error;
pub mod gbuffer;
pub mod gpu_gbuffer;
pub mod hash;
pub mod interface;
pub mod passes;
pub mod raster_pipeline;
pub mod readback;
pub mod rsm;
pub mod shaders;
pub mod shadow;
pub mod ssdo;
pub mod ssilvb;
pub mod submission;
pub mod temporal;
pub mod texture;
pub mod timing;
pub mod truth;
pub mod upload;

pub use context::{AdapterDescription, GpuContext};
pub use error::{GpuError, Result};
/// The wgpu this crate is built on, for callers that create their own resources.
pub use wgpu;
