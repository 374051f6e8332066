//! # Report: texture coordinates and bicubic filtering, speed against error
//!
//! Run with `make report` (or `cargo run --release --example report_texcoords`). It measures,
//! on the device you choose (`--device`, default the best one):
//! - `out/report/bicubic.csv`: each magnification filter's GPU time and its error against the
//!   exact 16-tap B-spline and against the continuous B-spline kernel (f64 on the CPU);
//! - `out/report/uv_precision.csv`: lesson 03's naive and f64-reduced UV offsets, 2^0 to 2^16;
//! - `out/report/seam.csv`: lesson 02's per-pixel seam fixes: GPU time and wrong-LOD pixels;
//! - a plot PNG for each and `out/report/texcoords.md`, a Markdown summary.
//!
//! GPU times are timestamp queries: the median of 20 passes after 3 warm-up passes (the
//! first pass also pays lavapipe's shader compilation). Validation is off here, so the layer
//! is not what is timed; every lesson and test runs with it on.

use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

use clap::Parser;
use parvo::lesson::{self, write_text, ReportArgs};
use parvo::measure::plot::{write_png, PlotSpec, Series};
use parvo::measure::stats::median;
use parvo::scenes::uv_precision;
use parvo::{Device, Result};

/// Speed against error for texture coordinates and bicubic filtering.
#[derive(Parser, Debug)]
#[command(about = "Report: bicubic filters, UV precision and seam fixes (GPU ms and error)")]
struct Args {
    #[command(flatten)]
    common: ReportArgs,
    /// Timed passes per configuration (after 3 warm-up passes).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=1000))]
    frames: u32,
}

/// Runs `pass` 3 times to warm up, then `frames` times, and returns the median GPU ms.
fn time(frames: u32, mut pass: impl FnMut() -> Result<f64>) -> Result<f64> {
    for _ in 0..3 {
        pass()?;
    }
    Ok(median(&(0..frames).map(|_| pass()).collect::<Result<Vec<_>>>()?))
}

fn bicubic(device: &std::sync::Arc<Device>, dir: &Path, frames: u32, md: &mut String) -> Result<()> {
    use parvo::measure::bicubic::{bspline_reference, error_lsb};
    use parvo::scenes::magnifier::{test_card, Magnifier, Method};
    let card = test_card();
    // 64× magnification to 1024×1024: one million pixels per pass, every one filtered.
    let size = (card.width() * 64, card.height() * 64);
    let m = Magnifier::new(device, &card, size)?;
    eprintln!("bicubic: continuous reference on the CPU ({}x{} pixels)...", size.0, size.1);
    let truth = bspline_reference(&card, size);
    let exact = m.render(Method::BSpline16, 1)?.0;
    let mut csv = String::from(
        "method,gpu_ms,max_err_vs_16tap_lsb,mean_err_vs_16tap_lsb,max_err_vs_kernel_lsb,mean_err_vs_kernel_lsb\n",
    );
    let _ = writeln!(md, "## Bicubic magnification (16×16 texture to 1024×1024)\n");
    let _ = writeln!(
        md,
        "| method | GPU ms | max / mean error vs 16-tap (LSB) | max / mean error vs continuous kernel (LSB) |"
    );
    let _ = writeln!(md, "| --- | --- | --- | --- |");
    let mut points = Vec::new();
    for method in Method::ALL {
        eprintln!("bicubic: {} ...", method.name());
        let ms = time(frames, || Ok(m.render(method, 1)?.1))?;
        let data = m.render(method, 1)?.0;
        let (max16, mean16) = error_lsb(&data, |i| f64::from(exact[i]));
        let (maxk, meank) = error_lsb(&data, |i| truth[i]);
        let _ = writeln!(csv, "{},{ms:.4},{max16:.4},{mean16:.5},{maxk:.4},{meank:.5}", method.name());
        let _ = writeln!(md, "| {} | {ms:.3} | {max16:.3} / {mean16:.4} | {maxk:.3} / {meank:.4} |", method.name());
        // A log axis cannot show 0: an error below 0.001 LSB is drawn at 0.001 and the legend
        // says so.
        let clamped = maxk < 1e-3;
        let label =
            if clamped { format!("{} (below 0.001, drawn at 0.001)", method.name()) } else { method.name().into() };
        points.push(Series { label, points: vec![(ms, maxk.max(1e-3))], line: false });
    }
    let _ = writeln!(md, "\nThe error columns measure distance from the *B-spline*: Catmull–Rom and bilinear are other filters, so their \"error\" is how different they look, not a defect. The 4-fetch B-spline's distance from 16 taps is the cost of the hardware's sub-texel rounding.\n");
    write_text(&dir.join("bicubic.csv"), &csv)?;
    write_png(
        &dir.join("bicubic.png"),
        &PlotSpec {
            title: "Magnification: GPU time against distance from the cubic B-spline",
            x_label: "GPU ms per 1024x1024 pass",
            y_label: "log10 max error vs continuous B-spline (LSB)",
            log_x: false,
            log_y: true,
        },
        &points,
    )
}

