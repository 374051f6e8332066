//! # Lesson 01: texture coordinates, pixels and texels
//!
//! **Slides:** Part 1, topics 1 to 3, "Textures" [Текстуры], "Pixels and texels"
//! [Пикселы и текселы], "Texture coordinates" [Текстурные координаты].
//!
//! A texture is an image that we look up while drawing. Its smallest unit is a *texel*, the
//! screen's is a *pixel*. Every vertex carries a texture coordinate (u, v) in [0, 1]:
//! u runs left to right across the texture, v through its rows: v = 0 is the first row in
//! memory (in Vulkan and OpenGL alike), which for an image loaded from a PNG is its top row.
//! The rasterizer interpolates (u, v) across the triangle, and the fragment shader asks the
//! sampler for the texel there. (The slide's names s, t, r, q: s and t are u and v, r is the
//! third coordinate of a 3D texture (lesson 04), q a projective divisor, as in `textureProj`.)
//!
//! This lesson draws the slide's quad, four vertices with one explicit (u, v) each, and then
//! applies a 3×3 matrix to the coordinates (the slide: "matrix transforms of texture
//! coordinates"), which scales, rotates and shifts the picture on the quad. It ends with the
//! case the slide calls ideal, one texel per pixel: a W×H texture drawn on a W×H target
//! reproduces the texture **bit-exactly**. That only works if every pixel centre lands on a
//! texel centre, u = (x + 0.5) / W, which is where half-texel mistakes show.
//!
//! ## Output
//! - `out/01_texture_quad.png`: the slide's quad with its four UVs.
//! - `out/01_texture_quad_transformed.png`: the same quad, UVs scaled ×2 (so the texture
//!   repeats twice, REPEAT addressing), rotated by 30° and shifted.
//! - `out/01_texture_quad_1to1.png`: a 253×131 noise texture drawn 1:1 (identical to its input).
//!
//! ## Note on the slide's code
//! The slide is legacy OpenGL: `glTexCoord2f(0,0)` at vertex (−1,−1). OpenGL puts clip-space
//! y = −1 at the *bottom* and treats the first texture row as v = 0, so an image loaded
//! top-row-first shows upside down there (the classic "flip your texture" step). Vulkan's
//! clip-space y = −1 is the *top*; the same vertex data shows the picture upright. Vulkan also
//! has no quads: the four vertices become two triangles through an index buffer.
//!
//! ## Try this
//! - `--rotate 90 --scale 1` and check which corner the white cell moves to.
//! - `--scale 4` to tile the texture 4×4 times; `--scale 0.5` to zoom into its centre.
//! - `--filter linear` and compare the cell edges with nearest.

use std::process::ExitCode;
use std::sync::Arc;

use clap::Parser;
use glam::{Mat3, Vec2};
use parvo::lesson::{self, save_png, CommonArgs};
use parvo::vulkan::commands::draw_indexed;
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, Buffer, DescriptorSet, Device, GraphicsDesc, GraphicsPipeline};
use parvo::{OffscreenTarget, Result, Sampler, SamplerDesc};

/// Lesson 01: the slide's textured quad, a UV transform, and a 1:1 texel-to-pixel copy.
#[derive(Parser, Debug)]
#[command(about = "Lesson 01: texture coordinates, pixels and texels")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// UV scale: 2 repeats the texture twice across the quad.
    #[arg(long, default_value_t = 2.0)]
    scale: f32,
    /// UV rotation in degrees, about the texture's centre.
    #[arg(long, default_value_t = 30.0)]
    rotate: f32,
    /// Texture filter for magnification and minification.
    #[arg(long, value_enum, default_value_t = Filter::Nearest)]
    filter: Filter,
    /// Output size in pixels (square) of the quad images.
    #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(16..=8192))]
    size: u32,
}

/// The sampler's filter, as `--filter` names it.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum Filter {
    /// The texel whose square holds the sample point.
    Nearest,
    /// The bilinear blend of the four nearest texels.
    Linear,
}

/// One vertex of the quad: where it is on screen, and which texture point it shows.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    /// Clip-space position (x right, y down in Vulkan).
    pub position: [f32; 2],
    /// Texture coordinate (u right, v down).
    pub uv: [f32; 2],
}

/// The push constants of `texture_quad.vert`: a `mat3` in std430 layout, each column padded
/// to 16 bytes (a plain `glam::Mat3` is 36 bytes and would shift every column).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    uv_transform: [[f32; 4]; 3],
}

