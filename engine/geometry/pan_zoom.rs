//! A pan and zoom control for flat lessons: drag moves the texture, the wheel zooms into it
//! around the pointer, down to single texels a few dozen pixels wide (to inspect filtering).
//!
//! It is a 2D affine map from the texture coordinates a lesson draws with (0…1 across its
//! quad or panel) to the ones it samples: `uv' = centre + (uv − ½) / zoom`. At `zoom` 1 and
//! `centre` (½, ½) it is the identity, so the unzoomed window shows exactly the lesson's
//! picture. Each flat lesson multiplies its own UV transform by [`PanZoom::matrix`].

use glam::{DVec2, Mat3, Vec2};

use crate::scene::{Button, Pointer};

/// Where the view is centred in the texture and how far it is zoomed in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PanZoom {
    /// The texture coordinate at the centre of the view.
    pub centre: DVec2,
    /// Magnification: 1 shows the whole 0…1 range, 2 half of it, …
    pub zoom: f64,
    /// The largest zoom: the one at which one texel spans [`MAX_PIXELS_PER_TEXEL`] pixels.
    pub max_zoom: f64,
    /// The view rectangle in window pixels (left, top, width, height): where 0…1 lies.
    view: [f64; 4],
}

/// How large one texel may get: big enough to see where a texel's filtered value comes from.
pub const MAX_PIXELS_PER_TEXEL: f64 = 48.0;
/// Zoom factor per wheel notch (about 19 %: ten notches zoom in by about six).
const ZOOM_PER_NOTCH: f64 = 1.2;

impl PanZoom {
    /// The identity view of a texture of `texels` texels across, shown over `view_px` pixels.
    pub fn new(texels: f64, view_px: [f64; 4]) -> Self {
        let mut p = PanZoom { centre: DVec2::splat(0.5), zoom: 1.0, max_zoom: 1.0, view: view_px };
        p.set_view(view_px, texels);
        p
    }

    /// The view is now the rectangle `view_px` (left, top, width, height) in window pixels
    /// showing `texels` texels across at zoom 1 (call it from `Scene::resize`).
    pub fn set_view(&mut self, view_px: [f64; 4], texels: f64) {
        self.view = view_px;
        self.max_zoom = (MAX_PIXELS_PER_TEXEL * texels / view_px[2].max(1.0)).max(1.0);
        self.zoom = self.zoom.clamp(1.0, self.max_zoom);
    }

    /// The lesson's coordinate (0…1 over the view) under window pixel (`x`, `y`).
    fn view_uv(&self, x: f64, y: f64) -> DVec2 {
        DVec2::new((x - self.view[0]) / self.view[2].max(1.0), (y - self.view[1]) / self.view[3].max(1.0))
    }

    /// Applies a left-button drag (pan: the texture follows the pointer) or the wheel (zoom
    /// about the point under the pointer, which stays put). Returns whether the view changed.
    pub fn pointer(&mut self, input: Pointer) -> bool {
        match input {
            Pointer::Drag { button: Button::Left, dx, dy, .. } => {
                let d = DVec2::new(f64::from(dx) / self.view[2].max(1.0), f64::from(dy) / self.view[3].max(1.0));
                self.centre -= d / self.zoom;
                dx != 0.0 || dy != 0.0
            }
            Pointer::Wheel { lines, x, y } => {
                let before = self.zoom;
                let under = self.map(self.view_uv(f64::from(x), f64::from(y)));
                self.zoom = (self.zoom * ZOOM_PER_NOTCH.powf(f64::from(lines))).clamp(1.0, self.max_zoom);
                // Keep the texel under the pointer where it is: solve map(view_uv) = under.
                let s = self.view_uv(f64::from(x), f64::from(y));
                self.centre = under - (s - DVec2::splat(0.5)) / self.zoom;
                self.zoom != before
            }
            Pointer::Drag { .. } => false,
        }
    }

    /// Maps a lesson coordinate (0…1 over the view) to the texture coordinate it shows.
    pub fn map(&self, uv: DVec2) -> DVec2 {
        self.centre + (uv - DVec2::splat(0.5)) / self.zoom
    }

    /// [`PanZoom::map`] as a 3×3 matrix for a shader's UV transform (`uv' = M · (u, v, 1)`).
    pub fn matrix(&self) -> Mat3 {
        let s = (1.0 / self.zoom) as f32;
        let c = self.centre.as_vec2();
        Mat3::from_translation(c) * Mat3::from_scale(Vec2::splat(s)) * Mat3::from_translation(Vec2::splat(-0.5))
    }

    /// Whether this is the identity view (the lesson's own picture).
    pub fn is_identity(&self) -> bool {
        self.zoom == 1.0 && self.centre == DVec2::splat(0.5)
    }

    /// Back to the identity view.
    pub fn reset(&mut self) {
        self.zoom = 1.0;
        self.centre = DVec2::splat(0.5);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_as_the_identity_and_the_matrix_agrees_with_map() {
        let mut p = PanZoom::new(256.0, [0.0, 0.0, 512.0, 512.0]);
        assert!(p.is_identity());
        assert!(p.matrix().abs_diff_eq(Mat3::IDENTITY, 1e-6));
        p.pointer(Pointer::Wheel { lines: 3.0, x: 100.0, y: 300.0 });
        p.pointer(Pointer::Drag { button: Button::Left, dx: 20.0, dy: -7.0, x: 0.0, y: 0.0 });
        for uv in [DVec2::new(0.1, 0.9), DVec2::new(0.5, 0.5), DVec2::new(1.0, 0.0)] {
            let m = p.matrix() * glam::Vec3::new(uv.x as f32, uv.y as f32, 1.0);
            assert!((m.truncate().as_dvec2() - p.map(uv)).length() < 1e-5);
        }
    }

    #[test]
    fn wheel_keeps_the_texel_under_the_pointer_and_stops_at_single_texels() {
        let mut p = PanZoom::new(256.0, [10.0, 20.0, 512.0, 512.0]);
        let (x, y) = (110.0f32, 400.0f32);
        let before = p.map(p.view_uv(f64::from(x), f64::from(y)));
        assert!(p.pointer(Pointer::Wheel { lines: 2.0, x, y }));
        let after = p.map(p.view_uv(f64::from(x), f64::from(y)));
        assert!((before - after).length() < 1e-9);
        p.pointer(Pointer::Wheel { lines: 1000.0, x, y });
        // 256 texels over 512 pixels, 48 pixels per texel at most: zoom 24.
        assert!((p.zoom - 24.0).abs() < 1e-9);
        p.pointer(Pointer::Wheel { lines: -1000.0, x, y });
        assert_eq!(p.zoom, 1.0);
    }

    #[test]
    fn dragging_moves_the_texture_with_the_pointer() {
        let mut p = PanZoom::new(256.0, [0.0, 0.0, 400.0, 400.0]);
        p.pointer(Pointer::Drag { button: Button::Left, dx: 40.0, dy: 0.0, x: 0.0, y: 0.0 });
        // The texture moved right by 40 px = 0.1 of the view: the view now starts at u = −0.1.
        assert!((p.map(DVec2::ZERO).x + 0.1).abs() < 1e-12);
    }
}
