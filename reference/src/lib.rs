//! ssgi-reference: the CPU reference of ssgi.
//!
//! Everything a GPU pass is checked against, written to be read: scenes ([`scene`]), the
//! camera ([`camera`]), a Vulkan-rules rasterizer ([`raster`]) producing the G-buffer
//! ([`gbuffer`]), the shared hash and samplers ([`hash`], [`sampling`]), the BVH ([`bvh`]) and
//! the ray-traced ground truth ([`truth`]), error metrics ([`metrics`]) and image files
//! ([`image`]). No GPU code lives here.

pub mod ao;
pub mod bvh;
pub mod camera;
pub mod error;
#[doc(hidden)]
pub mod fuzzing;
pub mod gbuffer;
pub mod hash;
pub mod image;
pub mod light;
pub mod metrics;
pub mod params;
pub mod raster;
pub mod rsm;
pub mod sampling;
pub mod scene;
pub mod settings;
pub mod shadow;
pub mod ssdo;
pub mod ssilvb;
pub mod temporal;
pub mod truth;

pub use error::{Error, Result};
