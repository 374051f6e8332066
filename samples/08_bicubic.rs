//! # Lesson 08: bicubic magnification
//!
//! **Slides:** Part 1, topic 10, "Filtering" [Фильтрация], the bicubic part.
//!
//! Magnified strongly, nearest filtering shows blocks and bilinear shows a diamond-shaped
//! blur with kinks at every texel. Bicubic filtering weights the 4×4 texels around the sample
//! with a smooth cubic kernel. Two kernels matter:
//! - the **cubic B-spline**: weights are positive and sum to 1, so it never overshoots, but it
//!   blurs (it does not pass through the texel values);
//! - **Catmull–Rom**: passes through every texel (sharper) but its negative lobes overshoot at
//!   a hard edge, by about 7.4 % of the step.
//!
//! The exact filter reads 16 texels. Because the B-spline's weights are all positive, each
//! pair of neighbouring texels can be read with one *bilinear* fetch at the right position in
//! between, so 4 bilinear fetches give the same result (Sigg and Hadwiger, GPU Gems 2,
//! ch. 20). "The same" up to the hardware: it rounds the fetch position to
//! `subTexelPrecisionBits` (8 on lavapipe) and may round each filtered value to the texture's
//! 8 bits (lavapipe does), which together cost about one 8-bit level (at most 1.5). This
//! lesson measures that against the exact 16-tap version and the continuous kernel in f64.
//!
//! The five filters are written in `shaders-glsl/bicubic.frag` (one file, a variant per
//! kernel); the Rust side that draws them, `parvo::scenes::magnifier`, is in the engine
//! because the texture-coordinate report times the same filters.
//!
//! **Erratum:** the slide says bicubic filtering "uses 8 neighbours". 2D bicubic filtering
//! reads a 4×4 neighbourhood: 16 texels (4 bilinear fetches for the B-spline).
//!
//! ## Output
//! - `out/08_bicubic.png`: a 16×16 texture magnified 16×: nearest, bilinear, B-spline with 16
//!   taps, B-spline with 4 bilinear fetches, Catmull–Rom with 16 taps, each panel under a
//!   caption naming its filter. The 8-bit picture clips Catmull–Rom's overshoot; the
//!   measurements read the same filters from a float target.
//!
//! ## In a window
//! `--window` shows the five panels live, all looking at the same part of the texture: drag
//! moves it, the wheel zooms in down to single texels (where the kernels differ most);
//! `1`…`5` show one filter alone, as large as the window, `0` all five again, `r` the whole
//! texture.
//!
//! ## Try this
//! - `--zoom 64` and look at the bilinear panel's diamond-shaped kinks.
//! - Compare the Catmull–Rom panel's dark ring around the white disk with the B-spline's.
//! - `--window`, zoom onto the yellow diagonal line and press `2` and `4`: bilinear's kinks
//!   at every texel against the B-spline's smooth but wider line.

use std::process::ExitCode;
use std::sync::Arc;

use parvo::geometry::pan_zoom::PanZoom;
use parvo::lesson::{self, save_png, CommonArgs, WindowArgs};
use parvo::measure::bicubic::{bspline_reference, error_lsb};
use parvo::scene::{render_headless, Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::magnifier::{test_card, Magnifier, Method};
use parvo::scenes::magnify_pass::{MagnifyPass, UvMap};
use parvo::scenes::panel_grid::{plain_background, PanelGrid};
use parvo::text::label::GridLayout;
use parvo::{vk, Device, Result};

/// Lesson 08: nearest, bilinear and three bicubic filters on a strongly magnified texture.
#[derive(clap::Parser, Debug)]
#[command(about = "Lesson 08: bicubic magnification (16 texels, or 4 bilinear fetches)")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
    /// Magnification factor (output pixels per texel).
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=256))]
    zoom: u32,
}

/// The picture is 8-bit UNORM, as the texture: what is stored is what the filters blend.
const FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("1…5", "one filter alone: nearest, bilinear, B-spline 16, B-spline 4, Catmull–Rom"),
    ("0", "all five side by side"),
    ("r", "back to the whole texture"),
    ("drag", "move the texture (in every panel)"),
    ("wheel", "zoom in, down to single texels"),
];

