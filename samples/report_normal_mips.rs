//! # Report: normal-map mip levels against a supersampled truth (`make report`)
//!
//! Slide part 2, "Normal mapping" [Normal mapping, Модуляция нормалей], and Task #6. Each
//! [`NormalMips`] scheme (renormalised averages, Toksvig, LEAN; `parvo::shading::normal_mips`)
//! renders a glossy-land Earth (`--land-specular`, so the sun's highlight meets the relief,
//! placed by the mirror rule on the Himalaya) at three distances
//! (`parvo::scenes::earth::EarthView::mip_views`): a close view with the limb at grazing
//! angles, Task #6's default view and twice as far. Each picture, sampled trilinearly
//! from the mip chains, is compared by FLIP with its **truth**: the same shading rendered 8×8
//! times larger from level 0 only and averaged in linear light
//! (`parvo::scenes::earth::render_supersampled`, 64 samples per pixel), over the Earth's disc
//! (black space would only dilute the mean). The GPU time is the median of 20 frames,
//! validation off, timed in four interleaved rounds. Writes to `out/report/`:
//!
//! * `normal_mips.csv` and `.md`: view, scheme, mean FLIP against the truth, GPU ms;
//! * `normal_mips.png`: FLIP against the eye's distance, one line per scheme;
//! * `normal_mips_<view>_truth.png` (`_truth_lean.png`: LEAN's own shading),
//!   `normal_mips_<view>_<scheme>.png`: the pictures; `normal_mips_far.png`: the far view's
//!   disc, truth, renormalised, Toksvig and LEAN from left to right, doubled.
//!
//! A row `level0` (no mips at all, one bilinear sample of level 0 per pixel) shows what the
//! chains are for.

use std::fmt::Write as _;
use std::process::ExitCode;

use parvo::lesson::{save_png, write_text, ReportArgs};
use parvo::measure::metrics::flip_mean_where;
use parvo::measure::plot::{write_png, PlotSpec, Series};
use parvo::measure::stats::median;
use parvo::scenes::earth::{load_textures, render_earth_sphere, render_stage, render_supersampled, EarthView, Output};
use parvo::shading::normal_mips::NormalMips;

/// Frames timed per configuration; the median is reported.
const TIMED: usize = 20;
/// Rounds the timed frames are split into.
const ROUNDS: usize = 4;
/// Samples per pixel of the truth, per axis.
const SUPERSAMPLE: u32 = 8;

/// Normal-map mips against a supersampled truth.
#[derive(clap::Parser, Debug)]
#[command(about = "Report: normal-map mip schemes (renormalised, Toksvig, LEAN) against a supersampled render")]
struct Args {
    #[command(flatten)]
    common: ReportArgs,
    /// Image size in pixels (square); the truth is rendered 8 times larger.
    #[arg(long, default_value_t = 400, value_parser = clap::value_parser!(u32).range(64..=1024))]
    size: u32,
}

