//! Scenes that several programs draw: the tilted ground plane (lessons 06 and 07, the
//! filtering report), one sphere draw (Task #6) and the textured quad (lesson 01 onwards).

pub mod plane;
pub mod sphere_pass;
pub mod textured_quad;
