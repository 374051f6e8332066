//! # A command: turn an equirectangular height map into a tangent-space normal map
//!
//! Slide part 2, "Normal mapping" [Normal mapping, Модуляция нормалей], the normal map itself.
//! No GPU: `parvo::shading::normal_map` does finite differences with the real spacing on the
//! sphere (the poles handled explicitly; `--stencil` picks the estimator from
//! `parvo::shading::stencil`), encodes (x, y, z) → ((x, y, z) + 1) / 2 (the slide's
//! inverse formula has −1 instead of +1: an erratum) and this command writes the PNG, so you
//! can look at it, and prints the mean blue channel.
//!
//! ```text
//! cargo run --release --example make_normal_map -- --exaggeration 30
//! ```
//!
//! **Try this.** `--exaggeration 0` gives the flat colour (128, 128, 255) everywhere; look at
//! the mean blue fall as you raise `--exaggeration`: normal maps are blue because most of a
//! surface is nearly flat, and they get less blue the more relief they hold.
//!
//! `--stencil wide_k` (the rule before issue 13) against the default `five_point`: the old
//! rule takes east-west slopes over twice the north-south distance near the equator, so
//! east-west relief comes out smoothed; `report_stencils` measures by how much.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use parvo::shading::normal_map::{self, HeightMap, NormalMap, Relief};
use parvo::shading::stencil::Stencil;

/// Command-line options.
#[derive(Parser, Debug)]
#[command(about = "Turn an equirectangular height map into a tangent-space normal map PNG")]
struct Options {
    /// Grey height map, equirectangular (north at the top, longitude −180° on the left).
    #[arg(long, default_value = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/earth/earth-topology.png"))]
    input: PathBuf,
    /// Folder to write the normal map into (as `<input name>_normal_map.png`, with
    /// `_<stencil>` before `.png` for a stencil other than the default).
    #[arg(long, default_value = "out", value_name = "DIR")]
    out: PathBuf,
    /// Metres per grey level (default: the Earth map, 248 = Everest's 8848 m).
    #[arg(long, default_value_t = normal_map::EARTH_TOPOLOGY_METRES_PER_LEVEL)]
    metres_per_level: f64,
    /// Radius of the sphere in metres (default: the Earth's).
    #[arg(long, default_value_t = normal_map::EARTH_RADIUS_M)]
    radius: f64,
    /// Vertical exaggeration (1 = true slopes).
    #[arg(long, default_value_t = normal_map::DEFAULT_EXAGGERATION)]
    exaggeration: f64,
    /// How the slopes are estimated (see `parvo::shading::stencil`).
    #[arg(long, value_enum, default_value_t = Stencil::DEFAULT)]
    stencil: Stencil,
}

fn main() -> ExitCode {
    parvo::lesson::main(|| {
        let opts = Options::parse();
        let grey = parvo::texture::load_luma8(&opts.input)?;
        let heights = HeightMap::from_gray8(&grey, opts.metres_per_level)?;
        let relief = Relief { radius: opts.radius, exaggeration: opts.exaggeration };
        let map = NormalMap::from_height_map_with(&heights, &relief, opts.stencil)?;
        let stem = opts.input.file_stem().map_or("height".into(), |s| s.to_string_lossy());
        // The default stencil's file keeps its plain name; another stencil's says which it is.
        let suffix = if opts.stencil == Stencil::DEFAULT { String::new() } else { format!("_{}", opts.stencil.name()) };
        parvo::lesson::save_png(&opts.out.join(format!("{stem}_normal_map{suffix}.png")), &map.to_rgba8())?;
        let steepest = map.normals.iter().map(|n| n.z.clamp(-1.0, 1.0).acos().to_degrees()).fold(0.0f32, f32::max);
        println!(
            "{}x{} texels, exaggeration {}, stencil {}: mean blue {:.4} (1 = every texel flat, code 255), steepest tilt {steepest:.1}°",
            map.width,
            map.height,
            opts.exaggeration,
            opts.stencil.name(),
            map.mean_blue()
        );
        Ok(())
    })
}
