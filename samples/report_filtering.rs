//! # Report: filtering speed against error, and mip generation
//!
//! **Slides:** Part 1, topics 7 to 10 ("Масштабирование", "MIP-текстурирование",
//! "Фильтрация"), measured.
//!
//! Renders the tilted-plane scene of lessons 06 and 07 with every filtering configuration the
//! course names (nearest and linear without mipmaps, the four mip modes, trilinear, hardware
//! anisotropy, the shader's N-sample anisotropy ×2 to ×16, and a RIP map sampled in the shader),
//! and measures for each:
//! - **GPU time**: timestamp queries around the draw, the median of 41 frames after 3
//!   warm-up frames (the first frame also pays lavapipe's shader compilation);
//! - **error** against the supersampled ground truth (`plane_scene::ground_truth`: up to
//!   32×32 samples of level 0 over each pixel's exact footprint), as mean FLIP (perceptual,
//!   0 = identical) and PSNR (dB, higher is better).
//!
//! Then it times the two mip generators (lesson 06's GPU blit loop and the engine's exact
//! area filter, plus the classic mistake of averaging sRGB codes) and measures every level
//! against an f64 area-filter reference computed directly from level 0.
//!
//! ## Output (in `out/report/`)
//! - `filtering.csv` (`config,gpu_ms,flip_mean,psnr_db`), `filtering.md` (the same as a
//!   Markdown table), `filtering.png` (error against GPU time, one colour per family),
//!   `ground_truth.png` and one `plane_<config>.png` per configuration.
//! - `mipgen.csv` (`image,method,where,ms,level,width,height,rmse_codes,max_err_codes`),
//!   `mipgen.md`, `mipgen.png` (RMSE per level in sRGB codes, one line per method).
//! - `filter_range.csv`, `filter_range.md`, `filter_range.png`: where bilinear serves (the
//!   slide: 0.5 to 2 texels per pixel). A 256×256 crop of the Blue Marble and white noise,
//!   shown at 0.25 to 16 texels per pixel, nearest, bilinear (level 0) and trilinear, each
//!   by FLIP against the area-average truth (`parvo::measure::filter_range`).
//! - `anisotropy_cost.md`: texels read per pixel by each filter and the memory traffic that
//!   is at 1920×1080 and 60 Hz without a texture cache (the slide's "tens of GB/s").
//!
//! ## Try this
//! - `--width 1280 --height 720` for a larger plane (slower).
//! - `--frames 50` for steadier medians on a busy machine.

use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use clap::Parser;
use parvo::lesson::{self, save_png, write_text, ReportArgs};
use parvo::measure::metrics::{flip_mean, psnr_db};
use parvo::measure::plot::{self, PlotSpec, Series};
use parvo::measure::stats::median;
use parvo::scenes::plane::{ground_truth, plane_texture, PlaneCamera, PlaneScene, Shading};
use parvo::texture::mip_chain::{self, area_reference, FilterMode, MipChain};
use parvo::texture::rip_map::RipMap;
use parvo::texture::{self, blit_chain};
use parvo::{vk, Device, GpuTimer, Result, Sampler, SamplerDesc};

/// Speed against error of every filtering configuration, and of mip generation.
#[derive(Parser, Debug)]
#[command(about = "Report: filtering speed against error, and mip generation")]
struct Args {
    #[command(flatten)]
    common: ReportArgs,
    /// Image width in pixels.
    #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(64..=4096))]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 480, value_parser = clap::value_parser!(u32).range(64..=4096))]
    height: u32,
    /// Timed frames per configuration (the median is reported; at least 20).
    #[arg(long, default_value_t = 41, value_parser = clap::value_parser!(u32).range(20..=1000))]
    frames: u32,
}

/// Untimed frames before timing: the first pays shader compilation, the next settle caches.
const WARMUP: u32 = 3;

/// The plot's series, one per family of configurations.
const FAMILIES: [&str; 6] = [
    "no mipmaps",
    "mip modes 1-3",
    "trilinear",
    "hardware anisotropy x2-x16",
    "shader anisotropy x2-x16",
    "RIP map (quadrilinear, 4x memory)",
];

