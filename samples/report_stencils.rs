//! # Report: slope stencils against exact slopes (`make report`)
//!
//! Slide part 2, "Normal mapping" [Normal mapping, Модуляция нормалей], the normal map
//! itself, and Task #6. Every [`Stencil`] of `parvo::shading::stencil` estimates the slopes of
//! analytic height fields with known gradients (`parvo::measure::relief_truth`: Gaussian bumps
//! and ripples of equal physical wavelength east and north, at latitudes from the equator to
//! the pole and feature sizes of 5 to 40 texels, on the Earth map's 2048×1024 grid, stored as
//! `f32` and as 8-bit heights). No GPU. Writes to `out/report/` (`--out`):
//!
//! * `stencils.csv`: every stencil on every field: angular error of the normal (mean, 95th
//!   percentile, maximum, degrees) and the east-west and north-south tilt errors separately.
//! * `stencils_summary.csv` and `.md`: per stencil and precision, the mean over the fields
//!   below 60° and over those at or above it, east-west against north-south, and the cost of
//!   building the Earth's normal map with it (median of 5, milliseconds, this machine).
//! * `stencils_latitude.png`: mean error against latitude (8-bit heights, all sizes; above
//!   75° only bumps, so the curves step down there);
//!   `stencils_size.png`: mean error against feature size (8-bit, below 60°);
//!   `stencils_anisotropy.png`: east-west and north-south errors against latitude for the old
//!   rule and the default.
//! * `stencils_bump.png`: the error of each texel of a 10-texel bump at 30° N, old rule (left)
//!   and default (right), on one colour scale (black 0°, white the old rule's maximum).
//!
//! **Try this.** `cargo run --release --example make_normal_map -- --stencil wide_k` and
//! `--stencil five_point`, then compare the two PNGs of the Himalaya; or
//! `task6_earth --stencil wide_k`.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use parvo::lesson::{save_png, write_text};
use parvo::measure::plot::{write_png, PlotSpec, Series};
use parvo::measure::relief_truth::{self, FieldKind, Precision, SlopeErrors, TestField, GRID};
use parvo::measure::stats::median;
use parvo::scenes::earth::ASSETS;
use parvo::shading::normal_map::{self, texel_lat_lon, HeightMap, NormalMap, Relief};
use parvo::shading::stencil::Stencil;

/// Slope stencils against exact slopes.
#[derive(Parser, Debug)]
#[command(about = "Report: slope stencils of the normal-map generator against analytic height fields (CPU only)")]
struct Args {
    /// Folder the tables, CSV files and plots are written to.
    #[arg(long, default_value = "out/report", value_name = "DIR")]
    out: PathBuf,
}

/// One measurement: a stencil on a field in a precision.
struct Row {
    stencil: Stencil,
    field: TestField,
    precision: Precision,
    errors: SlopeErrors,
}

