//! # Lesson 06: minification and mipmaps
//!
//! **Slides:** Part 1, topics 8 and 9, "Mipmaps" [MIP-текстурирование] and minification with
//! mipmaps.
//!
//! When a surface is far away, one pixel covers many texels. Sampling one of them (or four,
//! bilinearly) picks texels almost at random: the picture shows noise and moiré, and it
//! flickers when the camera moves. A **mip chain** stores the texture again at ½, ¼, … of its
//! size down to 1×1 (each dimension halving and clamped at 1: the slide's 256×64 chain has 9
//! levels), about one third more memory. The sampler measures the pixel's footprint in
//! texels (the LOD, λ = log2 of the footprint) and reads the level that fits. Vulkan has two
//! fields for the four minification modes of the slide: `min_filter` (nearest or bilinear
//! inside a level) and `mipmap_mode` (the nearest level, or a blend of the two nearest).
//!
//! This lesson fills the chain the classic GPU way, **the blit loop written out below**
//! ([`record_blit_chain`]): each level is a linear-filtered `vkCmdBlitImage` of the previous
//! one, with the barriers that move each level from "written" to "read" in between. (The
//! exact alternative, an area-weighted box filter in linear light, is `MipChain::build` in
//! the engine: `--mipgen exact`.) It then draws the textured ground plane to the horizon
//! without mipmaps and with each of the four modes, and with *tinted* levels so you can see
//! where the sampler switches from one level to the next.
//!
//! ## Output
//! - `out/06_no_mipmaps.png`: nearest, no mip chain: the far half is noise (the slide's
//!   "random texels, lost detail, flicker").
//! - `out/06_nearest_mipmap_nearest.png`, `06_linear_mipmap_nearest.png`,
//!   `06_nearest_mipmap_linear.png`, `06_linear_mipmap_linear.png`: the four modes.
//! - `out/06_tinted_levels.png`: every level tinted (level 0 untinted, 1 red, 2 green, 3
//!   blue, …) and `linear-mipmap-nearest`: sharp bands where the level switches (the slide's
//!   "visible boundary between mip levels"). `06_tinted_trilinear.png`: the same with
//!   `linear-mipmap-linear`, where the bands blend smoothly.
//! - `out/06_flicker.png`: flicker in a still picture: how much each pixel changes when the
//!   camera moves forward by about one texel, without mipmaps (left: the far plane
//!   sparkles) and with trilinear (right: almost black).
//! - `out/06_chain_256x64.png`: the slide's non-square 256×64 chain, read back from the GPU
//!   level by level and laid side by side (256×64, 128×32, …, 2×1, 1×1).
//!
//! ## Erratum on the slide
//! The slide labels its second mode "nearest-mipmap-linear" and its third
//! "linear-mipmap-nearest". In OpenGL's naming (filter first, then mip selection) the second,
//! bilinear inside the nearest level, is `GL_LINEAR_MIPMAP_NEAREST`, and the third, nearest
//! texel in each of the two nearest levels then blended, is `GL_NEAREST_MIPMAP_LINEAR`. The
//! slide swapped them; the presets in `engine/vulkan/sampler.rs` give all three namings.
//!
//! ## Try this
//! - `--mode nearest-mipmap-nearest --lod-bias -2` and watch the noise come back near the
//!   horizon (a negative bias picks too detailed a level).
//! - `--lod-bias 1.5` for the opposite mistake: everything blurs.
//! - `--mipgen exact` and compare `06_linear_mipmap_linear.png` with the blit version: with a
//!   power-of-two texture they nearly agree; lesson tests show where they differ (odd sizes).

use std::process::ExitCode;
use std::sync::Arc;

use clap::Parser;
use parvo::lesson::{self, save_png, CommonArgs};
use parvo::scenes::plane::{plane_texture, PlaneCamera, PlaneScene, Shading};
use parvo::texture::mip_chain::{self, FilterMode, MipChain};
use parvo::{texture, vk, Device, Image, ImageDesc, Result, Sampler, SamplerDesc};

