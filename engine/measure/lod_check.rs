//! Finding pixels that read the wrong mip level, for lessons and tests about seams.
//!
//! A texture-coordinate seam (u jumping from 1 to 0) makes the GPU's derivative of u huge in
//! the 2×2 pixel quads it crosses, so those pixels read a far smaller mip level than their
//! neighbours. With a texture whose levels have distinct colours ("level-coded"), the level
//! each pixel read can be read back and compared with its surroundings.

use crate::geometry::camera::Camera;
use crate::geometry::sphere::{dir_to_uv, ray_unit_sphere};

/// Which pixels of a `width`×`height` view of the unit sphere lie on its seam: a CPU ray cast
/// finds the sphere point under each pixel centre, and a pixel is on the seam if u wraps (jumps by
/// more than half) between it and a neighbour up to two pixels away.
pub fn seam_mask(camera: &Camera, width: u32, height: u32) -> Vec<bool> {
    let u_at = |x: i64, y: i64| -> Option<f64> {
        let (o, d) = camera.pixel_ray(x as f64 + 0.5, y as f64 + 0.5, width, height);
        ray_unit_sphere(o, d).map(|p| dir_to_uv(p).0)
    };
    let us: Vec<Option<f64>> = (0..i64::from(height))
        .flat_map(|y| (0..i64::from(width)).map(move |x| (x, y)))
        .map(|(x, y)| u_at(x, y))
        .collect();
    let at = |x: i64, y: i64| {
        { (0..i64::from(width)).contains(&x) && (0..i64::from(height)).contains(&y) }
            .then(|| us[(y * i64::from(width) + x) as usize])
            .flatten()
    };
    (0..i64::from(height))
        .flat_map(|y| (0..i64::from(width)).map(move |x| (x, y)))
        .map(|(x, y)| {
            let Some(u) = at(x, y) else { return false };
            (-2..=2).any(|dy| (-2..=2).any(|dx| at(x + dx, y + dy).is_some_and(|n| (n - u).abs() > 0.5)))
        })
        .collect()
}

/// Counts seam pixels of a level-coded image (alpha 255 on the object, anything else off it)
/// that read a mip level more than one above the median of their neighbours: the seam line's
/// signature. `level_of` reads the level back from a pixel's colour. The neighbours are the 16 pixels
/// two steps away (the ring around the 3×3 block): the line is up to two pixels wide (both
/// pixels of a 2×2 quad get the quad's derivative), so nearer neighbours can be on it too.
/// Pixels within two pixels of the silhouette are not counted.
pub fn wrong_lod_pixels(img: &image::RgbaImage, seam: &[bool], level_of: impl Fn(image::Rgba<u8>) -> u32) -> usize {
    let (w, h) = img.dimensions();
    let on_sphere = |x: u32, y: u32| img.get_pixel(x, y)[3] == 255;
    let mut count = 0;
    let ring: Vec<(i32, i32)> = (-2..=2)
        .flat_map(|dy| (-2..=2).map(move |dx| (dx, dy)))
        .filter(|&(dx, dy)| dx * dx == 4 || dy * dy == 4)
        .collect();
    for y in 2..h - 2 {
        for x in 2..w - 2 {
            if !seam[(y * w + x) as usize] || !on_sphere(x, y) {
                continue;
            }
            let mut n: Vec<u32> = Vec::with_capacity(16);
            for &(dx, dy) in &ring {
                let (nx, ny) = ((x as i32 + dx) as u32, (y as i32 + dy) as u32);
                if on_sphere(nx, ny) {
                    n.push(level_of(*img.get_pixel(nx, ny)));
                }
            }
            n.sort_unstable();
            // Only pixels whose whole ring is on the sphere: at the silhouette the level rises
            // steeply for a real reason (the surface turns away), and a partial ring is biased.
            if n.len() == ring.len() && level_of(*img.get_pixel(x, y)) > n[n.len() / 2] + 1 {
                count += 1;
            }
        }
    }
    count
}