/// The five filters side by side, each in a labelled panel, all through one pan/zoom view of
/// the texture: the picture, and the window.
struct BicubicScene {
    pass: MagnifyPass,
    grid: PanelGrid,
    /// One filter alone, or `None`: all five.
    alone: Option<Method>,
    view: PanZoom,
    size: (u32, u32),
}

impl BicubicScene {
    fn new(device: &Arc<Device>) -> Result<Self> {
        let card = test_card();
        let view = PanZoom::new(f64::from(card.width()), [0.0, 0.0, 1.0, 1.0]);
        Ok(BicubicScene {
            pass: MagnifyPass::new(device, &card, FORMAT)?,
            grid: PanelGrid::new(device, TargetDesc { format: FORMAT, depth: false }, plain_background)?,
            alone: None,
            view,
            size: (1, 1),
        })
    }

    /// The filters on show, in the picture's order.
    fn methods(&self) -> Vec<Method> {
        self.alone.map_or(Method::ALL.to_vec(), |m| vec![m])
    }

    /// Lays the panels out for the target's size; the view maps the first panel.
    fn arrange(&mut self) -> Result<()> {
        let methods = self.methods();
        let labels: Vec<&str> = methods.iter().map(|m| m.label()).collect();
        let layout = self.grid.arrange(&labels, labels.len(), self.size)?;
        let [x, y, w, h] = layout.panel_rect(0).map(f64::from);
        self.view.set_view([x, y, w, h], f64::from(self.pass.texture_size().0));
        Ok(())
    }

    /// The view as the shader's map: uv' = centre + (uv − ½) / zoom = uv / zoom + offset.
    fn uv_map(&self) -> UvMap {
        let z = self.view.zoom;
        let c = self.view.centre;
        UvMap { scale: [(1.0 / z) as f32; 2], offset: [(c.x - 0.5 / z) as f32, (c.y - 0.5 / z) as f32] }
    }
}

impl Scene for BicubicScene {
    fn name(&self) -> &str {
        "08_bicubic"
    }

    fn status(&self) -> String {
        let what = match self.alone {
            None => "all five filters".to_string(),
            Some(m) => format!("{} alone", m.label()),
        };
        format!("{what}, zoom {:.1}×", self.view.zoom)
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            Key::Char(c @ '1'..='5') => self.alone = Some(Method::ALL[c as usize - '1' as usize]),
            Key::Char('0') => self.alone = None,
            Key::Char('r') => {
                self.view.reset();
                return Ok(true);
            }
            _ => return Ok(false),
        }
        self.arrange()?;
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        // Every panel shows the same texture region: input over any of them acts as if over
        // the same place of the first, which the view maps.
        self.view.pointer(self.grid.to_first_panel(input))
    }

    fn pictures(&self) -> &'static [&'static str] {
        &["08_bicubic"]
    }

    fn show_picture(&mut self, _index: usize) -> Result<()> {
        self.alone = None;
        self.view.reset();
        self.arrange()
    }

    fn picture(&self) -> Option<usize> {
        (self.alone.is_none() && self.view.is_identity()).then_some(0)
    }

    fn target(&self) -> TargetDesc {
        TargetDesc { format: FORMAT, depth: false }
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.size = (width, height);
        self.arrange()
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        let (map, methods, pass) = (self.uv_map(), self.methods(), &self.pass);
        self.grid.record(frame.cmd, frame.target, |cmd, i| {
            pass.record(cmd, methods[i], map, 1);
            Ok(())
        })
    }
}

/// The size of the lesson's picture: five labelled panels of the texture magnified `zoom`×.
fn picture_size(zoom: u32) -> Result<(u32, u32)> {
    let (w, h) = test_card().dimensions();
    Ok(GridLayout::new(Method::ALL.len(), Method::ALL.len(), (w * zoom, h * zoom))?.size())
}

