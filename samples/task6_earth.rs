//! # Task #6 [Задача #6]: draw the Earth using a normal map
//!
//! Slide part 2, "Normal mapping" [Normal mapping, Модуляция нормалей]. A normal map
//! ("карта нормалей") stores, per texel, the direction the surface faces; the fragment shader
//! reads it instead of the interpolated vertex normal, so a smooth sphere of a few thousand
//! triangles shows mountains it does not have. The lesson follows the slide's three steps,
//! each its own image in `out/`:
//!
//! * `task6_earth_a_lighting.png`: step 1. One directional light (the sun), diffuse only, on
//!   a deliberately coarse sphere (`--lighting-segments`, 12 by default), turned so the
//!   terminator crosses the disc (`EarthView::stage_a`: the untextured sphere only needs the
//!   angle to the sun). Left: lighting per
//!   vertex (Task #3's vertex shader; the colour is interpolated). Right: the same
//!   lighting per pixel with the interpolated vertex normal. The left one shows the mesh
//!   (a star-shaped, blotchy terminator); the right one is smooth. Per-pixel lighting is
//!   also where the normal map belongs. The slide says the map can only be sampled in the
//!   pixel shader (HLSL's `tex2D` needs screen-space derivatives); a Vulkan vertex shader can
//!   sample it with `textureLod`, but a normal read per vertex is interpolated like any
//!   vertex normal, and the relief lives *inside* the triangles: the mapped normal must vary
//!   from pixel to pixel, so it is read per pixel.
//! * `task6_earth_b_normal_map.png`: step 3a. The normal from the normal map, in the tangent
//!   frame `--frame` (the sphere's exact east/north frame by default), grey, no colour: the
//!   relief alone. The Himalaya and the Tibetan plateau stand out in the upper half.
//! * `task6_earth_c_earth.png`: step 3b. The Blue Marble colour texture on top, with a
//!   specular highlight on the oceans only (the water mask).
//!
//! * `task6_earth_tangent_frames.png`: tangent space made visible: T (red), B (green) and N
//!   (blue) drawn as short lines over the sphere (a line-list pipeline,
//!   `parvo::scenes::tangent_view`), the default frame (T east along u everywhere) beside the
//!   slide's `cross(n, (1,1,1))` frame, which turns from place to place and collapses inside
//!   the yellow ring, at n = (1,1,1)/√3 (the view is centred there).
//! * `task6_earth_slide_frame.png`: the slide's defect on the relief: stage b in the default
//!   frame beside the slide's frame, same view and sun; with the slide's frame the mountains
//!   are lit from a side that turns around the ring.
//!
//! It also writes the normal map it generated from the height map,
//! `task6_earth_normal_map.png` (and `task6_earth_normal_map_preview.png`, smaller, with the
//! mean of each channel under it: why normal maps are blue), and prints its mean blue. Its slopes come from a
//! fourth-order stencil whose east-west baseline matches the north-south one at every
//! latitude (`--stencil`, `parvo::shading::stencil`): the same relief east-west and
//! north-south. All three textures get a full mip chain built on the CPU
//! (`parvo::texture::mip_chain`: sRGB colour averaged in linear light, the normal map averaged
//! and renormalised, the mask averaged), made and uploaded a few rows at a time
//! (`parvo::texture::upload_streamed`), and are sampled trilinearly, so the coastlines towards
//! the limb, where one pixel covers many texels, do not alias. The normal map's levels also
//! keep how much the normals inside them disagree, and the shader turns that into a wider
//! highlight and a softer diffuse term (Toksvig; `--normal-mips`,
//! `parvo::shading::normal_mips`), so distant mountains keep their shading.
//!
//! **Errata.** The slide's encoding formula (R, G, B) = ((x, y, z) − 1) / 2 is wrong; it is
//! ((x, y, z) + 1) / 2 (see `parvo::shading::normal_map`). The slide's frame t = cross(n, (1,1,1)) is
//! NaN where n ∥ ±(1,1,1)/√3 and rotates the relief by an arbitrary angle elsewhere;
//! `--frame slide` shows it (the shader then calls the slide's `calcNormalFromNormalMap`,
//! compiled as written). `docs/normal_mapping.md` has the measurements (`parvo::measure::normal_truth`).
//!
//! **Where the code is.** The shaders, `shaders-glsl/earth.vert` and `earth.frag`, hold the
//! slide's steps: per-vertex and per-pixel lighting, the normal-map decode and the five
//! tangent frames (`include/tangent_frames.glsl`, the slide's own function in
//! `include/normal_map_slide.glsl`). The Rust side, textures, uniforms and draws, is
//! `parvo::scenes::earth` (`engine/scenes/earth.rs`): the normal-mapping report and the tests
//! draw the same scene. The normal map is made by `parvo::shading::normal_map`.
//!
//! **In a window.** `--window` shows the Earth live ([`EarthScene`], which also draws the
//! PNGs): drag to turn it, drag with the right button to move the sun, the wheel to come
//! closer; `a`, `b`, `c` pick the stage (stage a shows its two spheres side by side), `f`
//! steps through the five tangent frames, `m` switches the mipmaps. Turning the globe shows
//! what a still cannot: the relief stays lit from the sun's side wherever it goes with the
//! analytic frame, and swims with the slide's.
//!
//! **Try this.**
//! * `--window`, then `f` until the frame is `slide`, and turn the Earth: the relief's light
//!   side jumps from place to place.
//! * `--frame slide`: the mountains are lit from the wrong side, differently in each place;
//!   look at the Zagros and Caucasus near (35° N, 45° E), where the slide's frame is NaN.
//! * `--sun-lon 150 --sun-lat 20`: light from the east; the relief flips its shading.
//! * `--exaggeration 1`: true-scale slopes. At this resolution the Earth is very smooth.
//! * `--lighting-segments 48`: the per-vertex sphere catches up with the per-pixel one.
//! * `--no-mipmaps --width 300 --height 300`: level 0 only; the coastlines and the relief
//!   near the limb break into noise (one pixel now covers about three colour texels at the
//!   centre, and the bilinear filter reads only four of them).
//! * `--width 400 --height 400`: the program says the colour map now starts at level 1
//!   (2048×1024): no pixel covers fewer than 2.2 of its texels, so level 0 would never be
//!   read and is not uploaded (`EarthView::top_level`; `--full-resolution` keeps it).
//! * `--stencil wide_k`: the normal map as it was made before, east-west slopes over twice
//!   the north-south distance near the equator; the Himalaya's east-west ridges soften.
//! * `--land-specular 0.5 --distance 4.8 --sun-lat 45 --sun-lon 96`: glossy land seen from
//!   afar with the sun glinting on Tibet; then add `--normal-mips renormalize` and watch the
//!   highlight break into sparkles (each mip texel lit as one flat mirror) or
//!   `--normal-mips lean` for the anisotropic lobe.