fn main() -> ExitCode {
    let args = Args::parse();
    parvo::lesson::main(|| {
        let dir = args.out.as_path();
        let (w, h) = GRID;
        let fields = relief_truth::fields();
        let mut rows = Vec::new();
        for (i, field) in fields.iter().enumerate() {
            eprintln!(
                "field {}/{}: {} at {}°, size {}",
                i + 1,
                fields.len(),
                field.kind.name(),
                field.lat_deg,
                field.size
            );
            for precision in [Precision::F32, Precision::Gray8] {
                let heights = field.height_map(w, h, precision)?;
                for stencil in Stencil::ALL {
                    rows.push(Row { stencil, field: *field, precision, errors: field.errors(&heights, stencil) });
                }
            }
        }

        let mut csv = String::from(
            "stencil,kind,precision,lat_deg,size_texels,texels,mean_deg,p95_deg,max_deg,east_mean_deg,east_p95_deg,north_mean_deg,north_p95_deg\n",
        );
        for r in &rows {
            let e = &r.errors;
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4}",
                r.stencil.name(),
                r.field.kind.name(),
                r.precision.name(),
                r.field.lat_deg,
                r.field.size,
                e.texels,
                e.angle.mean,
                e.angle.p95,
                e.angle.max,
                e.east.mean,
                e.east.p95,
                e.north.mean,
                e.north.p95
            );
        }
        write_text(&dir.join("stencils.csv"), &csv)?;

        // The cost on the real map: the Earth's heights, as Task #6 builds them.
        let grey = parvo::texture::load_luma8(&std::path::Path::new(ASSETS).join("earth-topology.png"))?;
        let earth = HeightMap::from_gray8(&grey, normal_map::EARTH_TOPOLOGY_METRES_PER_LEVEL)?;
        let mut cost = Vec::new();
        for stencil in Stencil::ALL {
            let mut times = Vec::new();
            let mut blue = 0.0;
            for _ in 0..5 {
                let start = Instant::now();
                let map = NormalMap::from_height_map_with(&earth, &Relief::default(), stencil)?;
                times.push(start.elapsed().as_secs_f64() * 1e3);
                blue = map.mean_blue();
            }
            cost.push((median(&times), blue));
        }

        let mut summary = String::from(
            "stencil,precision,band,fields,mean_deg,p95_deg_mean,max_deg,east_mean_deg,north_mean_deg,east_over_north,earth_ms,earth_mean_blue\n",
        );
        let mut md = String::from(
            "| stencil | heights | latitudes | mean ° | mean p95 ° | max ° | east-west ° | north-south ° | ratio | Earth map ms |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
        );
        println!(
            "{:<11} {:>5} {:>6} {:>8} {:>8} {:>8} {:>8} {:>8} {:>6} {:>9}",
            "stencil", "prec", "band", "mean", "p95", "max", "east", "north", "ratio", "earth_ms"
        );
        for precision in [Precision::F32, Precision::Gray8] {
            for (band, below) in [("below_60", true), ("60_to_90", false)] {
                for (i, stencil) in Stencil::ALL.into_iter().enumerate() {
                    let errors: Vec<SlopeErrors> = rows
                        .iter()
                        .filter(|r| {
                            r.stencil == stencil && r.precision == precision && (r.field.lat_deg < 60.0) == below
                        })
                        .map(|r| r.errors)
                        .collect();
                    let (mean, east, north) = relief_truth::mean_of_means(&errors);
                    let p95 = errors.iter().map(|e| e.angle.p95).sum::<f64>() / errors.len().max(1) as f64;
                    let max = errors.iter().map(|e| e.angle.max).fold(0.0f64, f64::max);
                    let (ms, blue) = cost[i];
                    let _ = writeln!(
                        summary,
                        "{},{},{band},{},{mean:.4},{p95:.4},{max:.4},{east:.4},{north:.4},{:.3},{ms:.1},{blue:.4}",
                        stencil.name(),
                        precision.name(),
                        errors.len(),
                        east / north
                    );
                    let _ = writeln!(
                        md,
                        "| `{}` | {} | {} | {mean:.3} | {p95:.3} | {max:.2} | {east:.3} | {north:.3} | {:.2} | {ms:.0} |",
                        stencil.name(),
                        precision.name(),
                        if below { "< 60°" } else { "≥ 60°" },
                        east / north
                    );
                    println!(
                        "{:<11} {:>5} {:>6} {mean:>8.4} {p95:>8.4} {max:>8.4} {east:>8.4} {north:>8.4} {:>6.2} {ms:>9.1}",
                        stencil.name(),
                        precision.name(),
                        if below { "<60" } else { ">=60" },
                        east / north
                    );
                }
            }
        }
        write_text(&dir.join("stencils_summary.csv"), &summary)?;
        write_text(&dir.join("stencils_summary.md"), &md)?;

        // Mean error against latitude and against size (8-bit heights, as the Earth's).
        let series_by = |key: fn(&TestField) -> f64, keep: fn(&TestField) -> bool| -> Vec<Series> {
            Stencil::ALL
                .into_iter()
                .map(|stencil| {
                    let mut keys: Vec<f64> = rows.iter().filter(|r| keep(&r.field)).map(|r| key(&r.field)).collect();
                    keys.sort_by(f64::total_cmp);
                    keys.dedup();
                    let points = keys
                        .iter()
                        .map(|&k| {
                            let errors: Vec<SlopeErrors> = rows
                                .iter()
                                .filter(|r| {
                                    r.stencil == stencil
                                        && r.precision == Precision::Gray8
                                        && keep(&r.field)
                                        && key(&r.field) == k
                                })
                                .map(|r| r.errors)
                                .collect();
                            (k, relief_truth::mean_of_means(&errors).0)
                        })
                        .collect();
                    Series { label: stencil.name().into(), points, line: true }
                })
                .collect()
        };
        write_png(
            &dir.join("stencils_latitude.png"),
            &PlotSpec {
                title: "Slope stencils: mean normal error against latitude (8-bit; above 75° bumps only)",
                x_label: "latitude of the bump or ripple (degrees)",
                y_label: "log10 mean angular error (degrees)",
                log_x: false,
                log_y: true,
            },
            &series_by(|f| f.lat_deg, |_| true),
        )?;
        write_png(
            &dir.join("stencils_size.png"),
            &PlotSpec {
                title: "Slope stencils: mean normal error against feature size (8-bit, below 60°)",
                x_label: "log10 feature size (texels: ripple wavelength, 4σ of a bump)",
                y_label: "log10 mean angular error (degrees)",
                log_x: true,
                log_y: true,
            },
            &series_by(|f| f.size, |f| f.lat_deg < 60.0),
        )?;
        let mut aniso = Vec::new();
        for stencil in [Stencil::WideK, Stencil::DEFAULT] {
            for (axis, east) in [("east-west", true), ("north-south", false)] {
                // Not the pole bump: its east-west slopes are zero by symmetry, and so is every
                // stencil's east-west error there (to 1e-12°, off any log scale).
                let mut lats: Vec<f64> = fields.iter().map(|f| f.lat_deg).filter(|&l| l < 90.0).collect();
                lats.sort_by(f64::total_cmp);
                lats.dedup();
                let points = lats
                    .iter()
                    .map(|&lat| {
                        let sel: Vec<&Row> = rows
                            .iter()
                            .filter(|r| {
                                r.stencil == stencil && r.precision == Precision::Gray8 && r.field.lat_deg == lat
                            })
                            .collect();
                        let v = sel
                            .iter()
                            .map(|r| if east { r.errors.east.mean } else { r.errors.north.mean })
                            .sum::<f64>()
                            / sel.len().max(1) as f64;
                        (lat, v)
                    })
                    .collect();
                aniso.push(Series { label: format!("{} {axis}", stencil.name()), points, line: true });
            }
        }
        write_png(
            &dir.join("stencils_anisotropy.png"),
            &PlotSpec {
                title: "East-west against north-south tilt error (8-bit heights, all sizes)",
                x_label: "latitude (degrees)",
                y_label: "log10 mean tilt error (degrees)",
                log_x: false,
                log_y: true,
            },
            &aniso,
        )?;

        // The picture: per-texel error around a bump at 30° N, old rule and default side by side.
        let bump = TestField { kind: FieldKind::Bump, lat_deg: 30.0, size: 10.0 };
        let heights = bump.height_map(w, h, Precision::F32)?;
        save_png(&dir.join("stencils_bump.png"), &error_picture(&bump, &heights)?)?;
        Ok(())
    })
}

