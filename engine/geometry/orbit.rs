//! An orbit control for lessons with a camera: drag to turn the view around a centre, wheel
//! to move closer or further.
//!
//! The convention is "the object follows the pointer", as when turning a globe by hand:
//! dragging right turns the object's front to the right (the eye moves left around it),
//! dragging down turns its front down (the eye moves up). Angles are in degrees; the pitch
//! stops short of the poles, where "up" would flip.

use glam::Vec3;

use crate::scene::{Button, Pointer};

/// Yaw, pitch and distance of an eye around a centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// Rotation about the vertical axis in degrees; 0 puts the eye on +z.
    pub yaw_deg: f64,
    /// Elevation above the horizontal plane in degrees (−89…89).
    pub pitch_deg: f64,
    /// Distance from the centre.
    pub distance: f64,
    /// The closest the wheel may bring the eye.
    pub min_distance: f64,
    /// The furthest the wheel may take it.
    pub max_distance: f64,
}

/// Degrees of turn per pixel of drag: 360° over about three window widths, slow enough to
/// aim and fast enough to go round.
const DEGREES_PER_PIXEL: f64 = 0.25;
/// Distance factor per wheel notch: ten notches roughly halve or double it.
const ZOOM_PER_NOTCH: f64 = 0.93;
/// The pitch limit: at ±90° the view direction is parallel to "up" and look-at breaks.
const MAX_PITCH: f64 = 89.0;

impl Orbit {
    /// An orbit at `yaw_deg`, `pitch_deg` and `distance`, zooming within `min`..`max`.
    pub fn new(yaw_deg: f64, pitch_deg: f64, distance: f64, (min_distance, max_distance): (f64, f64)) -> Self {
        Orbit { yaw_deg, pitch_deg: pitch_deg.clamp(-MAX_PITCH, MAX_PITCH), distance, min_distance, max_distance }
    }

    /// Applies a left-button drag (turn) or the wheel (distance); other input is ignored.
    /// Returns whether the orbit changed.
    pub fn pointer(&mut self, input: Pointer) -> bool {
        match input {
            Pointer::Drag { button: Button::Left, dx, dy, .. } => {
                self.yaw_deg = (self.yaw_deg - f64::from(dx) * DEGREES_PER_PIXEL).rem_euclid(360.0);
                self.pitch_deg = (self.pitch_deg + f64::from(dy) * DEGREES_PER_PIXEL).clamp(-MAX_PITCH, MAX_PITCH);
                dx != 0.0 || dy != 0.0
            }
            Pointer::Wheel { lines, .. } => {
                let before = self.distance;
                self.distance =
                    (self.distance * ZOOM_PER_NOTCH.powf(f64::from(lines))).clamp(self.min_distance, self.max_distance);
                self.distance != before
            }
            Pointer::Drag { .. } => false,
        }
    }

    /// The eye position around `centre`: yaw about +y from +z, then pitch up.
    pub fn eye(&self, centre: Vec3) -> Vec3 {
        let (yaw, pitch) = (self.yaw_deg.to_radians(), self.pitch_deg.to_radians());
        let dir = Vec3::new((pitch.cos() * yaw.sin()) as f32, pitch.sin() as f32, (pitch.cos() * yaw.cos()) as f32);
        centre + dir * self.distance as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drag(dx: f32, dy: f32) -> Pointer {
        Pointer::Drag { button: Button::Left, dx, dy, x: 0.0, y: 0.0 }
    }

    #[test]
    fn dragging_right_moves_the_eye_left_and_down_moves_it_up() {
        let mut o = Orbit::new(0.0, 0.0, 3.0, (1.0, 10.0));
        assert!((o.eye(Vec3::ZERO) - Vec3::new(0.0, 0.0, 3.0)).length() < 1e-6);
        assert!(o.pointer(drag(40.0, 0.0)));
        assert!(o.eye(Vec3::ZERO).x < 0.0, "{o:?}");
        assert!(o.pointer(drag(0.0, 40.0)));
        assert!(o.eye(Vec3::ZERO).y > 0.0, "{o:?}");
        assert!((o.eye(Vec3::ZERO).length() - 3.0).abs() < 1e-5);
    }

    #[test]
    fn pitch_and_distance_stay_in_their_ranges() {
        let mut o = Orbit::new(0.0, 0.0, 3.0, (1.0, 10.0));
        o.pointer(drag(0.0, 1e6));
        assert_eq!(o.pitch_deg, MAX_PITCH);
        o.pointer(Pointer::Wheel { lines: 1000.0, x: 0.0, y: 0.0 });
        assert_eq!(o.distance, 1.0);
        assert!(!o.pointer(Pointer::Wheel { lines: 1.0, x: 0.0, y: 0.0 }), "already at the limit");
        o.pointer(Pointer::Wheel { lines: -1000.0, x: 0.0, y: 0.0 });
        assert_eq!(o.distance, 10.0);
        assert!(!o.pointer(Pointer::Drag { button: Button::Right, dx: 5.0, dy: 5.0, x: 0.0, y: 0.0 }));
    }
}
