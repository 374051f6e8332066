//! Geometry on the CPU: cameras and the orbit and pan/zoom controls that move them, the UV
//! sphere, the icosphere and projected texture coordinates.

pub mod camera;
pub mod icosphere;
pub mod orbit;
pub mod pan_zoom;
pub mod sphere;
pub mod uv_projection;
pub mod vertex;