/// One configuration of the scene.
struct Config {
    name: &'static str,
    sampler: SamplerDesc,
    shading: Shading,
    /// Plot series (the family: no mips, mip modes, trilinear, hardware, shader anisotropy).
    family: &'static str,
}

fn configs() -> Vec<Config> {
    let tri = SamplerDesc::LINEAR_MIPMAP_LINEAR;
    let c = |name, sampler, shading, family| Config { name, sampler, shading, family };
    let [no_mips, mip_modes, trilinear, hardware, shader, rip] = FAMILIES;
    vec![
        c("nearest_no_mips", SamplerDesc::NEAREST, Shading::Hardware, no_mips),
        c("linear_no_mips", SamplerDesc::LINEAR, Shading::Hardware, no_mips),
        c("nearest_mipmap_nearest", SamplerDesc::NEAREST_MIPMAP_NEAREST, Shading::Hardware, mip_modes),
        c("linear_mipmap_nearest", SamplerDesc::LINEAR_MIPMAP_NEAREST, Shading::Hardware, mip_modes),
        c("nearest_mipmap_linear", SamplerDesc::NEAREST_MIPMAP_LINEAR, Shading::Hardware, mip_modes),
        c("trilinear (linear_mipmap_linear)", tri, Shading::Hardware, trilinear),
        c("hw_aniso_x2", SamplerDesc { anisotropy: Some(2.0), ..tri }, Shading::Hardware, hardware),
        c("hw_aniso_x4", SamplerDesc { anisotropy: Some(4.0), ..tri }, Shading::Hardware, hardware),
        c("hw_aniso_x8", SamplerDesc { anisotropy: Some(8.0), ..tri }, Shading::Hardware, hardware),
        c("hw_aniso_x16", SamplerDesc { anisotropy: Some(16.0), ..tri }, Shading::Hardware, hardware),
        c("shader_aniso_x2", tri, Shading::ShaderAnisotropic(2), shader),
        c("shader_aniso_x4", tri, Shading::ShaderAnisotropic(4), shader),
        c("shader_aniso_x8", tri, Shading::ShaderAnisotropic(8), shader),
        c("shader_aniso_x16", tri, Shading::ShaderAnisotropic(16), shader),
        // The scene for this one samples the RIP-map atlas; its sampler is not used.
        c("rip_map", SamplerDesc::NEAREST, Shading::RipMap, rip),
    ]
}

/// One measured row.
struct Row {
    name: String,
    gpu_ms: f64,
    flip: f32,
    psnr: f64,
    family: &'static str,
}