fn precision(device: &std::sync::Arc<Device>, dir: &Path, md: &mut String) -> Result<()> {
    eprintln!("uv precision: offsets 2^0 .. 2^16 ...");
    let scene = uv_precision::PrecisionScene::new(device, uv_precision::PRECISION_SIZE)?;
    let rows = uv_precision::precision_table(&scene, &(0..=16).collect::<Vec<_>>())?;
    let bits = device.limits().sub_texel_precision_bits;
    let mut csv = String::from("offset,naive_error,fixed_error,predicted_bound,fixed_vs_origin\n");
    let _ = writeln!(md, "## Texture-coordinate precision (16-texel tile, offset 2^k + 0.37)\n");
    let _ = writeln!(md, "Errors in 8-bit levels against the exact bilinear result (f64 on the CPU).\n");
    let _ = writeln!(md, "| k | naive error | fixed error | predicted bound (naive) |\n| --- | --- | --- | --- |");
    for r in &rows {
        let bound = uv_precision::predicted_bound(r.k, bits);
        let offset = f64::from(1u32 << r.k) + uv_precision::FRACTION;
        let _ = writeln!(csv, "{offset},{:.3},{:.3},{bound:.2},{}", r.naive, r.fixed, r.fixed_vs_origin);
        let _ = writeln!(md, "| {} | {:.2} | {:.2} | {bound:.1} |", r.k, r.naive, r.fixed);
    }
    write_text(&dir.join("uv_precision.csv"), &csv)?;
    let series = |label: &str, f: &dyn Fn(&uv_precision::PrecisionRow) -> f64| Series {
        label: label.into(),
        points: rows.iter().map(|r| (f64::from(r.k), f(r))).collect(),
        line: true,
    };
    write_png(
        &dir.join("uv_precision.png"),
        &PlotSpec {
            title: "UV offset 2^k: float32 loses sub-texel bits; reducing in f64 does not",
            x_label: "k (offset = 2^k + 0.37)",
            y_label: "max error vs exact result (8-bit levels)",
            log_x: false,
            log_y: false,
        },
        &[
            series("naive float32", &|r| r.naive),
            series("reduced in f64", &|r| r.fixed),
            series("predicted bound (naive)", &|r| uv_precision::predicted_bound(r.k, bits)),
        ],
    )
}

fn seam(device: &std::sync::Arc<Device>, dir: &Path, frames: u32, md: &mut String) -> Result<()> {
    use parvo::measure::lod_check::{seam_mask, wrong_lod_pixels};
    use parvo::scenes::projection::{level_of, PerPixel, ProjectionScene};
    let size = 512;
    let scene = ProjectionScene::new(device, size)?;
    let mask = seam_mask(&scene.seam_camera(), size, size);
    let mut csv = String::from("variant,gpu_ms,wrong_lod_pixels\n");
    let _ = writeln!(md, "## Per-pixel spherical UVs: the seam ({size}×{size})\n");
    let _ = writeln!(
        md,
        "| variant | GPU ms | seam pixels more than one mip level above their neighbours |\n| --- | --- | --- |"
    );
    let mut points = Vec::new();
    for v in PerPixel::ALL {
        eprintln!("seam: {v:?} ...");
        let ms = time(frames, || Ok(scene.draw_per_pixel(v, false)?.1))?;
        let wrong = wrong_lod_pixels(&scene.draw_per_pixel(v, true)?.0, &mask, level_of);
        let _ = writeln!(csv, "{v:?},{ms:.4},{wrong}");
        let _ = writeln!(md, "| {v:?} | {ms:.3} | {wrong} |");
        points.push(Series { label: format!("{v:?}"), points: vec![(ms, wrong as f64)], line: false });
    }
    write_text(&dir.join("seam.csv"), &csv)?;
    write_png(
        &dir.join("seam.png"),
        &PlotSpec {
            title: "Spherical UVs per pixel: cost of the seam fixes",
            x_label: "GPU ms per 512x512 pass",
            y_label: "wrong-LOD seam pixels",
            log_x: false,
            log_y: false,
        },
        &points,
    )
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let dir = args.common.out.clone();
    let mut md = format!("# Texture coordinates and bicubic filtering on {}\n\n", device.name());
    bicubic(&device, &dir, args.frames, &mut md)?;
    precision(&device, &dir, &mut md)?;
    seam(&device, &dir, args.frames, &mut md)?;
    print!("{md}");
    write_text(&dir.join("texcoords.md"), &md)?;
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args = Args::parse();
    lesson::main(|| run(args))
}