/// The lesson's picture: the five methods side by side, labelled, drawn by the window's scene.
fn picture(device: &Arc<Device>, zoom: u32) -> Result<image::RgbaImage> {
    render_headless(device, &mut BicubicScene::new(device)?, picture_size(zoom)?, 0.0)
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    save_png(&args.common.out.join("08_bicubic.png"), &picture(&device, args.zoom)?)?;

    let card = test_card();
    let size = (card.width() * args.zoom, card.height() * args.zoom);
    let magnifier = Magnifier::new(&device, &card, size)?;
    let exact = magnifier.render(Method::BSpline16, 1)?.0;
    let four = magnifier.render(Method::BSpline4, 1)?.0;
    let truth = bspline_reference(&card, size);
    let (max, mean) = error_lsb(&four, |i| f64::from(exact[i]));
    println!("4-fetch B-spline against 16 taps: max {max:.3} LSB, mean {mean:.4} LSB");
    let (max, mean) = error_lsb(&exact, |i| truth[i]);
    println!("16-tap B-spline against the continuous kernel: max {max:.5} LSB, mean {mean:.6} LSB");
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args: Args = lesson::parse(CONTROLS);
    let (window, common) = (args.window.clone(), args.common.clone());
    let size = match picture_size(args.zoom) {
        Ok(size) => size,
        Err(e) => return lesson::main(|| Err(e)),
    };
    lesson::run(window, common, size, BicubicScene::new, || run(args))
}

#[cfg(test)]
mod tests {
    //! Lesson 08: bicubic filters against the continuous kernel and against each other.

