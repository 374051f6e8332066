//! The CPU truth a normal-mapped sphere is measured against, and the comparisons.
//!
//! A GPU picture of a normal-mapped sphere is only as right as its tangent frame, its mesh and
//! its filtering. To tell these apart, the truth is computed on the CPU in f64, pixel by
//! pixel, for exactly the view the GPU rendered ([`SphereView`]): the ray through each pixel
//! centre hits the unit sphere (or the flat triangles of its mesh), the normal map is sampled
//! there and applied in the sphere's exact east/north frame. Comparing the GPU's world-space
//! normals with it gives angular errors ([`AngleStats`]); comparing a float diffuse image with
//! the analytic max(0, n·l) gives the error of per-vertex or per-pixel lighting.
//!
//! Used by Task #6 (`samples/task6_earth.rs`): its tests and `report_normal_mapping`.

use glam::{DMat3, DVec3};

use crate::error::Result;
use crate::geometry::camera::Camera;
use crate::geometry::sphere::{self, SphereMesh, VertexLayout};
use crate::shading::normal_map;

/// The unit sphere as the GPU drew it: its rotation, the camera and the image size. Each
/// reference image has one entry per pixel, row by row from the top, like a readback.
#[derive(Clone, Copy, Debug)]
pub struct SphereView {
    /// The camera the sphere was rendered with.
    pub camera: Camera,
    /// The sphere's model matrix, a pure rotation: world = model · local.
    pub model: DMat3,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

impl SphereView {
    /// Calls `f(origin, dir)` with the ray through each pixel centre, in the sphere's local
    /// space. World = model · local; the model is a rotation, so local = modelᵀ · world.
    fn local_rays<T>(&self, mut f: impl FnMut(DVec3, DVec3) -> T) -> Vec<T> {
        let to_local = self.model.transpose();
        let (w, h) = (self.width, self.height);
        let mut out = Vec::with_capacity(w as usize * h as usize);
        for y in 0..h {
            for x in 0..w {
                let (origin, dir) = self.camera.pixel_ray(f64::from(x) + 0.5, f64::from(y) + 0.5, w, h);
                out.push(f(to_local * origin, to_local * dir));
            }
        }
        out
    }