/// Lesson 06: minification, mip chains and the four mip modes.
#[derive(Parser, Debug)]
#[command(about = "Lesson 06: minification, mipmaps and the four mip modes")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Which plane images to draw: all, or one mode.
    #[arg(long, default_value = "all", value_parser = ["all", "none", "nearest-mipmap-nearest", "linear-mipmap-nearest", "nearest-mipmap-linear", "linear-mipmap-linear"])]
    mode: String,
    /// How the mip chain is made: GPU blits (this lesson's loop) or the exact CPU area filter.
    #[arg(long, default_value = "blit", value_parser = ["blit", "exact"])]
    mipgen: String,
    /// Added to every LOD (negative: sharper and noisier, positive: blurrier).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    lod_bias: f32,
    /// Image width in pixels.
    #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(16..=4096))]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 384, value_parser = clap::value_parser!(u32).range(16..=4096))]
    height: u32,
}

/// A sampler for the plane with every field written out. Only three fields choose the mode:
/// `min_filter` (nearest or bilinear *inside* a level), `mipmap_mode` (the nearest level, or
/// a blend of the two nearest) and `max_lod` (0 = level 0 only, i.e. no mipmapping).
pub const fn mode_sampler(min_filter: vk::Filter, mipmap_mode: vk::SamplerMipmapMode, max_lod: f32) -> SamplerDesc {
    SamplerDesc {
        // Near the camera the plane is magnified; use the same filter there, as the
        // engine's presets do, so each image shows one filter.
        mag_filter: min_filter,
        min_filter,
        mipmap_mode,
        // The texture tiles the plane.
        address: [vk::SamplerAddressMode::REPEAT; 3],
        border: vk::BorderColor::FLOAT_TRANSPARENT_BLACK,
        anisotropy: None,
        lod_bias: 0.0,
        min_lod: 0.0,
        max_lod,
    }
}

/// The four modes of the slide plus "no mipmaps", in slide order, with file names. The names
/// are OpenGL's (filter, then mip selection); the slide swaps modes 2 and 3 (see above).
pub const MODES: [(&str, SamplerDesc); 5] = {
    use vk::Filter as F;
    use vk::SamplerMipmapMode as M;
    [
        // max_lod 0: the sampler never leaves level 0, whatever the footprint.
        ("no_mipmaps", mode_sampler(F::NEAREST, M::NEAREST, 0.0)),
        // Slide mode 1, GL_NEAREST_MIPMAP_NEAREST.
        ("nearest_mipmap_nearest", mode_sampler(F::NEAREST, M::NEAREST, vk::LOD_CLAMP_NONE)),
        // Slide mode 2 (the slide: "nearest-mipmap-linear"), GL_LINEAR_MIPMAP_NEAREST.
        ("linear_mipmap_nearest", mode_sampler(F::LINEAR, M::NEAREST, vk::LOD_CLAMP_NONE)),
        // Slide mode 3 (the slide: "linear-mipmap-nearest"), GL_NEAREST_MIPMAP_LINEAR.
        ("nearest_mipmap_linear", mode_sampler(F::NEAREST, M::LINEAR, vk::LOD_CLAMP_NONE)),
        // Slide mode 4, GL_LINEAR_MIPMAP_LINEAR: trilinear.
        ("linear_mipmap_linear", mode_sampler(F::LINEAR, M::LINEAR, vk::LOD_CLAMP_NONE)),
    ]
};