use std::process::ExitCode;
use std::sync::Arc;

use parvo::geometry::orbit::Orbit;
use parvo::geometry::sphere::{self, SphereMesh, VertexLayout};
use parvo::lesson::{self, CommonArgs, WindowArgs};
use parvo::scene::{render_headless, Button, Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::earth::{load_textures, render_stage_a, EarthPass, EarthTextures, EarthView, Output, STAGE_A_LOOK};
use parvo::scenes::sphere_pass::SpherePass;
use parvo::scenes::tangent_view;
use parvo::shading::tangent_frames::TangentFrame;
use parvo::text::label;
use parvo::vulkan::commands::set_viewport;
use parvo::vulkan::offscreen::Load;
use parvo::{vk, Device, Result};

/// Command-line options (every one has a default: `make run` passes none).
#[derive(clap::Parser, Clone, Debug)]
#[command(about = "Task #6: the Earth with a normal map, in the slide's three steps")]
struct Args {
    /// Device and output folder.
    #[command(flatten)]
    common: CommonArgs,
    /// What is drawn: size, view, sun, relief, tangent frame.
    #[command(flatten)]
    view: EarthView,
    #[command(flatten)]
    window: WindowArgs,
}

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("a/b/c", "stage a (per-vertex | per-pixel lighting), b (the normal map), c (the Earth)"),
    ("f", "next tangent frame: slide, stable_onb, analytic, mikktspace, derivatives"),
    ("m", "mipmaps on/off"),
    ("r", "back to the starting view and sun"),
    ("drag", "turn the Earth"),
    ("right drag", "move the sun"),
    ("wheel", "closer / further"),
];

/// The stage pictures, the Earth first; `←`/`→` steps through them.
const PICTURES: [&str; 3] = ["task6_earth_c_earth", "task6_earth_a_lighting", "task6_earth_b_normal_map"];

/// The slide's three steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage {
    /// Per-vertex against per-pixel lighting, side by side.
    A,
    /// The relief from the normal map, grey.
    B,
    /// The Earth: colour, relief and the ocean highlight.
    C,
}

/// Task #6 as one scene: the stage, the tangent frame, mipmaps, the view and the sun. The
/// PNGs and the window are both drawn from it.
struct EarthScene {
    /// The command line's view (`r` returns to it).
    start: EarthView,
    /// The view now; its size is the size of the panel being drawn.
    view: EarthView,
    orbit: Orbit,
    stage: Stage,
    textures: EarthTextures,
    per_vertex: EarthPass,
    per_pixel: EarthPass,
    /// Stage b or c in the current tangent frame.
    earth: EarthPass,
    size: (u32, u32),
    device: Arc<Device>,
}

/// Degrees the sun moves per pixel of right-button drag.
const SUN_DEGREES_PER_PIXEL: f64 = 0.3;

impl EarthScene {
    /// Loads the textures and builds the passes for `view`, showing stage c.
    fn new(device: &Arc<Device>, view: &EarthView) -> Result<Self> {
        let textures = load_textures(device, view)?;
        let coarse = view.lighting_segments;
        let per_vertex = EarthPass::diffuse(device, view, coarse, true, STAGE_A_LOOK)?;
        let per_pixel = EarthPass::diffuse(device, view, coarse, false, STAGE_A_LOOK)?;
        let earth = EarthPass::stage(device, view, &textures, view.frame, Output::Earth)?;
        Ok(EarthScene {
            start: view.clone(),
            view: view.clone(),
            orbit: Self::orbit_of(view),
            stage: Stage::C,
            textures,
            per_vertex,
            per_pixel,
            earth,
            size: (view.width, view.height),
            device: device.clone(),
        })
    }

    /// Dragging turns the globe: the longitude at the centre is the orbit's yaw, the latitude
    /// its pitch, the eye's distance its distance (1.2 to 10 Earth radii).
    fn orbit_of(view: &EarthView) -> Orbit {
        Orbit::new(view.view_lon, view.view_lat, view.distance, (1.2, 10.0))
    }

    /// Rebuilds the stage b/c pass for the current stage, frame and mipmap setting.
    fn rebuild(&mut self) -> Result<()> {
        let output = if self.stage == Stage::B { Output::Relief } else { Output::Earth };
        self.earth = EarthPass::stage(&self.device, &self.view, &self.textures, self.view.frame, output)?;
        Ok(())
    }

    /// The view for a panel of `width`×`height` pixels.
    fn panel(&self, width: u32, height: u32) -> EarthView {
        EarthView {
            width,
            height,
            view_lon: self.orbit.yaw_deg,
            view_lat: self.orbit.pitch_deg,
            distance: self.orbit.distance,
            ..self.view.clone()
        }
    }
}

impl Scene for EarthScene {
    fn name(&self) -> &str {
        "task6_earth"
    }

