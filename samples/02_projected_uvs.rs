//! # Lesson 02: projected texture coordinates, the seam and the poles
//!
//! **Slides:** Part 1, topic 4, "Projected texture coordinates" [Проецирование текстурных
//! координат].
//!
//! Instead of storing a (u, v) per vertex, we can project the object onto a simple surface
//! and use that surface's coordinates: a plane (x, y), a cylinder (φ, z) or a sphere (φ, θ).
//! (The slide's z is the cylinder's axis; parvo's axis is y, which points up.)
//! This lesson does it twice:
//! - **on the CPU** (`parvo::geometry::uv_projection`), once per vertex of an icosphere, a mesh with no
//!   UVs of its own. A cylinder or sphere wraps around, so some triangles straddle the
//!   **seam** where u jumps from 1 back to 0; interpolating 0.98 → 0.02 squeezes the whole
//!   texture into that triangle. The fix is to duplicate the straddling vertices with u + 1.
//!   At the **poles** every u meets in one point: a triangle around the pole cannot be given
//!   sensible UVs. The usual remedy is a pole vertex duplicated per triangle, with u the
//!   mean of the triangle's other two vertices; the UV sphere of Task #6 (`parvo::geometry::sphere`)
//!   is built that way, one pole vertex per segment.
//! - **per pixel**, in the fragment shader, from the interpolated position. Now there is no
//!   triangle to fix, but a new problem: the GPU picks the mip level from the change of (u, v)
//!   across a 2×2 pixel quad, and across the seam u changes by almost 1, so those pixels
//!   read the smallest mip and a one-pixel **line** of average colour appears. Two fixes:
//!   `textureGrad` with the derivative of the (continuous) direction instead of u, and
//!   Tarini's trick: keep a second u with its seam on the opposite side and use, per pixel,
//!   the one that changes less.
//!
//! The scene that does both, with its hand-written vertex layouts and the three per-pixel
//! variants, is `parvo::scenes::projection` (`engine/scenes/projection.rs`): the
//! texture-coordinate report measures the seam with it too. The shaders are
//! `shaders-glsl/mesh_uv.*` (CPU UVs) and `sphere_projected.*` (per pixel).
//!
//! ## Output
//! - `out/02_projected_uvs.png`: planar, cylindrical and spherical CPU projections on an
//!   icosphere (seam vertices duplicated), seen from above so the north pole shows.
//! - `out/02_projected_uvs_seam.png`: the per-pixel spherical projection looking at the seam:
//!   naive, `textureGrad`, Tarini; below, the same with each mip level in its own colour.
//!
//! ## Try this
//! - `--no-seam-split` and find the smeared column of triangles in the two wrapped panels.
//! - Look at the level colours near the pole in the second row: the LOD rises there for a
//!   real reason (texels crowd together), unlike at the seam.

use std::process::ExitCode;

use clap::Parser;
use glam::Vec2;
use parvo::geometry::uv_projection::Projection;
use parvo::lesson::{self, grid, save_png, CommonArgs};
use parvo::scenes::projection::{level_of, PerPixel, ProjectionScene};
use parvo::Result;

/// Lesson 02: projected texture coordinates on the CPU and per pixel.
#[derive(Parser, Debug)]
#[command(about = "Lesson 02: planar, cylindrical and spherical texture coordinates; seams and poles")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Skip the CPU seam fix (duplicated vertices) to see what it repairs.
    #[arg(long)]
    no_seam_split: bool,
    /// Size of each panel in pixels.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(32..=4096))]
    size: u32,
}

/// The three CPU projections side by side.
fn projections_picture(scene: &ProjectionScene, split: bool) -> Result<image::RgbaImage> {
    let panels = [
        scene.draw_cpu(Projection::Planar { min: Vec2::splat(-1.0), max: Vec2::splat(1.0) }, split)?,
        scene.draw_cpu(Projection::Cylindrical { y_min: -1.0, y_max: 1.0 }, split)?,
        scene.draw_cpu(Projection::Spherical, split)?,
    ];
    Ok(grid(&panels.iter().collect::<Vec<_>>(), 3))
}

/// The seam picture: textured and level-coded, for the three per-pixel variants.
fn seam_picture(scene: &ProjectionScene) -> Result<image::RgbaImage> {
    let mut panels = Vec::new();
    for coded in [false, true] {
        for v in PerPixel::ALL {
            panels.push(scene.draw_per_pixel(v, coded)?.0);
        }
    }
    let mut picture = grid(&panels.iter().collect::<Vec<_>>(), 3);
    // The background was cleared with alpha 0 (to tell it from the sphere); show it opaque.
    picture.pixels_mut().for_each(|p| p[3] = 255);
    Ok(picture)
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let scene = ProjectionScene::new(&device, args.size)?;
    save_png(&args.common.out.join("02_projected_uvs.png"), &projections_picture(&scene, !args.no_seam_split)?)?;
    save_png(&args.common.out.join("02_projected_uvs_seam.png"), &seam_picture(&scene)?)?;
    let (w, h) = (args.size, args.size);
    let seam = parvo::measure::lod_check::seam_mask(&scene.seam_camera(), w, h);
    for v in PerPixel::ALL {
        let (img, ms) = scene.draw_per_pixel(v, true)?;
        let wrong = parvo::measure::lod_check::wrong_lod_pixels(&img, &seam, level_of);
        println!("{v:?}: {wrong} seam pixels read a mip level more than one above their neighbours ({ms:.3} GPU ms)");
    }
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args = Args::parse();
    lesson::main(|| run(args))
}

#[cfg(test)]
mod tests {
    //! Lesson 02: CPU projections and their seam fix, and the per-pixel seam line and its fixes.

    use super::*;
    use glam::Vec2;
    use parvo::geometry::icosphere::Icosphere;
    use parvo::geometry::uv_projection::{project_all, split_seam, Projection};
    use parvo::measure::lod_check::{seam_mask, wrong_lod_pixels};
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};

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
        let wide: Vec<&[u32]> =
            idx.chunks(3).zip(spans(&uvs, &idx)).filter(|(_, s)| *s > 0.5).map(|(t, _)| t).collect();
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
        check_screenshot("02_projected_uvs", &projections_picture(&scene, true).unwrap(), t);
        check_screenshot("02_projected_uvs_seam", &seam_picture(&scene).unwrap(), t);
        assert_clean(&device);
    }
}
