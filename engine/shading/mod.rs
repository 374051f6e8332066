//! Shading data: normal maps made from height maps, and the tangent frames that turn a
//! normal-map texel into a surface normal.

pub mod normal_map;
pub mod tangent_frames;