    fn status(&self) -> String {
        let stage = match self.stage {
            Stage::A => "stage a: per-vertex | per-pixel lighting".to_string(),
            Stage::B => format!("stage b: the normal map, {} frame", self.view.frame.name()),
            Stage::C => format!("stage c: the Earth, {} frame", self.view.frame.name()),
        };
        format!("{stage}, mipmaps {}", if self.view.mipmaps { "on" } else { "off" })
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            Key::Char('a') => self.stage = Stage::A,
            Key::Char('b') => self.stage = Stage::B,
            Key::Char('c') => self.stage = Stage::C,
            Key::Char('f') => {
                let all = TangentFrame::ALL;
                let i = all.iter().position(|&f| f == self.view.frame).unwrap_or(0);
                self.view.frame = all[(i + 1) % all.len()];
            }
            Key::Char('m') => self.view.mipmaps = !self.view.mipmaps,
            Key::Char('r') => {
                let size = (self.view.width, self.view.height);
                self.view = EarthView { width: size.0, height: size.1, ..self.start.clone() };
                self.orbit = Self::orbit_of(&self.start);
            }
            _ => return Ok(false),
        }
        self.rebuild()?;
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        match input {
            // The sun follows the pointer: right is east, up is north.
            Pointer::Drag { button: Button::Right, dx, dy, .. } => {
                self.view.sun_lon += f64::from(dx) * SUN_DEGREES_PER_PIXEL;
                self.view.sun_lat = (self.view.sun_lat - f64::from(dy) * SUN_DEGREES_PER_PIXEL).clamp(-90.0, 90.0);
                true
            }
            Pointer::Wheel { .. } => {
                let changed = self.orbit.pointer(input);
                // A closer eye needs a finer sphere to keep the silhouette round (the window
                // waits for the GPU before wheel input, so the buffers may be replaced).
                let panel = self.panel(self.size.0, self.size.1);
                changed && self.earth.retessellate(&panel).is_ok()
            }
            _ => self.orbit.pointer(input),
        }
    }

    fn pictures(&self) -> &'static [&'static str] {
        &PICTURES
    }

    fn show_picture(&mut self, index: usize) -> Result<()> {
        self.stage = [Stage::C, Stage::A, Stage::B][index.min(2)];
        self.rebuild()
    }

    fn picture(&self) -> Option<usize> {
        Some(match self.stage {
            Stage::C => 0,
            Stage::A => 1,
            Stage::B => 2,
        })
    }

    fn target(&self) -> TargetDesc {
        TargetDesc { format: vk::Format::R8G8B8A8_SRGB, depth: false }
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.size = (width, height);
        // The sphere's tessellation follows the picture's height (half a pixel of silhouette).
        let panel = self.panel(width, height);
        self.earth.retessellate(&panel)
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        let (w, h) = frame.target.size();
        let clear = Load::Clear(SpherePass::clear_colour(self.earth.format));
        if self.stage == Stage::A {
            // Two panels in one pass, as the PNG puts two images side by side.
            let left =
                vk::Rect2D { offset: vk::Offset2D { x: 0, y: 0 }, extent: vk::Extent2D { width: w / 2, height: h } };
            let right = vk::Rect2D {
                offset: vk::Offset2D { x: (w / 2) as i32, y: 0 },
                extent: vk::Extent2D { width: w - w / 2, height: h },
            };
            self.per_vertex.update(frame.cmd, &self.panel(w / 2, h).stage_a());
            self.per_pixel.update(frame.cmd, &self.panel(w - w / 2, h).stage_a());
            let device = &self.device;
            let (pv, pp) = (&self.per_vertex, &self.per_pixel);
            return frame.target.record_pass(frame.cmd, clear, |cmd| {
                set_viewport(device, cmd, left);
                pv.draw(cmd);
                set_viewport(device, cmd, right);
                pp.draw(cmd);
                Ok(())
            });
        }
        self.earth.update(frame.cmd, &self.panel(w, h));
        let earth = &self.earth;
        frame.target.record_pass(frame.cmd, clear, |cmd| {
            earth.draw(cmd);
            Ok(())
        })
    }
}

/// The headless lesson: the three stage pictures and the normal map, as PNGs.
fn run(args: Args) -> Result<()> {
    let opts = &args.view;
    let device = args.common.open_device()?;
    let segments = opts.earth_segments()?;
    let radius_px = sphere::projected_radius_px(1.0, opts.distance, opts.fov.to_radians(), f64::from(opts.height));
    println!(
        "Earth sphere: {segments} segments, {} triangles; on-screen radius {radius_px:.0} px, silhouette error {:.2} px",
        SphereMesh::new(segments, VertexLayout::POSITION_NORMAL)?.triangle_count(),
        sphere::silhouette_error_px(segments, opts.distance, opts.fov.to_radians(), f64::from(opts.height))
    );
    let mut scene = EarthScene::new(&device, opts)?;
    let textures = &scene.textures;
    println!(
        "normal map {}x{} at exaggeration {}: mean blue {:.4} (1 = every texel flat; normal maps are blue because most of a surface is nearly flat)",
        textures.normal_map_rgba.width(),
        textures.normal_map_rgba.height(),
        opts.exaggeration,
        textures.mean_blue
    );
    println!(
        "mip chains of the normal map, colour and water mask built and uploaded in {:.0} ms{}; colour from level {} ({}x{}), water mask from level {} (the finest levels this view reads)",
        textures.mip_ms,
        if opts.mipmaps { "" } else { " (not sampled: --no-mipmaps)" },
        textures.colour_top_level,
        textures.colour.desc.extent.width,
        textures.colour.desc.extent.height,
        textures.water_top_level
    );
    lesson::save_png(&args.common.out.join("task6_earth_normal_map.png"), &textures.normal_map_rgba)?;
    // A smaller copy for reading (the README's), with the mean of each channel under it: the
    // slide's "why normal maps are blue" in numbers.
    lesson::save_png(
        &args.common.out.join("task6_earth_normal_map_preview.png"),
        &normal_map_preview(&textures.normal_map_rgba)?,
    )?;
    println!("tangent frame: {}", opts.frame.name());
    // Stage a: two pictures of the given size side by side. The window draws them as two
    // viewports of one pass instead; the two agree but for float rounding of the shifted
    // viewport (measured at 256×256: 7 of 131,072 pixels one level apart).
    let a = render_stage_a(&device, opts)?;
    let a = if args.window.no_overlay { a } else { stage_a_labelled(&a)? };
    lesson::save_png(&args.common.out.join("task6_earth_a_lighting.png"), &a)?;
    // Stages b and c: exactly what the window draws.
    for index in [2, 0] {
        scene.show_picture(index)?;
        let image = render_headless(&device, &mut scene, (opts.width, opts.height), args.window.time)?;
        lesson::save_png(&args.common.out.join(format!("{}.png", PICTURES[index])), &image)?;
    }
    // Tangent space made visible, and the slide's frame defect, both centred on the slide's
    // singular point (1, 1, 1)/√3.
    let view = tangent_view::singular_view(opts, opts.width.min(opts.height).min(400));
    save_labelled(&args, "task6_earth_tangent_frames.png", &frames_pictures(&device, &view)?)?;
    save_labelled(&args, "task6_earth_slide_frame.png", &relief_pictures(&device, &view, &scene.textures)?)?;
    drop(scene);
    lesson::finish(&device)
}

