//! Lesson 02: CPU projections and their seam fix, and the per-pixel seam line and its fixes.

mod common;

#[allow(dead_code)]
#[path = "../samples/02_projected_uvs.rs"]
mod lesson02;

use common::{assert_clean, check_screenshot, lavapipe, Thresholds};
use glam::Vec2;
use lesson02::{level_of, PerPixel, ProjectionScene};
use parvo::geometry::icosphere::Icosphere;
use parvo::geometry::uv_projection::{project_all, split_seam, Projection};
use parvo::measure::lod_check::{seam_mask, wrong_lod_pixels};

fn spans(uvs: &[Vec2], indices: &[u32]) -> Vec<f32> {
    indices
        .chunks(3)
        .map(|t| {
            let us: Vec<f32> = t.iter().map(|&i| uvs[i as usize].x).collect();
            us.iter().cloned().fold(f32::MIN, f32::max) - us.iter().cloned().fold(f32::MAX, f32::min)
        })
        .collect()
}

/// On the icosphere, the spherical projection makes triangles that straddle the seam; after
/// the split, the only triangles that still span more than half the texture are the two
/// that contain a pole, where every u meets (duplication cannot fix those: the lesson's pole
/// problem), and only a few vertices were added.
#[test]
fn cpu_seam_split_removes_every_straddling_triangle() {
    let sphere = Icosphere::new(4).unwrap();
    let (mut pos, mut idx) = (sphere.positions.clone(), sphere.indices.clone());
    let mut uvs = project_all(&pos, Projection::Spherical);
    let straddling = spans(&uvs, &idx).iter().filter(|&&s| s > 0.5).count();
    assert!(straddling > 10, "only {straddling} triangles straddle the seam?");
    let added = split_seam(&mut pos, &mut uvs, &mut idx).unwrap();
    assert!(added > 0 && added < pos.len() / 10, "{added} vertices added");
    let contains_pole = |t: &[u32]| {
        // The y axis passes through the triangle if its xz projection contains the origin.
        let p: Vec<Vec2> = t.iter().map(|&i| Vec2::new(pos[i as usize].x, pos[i as usize].z)).collect();
        let side = |a: Vec2, b: Vec2| (b - a).perp_dot(-a);
        let s = [side(p[0], p[1]), side(p[1], p[2]), side(p[2], p[0])];
        s.iter().all(|&v| v >= 0.0) || s.iter().all(|&v| v <= 0.0)
    };
    let wide: Vec<&[u32]> = idx.chunks(3).zip(spans(&uvs, &idx)).filter(|(_, s)| *s > 0.5).map(|(t, _)| t).collect();
    assert_eq!(wide.len(), 2, "one triangle at each pole");
    assert!(wide.iter().all(|t| contains_pole(t)), "a non-pole triangle still straddles the seam");
}

/// The naive per-pixel projection draws the seam line: hundreds of seam pixels read a mip level
/// far above their neighbours. Both fixes leave none.
#[test]
fn per_pixel_seam_line_and_its_fixes() {
    let device = lavapipe();
    let scene = ProjectionScene::new(&device, 256).unwrap();
    let seam = seam_mask(&scene.seam_camera(), 256, 256);
    assert!(seam.iter().filter(|&&s| s).count() > 500, "the seam must be in view");
    let count = |v| wrong_lod_pixels(&scene.draw_per_pixel(v, true).unwrap().0, &seam, level_of);
    let naive = count(PerPixel::Naive);
    // The sphere is about 230 pixels tall here; the line is one to two pixels wide.
    assert!(naive > 150, "the naive line has only {naive} pixels");
    assert_eq!(count(PerPixel::Grad), 0, "textureGrad fix");
    assert_eq!(count(PerPixel::Tarini), 0, "Tarini fix");
    assert_clean(&device);
}

/// Smoothly lit spheres with a grid: a mean FLIP of 0.01 absorbs other CPUs' rounding; the
/// seam line alone (one column) is caught by the 99.9th percentile bound in the seam picture.
#[test]
fn screenshots() {
    let device = lavapipe();
    let scene = ProjectionScene::new(&device, 160).unwrap();
    let t = Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) };
    check_screenshot("02_projected_uvs", &lesson02::projections_picture(&scene, true).unwrap(), t);
    check_screenshot("02_projected_uvs_seam", &lesson02::seam_picture(&scene).unwrap(), t);
    assert_clean(&device);
}