impl Push {
    fn new(m: Mat3) -> Self {
        let c = |v: glam::Vec3| [v.x, v.y, v.z, 0.0];
        Push { uv_transform: [c(m.x_axis), c(m.y_axis), c(m.z_axis)] }
    }
}

/// The slide's quad (its z = −1 dropped: we draw straight in clip space), scaled by `extent`
/// (1.0 fills the target). The UVs are the slide's, one per vertex.
fn slide_quad(extent: f32) -> [Vertex; 4] {
    let v = |x: f32, y: f32, u: f32, t: f32| Vertex { position: [x * extent, y * extent], uv: [u, t] };
    [v(-1.0, -1.0, 0.0, 0.0), v(-1.0, 1.0, 0.0, 1.0), v(1.0, 1.0, 1.0, 1.0), v(1.0, -1.0, 1.0, 0.0)]
}

/// Vulkan has no `GL_QUADS`: the quad is two triangles sharing the diagonal 0–2.
const QUAD_INDICES: [u32; 6] = [0, 1, 2, 0, 2, 3];

/// A UV transform about the texture's centre: scale, then rotate (degrees), then shift.
fn uv_transform(scale: f32, rotate_deg: f32, shift: Vec2) -> Mat3 {
    let centre = Vec2::splat(0.5);
    Mat3::from_translation(centre + shift)
        * Mat3::from_angle(rotate_deg.to_radians())
        * Mat3::from_scale(Vec2::splat(scale))
        * Mat3::from_translation(-centre)
}

/// Draws `quad` textured with `texture` through `sampler` into a `width`×`height` image.
///
/// Everything this lesson is about is here: the vertex data with its UVs, the sampler, the
/// descriptor that hands texture and sampler to the shader, and the UV matrix.
fn render(
    device: &Arc<Device>,
    texture: &image::RgbaImage,
    sampler: SamplerDesc,
    quad: &[Vertex; 4],
    uv_matrix: Mat3,
    (width, height): (u32, u32),
) -> Result<image::RgbaImage> {
    // UNORM everywhere: texel bytes pass through unchanged, so the 1:1 copy can be exact.
    // (Colour-correct sRGB textures come in the sampling lessons.)
    let format = vk::Format::R8G8B8A8_UNORM;
    let tex = texture::upload_rgba8(device, "lesson 01 texture", texture, format)?;
    let sampler = Sampler::new(device, "lesson 01 sampler", sampler)?;
    let vertices = Buffer::with_data(device, "quad vertices", vk::BufferUsageFlags::VERTEX_BUFFER, quad)?;
    let indices = Buffer::with_data(device, "quad indices", vk::BufferUsageFlags::INDEX_BUFFER, &QUAD_INDICES)?;
    let set = DescriptorSet::new(device, "lesson 01 set", &[Binding::fragment_texture(&tex, &sampler)])?;

    // The vertex layout lists exactly what the vertex shader reads: position and uv.
    let bindings = [vk::VertexInputBindingDescription {
        binding: 0,
        stride: std::mem::size_of::<Vertex>() as u32,
        input_rate: vk::VertexInputRate::VERTEX,
    }];
    let attributes = [
        vk::VertexInputAttributeDescription { location: 0, binding: 0, format: vk::Format::R32G32_SFLOAT, offset: 0 },
        vk::VertexInputAttributeDescription { location: 1, binding: 0, format: vk::Format::R32G32_SFLOAT, offset: 8 },
    ];
    let pipeline = GraphicsPipeline::new(
        device,
        &GraphicsDesc {
            vertex_bindings: &bindings,
            vertex_attributes: &attributes,
            set_layouts: &[set.layout],
            push_constant_bytes: std::mem::size_of::<Push>() as u32,
            ..GraphicsDesc::new("textured quad", shaders::TEXTURE_QUAD_VERT, shaders::TEXTURE_QUAD_FRAG, format)
        },
    )?;

    let target = OffscreenTarget::new(device, "lesson 01 target", width, height, format, false)?;
    let gpu_ms = target.render("draw quad", [0.25, 0.25, 0.25, 1.0], |cmd| {
        pipeline.bind(cmd, Some(set.set));
        pipeline.push(cmd, &Push::new(uv_matrix));
        draw_indexed(device, cmd, &vertices, &indices, QUAD_INDICES.len() as u32);
        Ok(())
    })?;
    // GPU timestamps around the pass; the first draw also pays lavapipe's shader JIT.
    println!("drew {width}x{height} in {gpu_ms:.3} GPU ms");
    target.read_rgba8()
}