fn filtering(device: &Arc<Device>, args: &Args, dir: &Path) -> Result<Vec<Row>> {
    let size = (args.width, args.height);
    let tex = plane_texture(256);
    let chain = MipChain::build(tex.as_raw(), [256, 256, 1], FilterMode::Srgb)?;
    let image =
        texture::upload_levels(device, "plane texture", &chain.to_bytes(), (256, 256), vk::Format::R8G8B8A8_SRGB)?;
    let scene = PlaneScene::new(device, &image, size, PlaneCamera::CLASSIC)?;
    // The same plane with the RIP map of the same texture (every level from level 0 by the
    // exact area filter in linear light), for the `rip_map` configuration.
    let rip = RipMap::build(&tex)?;
    let atlas = texture::upload_rgba8(device, "plane RIP atlas", &rip.atlas, vk::Format::R8G8B8A8_SRGB)?;
    let rip_scene = PlaneScene::new(device, &atlas, size, PlaneCamera::CLASSIC)?;
    let scene_for = |shading: Shading| if shading == Shading::RipMap { &rip_scene } else { &scene };
    eprintln!("computing the supersampled ground truth at {}x{} (a few seconds)...", size.0, size.1);
    let t0 = Instant::now();
    let truth = ground_truth(&PlaneCamera::CLASSIC, &tex, size);
    eprintln!("  done in {:.1} s", t0.elapsed().as_secs_f64());
    save_png(&dir.join("ground_truth.png"), &truth)?;
    let all = configs();
    let samplers: Vec<Arc<Sampler>> = all
        .iter()
        .map(|c| Sampler::new(device, c.name, c.sampler.with_address(vk::SamplerAddressMode::REPEAT)))
        .collect::<Result<_>>()?;
    let sets =
        samplers.iter().zip(&all).map(|(s, c)| scene_for(c.shading).descriptor_set(s)).collect::<Result<Vec<_>>>()?;
    // Round-robin: every round draws every configuration once, so a change in the machine's
    // load (this is a shared CPU for lavapipe) affects all configurations alike.
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); all.len()];
    for round in 0..WARMUP + args.frames {
        for (k, c) in all.iter().enumerate() {
            let ms = scene_for(c.shading).frame(&sets[k], c.shading)?;
            if round >= WARMUP {
                times[k].push(ms);
            }
        }
        // Progress on stderr (a carriage return rewrites the line), so stdout stays the table.
        eprint!("\rtiming: round {}/{}", round + 1, WARMUP + args.frames);
    }
    eprintln!();
    let mut rows = Vec::new();
    for (i, c) in all.iter().enumerate() {
        scene_for(c.shading).frame(&sets[i], c.shading)?;
        let img = scene_for(c.shading).target.read_rgba8()?;
        let row = Row {
            name: c.name.into(),
            gpu_ms: median(&times[i]),
            flip: flip_mean(&truth, &img),
            psnr: psnr_db(&truth, &img),
            family: c.family,
        };
        println!(
            "[{:>2}/{}] {:<34} {:>8.3} GPU ms  FLIP {:.4}  PSNR {:.2} dB",
            i + 1,
            all.len(),
            row.name,
            row.gpu_ms,
            row.flip,
            row.psnr
        );
        let file = c.name.split(' ').next().unwrap_or(c.name);
        save_png(&dir.join(format!("plane_{file}.png")), &img)?;
        rows.push(row);
    }
    let mut csv = String::from("config,gpu_ms,flip_mean,psnr_db\n");
    let mut md = format!(
        "Tilted plane, {}x{} pixels, 256x256 sRGB texture with exact mips, on {}; GPU ms = median of {} frames, measured round-robin.\n\n\
         | configuration | GPU ms | FLIP mean (lower is better) | PSNR dB (higher is better) |\n|---|---:|---:|---:|\n",
        size.0,
        size.1,
        device.name(),
        args.frames
    );
    for r in &rows {
        csv +=
            &format!("{},{:.4},{:.5},{:.3}\n", r.name.split(' ').next().unwrap_or(&r.name), r.gpu_ms, r.flip, r.psnr);
        md += &format!("| {} | {:.2} | {:.4} | {:.2} |\n", r.name, r.gpu_ms, r.flip, r.psnr);
    }
    let mips = mip_chain::memory(256, 256, 1, 4);
    md += &format!(
        "\nMemory of the 256x256 RGBA8 texture: {} B alone, {} B with its mip chain (x{:.2}), {} B as a RIP map (x{:.2}).\n",
        mips.base_bytes,
        mips.chain_bytes,
        mips.ratio(),
        rip.bytes(),
        rip.bytes() as f64 / mips.base_bytes as f64
    );
    write_text(&dir.join("filtering.csv"), &csv)?;
    write_text(&dir.join("filtering.md"), &md)?;
    // One series per family, except the three mip modes, which get one each so that their
    // points can be told apart (they lie close together).
    let mut series: Vec<Series> = rows
        .iter()
        .filter(|r| r.family == FAMILIES[1])
        .map(|r| Series { label: r.name.clone(), points: vec![(r.gpu_ms, f64::from(r.flip))], line: false })
        .collect();
    series.extend(
        FAMILIES
            .iter()
            .map(|&f| Series {
                label: f.into(),
                points: rows.iter().filter(|r| r.family == f).map(|r| (r.gpu_ms, f64::from(r.flip))).collect(),
                line: f.starts_with("shader"),
            })
            .filter(|s| !s.points.is_empty() && s.label != FAMILIES[1]),
    );
    let spec = PlotSpec {
        title: "Tilted plane: error against GPU time (lavapipe)",
        x_label: "GPU ms per frame (median)",
        y_label: "mean FLIP against the supersampled truth",
        log_x: false,
        log_y: false,
    };
    plot::write_png(&dir.join("filtering.png"), &spec, &series)?;
    Ok(rows)
}

