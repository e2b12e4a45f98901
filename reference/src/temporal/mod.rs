//! Time: the reprojection of a frame into the one before ([`reprojection`]: motion vectors),
//! the temporal accumulation stage any screen-space technique can put after itself
//! ([`accumulate`]), and the figures of the error over a sequence ([`figures`]).

pub mod accumulate;
pub mod figures;
pub mod reprojection;
pub mod sequence;