fn main() -> ExitCode {
    let args = <Args as clap::Parser>::parse();
    parvo::lesson::main(|| {
        let device = args.common.open_device()?;
        let dir = args.common.out.as_path();
        let mut csv = String::from("view,distance,scheme,flip_mean,gpu_ms\n");
        let mut md = String::from("| view | scheme | mean FLIP | GPU ms |\n| --- | --- | --- | --- |\n");
        let mut series: Vec<Series> = NormalMips::ALL
            .iter()
            .map(|m| Series { label: m.name().into(), points: Vec::new(), line: true })
            .chain(std::iter::once(Series { label: "level 0 only".into(), points: Vec::new(), line: true }))
            .collect();
        // One set of textures for every view and scheme: LEAN's moments too, and every level 0
        // (the truth reads them).
        let textures = load_textures(
            &device,
            &EarthView {
                normal_mips: NormalMips::Lean,
                full_resolution: true,
                ..EarthView::mip_views(args.size)[0].1.clone()
            },
        )?;
        println!("{:<8} {:<12} {:>9} {:>8}", "view", "scheme", "flip", "gpu_ms");
        for (name, view) in EarthView::mip_views(args.size) {
            eprintln!("view {name}: sun at ({:.1}°, {:.1}°)", view.sun_lat, view.sun_lon);
            let truth_of = |mips: NormalMips| -> parvo::Result<image::RgbaImage> {
                let v = EarthView { normal_mips: mips, ..view.clone() };
                render_supersampled(&device, &v, &textures, Output::Earth, SUPERSAMPLE)
            };
            // Renormalised and Toksvig shade level 0 alike (Toksvig's length is 1 there).
            let plain_truth = truth_of(NormalMips::Renormalize)?;
            let lean_truth = truth_of(NormalMips::Lean)?;
            save_png(&dir.join(format!("normal_mips_{name}_truth.png")), &plain_truth)?;
            save_png(&dir.join(format!("normal_mips_{name}_truth_lean.png")), &lean_truth)?;
            let configs: Vec<(NormalMips, bool)> = NormalMips::ALL
                .iter()
                .map(|&m| (m, true))
                .chain(std::iter::once((NormalMips::Renormalize, false)))
                .collect();
            let view_of =
                |(mips, mipmaps): (NormalMips, bool)| EarthView { normal_mips: mips, mipmaps, ..view.clone() };
            // Timed in interleaved rounds, so a burst of load on this shared machine slows every
            // scheme alike instead of one: each round renders WARM_UP + TIMED / ROUNDS frames of
            // every configuration and keeps all but the first (it pays for shader compilation).
            let mut times = vec![Vec::new(); configs.len()];
            for _ in 0..ROUNDS {
                for (i, &c) in configs.iter().enumerate() {
                    let v = view_of(c);
                    let (_, t) =
                        render_earth_sphere(&device, &v, &textures, v.frame, Output::Earth, 1 + TIMED / ROUNDS)?;
                    times[i].extend_from_slice(&t[1..]);
                }
            }
            // The far view's disc, truth and each scheme side by side, doubled (nearest) so the
            // sparkles of renormalised highlights show: `normal_mips_far.png` for the docs.
            let r = view.disc_radius_px().ceil() as u32 + 4;
            let crop = |img: &image::RgbaImage| {
                let c =
                    image::imageops::crop_imm(img, view.width / 2 - r, view.height / 2 - r, 2 * r, 2 * r).to_image();
                image::imageops::resize(&c, 4 * r, 4 * r, image::imageops::FilterType::Nearest)
            };
            let mut strip = vec![crop(&plain_truth)];
            for (i, &(mips, mipmaps)) in configs.iter().enumerate() {
                let v = view_of((mips, mipmaps));
                let img = render_stage(&device, &v, &textures, Output::Earth)?;
                let truth = if mips == NormalMips::Lean { &lean_truth } else { &plain_truth };
                let flip = flip_mean_where(truth, &img, |x, y| view.in_disc(x, y, 0.0));
                let ms = median(&times[i]);
                let label = if mipmaps { mips.name() } else { "level0" };
                let _ = writeln!(csv, "{name},{},{label},{flip:.5},{ms:.3}", view.distance);
                let _ = writeln!(md, "| {name} ({} radii) | `{label}` | {flip:.4} | {ms:.2} |", view.distance);
                println!("{name:<8} {label:<12} {flip:>9.5} {ms:>8.3}");
                series[i].points.push((view.distance, flip));
                save_png(&dir.join(format!("normal_mips_{name}_{label}.png")), &img)?;
                if mipmaps {
                    strip.push(crop(&img));
                }
            }
            if name == "far" {
                let cells: Vec<&image::RgbaImage> = strip.iter().collect();
                save_png(&dir.join("normal_mips_far.png"), &parvo::lesson::grid(&cells, cells.len()))?;
            }
        }
        drop(textures);
        write_text(&dir.join("normal_mips.csv"), &csv)?;
        write_text(&dir.join("normal_mips.md"), &md)?;
        write_png(
            &dir.join("normal_mips.png"),
            &PlotSpec {
                title: "Normal-map mips: glossy-land Earth against a 64-spp truth",
                x_label: "eye distance from the Earth's centre (Earth radii)",
                y_label: "mean FLIP over the disc (0 = identical)",
                log_x: false,
                log_y: false,
            },
            &series,
        )?;
        parvo::lesson::finish(&device)
    })
}