/// Records the classic mip-generation loop: level `i` is a linearly filtered blit of level
/// `i − 1`, for every level of `image`. On entry every level is in `TRANSFER_DST_OPTIMAL`
/// with level 0 written (by a copy); on exit every level is in `SHADER_READ_ONLY_OPTIMAL`.
///
/// One bilinear sample per destination texel: exact for even sizes (the 2×2 box), but for
/// odd sizes some source texels get no weight (see the tests and `docs/sampling.md`).
pub fn record_blit_chain(device: &Device, cmd: vk::CommandBuffer, image: &Arc<Image>) {
    let levels = image.desc.mip_levels;
    let transfer = vk::PipelineStageFlags2::COPY | vk::PipelineStageFlags2::BLIT;
    let shaders = vk::PipelineStageFlags2::FRAGMENT_SHADER | vk::PipelineStageFlags2::COMPUTE_SHADER;
    let corner = |e: vk::Extent3D| vk::Offset3D { x: e.width as i32, y: e.height as i32, z: e.depth as i32 };
    let layers = |level: u32| vk::ImageSubresourceLayers {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        mip_level: level,
        base_array_layer: 0,
        layer_count: image.desc.layers,
    };
    for i in 1..levels {
        // Level i−1 was just written (the upload's copy for level 0, the previous blit
        // otherwise): those writes must finish before the blit reads it, and it becomes a
        // transfer source.
        image.barrier(
            cmd,
            image.level_range(i - 1),
            (vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::ImageLayout::TRANSFER_SRC_OPTIMAL),
            (transfer, vk::AccessFlags2::TRANSFER_WRITE),
            (vk::PipelineStageFlags2::BLIT, vk::AccessFlags2::TRANSFER_READ),
        );
        let blit = vk::ImageBlit {
            src_subresource: layers(i - 1),
            src_offsets: [vk::Offset3D::default(), corner(image.level_extent(i - 1))],
            dst_subresource: layers(i),
            dst_offsets: [vk::Offset3D::default(), corner(image.level_extent(i))],
        };
        // SAFETY: level i−1 is TRANSFER_SRC_OPTIMAL and level i TRANSFER_DST_OPTIMAL (set by
        // the upload); both regions lie inside their levels; the format supports linear
        // blits (checked by `mip_chain::check_blit_support` before recording).
        unsafe {
            device.raw.cmd_blit_image(
                cmd,
                image.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[blit],
                vk::Filter::LINEAR,
            )
        };
        // Level i−1 is final: the blit's read must finish before anything reuses it, and
        // shaders will sample it.
        image.barrier(
            cmd,
            image.level_range(i - 1),
            (vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL),
            (vk::PipelineStageFlags2::BLIT, vk::AccessFlags2::TRANSFER_READ),
            (shaders, vk::AccessFlags2::SHADER_SAMPLED_READ),
        );
    }
    // The last level was only written (by the last blit, or by the upload if there is one
    // level): make those writes visible to the shaders' sampled reads.
    image.barrier(
        cmd,
        image.level_range(levels - 1),
        (vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL),
        (transfer, vk::AccessFlags2::TRANSFER_WRITE),
        (shaders, vk::AccessFlags2::SHADER_SAMPLED_READ),
    );
}

/// Uploads level 0 (`width`×`height` RGBA8 bytes) of a texture with a full chain and fills the
/// rest with [`record_blit_chain`]. Checks first that `format` allows linear blits.
pub fn upload_with_blits(
    device: &Arc<Device>,
    name: &str,
    level0: &[u8],
    (width, height): (u32, u32),
    format: vk::Format,
) -> Result<Arc<Image>> {
    mip_chain::check_blit_support(device, format)?;
    let desc = ImageDesc {
        mip_levels: mip_chain::level_count(width, height, 1),
        ..ImageDesc::new_2d(name, width, height, format, vk::ImageUsageFlags::TRANSFER_SRC)
    };
    // Only level 0 is given: `upload` leaves every level in TRANSFER_DST_OPTIMAL for us.
    let image = texture::upload(device, desc, &[level0])?;
    device.submit_once(&format!("mip chain of {name}"), |cmd| {
        record_blit_chain(device, cmd, &image);
        Ok(())
    })?;
    Ok(image)
}

/// Uploads a chain made on the CPU (every level given).
pub fn upload_levels(
    device: &Arc<Device>,
    name: &str,
    levels: &[Vec<u8>],
    (width, height): (u32, u32),
    format: vk::Format,
) -> Result<Arc<Image>> {
    let desc = ImageDesc {
        mip_levels: levels.len() as u32,
        ..ImageDesc::new_2d(name, width, height, format, vk::ImageUsageFlags::TRANSFER_SRC)
    };
    let slices: Vec<&[u8]> = levels.iter().map(|l| l.as_slice()).collect();
    texture::upload(device, desc, &slices)
}

/// The tint of level `level`: level 0 white (untinted), then red, green, blue, yellow,
/// magenta, cyan, orange, and grey for the rest.
pub fn tint(level: usize) -> [f32; 3] {
    const TINTS: [[f32; 3]; 8] = [
        [1.0, 1.0, 1.0],
        [1.0, 0.25, 0.25],
        [0.3, 1.0, 0.3],
        [0.35, 0.45, 1.0],
        [1.0, 1.0, 0.2],
        [1.0, 0.3, 1.0],
        [0.3, 1.0, 1.0],
        [1.0, 0.6, 0.2],
    ];
    TINTS.get(level).copied().unwrap_or([0.5, 0.5, 0.5])
}

