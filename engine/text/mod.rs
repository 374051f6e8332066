//! Text: a font atlas rasterised once from the embedded DejaVu Sans ([`font_atlas`]), drawn
//! by the window's overlay on the GPU and by [`label`] into the lessons' PNG pictures on the
//! CPU, so that a multi-panel picture says what each panel is.

pub mod font_atlas;
pub mod label;