/// A 64×64 texture whose orientation is obvious: red grows with u, green with v, a checker
/// of 8×8-texel cells, and a white top-left cell (u ≈ 0, v ≈ 0).
fn orientation_texture() -> image::RgbaImage {
    image::RgbaImage::from_fn(64, 64, |x, y| {
        let (cx, cy) = (x / 8, y / 8);
        if cx == 0 && cy == 0 {
            return image::Rgba([255, 255, 255, 255]);
        }
        let dark = (cx + cy) % 2 == 0;
        let r = (x * 255 / 63) as u8;
        let g = (y * 255 / 63) as u8;
        let b = if dark { 40 } else { 200 };
        image::Rgba([r, g, b, 255])
    })
}

/// A `width`×`height` texture of pseudo-random texels: any half-texel shift changes it.
fn noise_texture(width: u32, height: u32) -> image::RgbaImage {
    lesson::noise_texture(width, height, 0xC2B2_AE3D)
}

/// The 1:1 case: a W×H texture on a W×H target, the quad filling the target exactly.
fn render_one_to_one(
    device: &Arc<Device>,
    texture: &image::RgbaImage,
    sampler: SamplerDesc,
) -> Result<image::RgbaImage> {
    render(device, texture, sampler, &slide_quad(1.0), Mat3::IDENTITY, texture.dimensions())
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let out = &args.common.out;
    let sampler = match args.filter {
        Filter::Nearest => SamplerDesc::NEAREST,
        Filter::Linear => SamplerDesc::LINEAR,
    }
    // REPEAT: coordinates outside [0, 1] wrap around, so a UV scale of 2 tiles the texture.
    .with_address(vk::SamplerAddressMode::REPEAT);
    let size = (args.size, args.size);
    let tex = orientation_texture();

    let plain = render(&device, &tex, sampler, &slide_quad(0.8), Mat3::IDENTITY, size)?;
    save_png(&out.join("01_texture_quad.png"), &plain)?;

    let m = uv_transform(args.scale, args.rotate, Vec2::new(0.1, 0.0));
    let transformed = render(&device, &tex, sampler, &slide_quad(0.8), m, size)?;
    save_png(&out.join("01_texture_quad_transformed.png"), &transformed)?;

    let noise = noise_texture(253, 131);
    let copy = render_one_to_one(&device, &noise, SamplerDesc::NEAREST)?;
    let same = copy.as_raw() == noise.as_raw();
    save_png(&out.join("01_texture_quad_1to1.png"), &copy)?;
    println!("1:1 copy of a 253x131 texture is {}", if same { "bit-exact" } else { "NOT bit-exact" });
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args = Args::parse();
    lesson::main(|| run(args))
}

#[cfg(test)]
mod tests {
    //! Lesson 01: screenshots, the exact 1:1 texel-to-pixel copy, and the UV transform.

    use super::*;
    use glam::{Mat3, Vec2};
    use parvo::measure::metrics::flip_mean;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::{vk, SamplerDesc};

    /// Screenshots of the lesson's two quad images at a fixed size.
    ///
    /// Threshold: the images are flat-shaded checkers; on one machine lavapipe is byte-identical
    /// run to run, and across CPUs it may differ by a few levels in a few pixels. A mean FLIP of
    /// 0.01 allows that; a UV or orientation mistake moves whole cells and gives a mean far above
    /// it (the upside-down check below measures one). The 99.9th percentile bound catches one
    /// wrong cell: a cell is about 26×26 of the 256×256 pixels, 1 % of the image, far more than the
    /// 0.1 % the percentile leaves out.
    #[test]
    fn screenshots() {
        let device = lavapipe();
        let tex = orientation_texture();
        let sampler = SamplerDesc::NEAREST.with_address(vk::SamplerAddressMode::REPEAT);
        let t = Thresholds { mean: 0.01, percentile: Some((0.999, 0.2)) };
        let plain = render(&device, &tex, sampler, &slide_quad(0.8), Mat3::IDENTITY, (256, 256)).unwrap();
        check_screenshot("01_texture_quad", &plain, t);
        let m = uv_transform(2.0, 30.0, Vec2::new(0.1, 0.0));
        let transformed = render(&device, &tex, sampler, &slide_quad(0.8), m, (256, 256)).unwrap();
        check_screenshot("01_texture_quad_transformed", &transformed, t);
        // The threshold is not blind: the texture upside down (what the slide's OpenGL code shows
        // without a flip) is far above it.
        let flipped = image::imageops::flip_vertical(&plain);
        let m = flip_mean(&plain, &flipped);
        assert!(m > 10.0 * t.mean, "an upside-down quad scores only {m}");
        assert_clean(&device);
    }