/// A chain whose every level is multiplied by its [`tint`] (in linear light), so the picture
/// shows which level the sampler read.
pub fn tinted_levels(chain: &MipChain) -> Vec<Vec<u8>> {
    let mut tinted = chain.clone();
    for (l, level) in tinted.levels.iter_mut().enumerate() {
        let t = tint(l);
        for texel in &mut level.texels {
            for c in 0..3 {
                texel[c] *= t[c];
            }
        }
    }
    tinted.to_bytes()
}

/// The slide's chain laid out left to right at natural size, 2-pixel gaps, on dark grey.
pub fn chain_strip(levels: &[(u32, u32, Vec<u8>)]) -> image::RgbaImage {
    let width: u32 = levels.iter().map(|l| l.0 + 2).sum::<u32>() + 2;
    let height = levels.iter().map(|l| l.1).max().unwrap_or(1) + 4;
    let mut strip = image::RgbaImage::from_pixel(width, height, image::Rgba([48, 48, 48, 255]));
    let mut x0 = 2;
    for (w, h, bytes) in levels {
        if let Some(level) = image::RgbaImage::from_raw(*w, *h, bytes.clone()) {
            image::imageops::overlay(&mut strip, &level, i64::from(x0), 2);
        }
        x0 += w + 2;
    }
    strip
}

/// A 256×64 texture for the non-square chain: a hue ramp across, bars every 16 texels.
pub fn slide_texture() -> image::RgbaImage {
    image::RgbaImage::from_fn(256, 64, |x, y| {
        if x % 32 < 2 || y % 16 < 2 {
            return image::Rgba([20, 20, 20, 255]);
        }
        let t = x as f32 / 255.0;
        let r = (255.0 * (1.0 - t)) as u8;
        let b = (255.0 * t) as u8;
        let g = (40 + y * 3) as u8;
        image::Rgba([r, g, b, 255])
    })
}

/// Generates the slide's 256×64 chain with [`upload_with_blits`] and reads every level back.
pub fn slide_chain(device: &Arc<Device>) -> Result<Vec<(u32, u32, Vec<u8>)>> {
    let tex = slide_texture();
    let format = vk::Format::R8G8B8A8_SRGB;
    let image = upload_with_blits(device, "256x64 chain", tex.as_raw(), tex.dimensions(), format)?;
    (0..image.desc.mip_levels)
        .map(|l| {
            let e = image.level_extent(l);
            Ok((
                e.width,
                e.height,
                mip_chain::read_level(device, &image, l, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)?,
            ))
        })
        .collect()
}

/// The plane's texture (256×256 sRGB) with its chain made by `mipgen` ("blit" or "exact"),
/// optionally tinted per level (tinting needs the CPU chain, so it uses the exact filter).
pub fn plane_texture_image(device: &Arc<Device>, mipgen: &str, tinted: bool) -> Result<Arc<Image>> {
    let tex = plane_texture(256);
    let format = vk::Format::R8G8B8A8_SRGB;
    if mipgen == "blit" && !tinted {
        return upload_with_blits(device, "plane texture", tex.as_raw(), tex.dimensions(), format);
    }
    let chain = MipChain::build(tex.as_raw(), [256, 256, 1], FilterMode::Srgb)?;
    let levels = if tinted { tinted_levels(&chain) } else { chain.to_bytes() };
    upload_levels(device, "plane texture", &levels, tex.dimensions(), format)
}

/// Draws the plane with `sampler` (REPEAT is set here: the texture tiles the plane).
pub fn render_plane(
    device: &Arc<Device>,
    texture: &Arc<Image>,
    sampler: SamplerDesc,
    size: (u32, u32),
) -> Result<image::RgbaImage> {
    render_plane_from(device, texture, sampler, size, PlaneCamera::CLASSIC)
}

/// [`render_plane`] from any camera.
pub fn render_plane_from(
    device: &Arc<Device>,
    texture: &Arc<Image>,
    sampler: SamplerDesc,
    size: (u32, u32),
    camera: PlaneCamera,
) -> Result<image::RgbaImage> {
    let scene = PlaneScene::new(device, texture, size, camera)?;
    let sampler = Sampler::new(device, "plane sampler", sampler.with_address(vk::SamplerAddressMode::REPEAT))?;
    scene.render(&sampler, Shading::Hardware)
}

