//! Time on the GPU: the reprojection pass (motion vectors, twin of
//! `ssgi_reference::temporal::reprojection`) and the temporal accumulation stage (twin of
//! `ssgi_reference::temporal::accumulate`).

pub mod accumulate;
pub mod reprojection;
