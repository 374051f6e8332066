//! Scenes that several programs draw: a lesson and a report, or several lessons. Each is
//! named after what it shows, and its module doc says which lesson teaches it:
//! the projected-UV icosphere (lesson 02), the UV precision experiment (lesson 03), the
//! magnifier with its bicubic filters (lesson 08), the tilted ground plane (lessons 06 and
//! 07), one sphere draw (Task #6), the textured quad (lessons 01 and 03), and the panel grid
//! that draws the labelled multi-panel pictures live (lessons 02 to 04 and 08 to 10).

pub mod affine;
pub mod earth;
pub mod magnifier;
pub mod magnify_pass;
pub mod panel_grid;
pub mod plane;
pub mod projection;
pub mod sphere_pass;
pub mod tangent_view;
pub mod textured_quad;
pub mod uv_precision;
