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
//!   icosphere (seam vertices duplicated), seen from above so the north pole shows; each
//!   panel is labelled with its projection.
//! - `out/02_projected_uvs_seam.png`: the per-pixel spherical projection looking at the seam:
//!   naive, `textureGrad`, Tarini; below, the same with each mip level in its own colour.
//!
//! Both pictures are drawn by one scene (below), panel by panel into viewports of one pass,
//! over a backdrop of gaps and caption bands (`parvo::scenes::panel_grid`): the window
//! shows exactly the PNG. The seam counts the lesson prints are measured on separate,
//! unlabelled images of the per-pixel views.
//!
//! ## In a window
//! `--window` shows the three projections; drag turns the spheres (the camera orbits them,
//! all panels together) and the wheel moves it closer or further, so the seam at the back and
//! the crowded texels at the poles can be looked at from any side. `d` switches the CPU seam
//! split (the duplicated vertices) off and on: watch the smeared column appear at the back;
//! `r` brings the picture's camera back, `→` shows the seam picture.
//!
//! ## Try this
//! - `--no-seam-split --yaw 180` and find the smeared column of triangles in the two wrapped
//!   panels (the seam is at the back; from the front only its end at the pole shows).
//! - Look at the level colours near the pole in the second row: the LOD rises there for a
//!   real reason (texels crowd together), unlike at the seam.
//! - `--window`, drag the spheres round to their back (the seam), then press `d`.

use std::process::ExitCode;
use std::sync::Arc;

use glam::Vec3;
use parvo::geometry::camera::Camera;
use parvo::geometry::orbit::Orbit;
use parvo::lesson::{self, save_png, CommonArgs, WindowArgs};
use parvo::scene::{render_headless, Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::panel_grid::PanelGrid;
use parvo::scenes::projection::{self, level_of, PerPixel, ProjectionPass, ProjectionScene, PROJECTION_FORMAT};
use parvo::text::label::GridLayout;
use parvo::{Device, Result};

/// Lesson 02: projected texture coordinates on the CPU and per pixel.
#[derive(clap::Parser, Debug)]
#[command(about = "Lesson 02: planar, cylindrical and spherical texture coordinates; seams and poles")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
    /// Skip the CPU seam fix (duplicated vertices) to see what it repairs.
    #[arg(long)]
    no_seam_split: bool,
    /// Turn the camera of the projections picture around the spheres by this many degrees
    /// (180: their back, where the seam of the two wrapped projections is).
    #[arg(long, value_name = "DEGREES", default_value_t = 0.0, allow_hyphen_values = true, value_parser = parse_yaw)]
    yaw: f32,
    /// Size of each panel in pixels.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(32..=4096))]
    size: u32,
}

fn parse_yaw(s: &str) -> std::result::Result<f32, String> {
    match s.parse::<f32>() {
        Ok(d) if (-360.0..=360.0).contains(&d) => Ok(d),
        _ => Err(format!("{s:?}: an angle in degrees from -360 to 360")),
    }
}

/// The lesson's two pictures, in the order `←`/`→` steps through them.
const PICTURES: [&str; 2] = ["02_projected_uvs", "02_projected_uvs_seam"];

/// The captions of the projections picture, one per projection of `projection::projections()`.
const PROJECTION_LABELS: [&str; 3] = ["planar", "cylindrical", "spherical"];

/// The captions of the seam picture: the three per-pixel variants, textured, then level-coded.
const SEAM_LABELS: [&str; 6] =
    ["naive texture()", "textureGrad", "Tarini's two u", "naive: mip levels", "textureGrad: levels", "Tarini: levels"];

/// The panels of picture `index` and how many columns they take.
fn labels(index: usize) -> (&'static [&'static str], usize) {
    if index == 0 {
        (&PROJECTION_LABELS, 3)
    } else {
        (&SEAM_LABELS, 3)
    }
}

/// The size of picture `index` with square panels of `panel` pixels.
fn picture_size(index: usize, panel: u32) -> Result<(u32, u32)> {
    let (labels, columns) = labels(index);
    Ok(GridLayout::new(labels.len(), columns, (panel, panel))?.size())
}

/// Behind the spheres, in every panel's place of the picture's backdrop: a dark blue-grey,
/// (0.1, 0.1, 0.12) as 8-bit UNORM bytes (the target is UNORM, so they arrive unchanged).
fn sky(width: u32, height: u32) -> image::RgbaImage {
    image::RgbaImage::from_pixel(width, height, image::Rgba([26, 26, 31, 255]))
}

/// The scene's target: the projection pass's format, with depth (the spheres are 3D).
const TARGET: TargetDesc = TargetDesc { format: PROJECTION_FORMAT, depth: true };

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("d", "duplicated seam vertices on/off (the CPU seam split)"),
    ("r", "back to the picture's camera"),
    ("drag", "turn the spheres (the camera orbits them)"),
    ("wheel", "closer / further"),
];

/// The lesson as one scene: which picture, the seam split, and the camera (the picture's own,
/// or one the student has orbited). Both pictures are grids of panels drawn in one pass.
struct ProjectedUvScene {
    pass: ProjectionPass,
    grid: PanelGrid,
    picture: usize,
    /// The target's size, which the grid's panels fill.
    size: (u32, u32),
    split: bool,
    start_split: bool,
    /// `--yaw` in degrees: where the projections picture's camera stands.
    yaw: f32,
    /// `None`: the picture's camera; `Some`: the student's, after a drag or a wheel notch.
    orbit: Option<Orbit>,
}