    /// Calls `f(hit)` with the local-space point where each pixel's ray hits the unit sphere.
    fn per_pixel_hits<T>(&self, f: impl Fn(DVec3) -> T) -> Vec<Option<T>> {
        self.local_rays(|origin, dir| sphere::ray_unit_sphere(origin, dir).map(&f))
    }
}

/// The truth, on the CPU in f64: for every pixel, the ray through its centre hits the exact
/// sphere; at that point `normal_map` (the 8-bit tangent-space map exactly as the GPU's level
/// 0 holds it) is sampled bilinearly at the exact uv, applied in the exact east/north frame,
/// and turned to world space. `None` where the ray misses. The GPU pass compared with it must
/// read level 0 bilinearly too (no mips), or the filtering would count as frame error.
pub fn reference_normals(view: &SphereView, normal_map: &image::RgbaImage) -> Vec<Option<DVec3>> {
    let model = view.model;
    view.per_pixel_hits(|local| {
        let (u, v) = sphere::dir_to_uv(local);
        let n_tex = normal_map::sample_bilinear(normal_map, u, v);
        let (east, north) = sphere::east_north(local);
        model * (east * n_tex.x + north * n_tex.y + local * n_tex.z).normalize()
    })
}

/// The truth *as the mesh samples it*: the ray meets the flat triangles of the UV sphere of
/// `segments` segments (not the sphere); at that point's interpolated uv the normal map is
/// sampled and applied in the exact east/north frame of the sphere point with that uv. A
/// perfect tangent frame on this mesh would give exactly this, so the GPU's difference from
/// it is the frame's own error, and its difference from [`reference_normals`] is the error of
/// sampling the map on flat triangles (common to every frame, and falling with the square of
/// the segment count).
pub fn reference_normals_on_mesh(
    view: &SphereView,
    segments: u32,
    normal_map: &image::RgbaImage,
) -> Result<Vec<Option<DVec3>>> {
    let mesh = SphereMesh::new(segments, VertexLayout::POSITION_NORMAL_UV)?;
    let model = view.model;
    Ok(view.local_rays(|origin, dir| {
        mesh.ray_hit(origin, dir).map(|(_, uv)| {
            let n_tex = normal_map::sample_bilinear(normal_map, uv.x, uv.y);
            let (lat, lon) = normal_map::uv_to_lat_lon(uv.x, uv.y);
            let up = sphere::lat_lon_to_dir(lat, lon);
            let (east, north) = sphere::east_north(up);
            model * (east * n_tex.x + north * n_tex.y + up * n_tex.z).normalize()
        })
    }))
}

/// The analytic per-pixel diffuse term max(0, n·l) with the exact sphere normal, for the
/// world-space direction `light` towards the light (unit length).
pub fn reference_diffuse(view: &SphereView, light: DVec3) -> Vec<Option<f64>> {
    let model = view.model;
    view.per_pixel_hits(|local| (model * local).dot(light).max(0.0))
}

/// Angular error of a normal image against the reference, over the pixels both cover.
#[derive(Clone, Copy, Debug, Default)]
pub struct AngleStats {
    /// Mean angle in degrees (finite pixels only).
    pub mean_deg: f64,
    /// 95th percentile in degrees.
    pub p95_deg: f64,
    /// Maximum in degrees.
    pub max_deg: f64,
    /// Covered pixels whose normal is NaN or infinite.
    pub nan_pixels: usize,
    /// Pixels compared.
    pub pixels: usize,
}

/// Compares RGBA32F normals (a readback; alpha 1 = covered by the sphere) with `reference`.
/// The angle is atan2(|a × b|, a · b): accurate for tiny angles too, where acos(a · b) loses
/// half its digits.
pub fn compare_normals(gpu: &[f32], reference: &[Option<DVec3>]) -> AngleStats {
    let mut angles = Vec::new();
    let mut nan_pixels = 0;
    for (px, want) in gpu.chunks_exact(4).zip(reference) {
        let (Some(want), true) = (want, px[3] == 1.0) else { continue };
        let got = DVec3::new(f64::from(px[0]), f64::from(px[1]), f64::from(px[2]));
        if !got.is_finite() {
            nan_pixels += 1;
            continue;
        }
        angles.push(got.cross(*want).length().atan2(got.dot(*want)).to_degrees());
    }
    angles.sort_by(f64::total_cmp);
    let n = angles.len();
    if n == 0 {
        return AngleStats { nan_pixels, ..Default::default() };
    }
    AngleStats {
        mean_deg: angles.iter().sum::<f64>() / n as f64,
        p95_deg: angles[((n - 1) as f64 * 0.95).round() as usize],
        max_deg: angles[n - 1],
        nan_pixels,
        pixels: n + nan_pixels,
    }
}

/// Angular error between two reference normal images (where both exist): `a` is laid out as
/// a GPU readback (in f32, as [`compare_normals`] reads it) and compared with `b`.
pub fn compare_references(a: &[Option<DVec3>], b: &[Option<DVec3>]) -> AngleStats {
    let as_gpu: Vec<f32> = a
        .iter()
        .flat_map(|n| match n {
            Some(n) => [n.x as f32, n.y as f32, n.z as f32, 1.0],
            None => [0.0; 4],
        })
        .collect();
    compare_normals(&as_gpu, b)
}

/// Mean and maximum absolute difference of a float diffuse image (red channel, alpha 1 =
/// covered) from the analytic per-pixel diffuse, over the pixels both cover.
pub fn compare_diffuse(gpu: &[f32], reference: &[Option<f64>]) -> (f64, f64) {
    let (mut sum, mut max, mut n) = (0.0, 0.0f64, 0usize);
    for (px, want) in gpu.chunks_exact(4).zip(reference) {
        if let (Some(want), true) = (want, px[3] == 1.0) {
            let err = (f64::from(px[0]) - want).abs();
            sum += err;
            max = max.max(err);
            n += 1;
        }
    }
    (sum / n.max(1) as f64, max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn view() -> SphereView {
        let camera = Camera {
            eye: Vec3::new(0.0, 0.0, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 0.8,
            aspect: 1.0,
            near: 0.1,
            far: 10.0,
        };
        // An odd size, so the middle pixel's ray is the camera axis.
        SphereView { camera, model: DMat3::from_rotation_y(0.3), width: 25, height: 25 }
    }

    #[test]
    fn a_flat_normal_map_gives_the_sphere_normal() {
        // Every texel (0.5, 0.5, 1.0): the tangent-space normal (0, 0, 1) to 8-bit precision.
        let flat = image::RgbaImage::from_pixel(16, 8, image::Rgba([128, 128, 255, 255]));
        let v = view();
        let truth = reference_normals(&v, &flat);
        let diffuse = reference_diffuse(&v, DVec3::Z);
        assert_eq!(truth.len(), 25 * 25);
        // The middle pixel sees the point facing the camera: normal +z, to 8-bit precision.
        let centre = truth[12 * 25 + 12].unwrap_or(DVec3::ZERO);
        assert!(centre.angle_between(DVec3::Z) < 0.01, "{centre}");
        assert!(truth[0].is_none() && diffuse[0].is_none(), "the corner ray misses the sphere");
        let stats = compare_references(&truth, &truth);
        assert!(stats.pixels > 100 && stats.max_deg < 1e-4 && stats.nan_pixels == 0, "{stats:?}");
        let as_gpu: Vec<f32> = diffuse.iter().flat_map(|d| d.map_or([0.0; 4], |d| [d as f32, 0.0, 0.0, 1.0])).collect();
        let (mean, max) = compare_diffuse(&as_gpu, &diffuse);
        assert!(mean < 1e-6 && max < 1e-6);
    }
}