/// The test image for mip generation: the plane texture cropped to an odd 255×127, with a
/// one-texel bright column, so the blit chain meets odd sizes at every level.
fn mip_test_image() -> image::RgbaImage {
    let tex = plane_texture(256);
    let mut img = image::imageops::crop_imm(&tex, 0, 0, 255, 127).to_image();
    for y in 0..127 {
        img.put_pixel(100, y, image::Rgba([255, 255, 255, 255]));
    }
    img
}

/// Errors of each level (8-bit sRGB codes) against the f64 area reference, in sRGB codes.
fn level_errors(levels: &[Vec<u8>], level0: &[u8], extent: [u32; 3]) -> Vec<(f64, f64)> {
    levels
        .iter()
        .enumerate()
        .map(|(l, bytes)| {
            let reference = area_reference(level0, extent, FilterMode::Srgb, l as u32);
            let (mut sum, mut max, mut n) = (0.0f64, 0.0f64, 0u64);
            for (t, r) in bytes.chunks_exact(4).zip(&reference) {
                for c in 0..3 {
                    // The reference's exact sRGB code, unrounded.
                    let want = srgb_code(r[c]);
                    let d = f64::from(t[c]) - want;
                    sum += d * d;
                    max = max.max(d.abs());
                    n += 1;
                }
            }
            ((sum / n.max(1) as f64).sqrt(), max)
        })
        .collect()
}

/// Linear light to an unrounded sRGB code 0..=255.
fn srgb_code(l: f64) -> f64 {
    let l = l.clamp(0.0, 1.0);
    255.0 * if l <= 0.0031308 { l * 12.92 } else { 1.055 * l.powf(1.0 / 2.4) - 0.055 }
}