    use super::*;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};

    /// The 4-fetch B-spline matches the exact 16-tap version within the bound the hardware's
    /// filtering precision sets, and the 16-tap version matches the continuous kernel.
    ///
    /// Bound, two parts:
    /// - Position: the sampler rounds each fetch position to 1/2^b of a texel (b =
    ///   subTexelPrecisionBits), an error of at most 2^−(b+1) per axis. A bilinear result changes
    ///   by at most (position error) × (largest neighbour difference, ≤ 1) per axis, so by
    ///   2·2^−(b+1) = 2^−b of full scale: 255/256 ≈ 0.996 LSB of an 8-bit texture at b = 8.
    /// - Result: a filtered UNORM8 value may be returned rounded to 8 bits (lavapipe does: every
    ///   bilinear result is a multiple of 1/255, see `bilinear_results_are_rounded_to_8_bits`),
    ///   up to 0.5 LSB per fetch.
    ///
    /// The four fetches are blended with weights that sum to 1, so the filter is off by at most
    /// 255·2^−b + 0.5 ≈ 1.5 LSB at b = 8. (At 16× zoom lavapipe measures 0.98 LSB, at 64× 1.02:
    /// more pixels, closer to the worst case.) The 16-tap filter only suffers float32 rounding.
    #[test]
    fn four_fetches_match_sixteen_taps_within_the_precision_bound() {
        let device = lavapipe();
        let card = test_card();
        let size = (card.width() * 64, card.height() * 64);
        let m = Magnifier::new(&device, &card, size).unwrap();
        let exact = m.render(Method::BSpline16, 1).unwrap().0;
        let four = m.render(Method::BSpline4, 1).unwrap().0;
        let truth = bspline_reference(&card, size);

        let bits = device.limits().sub_texel_precision_bits;
        let bound = 255.0 * 2f64.powi(-(bits as i32)) + 0.5;
        let (max4, mean4) = error_lsb(&four, |i| f64::from(exact[i]));
        eprintln!("4-fetch vs 16-tap: max {max4:.3} LSB, mean {mean4:.4} LSB (bound {bound:.3} at {bits} bits)");
        assert!(max4 <= bound + 0.01, "4-fetch B-spline off by {max4:.3} LSB, bound {bound:.3}");
        let (max16, _) = error_lsb(&exact, |i| truth[i]);
        assert!(max16 < 0.01, "16-tap B-spline off the continuous kernel by {max16} LSB");

        // The comparison is not blind: bilinear filtering is far from the B-spline.
        let bilinear = m.render(Method::Bilinear, 1).unwrap().0;
        let (max_bl, _) = error_lsb(&bilinear, |i| truth[i]);
        assert!(max_bl > 10.0, "bilinear is only {max_bl} LSB from the B-spline?");
        assert_clean(&device);
    }

    /// The second part of the bound above, checked: lavapipe rounds bilinear results of an
    /// 8-bit texture to 8 bits. (On a device that returns more bits this test fails and the bound
    /// above still holds: it only assumes rounding *may* happen.)
    #[test]
    fn bilinear_results_are_rounded_to_8_bits() {
        let device = lavapipe();
        let card = test_card();
        let m = Magnifier::new(&device, &card, (256, 256)).unwrap();
        let data = m.render(Method::Bilinear, 1).unwrap().0;
        let off_grid = data.iter().filter(|&&v| ((v * 255.0) - (v * 255.0).round()).abs() > 1e-3).count();
        assert_eq!(off_grid, 0, "{off_grid} bilinear results are not multiples of 1/255");
        assert_clean(&device);
    }

    /// On a black-to-white step, Catmull–Rom overshoots by the amount its kernel predicts and the
    /// B-spline stays inside [0, 1].
    #[test]
    fn catmull_rom_overshoots_and_the_bspline_does_not() {
        // Black texels up to 0, white from 1 on. Sampling at offset t past texel −1 reads texels
        // −2, −1, 0 (black) and 1 (white, weight w3(t) = (t³ − t²)/2, negative): the response dips
        // below 0 by max over t of −w3(t) = 2/27 ≈ 0.074 (at t = 2/3). By symmetry the white side
        // rises above 1 by the same amount.
        let w3 = |t: f64| 0.5 * (t * t * t - t * t);
        let predicted = (0..10_000).map(|i| -w3(f64::from(i) / 10_000.0)).fold(f64::MIN, f64::max);
        assert!((predicted - 0.074).abs() < 0.001, "Catmull–Rom overshoot {predicted}");

        let device = lavapipe();
        let step =
            image::RgbaImage::from_fn(
                8,
                2,
                |x, _| if x < 4 { image::Rgba([0, 0, 0, 255]) } else { image::Rgba([255; 4]) },
            );
        let m = Magnifier::new(&device, &step, (8 * 64, 2)).unwrap();
        let red = |data: &[f32]| data.iter().step_by(4).copied().collect::<Vec<f32>>();
        let catmull = red(&m.render(Method::CatmullRom16, 1).unwrap().0);
        let bspline = red(&m.render(Method::BSpline16, 1).unwrap().0);
        let over = catmull.iter().fold(f32::MIN, |a, &b| a.max(b)) - 1.0;
        let under = -catmull.iter().fold(f32::MAX, |a, &b| a.min(b));
        assert!((f64::from(over) - predicted).abs() < 0.003, "overshoot {over} vs predicted {predicted}");
        assert!((f64::from(under) - predicted).abs() < 0.003, "undershoot {under} vs predicted {predicted}");
        assert!(bspline.iter().all(|&v| (-1e-6..=1.0 + 1e-6).contains(&v)), "the B-spline left [0, 1]");
        assert_clean(&device);
    }

    /// Smooth magnified panels under their captions; 0.01 mean FLIP absorbs other CPUs'
    /// rounding. Swapping two filters (e.g. nearest for bilinear) scores far above it.
    ///
    /// The picture's panels are the measured filters: each equals the float render of the
    /// same filter (what the tests above measure) converted to 8 bits, within half a level
    /// (round to nearest) plus 0.1 for a conversion that is not correctly rounded (Direct3D
    /// allows 0.6 ULP). Measured on lavapipe: every byte equal to the rounded float.
    #[test]
    fn screenshot() {
        let device = lavapipe();
        let img = picture(&device, 8).unwrap();
        check_screenshot("08_bicubic", &img, Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) });
        let card = test_card();
        let size = (card.width() * 8, card.height() * 8);
        let magnifier = Magnifier::new(&device, &card, size).unwrap();
        let layout = GridLayout::new(Method::ALL.len(), Method::ALL.len(), size).unwrap();
        for (i, &method) in Method::ALL.iter().enumerate() {
            let float = magnifier.render(method, 1).unwrap().0;
            let [x, y, w, h] = layout.panel_rect(i);
            let panel = image::imageops::crop_imm(&img, x, y, w, h).to_image();
            let worst = panel
                .as_raw()
                .iter()
                .zip(&float)
                .map(|(&b, &f)| (f64::from(b) - f64::from(f.clamp(0.0, 1.0)) * 255.0).abs())
                .fold(0.0, f64::max);
            assert!(worst <= 0.6, "{method:?}: the picture's panel is {worst:.2} levels from the measured filter");
        }
        assert_clean(&device);
    }
}
