//! Line and scatter plots as PNG files, for the report programs (`make report`).
//!
//! Built on `plotters` with its bitmap backend; text is drawn with DejaVu Sans, embedded from
//! `assets/fonts/` (free licence, see `assets/fonts/DejaVu-LICENSE.txt`), so plots need no
//! system fonts or fontconfig.

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;

use crate::error::{Error, Result};

static FONT: &[u8] = include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/fonts/DejaVuSans.ttf"));
static REGISTER: Once = Once::new();

/// A tick label: up to two decimals, trailing zeros dropped, and no "-0".
fn tick(v: f64) -> String {
    let t = format!("{v:.2}");
    let t = t.trim_end_matches('0').trim_end_matches('.').to_string();
    if t == "-0" {
        "0".into()
    } else {
        t
    }
}

/// One named set of points.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points, drawn as dots; joined by a line if `line`.
    pub points: Vec<(f64, f64)>,
    /// Join the points (a measured curve) or not (a scatter of configurations).
    pub line: bool,
}

/// A plot's texts and axes.
#[derive(Clone, Debug)]
pub struct PlotSpec<'a> {
    /// Title above the plot.
    pub title: &'a str,
    /// Horizontal axis label.
    pub x_label: &'a str,
    /// Vertical axis label.
    pub y_label: &'a str,
    /// Plot log10(x) instead of x (the label should say so).
    pub log_x: bool,
    /// Plot log10(y) instead of y.
    pub log_y: bool,
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Writes an 900×560 PNG plot of `series` to `path` (written to a temporary name first and
/// renamed, so a failure never leaves half a PNG).
pub fn write_png(path: &Path, spec: &PlotSpec<'_>, series: &[Series]) -> Result<()> {
    REGISTER.call_once(|| {
        // The font is compiled in; registering it cannot fail for a valid TTF.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
    let fail = |e: String| Error::Image { path: path.into(), message: format!("cannot draw plot: {e}") };
    let tx = |v: f64, log: bool| if log { v.max(1e-12).log10() } else { v };
    let pts: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| s.points.iter().map(|&(x, y)| (tx(x, spec.log_x), tx(y, spec.log_y))).collect())
        .collect();
    let all: Vec<(f64, f64)> = pts.iter().flatten().copied().filter(|(x, y)| x.is_finite() && y.is_finite()).collect();
    if all.is_empty() {
        return Err(fail("no finite points".into()));
    }
    let range = |f: fn(&(f64, f64)) -> f64| {
        let lo = all.iter().map(f).fold(f64::INFINITY, f64::min);
        let hi = all.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        let pad = ((hi - lo) * 0.08).max(1e-9);
        (lo - pad)..(hi + pad)
    };
    let (xr, yr) = (range(|p| p.0), range(|p| p.1));
    crate::lesson::create_parent(path)?;
    // The backend picks the encoder from the extension, so the temporary name ends in .png.
    let tmp = path.with_extension("partial.png");
    {
        // The legend gets its own column to the right of the chart, so it never covers data.
        let legend_width = 40 + 8 * series.iter().map(|s| s.label.chars().count()).max().unwrap_or(0) as u32;
        let root = BitMapBackend::new(&tmp, (760 + legend_width, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
        let (chart_area, legend_area) = root.split_horizontally(760);
        let mut chart = ChartBuilder::on(&chart_area)
            .caption(spec.title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(xr, yr)
            .map_err(|e| fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(spec.x_label)
            .y_desc(spec.y_label)
            .label_style(("sans-serif", 14))
            // "-0.0" is 0: format the tick labels without a sign on zero.
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        for (i, (s, p)) in series.iter().zip(&pts).enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            if s.line {
                chart
                    .draw_series(LineSeries::new(p.iter().copied(), colour.stroke_width(2)))
                    .map_err(|e| fail(e.to_string()))?;
            }
            // Series after the eighth reuse a colour; a different marker tells them apart.
            if (i / COLOURS.len()).is_multiple_of(2) {
                chart
                    .draw_series(p.iter().map(|&q| Circle::new(q, 5, colour.filled())))
                    .map_err(|e| fail(e.to_string()))?;
            } else {
                chart
                    .draw_series(p.iter().map(|&q| TriangleMarker::new(q, 6, colour.filled())))
                    .map_err(|e| fail(e.to_string()))?;
            }
        }
        for (i, s) in series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let y = 60 + 24 * i as i32;
            let marker: DynElement<BitMapBackend, (i32, i32)> = if (i / COLOURS.len()).is_multiple_of(2) {
                Circle::new((12, y), 5, colour.filled()).into_dyn()
            } else {
                TriangleMarker::new((12, y), 6, colour.filled()).into_dyn()
            };
            legend_area.draw(&marker).map_err(|e| fail(e.to_string()))?;
            legend_area
                .draw(&Text::new(s.label.clone(), (26, y - 8), ("sans-serif", 14).into_font()))
                .map_err(|e| fail(e.to_string()))?;
        }
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    std::fs::rename(&tmp, path).map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        Error::Io { action: "cannot write", path: path.into(), source }
    })?;
    eprintln!("wrote {}", path.display());
    Ok(())
}
