//! Shading data: normal maps made from height maps (and the stencils that estimate their
//! slopes), what their mip levels keep of the relief, and the tangent frames that turn a
//! normal-map texel into a surface normal.

pub mod normal_map;
pub mod normal_mips;
pub mod stencil;
pub mod tangent_frames;
