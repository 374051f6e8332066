//! # Report: normal mapping, speed against error (`make report`)
//!
//! Slide part 2, "Normal mapping" [Normal mapping, Модуляция нормалей] and Task #6.
//! Writes to `out/report/` (copied by hand into `docs/normal_mapping/` for the docs):
//!
//! * `tangent_frames.csv`: for each tangent frame, the GPU time of one frame (median of 20
//!   after 5 warm-up frames) and the angular error of the world-space normal against the
//!   truth (the normal map applied in the exact east/north frame of the exact sphere,
//!   computed on the CPU in f64), in a view centred on the slide's singular direction
//!   (1,1,1)/√3, and the number of NaN pixels. `tangent_frames_vs_mesh.csv`: the same
//!   against the truth as the flat triangles sample it, i.e. each frame's own error.
//! * `tangent_frames_tessellation.csv` and `.png`: the analytic frame's error against the
//!   triangle count.
//! * `lighting.csv` and `.png`: per-vertex against per-pixel diffuse lighting at increasing
//!   sphere tessellation: triangles, GPU time, and the error against the analytic per-pixel
//!   answer max(0, n·l) on the exact sphere.
//!
//! The plots are log-log, with titles, axis labels and legends (`parvo::measure::plot`).
//!
//! Validation is off here so the timings measure the driver, not the layer; the tests run
//! the same code with validation on.

use std::fmt::Write as _;
use std::process::ExitCode;

use parvo::geometry::sphere::{SphereMesh, VertexLayout};
use parvo::lesson::{write_text, ReportArgs};
use parvo::measure::normal_truth;
use parvo::measure::plot::{write_png, PlotSpec, Series};
use parvo::measure::stats::median;
use parvo::scenes::earth::{load_textures, render_diffuse, render_normals, EarthView};
use parvo::shading::tangent_frames::TangentFrame;
use parvo::vk;

/// Frames thrown away before timing (the first pays for shader compilation in the driver).
const WARM_UP: usize = 5;
/// Frames timed; the median is reported (robust against a scheduler hiccup on a CPU driver).
const TIMED: usize = 20;

fn timed(times: &[f64]) -> f64 {
    median(&times[WARM_UP..])
}

/// The view of the accuracy measurements: 512×512, centred on (1,1,1)/√3, which in the
/// Earth's local axes is latitude asin(1/√3) = 35.26° N, longitude 45° E (Iraq and Iran).
fn accuracy_view() -> EarthView {
    let mut opts = EarthView::DEFAULT;
    opts.width = 512;
    opts.height = 512;
    opts.view_lat = (1.0f64 / 3f64.sqrt()).asin().to_degrees();
    opts.view_lon = 45.0;
    opts
}

/// Speed against error for normal mapping.
#[derive(clap::Parser, Debug)]
#[command(about = "Report: tangent frames against the analytic truth, per-vertex against per-pixel lighting")]
struct Args {
    #[command(flatten)]
    common: ReportArgs,
}