    /// The slide's quad shows the texture upright in Vulkan: the white (u≈0, v≈0) cell is at the
    /// top left of the quad, red grows to the right and green downwards. Exact pixel checks.
    #[test]
    fn quad_orientation() {
        let device = lavapipe();
        let tex = orientation_texture();
        // The quad fills the 64×64 target exactly: pixel (x, y) shows texel (x, y).
        let img = render(&device, &tex, SamplerDesc::NEAREST, &slide_quad(1.0), Mat3::IDENTITY, (64, 64)).unwrap();
        assert_eq!(img.get_pixel(3, 3).0, [255, 255, 255, 255], "white cell must be top-left");
        assert_eq!(img.get_pixel(60, 60).0, tex.get_pixel(60, 60).0);
        assert!(img.get_pixel(60, 20)[0] > img.get_pixel(20, 20)[0], "red grows with u (to the right)");
        assert!(img.get_pixel(20, 60)[1] > img.get_pixel(20, 20)[1], "green grows with v (downwards)");
        assert_clean(&device);
    }

    /// Texel count equals pixel count: a 253×131 texture (odd, non-power-of-two, where a
    /// half-texel mistake shows) on a 253×131 target is reproduced bit for bit, with NEAREST and
    /// with LINEAR (pixel centres land on texel centres, so the bilinear weights are 1 and 0).
    #[test]
    fn one_to_one_is_bit_exact() {
        let device = lavapipe();
        let noise = noise_texture(253, 131);
        for (name, sampler) in [("nearest", SamplerDesc::NEAREST), ("linear", SamplerDesc::LINEAR)] {
            let copy = render_one_to_one(&device, &noise, sampler).unwrap();
            let wrong = copy.pixels().zip(noise.pixels()).filter(|(a, b)| a != b).count();
            assert_eq!(wrong, 0, "{name}: {wrong} of {} pixels differ from the texture", 253 * 131);
        }
        assert_clean(&device);
    }

    /// A half-texel shift of the UVs must break the exact copy under LINEAR (the test above
    /// could not fail if the comparison were blind): every texel then blends with a neighbour.
    #[test]
    fn half_texel_shift_is_detected() {
        let device = lavapipe();
        let noise = noise_texture(253, 131);
        let shift = Mat3::from_translation(Vec2::new(0.5 / 253.0, 0.0));
        let img = render(&device, &noise, SamplerDesc::LINEAR, &slide_quad(1.0), shift, (253, 131)).unwrap();
        let wrong = img.pixels().zip(noise.pixels()).filter(|(a, b)| a != b).count();
        assert!(wrong > 253 * 131 / 2, "only {wrong} pixels changed under a half-texel shift");
        assert_clean(&device);
    }

    /// The UV matrix moves a marked texel exactly where the matrix says. With
    /// uv' = T(37/W, 11/H) · S(0.5) · uv, pixel x samples texel floor(0.5·x + 0.25 + 37), so
    /// texel 60 shows at pixels 46 and 47; in y, texel 40 at rows 58 and 59 (H = 131, 11 rows).
    #[test]
    fn uv_transform_moves_marked_texel() {
        let device = lavapipe();
        let (w, h) = (253u32, 131u32);
        let (tx, ty) = (60u32, 40u32);
        let mut tex = image::RgbaImage::from_pixel(w, h, image::Rgba([0, 0, 0, 255]));
        tex.put_pixel(tx, ty, image::Rgba([255, 255, 255, 255]));
        let m =
            Mat3::from_translation(Vec2::new(37.0 / w as f32, 11.0 / h as f32)) * Mat3::from_scale(Vec2::splat(0.5));
        let img = render(&device, &tex, SamplerDesc::NEAREST, &slide_quad(1.0), m, (w, h)).unwrap();
        // Predict every pixel in f64 from the same matrix.
        let mut expected = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let u = 0.5 * (f64::from(x) + 0.5) / f64::from(w) + 37.0 / f64::from(w);
                let v = 0.5 * (f64::from(y) + 0.5) / f64::from(h) + 11.0 / f64::from(h);
                if (u * f64::from(w)).floor() as u32 == tx && (v * f64::from(h)).floor() as u32 == ty {
                    expected.push((x, y));
                }
            }
        }
        assert_eq!(expected, vec![(46, 58), (47, 58), (46, 59), (47, 59)]);
        let lit: Vec<(u32, u32)> =
            img.enumerate_pixels().filter(|(_, _, p)| p[0] == 255).map(|(x, y, _)| (x, y)).collect();
        assert_eq!(lit, expected);
        assert_clean(&device);
    }
}