/// The angular error of every texel within 20 texels of the bump's centre, for the old rule
/// and the default, each texel drawn as an 8×8 block on one colour scale.
fn error_picture(bump: &TestField, heights: &HeightMap) -> parvo::Result<image::RgbaImage> {
    let (w, h) = (heights.width, heights.height);
    let half = 20u32;
    let row0 = ((90.0 - bump.lat_deg) / 180.0 * f64::from(h)) as u32 - half;
    let col0 = ((0.37f64.to_degrees() + 180.0) / 360.0 * f64::from(w)) as u32 - half;
    let maps: Vec<Vec<f64>> = [Stencil::WideK, Stencil::DEFAULT]
        .into_iter()
        .map(|stencil| {
            let mut out = Vec::new();
            for row in row0..row0 + 2 * half {
                let rs = stencil.row(w, h, row, normal_map::EARTH_RADIUS_M);
                for col in col0..col0 + 2 * half {
                    let (lat, lon) = texel_lat_lon(w, h, col, row);
                    let (ge, gn) = bump.slope(lat, lon);
                    let (se, sn) = rs.slopes(heights, col, row);
                    let a = glam::DVec3::new(-ge, -gn, 1.0).normalize();
                    let b = glam::DVec3::new(-se, -sn, 1.0).normalize();
                    out.push(a.angle_between(b).to_degrees());
                }
            }
            out
        })
        .collect();
    let scale = maps[0].iter().copied().fold(1e-9, f64::max);
    eprintln!("stencils_bump.png: white = {scale:.2}° (the old rule's largest error on the bump)");
    let side = 2 * half * 8;
    let mut img = image::RgbaImage::from_pixel(2 * side + 8, side, image::Rgba([255, 255, 255, 255]));
    for (m, map) in maps.iter().enumerate() {
        for (i, &e) in map.iter().enumerate() {
            let (x, y) = ((i as u32 % (2 * half)) * 8, (i as u32 / (2 * half)) * 8);
            let c = heat((e / scale).clamp(0.0, 1.0));
            for dy in 0..8 {
                for dx in 0..8 {
                    img.put_pixel(m as u32 * (side + 8) + x + dx, y + dy, c);
                }
            }
        }
    }
    Ok(img)
}

/// A black–red–yellow–white colour scale for t in [0, 1].
fn heat(t: f64) -> image::Rgba<u8> {
    let c = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    image::Rgba([c(3.0 * t), c(3.0 * t - 1.0), c(3.0 * t - 2.0), 255])
}