fn main() -> ExitCode {
    let args = <Args as clap::Parser>::parse();
    parvo::lesson::main(|| {
        let device = args.common.open_device()?;
        let dir = args.common.out.as_path();

        // ---- Tangent frames: speed and accuracy --------------------------------------------
        let opts = accuracy_view();
        let textures = load_textures(&device, &opts)?;
        let truth = normal_truth::reference_normals(&opts.view(), &textures.normal_map_rgba);
        let on_mesh =
            normal_truth::reference_normals_on_mesh(&opts.view(), opts.earth_segments()?, &textures.normal_map_rgba)?;
        let mut csv = String::from("variant,gpu_ms,mean_deg,p95_deg,max_deg,nan_pixels\n");
        // The same, against the truth as this mesh samples it: the frame's own error. Its
        // first row is the mesh's share, common to all frames.
        let m = normal_truth::compare_references(&on_mesh, &truth);
        let mut frame_only = String::from("variant,mean_deg,p95_deg,max_deg,nan_pixels\n");
        let _ = writeln!(frame_only, "mesh_sampling,{:.3},{:.3},{:.3},0", m.mean_deg, m.p95_deg, m.max_deg);
        println!("{:<12} {:>8} {:>9} {:>8} {:>8} {:>5}", "variant", "gpu_ms", "mean_deg", "p95_deg", "max_deg", "nan");
        for frame in TangentFrame::ALL {
            let (normals, times) = render_normals(&device, &opts, &textures, frame, WARM_UP + TIMED)?;
            let s = normal_truth::compare_normals(&normals, &truth);
            let f = normal_truth::compare_normals(&normals, &on_mesh);
            let _ = writeln!(
                frame_only,
                "{},{:.3},{:.3},{:.3},{}",
                frame.name(),
                f.mean_deg,
                f.p95_deg,
                f.max_deg,
                f.nan_pixels
            );
            let ms = timed(&times);
            let _ = writeln!(
                csv,
                "{},{ms:.3},{:.3},{:.3},{:.3},{}",
                frame.name(),
                s.mean_deg,
                s.p95_deg,
                s.max_deg,
                s.nan_pixels
            );
            println!(
                "{:<12} {ms:>8.3} {:>9.3} {:>8.3} {:>8.3} {:>5}",
                frame.name(),
                s.mean_deg,
                s.p95_deg,
                s.max_deg,
                s.nan_pixels
            );
        }
        write_text(&dir.join("tangent_frames.csv"), &csv)?;
        write_text(&dir.join("tangent_frames_vs_mesh.csv"), &frame_only)?;
        print!("{frame_only}");

        // The mesh's share falls with the square of the segment count (the flat triangles'
        // distance from the sphere), the frame's does not: the analytic frame at finer meshes.
        let mut conv = String::from("segments,triangles,mean_deg,p95_deg,max_deg\n");
        let (mut conv_mean, mut conv_p95) = (Vec::new(), Vec::new());
        for segments in [opts.earth_segments()?, 128, 256, 512] {
            let mut o = opts.clone();
            o.segments = Some(segments);
            let (normals, _) = render_normals(&device, &o, &textures, TangentFrame::Analytic, 1)?;
            let s = normal_truth::compare_normals(&normals, &truth);
            let triangles = SphereMesh::new(segments, VertexLayout::POSITION_NORMAL)?.triangle_count();
            let _ = writeln!(conv, "{segments},{triangles},{:.3},{:.3},{:.3}", s.mean_deg, s.p95_deg, s.max_deg);
            conv_mean.push((f64::from(triangles), s.mean_deg));
            conv_p95.push((f64::from(triangles), s.p95_deg));
        }
        write_text(&dir.join("tangent_frames_tessellation.csv"), &conv)?;
        write_png(
            &dir.join("tangent_frames_tessellation.png"),
            &PlotSpec {
                title: "Analytic tangent frame against the truth: the mesh's share shrinks",
                x_label: "log10 triangles of the sphere",
                y_label: "log10 angular error (degrees)",
                log_x: true,
                log_y: true,
            },
            &[
                Series { label: "mean".into(), points: conv_mean, line: true },
                Series { label: "95th percentile".into(), points: conv_p95, line: true },
            ],
        )?;
        print!("{conv}");
        drop(textures);

        // ---- Lighting: per vertex against per pixel ------------------------------------------
        let mut opts = EarthView::DEFAULT;
        opts.width = 512;
        opts.height = 512;
        let truth = normal_truth::reference_diffuse(&opts.view(), opts.light());
        let mut csv = String::from(
            "segments,triangles,per_vertex_gpu_ms,per_vertex_mean_err,per_vertex_max_err,per_pixel_gpu_ms,per_pixel_mean_err,per_pixel_max_err\n",
        );
        // Albedo 1, no ambient, a float target: the pixel value is the diffuse term itself.
        let measure = (1.0, 0.0, vk::Format::R32G32B32A32_SFLOAT);
        let (mut vertex_err, mut pixel_err) = (Vec::new(), Vec::new());
        for segments in [8u32, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256] {
            let triangles = SphereMesh::new(segments, VertexLayout::POSITION_NORMAL)?.triangle_count();
            let mut row = format!("{segments},{triangles}");
            for per_vertex in [true, false] {
                let (target, times) = render_diffuse(&device, &opts, segments, per_vertex, measure, WARM_UP + TIMED)?;
                let (mean, max) = normal_truth::compare_diffuse(&target.read_f32()?, &truth);
                let _ = write!(row, ",{:.3},{mean:.5},{max:.5}", timed(&times));
                let errors = if per_vertex { &mut vertex_err } else { &mut pixel_err };
                errors.push((f64::from(triangles), mean));
            }
            println!("{row}");
            csv.push_str(&row);
            csv.push('\n');
        }
        write_text(&dir.join("lighting.csv"), &csv)?;
        write_png(
            &dir.join("lighting.png"),
            &PlotSpec {
                title: "Diffuse lighting per vertex and per pixel against the exact sphere",
                x_label: "log10 triangles of the sphere",
                y_label: "log10 mean |error| (1 = full brightness)",
                log_x: true,
                log_y: true,
            },
            &[
                Series { label: "per vertex (Gouraud)".into(), points: vertex_err, line: true },
                Series { label: "per pixel (interpolated normal)".into(), points: pixel_err, line: true },
            ],
        )?;
        Ok(())
    })
}