/// The normal map at 1024×512 (an area average of the 8-bit map, for the eye only) with the
/// mean of R, G and B written under it.
fn normal_map_preview(map: &image::RgbaImage) -> Result<image::RgbaImage> {
    let mut mean = [0.0f64; 3];
    for p in map.pixels() {
        for (c, m) in mean.iter_mut().enumerate() {
            *m += f64::from(p[c]) / 255.0;
        }
    }
    let n = f64::from(map.width() * map.height());
    let [r, g, b] = mean.map(|m| m / n);
    let small = image::imageops::resize(map, 1024, 512, image::imageops::FilterType::Triangle);
    let caption = format!(
        "mean R {r:.3}, G {g:.3}, B {b:.3}: a flat texel is (0.5, 0.5, 1.0), and most of the Earth is flat, so the map is blue"
    );
    label::captioned_below(&small, &[&caption])
}

/// Stage a's two halves, labelled.
fn stage_a_labelled(a: &image::RgbaImage) -> Result<image::RgbaImage> {
    let (w, h) = (a.width() / 2, a.height());
    let left = image::imageops::crop_imm(a, 0, 0, w, h).to_image();
    let right = image::imageops::crop_imm(a, w, 0, w, h).to_image();
    label::labelled_grid(
        &[(&left, "lit per vertex: the colour is interpolated"), (&right, "lit per pixel: the normal is interpolated")],
        2,
    )
}

/// Two panels with their captions, or side by side without them (`--no-overlay`).
fn save_labelled(args: &Args, file: &str, panels: &[(image::RgbaImage, &str); 2]) -> Result<()> {
    let picture = if args.window.no_overlay {
        lesson::grid(&[&panels[0].0, &panels[1].0], 2)
    } else {
        label::labelled_grid(&[(&panels[0].0, panels[0].1), (&panels[1].0, panels[1].1)], 2)?
    };
    lesson::save_png(&args.common.out.join(file), &picture)
}