/// Flicker, made visible in a still picture: the plane drawn twice, the camera moved forward
/// by `step` world units in between (0.01 is about one texel: a tiny move). Returns the
/// per-pixel change (×4, as grey) and its mean over the upper half of the image (the far
/// plane and the sky) in 8-bit levels. Without mipmaps far pixels jump to unrelated texels
/// (the slide's flicker); with mipmaps they change about as little as the camera moved.
pub fn flicker(
    device: &Arc<Device>,
    texture: &Arc<Image>,
    sampler: SamplerDesc,
    size: (u32, u32),
    step: f32,
) -> Result<(image::RgbaImage, f64)> {
    let a = render_plane_from(device, texture, sampler, size, PlaneCamera::CLASSIC)?;
    let b = render_plane_from(device, texture, sampler, size, PlaneCamera { forward: step, ..PlaneCamera::CLASSIC })?;
    let mut far = (0.0f64, 0u64);
    let diff = image::RgbaImage::from_fn(size.0, size.1, |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let d = (0..3).map(|c| i32::from(p[c]).abs_diff(i32::from(q[c]))).max().unwrap_or(0);
        if y < size.1 / 2 {
            far = (far.0 + f64::from(d), far.1 + 1);
        }
        let g = (d * 4).min(255) as u8;
        image::Rgba([g, g, g, 255])
    });
    Ok((diff, far.0 / far.1.max(1) as f64))
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let out = &args.common.out;
    let size = (args.width, args.height);

    // The slide's chain: 9 levels for 256×64, each dimension clamped at 1.
    let chain = slide_chain(&device)?;
    let sizes: Vec<String> = chain.iter().map(|(w, h, _)| format!("{w}x{h}")).collect();
    println!("256x64 chain, {} levels: {}", chain.len(), sizes.join(", "));
    let m = mip_chain::memory(256, 64, 1, 4);
    println!(
        "memory: {} bytes without the chain, {} with it (x{:.3}, the slide's 'one third more')",
        m.base_bytes,
        m.chain_bytes,
        m.ratio()
    );
    save_png(&out.join("06_chain_256x64.png"), &chain_strip(&chain))?;

    let texture = plane_texture_image(&device, &args.mipgen, false)?;
    let plane = mip_chain::memory(256, 256, 1, 4);
    println!(
        "plane texture 256x256 RGBA8: {} bytes alone, {} with its {} levels; the driver allocated {} bytes",
        plane.base_bytes, plane.chain_bytes, texture.desc.mip_levels, texture.memory_bytes
    );
    for (name, desc) in MODES {
        let wanted =
            args.mode == "all" || args.mode.replace('-', "_") == name || (args.mode == "none" && name == "no_mipmaps");
        if !wanted {
            continue;
        }
        let img = render_plane(&device, &texture, SamplerDesc { lod_bias: args.lod_bias, ..desc }, size)?;
        save_png(&out.join(format!("06_{name}.png")), &img)?;
    }
    // Flicker: the change between two frames a tiny camera step apart.
    let (none, none_change) = flicker(&device, &texture, SamplerDesc::NEAREST, size, 0.01)?;
    let (tri, tri_change) = flicker(&device, &texture, SamplerDesc::LINEAR_MIPMAP_LINEAR, size, 0.01)?;
    println!(
        "a camera step of 0.01 changes the far half by {none_change:.2} levels per pixel without mipmaps, \
         {tri_change:.2} with trilinear"
    );
    save_png(&out.join("06_flicker.png"), &lesson::grid(&[&none, &tri], 2))?;

    let tinted = plane_texture_image(&device, "exact", true)?;
    let bias = args.lod_bias;
    let img =
        render_plane(&device, &tinted, SamplerDesc { lod_bias: bias, ..SamplerDesc::LINEAR_MIPMAP_NEAREST }, size)?;
    save_png(&out.join("06_tinted_levels.png"), &img)?;
    let img =
        render_plane(&device, &tinted, SamplerDesc { lod_bias: bias, ..SamplerDesc::LINEAR_MIPMAP_LINEAR }, size)?;
    save_png(&out.join("06_tinted_trilinear.png"), &img)?;
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args = Args::parse();
    lesson::main(|| run(args))
}
