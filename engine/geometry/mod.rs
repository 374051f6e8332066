//! Geometry on the CPU: cameras, the UV sphere, the icosphere and projected texture
//! coordinates.

pub mod camera;
pub mod icosphere;
pub mod sphere;
pub mod uv_projection;
pub mod vertex;
