//! A perspective look-at camera, and the ray through any pixel (for CPU reference images).
//!
//! World space is right-handed with +y up. The projection is glam's Vulkan one: depth in
//! [0, 1] and NDC y pointing *down*, matching Vulkan's framebuffer, so with parvo's ordinary
//! (positive-height) viewport the world's up is the image's top without any flip.

use glam::{DVec3, Mat4, Vec3};

/// Where the eye is, what it looks at, and its lens.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position (world).
    pub eye: Vec3,
    /// The point at the image centre (world).
    pub target: Vec3,
    /// Which way is up for the viewer (world; need not be exactly orthogonal to the view).
    pub up: Vec3,
    /// Vertical field of view in radians.
    pub fov_y: f32,
    /// Width over height of the image.
    pub aspect: f32,
    /// Near clipping distance.
    pub near: f32,
    /// Far clipping distance.
    pub far: f32,
}

impl Camera {
    /// World → view (right-handed, looking down −z).
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye, self.target, self.up.normalize())
    }

    /// View → clip, Vulkan conventions (depth 0..1, y down).
    pub fn projection(&self) -> Mat4 {
        glam::camera::rh::proj::vulkan::perspective(self.fov_y, self.aspect, self.near, self.far)
    }

    /// World → clip.
    pub fn view_proj(&self) -> Mat4 {
        self.projection() * self.view()
    }

    /// The ray from the eye through pixel position (`x`, `y`) of a `width`×`height` image
    /// (pixel centres are at +0.5; y grows downwards), in f64: origin and unit direction.
    pub fn pixel_ray(&self, x: f64, y: f64, width: u32, height: u32) -> (DVec3, DVec3) {
        let eye = self.eye.as_dvec3();
        let forward = (self.target.as_dvec3() - eye).normalize();
        let right = forward.cross(self.up.as_dvec3()).normalize();
        let up = right.cross(forward);
        let tan_half = (f64::from(self.fov_y) / 2.0).tan();
        let ndc_x = 2.0 * x / f64::from(width) - 1.0;
        let ndc_y = 2.0 * y / f64::from(height) - 1.0; // −1 at the top row
        let dir = forward + right * (ndc_x * tan_half * f64::from(self.aspect)) - up * (ndc_y * tan_half);
        (eye, dir.normalize())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    #[test]
    fn pixel_rays_agree_with_the_projection_matrix() {
        let cam = Camera {
            eye: Vec3::new(0.3, 0.5, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 0.7,
            aspect: 1.5,
            near: 0.1,
            far: 10.0,
        };
        let (w, h) = (300, 200);
        for (x, y) in [(0.5, 0.5), (150.0, 100.0), (299.5, 10.5), (20.0, 180.0)] {
            let (o, d) = cam.pixel_ray(x, y, w, h);
            let p = (o + d * 2.5).as_vec3();
            let clip = cam.view_proj() * Vec4::new(p.x, p.y, p.z, 1.0);
            let (px, py) = ((clip.x / clip.w + 1.0) * 0.5 * w as f32, (clip.y / clip.w + 1.0) * 0.5 * h as f32);
            assert!((f64::from(px) - x).abs() < 1e-3 && (f64::from(py) - y).abs() < 1e-3, "{x},{y} -> {px},{py}");
        }
        // World up is the image's top: a point above the target projects above the centre.
        let clip = cam.view_proj() * Vec4::new(0.0, 0.5, 0.0, 1.0);
        assert!(clip.y / clip.w < 0.0);
    }
}