impl ProjectedUvScene {
    fn new(device: &Arc<Device>, split: bool, yaw: f32) -> Result<Self> {
        let grid = PanelGrid::new(device, TARGET, sky)?;
        let pass = ProjectionPass::new(device)?;
        Ok(ProjectedUvScene { pass, grid, picture: 0, size: (1, 1), split, start_split: split, yaw, orbit: None })
    }

    /// Lays the current picture's panels out for the target's size.
    fn arrange(&mut self) -> Result<()> {
        let (labels, columns) = labels(self.picture);
        self.grid.arrange(labels, columns, self.size)?;
        Ok(())
    }

    /// The picture's own camera position and up direction.
    fn picture_eye(&self) -> (Vec3, Vec3) {
        if self.picture == 0 {
            // Turned about the vertical axis; at 0° exactly the engine's eye (no rounding).
            let eye = if self.yaw == 0.0 {
                projection::PROJECTION_EYE
            } else {
                glam::Mat3::from_rotation_y(self.yaw.to_radians()) * projection::PROJECTION_EYE
            };
            (eye, Vec3::Y)
        } else {
            (projection::SEAM_EYE, projection::seam_up())
        }
    }

    /// The orbit that starts at the picture's camera.
    fn picture_orbit(&self) -> Orbit {
        let eye = self.picture_eye().0.as_dvec3();
        let d = eye.length();
        // From just outside the unit sphere (the near plane is 0.1) to where it is a small disc.
        Orbit::new(eye.x.atan2(eye.z).to_degrees(), (eye.y / d).asin().to_degrees(), d, (1.5, 8.0))
    }

    /// The camera of every panel of the current picture, for panels of `aspect`.
    fn camera(&self, aspect: f32) -> Camera {
        let (eye, up) = match &self.orbit {
            None => self.picture_eye(),
            Some(orbit) => (orbit.eye(Vec3::ZERO), self.picture_eye().1),
        };
        projection::camera(eye, up, aspect)
    }
}

impl Scene for ProjectedUvScene {
    fn name(&self) -> &str {
        "02_projected_uvs"
    }

    fn status(&self) -> String {
        let camera = if self.orbit.is_some() { "your camera" } else { "the picture's camera" };
        if self.picture == 0 {
            let split = if self.split { "seam vertices duplicated" } else { "seam split off" };
            format!("CPU projections planar | cylindrical | spherical, {split}, {camera}")
        } else {
            format!("per-pixel spherical UVs: naive | textureGrad | Tarini, textured and level-coded, {camera}")
        }
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            Key::Char('d') => self.split = !self.split,
            Key::Char('r') => self.orbit = None,
            _ => return Ok(false),
        }
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        let start = self.picture_orbit();
        self.orbit.get_or_insert(start).pointer(input)
    }

    fn pictures(&self) -> &'static [&'static str] {
        &PICTURES
    }

    fn show_picture(&mut self, index: usize) -> Result<()> {
        self.picture = index.min(PICTURES.len() - 1);
        self.split = self.start_split;
        self.orbit = None;
        self.arrange()
    }

    fn picture(&self) -> Option<usize> {
        // The seam picture does not show the CPU meshes, so the split does not change it.
        let own = self.orbit.is_none() && (self.picture == 1 || self.split == self.start_split);
        own.then_some(self.picture)
    }

    fn target(&self) -> TargetDesc {
        TARGET
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.size = (width, height);
        self.arrange()
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        let (w, h) = self.grid.layout().map_or((1, 1), |l| l.panel);
        let camera = self.camera(w as f32 / h as f32);
        let (pass, picture, split) = (&self.pass, self.picture, self.split);
        self.grid.record(frame.cmd, frame.target, |cmd, i| {
            if picture == 0 {
                pass.record_cpu(cmd, i, split, &camera);
            } else {
                pass.record_per_pixel(cmd, PerPixel::ALL[i % 3], i >= 3, &camera);
            }
            Ok(())
        })
    }
}

/// Picture `index` with panels of `panel` pixels, drawn by the scene the window shows.
fn render_picture(
    device: &Arc<Device>,
    scene: &mut ProjectedUvScene,
    index: usize,
    panel: u32,
) -> Result<image::RgbaImage> {
    scene.show_picture(index)?;
    render_headless(device, scene, picture_size(index, panel)?, 0.0)
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let mut scene = ProjectedUvScene::new(&device, !args.no_seam_split, args.yaw)?;
    for (index, name) in PICTURES.iter().enumerate() {
        let picture = render_picture(&device, &mut scene, index, args.size)?;
        save_png(&args.common.out.join(format!("{name}.png")), &picture)?;
    }
    drop(scene);
    // The seam, measured on the per-pixel views one at a time (unlabelled, background marked).
    let scene = ProjectionScene::new(&device, args.size)?;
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
    let args: Args = lesson::parse(CONTROLS);
    let size = match picture_size(0, args.size) {
        Ok(size) => size,
        Err(e) => return lesson::main(|| Err(e)),
    };
    let (window, common, split, yaw) = (args.window.clone(), args.common.clone(), !args.no_seam_split, args.yaw);
    lesson::run(window, common, size, |device| ProjectedUvScene::new(device, split, yaw), || run(args))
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
    /// The pictures are the lesson's own, captions included, at 160-pixel panels.
    #[test]
    fn screenshots() {
        let device = lavapipe();
        let mut scene = ProjectedUvScene::new(&device, true, 0.0).unwrap();
        let t = Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) };
        check_screenshot("02_projected_uvs", &render_picture(&device, &mut scene, 0, 160).unwrap(), t);
        check_screenshot("02_projected_uvs_seam", &render_picture(&device, &mut scene, 1, 160).unwrap(), t);
        assert_clean(&device);
    }
}