/// Times and measures the three generators on `img`, appending to the CSV, Markdown and plot.
fn mipgen(
    device: &Arc<Device>,
    args: &Args,
    img: &image::RgbaImage,
    csv: &mut String,
    md: &mut String,
    series: &mut Vec<Series>,
) -> Result<()> {
    let (w, h) = img.dimensions();
    let extent = [w, h, 1];
    let format = vk::Format::R8G8B8A8_SRGB;
    eprintln!("mip generation on a {w}x{h} sRGB image ({} levels)...", mip_chain::level_count(w, h, 1));
    // GPU blit chain (the loop lesson 06 teaches), timed with timestamps around the loop alone.
    let image = blit_chain::upload_with_blits(device, "mipgen blit", img.as_raw(), (w, h), format)?;
    let timer = GpuTimer::new(device, "blit chain timer")?;
    let mut times = Vec::new();
    for frame in 0..WARMUP + args.frames {
        device.submit_once("timed blit chain", |cmd| {
            // Every level back to TRANSFER_DST (contents kept: the old layout is not
            // UNDEFINED), after the previous run's shader-read transitions (the stages the
            // blit loop hands the levels to), so the loop runs again exactly as the first time.
            // Nothing writes a level in SHADER_READ_ONLY_OPTIMAL: no access to make available.
            image.barrier(
                cmd,
                image.full_range(),
                (vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, vk::ImageLayout::TRANSFER_DST_OPTIMAL),
                (
                    vk::PipelineStageFlags2::FRAGMENT_SHADER | vk::PipelineStageFlags2::COMPUTE_SHADER,
                    vk::AccessFlags2::NONE,
                ),
                (vk::PipelineStageFlags2::COPY | vk::PipelineStageFlags2::BLIT, vk::AccessFlags2::TRANSFER_WRITE),
            );
            timer.start(cmd);
            blit_chain::record_blit_chain(device, cmd, &image);
            timer.stop(cmd);
            Ok(())
        })?;
        if frame >= WARMUP {
            times.push(timer.millis()?);
        }
    }
    let blit_ms = median(&times);
    let blit_levels: Vec<Vec<u8>> = (0..image.desc.mip_levels)
        .map(|l| mip_chain::read_level(device, &image, l, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL))
        .collect::<Result<_>>()?;
    // CPU exact filter and the gamma-space mistake, timed on the wall clock (median).
    let cpu = |mode: FilterMode| -> Result<(f64, Vec<Vec<u8>>)> {
        let mut times = Vec::new();
        let mut levels = Vec::new();
        for _ in 0..5 {
            let t0 = Instant::now();
            levels = MipChain::build(img.as_raw(), extent, mode)?.to_bytes();
            times.push(t0.elapsed().as_secs_f64() * 1e3);
        }
        Ok((median(&times), levels))
    };
    let (exact_ms, exact_levels) = cpu(FilterMode::Srgb)?;
    let (naive_ms, naive_levels) = cpu(FilterMode::Unorm)?;
    let methods = [
        ("gpu_blit_chain", "gpu", blit_ms, &blit_levels),
        ("cpu_exact_area_linear_light", "cpu", exact_ms, &exact_levels),
        ("cpu_box_on_srgb_codes (mistake)", "cpu", naive_ms, &naive_levels),
    ];
    *md += &format!(
        "{w}x{h} sRGB image (the plane texture cropped; the odd one has a one-texel white column); \
         error of each level in 8-bit sRGB codes against the f64 area reference computed directly from level 0.\n\n\
         | method | ms | {} |\n|---|---:|{}\n",
        (0..blit_levels.len()).map(|l| format!("level {l} RMSE / max")).collect::<Vec<_>>().join(" | "),
        "---:|".repeat(blit_levels.len())
    );
    for (name, place, ms, levels) in &methods {
        let errs = level_errors(levels, img.as_raw(), extent);
        *md += &format!("| {name} ({place}) | {ms:.3} |");
        for (l, (rmse, max)) in errs.iter().enumerate() {
            let e = mip_chain::level_extent(w, h, 1, l as u32);
            *csv += &format!(
                "{w}x{h},{},{place},{ms:.4},{l},{},{},{rmse:.4},{max:.4}\n",
                name.split(' ').next().unwrap_or(name),
                e[0],
                e[1]
            );
            *md += &format!(" {rmse:.2} / {max:.1} |");
        }
        *md += "\n";
        series.push(Series {
            label: format!("{name}, {w}x{h}"),
            points: errs.iter().enumerate().map(|(l, e)| (l as f64, e.0)).collect(),
            line: true,
        });
        println!(
            "  {name:<34} {ms:>8.3} ms ({place}); RMSE per level: {}",
            errs.iter().map(|e| format!("{:.2}", e.0)).collect::<Vec<_>>().join(" ")
        );
    }
    // The one number the bright column is about: the 1×1 level.
    let last = blit_levels.len() - 1;
    let true_mean = area_reference(img.as_raw(), extent, FilterMode::Srgb, last as u32)[0];
    *md += &format!(
        "\n1x1 level, red channel: reference {:.1}, exact filter {}, blit chain {}, box on sRGB codes {}.\n",
        srgb_code(true_mean[0]),
        exact_levels[last][0],
        blit_levels[last][0],
        naive_levels[last][0]
    );
    Ok(())
}