/// T (red), B (green), N (blue) over the lit sphere: the default frame against the slide's.
fn frames_pictures(device: &Arc<Device>, view: &EarthView) -> Result<[(image::RgbaImage, &'static str); 2]> {
    Ok([
        (tangent_view::frames_picture(device, view, TangentFrame::Analytic)?, "default frame: T east (u), B north (v)"),
        (tangent_view::frames_picture(device, view, TangentFrame::Slide)?, "slide: t = cross(n, (1,1,1)), ring: t = 0"),
    ])
}

/// Stage b (the relief alone) in the default frame against the slide's.
fn relief_pictures(
    device: &Arc<Device>,
    view: &EarthView,
    textures: &EarthTextures,
) -> Result<[(image::RgbaImage, &'static str); 2]> {
    Ok([
        (tangent_view::relief_picture(device, view, textures, TangentFrame::Analytic)?, "relief, default frame"),
        (
            tangent_view::relief_picture(device, view, textures, TangentFrame::Slide)?,
            "relief, slide's frame: lit from turning sides",
        ),
    ])
}

fn main() -> ExitCode {
    let args: Args = lesson::parse(CONTROLS);
    let (window, common, view) = (args.window.clone(), args.common.clone(), args.view.clone());
    // The window can be made larger and come closer than the picture's view: it uploads the
    // colour map and the water mask from their level 0 (`--full-resolution`). The levels a
    // view never reads change none of its pixels, so the window still shows the PNG's.
    let window_view = EarthView { full_resolution: true, ..view.clone() };
    let size = (view.width, view.height);
    lesson::run(window, common, size, |device| EarthScene::new(device, &window_view), || run(args))
}

#[cfg(test)]
mod tests {
    //! Task #6: screenshots of the three stages, the accuracy of each tangent frame against the
    //! truth, and per-vertex against per-pixel lighting.

    use super::*;
    use glam::DVec3;
    use parvo::geometry::sphere::{self, SphereMesh, VertexLayout};
    use parvo::measure::normal_truth;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::scenes::earth::{render_diffuse, render_normals, render_stage, ASSETS};
    use parvo::shading::normal_map::uv_to_lat_lon;
    use parvo::shading::tangent_frames::TangentFrame;
    use parvo::vk;

    /// Smooth shading and photographs: identical run to run on one machine. A mean FLIP of 0.02
    /// leaves room for other CPUs' rounding in a few pixels; a wrong frame (relief lit from
    /// another side) or a missing texture moves whole regions (mean > 0.05).
    const T: Thresholds = Thresholds { mean: 0.02, percentile: Some((0.999, 0.5)) };

    fn small(width: u32, height: u32) -> EarthView {
        let mut opts = EarthView::DEFAULT;
        opts.width = width;
        opts.height = height;
        opts
    }

    /// Tangent space made visible and the slide's defect shown, at 256×256 per panel: the
    /// frames over the sphere and the relief in both frames (threshold as for the stages).
    /// The pictures are not blind: the slide's frames differ from the default ones far above
    /// the threshold, and the ring lies where (1, 1, 1)/√3 projects.
    #[test]
    fn tangent_frames_and_the_slides_defect() {
        let device = lavapipe();
        let view = tangent_view::singular_view(&small(256, 256), 256);
        let frames = frames_pictures(&device, &view).unwrap();
        let grid = |p: &[(image::RgbaImage, &str); 2]| {
            label::labelled_grid(&[(&p[0].0, p[0].1), (&p[1].0, p[1].1)], 2).unwrap()
        };
        check_screenshot("task6_earth_tangent_frames", &grid(&frames), T);
        let m = parvo::measure::metrics::flip_mean(&frames[0].0, &frames[1].0);
        assert!(m > 2.0 * T.mean, "the slide's frames against the default differ only by {m}");
        let (x, y) = tangent_view::singular_pixel(&view).expect("the view is centred on it");
        assert!((x - 128.0).abs() < 1.0 && (y - 128.0).abs() < 1.0, "(1,1,1)/√3 at ({x}, {y})");
        let ring = frames[0].0.enumerate_pixels().filter(|(_, _, p)| p[0] > 200 && p[1] > 150 && p[2] < 60);
        let (n, sx, sy) =
            ring.fold((0u32, 0.0f32, 0.0f32), |(n, sx, sy), (px, py, _)| (n + 1, sx + px as f32, sy + py as f32));
        assert!(n > 20, "the yellow ring is drawn: {n} pixels");
        assert!((sx / n as f32 - x).abs() < 3.0 && (sy / n as f32 - y).abs() < 3.0, "the ring is centred on the point");
        let textures = load_textures(&device, &view).unwrap();
        let relief = relief_pictures(&device, &view, &textures).unwrap();
        check_screenshot("task6_earth_slide_frame", &grid(&relief), T);
        // The normal map itself, as the README shows it (computed on the CPU: deterministic).
        check_screenshot("task6_earth_normal_map_preview", &normal_map_preview(&textures.normal_map_rgba).unwrap(), T);
        drop(textures);
        assert_clean(&device);
    }

    #[test]
    fn screenshots_of_the_three_stages() {
        let device = lavapipe();
        let opts = small(256, 256);
        let a = stage_a_labelled(&render_stage_a(&device, &opts).unwrap()).unwrap();
        check_screenshot("task6_earth_a_lighting", &a, T);
        // Stages b and c as the lesson writes them and the window shows them: the scene.
        let mut scene = EarthScene::new(&device, &opts).unwrap();
        scene.show_picture(2).unwrap();
        check_screenshot(
            "task6_earth_b_normal_map",
            &render_headless(&device, &mut scene, (256, 256), 0.0).unwrap(),
            T,
        );
        scene.show_picture(0).unwrap();
        check_screenshot("task6_earth_c_earth", &render_headless(&device, &mut scene, (256, 256), 0.0).unwrap(), T);
        drop(scene);
        assert_clean(&device);
    }

    /// Every texture goes up with its whole mip chain, level for level as the CPU built it (the
    /// streamed upload makes the same bytes as `MipChain::build`), the mask as its red channel;
    /// a view that reads no fine levels gets the same chain from its first needed level; and
    /// the normal map's small levels are renormalised (a plain average would shorten them).
    #[test]
    fn earth_textures_are_uploaded_with_full_mip_chains() {
        use parvo::texture::mip_chain::{self, FilterMode, MipChain};
        let device = lavapipe();
        let opts = small(64, 64);
        let textures = load_textures(&device, &EarthView { full_resolution: true, ..opts.clone() }).unwrap();
        // At 64×64 a pixel covers about 14 colour texels at the least (0.0143 radians of arc at
        // the centre, 686 texels per radian): the chain can start at level 3 (8 texels, less 5 %).
        let reduced = load_textures(&device, &opts).unwrap();
        assert_eq!((reduced.colour_top_level, reduced.water_top_level), (3, 2));
        let assets = std::path::Path::new(ASSETS);
        let colour = parvo::texture::load_rgba8(&assets.join("earth-blue-marble.jpg")).unwrap();
        let water = parvo::texture::load_rgba8(&assets.join("earth-water.png")).unwrap();
        let red = |rgba: &[u8]| rgba.iter().step_by(4).copied().collect::<Vec<u8>>();
        let cases = [
            (
                &textures.normal_map_image,
                &textures.normal_map_image,
                0,
                &textures.normal_map_rgba,
                FilterMode::NormalMap,
                12,
            ),
            (&textures.colour, &reduced.colour, 3, &colour, FilterMode::Srgb, 13),
            (&textures.water, &reduced.water, 2, &water, FilterMode::Unorm, 11),
        ];
        let read =
            |image, level| mip_chain::read_level(&device, image, level, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL);
        for (image, reduced_image, top, level0, mode, levels) in cases {
            let name = &image.desc.name;
            // The mask is one channel: compare with the chain's red channel.
            let want = |bytes: Vec<u8>| if image.desc.format == vk::Format::R8_UNORM { red(&bytes) } else { bytes };
            // 2048×1024: 12 levels; 4096×2048: 13; 1600×800: 11 (floor(log2(1600)) + 1).
            assert_eq!(image.desc.mip_levels, levels, "{name}");
            assert_eq!(read(image, 0).unwrap(), want(level0.as_raw().clone()), "{name}: level 0");
            let chain = MipChain::build(level0.as_raw(), [level0.width(), level0.height(), 1], mode).unwrap();
            for level in [3, levels - 1] {
                let got = read(image, level).unwrap();
                assert_eq!(got, want(chain.level_bytes(level as usize)), "{name}: level {level}");
            }
            assert_eq!(reduced_image.desc.mip_levels, levels - top, "{name}: reduced");
            for level in [0, levels - top - 1] {
                let got = read(reduced_image, level).unwrap();
                // Level 0 goes up as given; the others as the chain encodes them.
                let l = (level + top) as usize;
                let expected = if l == 0 { level0.as_raw().clone() } else { chain.level_bytes(l) };
                assert_eq!(got, want(expected), "{name}: reduced level {level}");
            }
        }
        // Level 4 of the normal map (128×64, each texel the mean of 16×16): unit vectors to 8-bit
        // precision. Rounding to the nearest code moves each decoded component by at most 1/255,
        // so the length by at most √3/255 ≈ 0.0068; an unnormalised average of the steep
        // mountain texels would be shorter by far more.
        let level4 = read(&textures.normal_map_image, 4).unwrap();
        let longest_miss = level4
            .chunks_exact(4)
            .map(|t| {
                let n = glam::Vec3::new(t[0].into(), t[1].into(), t[2].into()) / 255.0 * 2.0 - glam::Vec3::ONE;
                (n.length() - 1.0).abs()
            })
            .fold(0.0f32, f32::max);
        assert!(
            longest_miss <= 3f32.sqrt() / 255.0 + 1e-5,
            "normal map level 4: a texel is {longest_miss} off unit length"
        );
        drop((textures, reduced));
        assert_clean(&device);
    }

    /// Issue 12: leaving out the levels a view never reads loses nothing visible. At each
    /// size stage c rendered from textures that start at the view's first needed level
    /// (`EarthView::top_level`) is compared with stage c from the whole chains (stage b reads
    /// only the normal map, which is always whole).
    ///
    /// The levels left out are exactly those no pixel's footprint reaches, and the GPU picks a
    /// level from the footprint relative to the texture's size, so the reduced render reads the
    /// same texels with the same weights: measured identical (mean FLIP 0 over the disc) at 400,
    /// 256 and 128 pixels on lavapipe, where the colour map starts at level 1, 1 and 2. Leaving
    /// out one level more measured 0.0077, 0.0014 and 0.0017; 0.0005 catches that and leaves
    /// room for another CPU's rounding in a few pixels.
    #[test]
    fn leaving_out_unread_levels_loses_nothing_visible() {
        use parvo::measure::metrics::flip_mean_where;
        let device = lavapipe();
        let whole = load_textures(&device, &EarthView { full_resolution: true, ..EarthView::DEFAULT }).unwrap();
        for (size, top) in [(400, 1), (256, 1), (128, 2)] {
            let opts = small(size, size);
            let reduced = load_textures(&device, &opts).unwrap();
            assert_eq!(reduced.colour_top_level, top, "{size} px");
            let want = render_stage(&device, &opts, &whole, Output::Earth).unwrap();
            let got = render_stage(&device, &opts, &reduced, Output::Earth).unwrap();
            let flip = flip_mean_where(&want, &got, |x, y| opts.in_disc(x, y, 0.0));
            eprintln!("{size} px: colour from level {top}, mean FLIP over the disc {flip:.5}");
            assert!(flip < 0.0005, "{size} px: mean FLIP {flip}");
        }
        drop(whole);
        assert_clean(&device);
    }

    /// Mipmapping is what removes the aliasing. A pixel's right value is the mean of the light
    /// over its footprint; the reference estimates it with 16 samples per pixel (rendered at 4×
    /// the size from level 0 only, so it owes nothing to the mip chains, each 4×4 block averaged
    /// in linear light). Inside the disc (the hard-edged silhouette is the same problem for both
    /// and is left out) the trilinear picture is clearly closer to it in linear light than the
    /// picture that reads level 0 only.
    ///
    /// Measured on lavapipe at 256×256: RMS 0.0130 against 0.0202. A perceptual metric hardly
    /// tells them apart (mean FLIP 0.0258 against 0.0289): trilinear filtering also blurs a
    /// little more than the box, and FLIP counts blur about as it counts aliasing.
    #[test]
    fn mipmaps_bring_stage_c_closer_to_a_supersampled_render() {
        use parvo::texture::mip_chain::srgb_to_linear;
        use parvo::{FilterMode, MipChain};
        let device = lavapipe();
        let opts = small(256, 256);
        // Level 0 of every texture: the references below read it.
        let textures = load_textures(&device, &EarthView { full_resolution: true, ..opts.clone() }).unwrap();
        let render = |o: &EarthView| render_stage(&device, o, &textures, Output::Earth).unwrap();
        let mipmapped = render(&opts);
        let level0_only = render(&EarthView { mipmaps: false, ..opts.clone() });
        let big = render(&EarthView { mipmaps: false, ..small(1024, 1024) });
        // The exact area filter in linear light: level 2 of the big image's chain is its 4×4 mean.
        let chain = MipChain::build(big.as_raw(), [1024, 1024, 1], FilterMode::Srgb).unwrap();
        let supersampled = image::RgbaImage::from_raw(256, 256, chain.level_bytes(2)).unwrap();
        // The disc less a 3-pixel ring at the silhouette (the camera looks at the Earth's centre).
        let radius = sphere::projected_radius_px(1.0, opts.distance, opts.fov.to_radians(), 256.0) - 3.0;
        let rms = |img: &image::RgbaImage| {
            let (mut sum, mut n) = (0.0f64, 0usize);
            for (x, y, px) in img.enumerate_pixels() {
                if (f64::from(x) + 0.5 - 128.0).hypot(f64::from(y) + 0.5 - 128.0) < radius {
                    let want = supersampled.get_pixel(x, y);
                    for c in 0..3 {
                        sum += f64::from(srgb_to_linear(px[c]) - srgb_to_linear(want[c])).powi(2);
                        n += 1;
                    }
                }
            }
            assert!(n > 3 * 20_000, "only {n} channels compared");
            (sum / n as f64).sqrt()
        };
        let (with, without) = (rms(&mipmapped), rms(&level0_only));
        eprintln!(
            "RMS (linear light) against 16 spp inside the disc: trilinear {with:.5}, level 0 only {without:.5}; mean FLIP {:.4} against {:.4}",
            parvo::measure::metrics::flip_mean(&supersampled, &mipmapped),
            parvo::measure::metrics::flip_mean(&supersampled, &level0_only)
        );
        // Measured ratio 0.64; 0.75 leaves room for other CPUs' rounding, and aliasing that came
        // back (a chain not sampled, or a sampler with max_lod 0) gives a ratio of 1.
        assert!(with < 0.75 * without, "trilinear {with} is not clearly closer than level 0 only {without}");
        drop(textures);
        assert_clean(&device);
    }

    /// The largest angle between the interpolated vertex normal normalize(P) at a point P of a
    /// flat triangle and the sphere's normal at P's interpolated uv: how far even a perfect frame
    /// built from the interpolated normal can be rotated on this mesh.
    fn normal_uv_mismatch_deg(segments: u32) -> f64 {
        let mesh = SphereMesh::new(segments, VertexLayout::POSITION_NORMAL_UV).unwrap();
        let f = mesh.layout.floats() as usize;
        let v = |i: u32| {
            let s = &mesh.vertices[i as usize * f..];
            (DVec3::new(s[0].into(), s[1].into(), s[2].into()), glam::DVec2::new(s[6].into(), s[7].into()))
        };
        let mut worst = 0.0f64;
        for r in 0..mesh.rings {
            for t in sphere::quad_triangles(segments, r, 0) {
                let [(p0, t0), (p1, t1), (p2, t2)] = t.map(v);
                for i in 0..=16 {
                    for j in 0..=16 - i {
                        let (a, b) = (f64::from(i) / 16.0, f64::from(j) / 16.0);
                        let p = (p0 * (1.0 - a - b) + p1 * a + p2 * b).normalize();
                        let uv = t0 * (1.0 - a - b) + t1 * a + t2 * b;
                        let (lat, lon) = uv_to_lat_lon(uv.x, uv.y);
                        worst = worst.max(p.angle_between(sphere::lat_lon_to_dir(lat, lon)));
                    }
                }
            }
        }
        worst.to_degrees()
    }

    /// Each frame's world normals against the truth, in a view centred on the slide's singular
    /// direction (1,1,1)/√3 (35.26° N, 45° E in the Earth's axes), facing the camera.
    #[test]
    fn tangent_frames_against_the_truth() {
        let device = lavapipe();
        let mut opts = small(192, 192);
        opts.view_lat = (1.0f64 / 3f64.sqrt()).asin().to_degrees();
        opts.view_lon = 45.0;
        let segments = opts.earth_segments().unwrap();
        let textures = load_textures(&device, &opts).unwrap();
        let truth = normal_truth::reference_normals(&opts.view(), &textures.normal_map_rgba);
        let on_mesh =
            normal_truth::reference_normals_on_mesh(&opts.view(), segments, &textures.normal_map_rgba).unwrap();
        let mesh_share = normal_truth::compare_references(&on_mesh, &truth);

        // The bound for a frame that follows the UVs, against the truth as the mesh samples it:
        // (1) the frame is built around the interpolated normal, which differs from the exact
        // normal at the interpolated uv by at most `mismatch`; rotating a frame by an angle moves
        // the mapped normal by at most that angle. (2) The GPU may filter 8-bit texels in 8-bit
        // precision (lavapipe does, and the Vulkan spec allows it), so the filtered texel can be
        // one code off in each component: 2/255 in x and in y, an angle of atan(√2·2/255) ≈ 0.64°.
        let mismatch = normal_uv_mismatch_deg(segments);
        let quantum = (2f64.sqrt() * 2.0 / 255.0).atan().to_degrees();
        let frame_bound = mismatch + quantum;
        // Against the truth itself the angles add (triangle inequality, pixel by pixel, so also
        // for the means): the mesh's share, computed on the CPU, plus the frame's bound.
        let truth_bound = mesh_share.mean_deg + frame_bound;

        let mut stats = std::collections::HashMap::new();
        for frame in TangentFrame::ALL {
            let (normals, _) = render_normals(&device, &opts, &textures, frame, 1).unwrap();
            let vs_truth = normal_truth::compare_normals(&normals, &truth);
            let vs_mesh = normal_truth::compare_normals(&normals, &on_mesh);
            eprintln!("{:<12} vs truth {vs_truth:?}\n{:<12} vs mesh  {vs_mesh:?}", frame.name(), "");
            assert!(vs_truth.pixels > 20_000, "{}: only {} pixels compared", frame.name(), vs_truth.pixels);
            if frame != TangentFrame::Slide {
                assert_eq!(vs_truth.nan_pixels, 0, "{}: NaN pixels", frame.name());
                assert!(vs_truth.max_deg.is_finite());
            }
            stats.insert(frame, (vs_truth, vs_mesh));
        }
        let (analytic, analytic_mesh) = stats[&TangentFrame::Analytic];
        eprintln!("mesh share {mesh_share:?}; mismatch {mismatch:.3}°, quantum {quantum:.3}°");
        // The lesson's default.
        assert!(analytic.mean_deg < truth_bound, "analytic mean {} >= {truth_bound}", analytic.mean_deg);
        for frame in [TangentFrame::Analytic, TangentFrame::MikkTSpace] {
            let (_, m) = stats[&frame];
            assert!(m.mean_deg < frame_bound, "{}: own error {} >= {frame_bound}", frame.name(), m.mean_deg);
        }
        // The derivative frame's T is the gradient of u over one flat triangle; it differs from
        // the exact east by at most the triangle's angular size, 360°/segments.
        let (_, d) = stats[&TangentFrame::Derivatives];
        let facet = 360.0 / f64::from(segments);
        assert!(
            d.max_deg < facet + frame_bound,
            "derivatives: own error up to {} >= {}",
            d.max_deg,
            facet + frame_bound
        );
        // Frames that ignore the UVs rotate the relief: many times the UV-following error.
        for frame in [TangentFrame::Slide, TangentFrame::StableOnb] {
            let (_, m) = stats[&frame];
            assert!(m.mean_deg > 5.0 * analytic_mesh.mean_deg, "{}: {} is not clearly worse", frame.name(), m.mean_deg);
        }
        // Around the singular point the slide's frame spins through every angle.
        assert!(stats[&TangentFrame::Slide].0.max_deg > 90.0);
        drop(textures);
        assert_clean(&device);
    }

    /// Issue 13: far away, the default normal-map mip scheme (Toksvig) is closer to the truth
    /// than renormalised averages. The truth is the same shading from level 0 with 64 samples
    /// per pixel; the scene is the report's far view (glossy land, the sun glinting on the
    /// Himalaya), FLIP over the disc.
    ///
    /// Measured on lavapipe at 160×160: Toksvig 0.0610 against renormalised 0.0798 (0.76 of it;
    /// 0.70 at the report's 400×400). 0.85 leaves room for other CPUs' rounding, which moves
    /// both alike; a scheme that throws the spread away again gives a ratio near 1.
    #[test]
    fn the_default_normal_mips_beat_renormalised_averages_far_away() {
        use parvo::measure::metrics::flip_mean_where;
        use parvo::scenes::earth::render_supersampled;
        use parvo::shading::normal_mips::NormalMips;
        let device = lavapipe();
        let [_, _, (_, far)] = EarthView::mip_views(160);
        // The truth samples level 0 of every texture.
        let textures = load_textures(&device, &EarthView { full_resolution: true, ..far.clone() }).unwrap();
        let flip = |mips| {
            let v = EarthView { normal_mips: mips, ..far.clone() };
            let truth = render_supersampled(&device, &v, &textures, Output::Earth, 8).unwrap();
            let img = render_stage(&device, &v, &textures, Output::Earth).unwrap();
            flip_mean_where(&truth, &img, |x, y| v.in_disc(x, y, 0.0))
        };
        let (chosen, renormalised) = (flip(NormalMips::DEFAULT), flip(NormalMips::Renormalize));
        eprintln!(
            "far view, FLIP over the disc: {} {chosen:.4}, renormalize {renormalised:.4}",
            NormalMips::DEFAULT.name()
        );
        assert!(chosen < 0.85 * renormalised, "{chosen} is not clearly below renormalised {renormalised}");
        drop(textures);
        assert_clean(&device);
    }

    /// Every mip scheme draws both stages with validation clean, and asking for LEAN from
    /// textures loaded without its moments is an error that says what to do, not a panic.
    #[test]
    fn every_normal_mip_scheme_renders() {
        use parvo::shading::normal_mips::NormalMips;
        let device = lavapipe();
        let opts = EarthView { normal_mips: NormalMips::Lean, land_specular: 0.5, ..small(64, 64) };
        let textures = load_textures(&device, &opts).unwrap();
        for mips in NormalMips::ALL {
            let v = EarthView { normal_mips: mips, ..opts.clone() };
            for output in [Output::Relief, Output::Earth] {
                let img = render_stage(&device, &v, &textures, output).unwrap();
                let lit = img.pixels().filter(|p| p[0] > 40).count();
                assert!(lit > 500, "{} {output:?}: only {lit} lit pixels", mips.name());
            }
        }
        let plain = load_textures(&device, &small(64, 64)).unwrap();
        let err = render_stage(&device, &opts, &plain, Output::Earth).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(err.contains("normal_mips = lean"), "{err}");
        drop((textures, plain));
        assert_clean(&device);
    }

    /// Per-vertex lighting is worse than per-pixel on a coarse sphere, and both converge to the
    /// analytic answer as the sphere gets finer.
    #[test]
    fn per_pixel_lighting_beats_per_vertex_lighting() {
        let device = lavapipe();
        let opts = small(160, 160);
        let truth = normal_truth::reference_diffuse(&opts.view(), opts.light());
        let measure = (1.0, 0.0, vk::Format::R32G32B32A32_SFLOAT);
        let err = |segments: u32, per_vertex: bool| {
            let (target, _) = render_diffuse(&device, &opts, segments, per_vertex, measure, 1).unwrap();
            normal_truth::compare_diffuse(&target.read_f32().unwrap(), &truth).0
        };
        let (v12, p12, v48) = (err(12, true), err(12, false), err(48, true));
        eprintln!("mean |error|: per vertex 12 seg {v12:.5}, per pixel 12 seg {p12:.5}, per vertex 48 seg {v48:.5}");
        assert!(v12 > 1.3 * p12, "per vertex {v12} vs per pixel {p12}");
        // Halving the triangle size quarters the interpolation error (second order): 4× finer
        // should give well over 4× less.
        assert!(v48 < v12 / 4.0, "{v48} vs {v12}");
        assert_clean(&device);
    }

    /// The Earth's normal map: mostly blue, tilted where the Himalaya are.
    #[test]
    fn earth_normal_map_is_blue_with_tilted_mountains() {
        let grey = parvo::texture::load_luma8(&std::path::Path::new(ASSETS).join("earth-topology.png")).unwrap();
        let heights = parvo::shading::normal_map::HeightMap::from_gray8(
            &grey,
            parvo::shading::normal_map::EARTH_TOPOLOGY_METRES_PER_LEVEL,
        )
        .unwrap();
        let map = parvo::shading::normal_map::NormalMap::from_height_map(&heights, &Default::default()).unwrap();
        assert!(map.normals.iter().all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-5 && n.z > 0.0));
        let blue = map.mean_blue();
        assert!(blue > 0.95 && blue < 1.0, "mean blue {blue}");
        // Texel of (28° N, 87° E), Everest's neighbourhood: steep at 30× exaggeration.
        let (col, row) = (((87.0 + 180.0) / 360.0 * 2048.0) as u32, ((90.0 - 28.0) / 180.0 * 1024.0) as u32);
        let tilt = (row - 8..row + 8)
            .flat_map(|r| (col - 8..col + 8).map(move |c| (c, r)))
            .map(|(c, r)| map.at(c, r).z.acos().to_degrees())
            .fold(0.0f32, f32::max);
        assert!(tilt > 20.0, "Himalaya tilt {tilt}°");
        // And the middle of the Pacific is flat.
        assert_eq!(map.at(((-150.0 + 180.0) / 360.0 * 2048.0) as u32, 512).z, 1.0);
    }
}