/// Where bilinear serves: error of nearest, bilinear and trilinear against texels per pixel.
fn filter_range(device: &Arc<Device>, dir: &Path) -> Result<()> {
    let earth = texture::load_rgba8(&lesson::asset("earth/earth-blue-marble.jpg"))?;
    let photo = image::imageops::crop_imm(&earth, 2800, 560, 256, 256).to_image();
    let noise = lesson::noise_texture(256, 256, 7);
    let scales = [0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0];
    let mut csv =
        String::from("texture,texels_per_pixel,nearest_flip,bilinear_flip,trilinear_flip,bilinear_over_trilinear\n");
    let mut md = String::from(
        "| texture | texels per pixel | nearest | bilinear (level 0) | trilinear | bilinear / trilinear |\n| --- | --- | --- | --- | --- | --- |\n",
    );
    let mut series = Vec::new();
    for (name, tex) in [("photo", &photo), ("noise", &noise)] {
        eprintln!("filter range: {name} at {} scales...", scales.len());
        let (image, _) = texture::upload_with_mips(
            device,
            name,
            tex,
            vk::Format::R8G8B8A8_UNORM,
            FilterMode::Unorm,
            vk::ImageUsageFlags::empty(),
        )?;
        let rows = parvo::measure::filter_range::measure(device, tex, &image, (128, 128), &scales)?;
        for r in &rows {
            let ratio = f64::from(r.bilinear / r.trilinear);
            csv += &format!(
                "{name},{},{:.5},{:.5},{:.5},{ratio:.3}\n",
                r.texels_per_pixel, r.nearest, r.bilinear, r.trilinear
            );
            md += &format!(
                "| {name} | {} | {:.4} | {:.4} | {:.4} | {ratio:.2} |\n",
                r.texels_per_pixel, r.nearest, r.bilinear, r.trilinear
            );
        }
        let line = |label: &str, f: &dyn Fn(&parvo::measure::filter_range::RangeRow) -> f32| Series {
            label: format!("{label}, {name}"),
            points: rows.iter().map(|r| (r.texels_per_pixel, f64::from(f(r)))).collect(),
            line: true,
        };
        series.push(line("nearest", &|r| r.nearest));
        series.push(line("bilinear", &|r| r.bilinear));
        series.push(line("trilinear", &|r| r.trilinear));
    }
    print!("{md}");
    write_text(&dir.join("filter_range.csv"), &csv)?;
    write_text(&dir.join("filter_range.md"), &md)?;
    let spec = PlotSpec {
        title: "Where bilinear serves: error against texels per pixel",
        x_label: "log10 texels per pixel (0.25 to 16)",
        y_label: "mean FLIP vs area-average truth",
        log_x: true,
        log_y: false,
    };
    plot::write_png(&dir.join("filter_range.png"), &spec, &series)?;

    use parvo::measure::filter_range::FilterCost;
    let mut md = String::from(
        "| filter | texels read per pixel | GB/s at 1920x1080, 60 Hz, RGBA8, no cache |\n| --- | --- | --- |\n",
    );
    for (name, cost) in [
        ("nearest", FilterCost::Nearest),
        ("bilinear", FilterCost::Bilinear),
        ("trilinear", FilterCost::Trilinear),
        ("anisotropic x2", FilterCost::Anisotropic(2)),
        ("anisotropic x4", FilterCost::Anisotropic(4)),
        ("anisotropic x8", FilterCost::Anisotropic(8)),
        ("anisotropic x16", FilterCost::Anisotropic(16)),
    ] {
        md += &format!("| {name} | {} | {:.1} |\n", cost.texels(), cost.uncached_gb_per_s((1920, 1080), 60, 4));
    }
    print!("{md}");
    write_text(&dir.join("anisotropy_cost.md"), &md)
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let dir = &args.common.out;
    filtering(&device, &args, dir)?;
    let mut csv = String::from("image,method,where,ms,level,width,height,rmse_codes,max_err_codes\n");
    let (mut md, mut series) = (String::new(), Vec::new());
    // An odd-sized image (where the blit chain's single bilinear tap loses texels) and a
    // power-of-two one (where that tap is exactly the 2×2 box).
    let pot = image::imageops::crop_imm(&plane_texture(256), 0, 0, 256, 128).to_image();
    for img in [mip_test_image(), pot] {
        mipgen(&device, &args, &img, &mut csv, &mut md, &mut series)?;
        md += "\n";
    }
    write_text(&dir.join("mipgen.csv"), &csv)?;
    write_text(&dir.join("mipgen.md"), &md)?;
    let spec = PlotSpec {
        title: "Mip generation: error of each level",
        x_label: "mip level",
        y_label: "RMSE in 8-bit sRGB codes vs the f64 area reference",
        log_x: false,
        log_y: false,
    };
    plot::write_png(&dir.join("mipgen.png"), &spec, &series)?;
    filter_range(&device, dir)?;
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args = Args::parse();
    lesson::main(|| run(args))
}
