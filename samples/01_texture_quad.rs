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
    /// Texture filter: nearest or linear.
    #[arg(long, default_value = "nearest", value_parser = ["nearest", "linear"])]
    filter: String,
    /// Output size in pixels (square) of the quad images.
    #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(16..=8192))]
    size: u32,
}

/// One vertex of the quad: where it is on screen, and which texture point it shows.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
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
pub fn slide_quad(extent: f32) -> [Vertex; 4] {
    let v = |x: f32, y: f32, u: f32, t: f32| Vertex { position: [x * extent, y * extent], uv: [u, t] };
    [v(-1.0, -1.0, 0.0, 0.0), v(-1.0, 1.0, 0.0, 1.0), v(1.0, 1.0, 1.0, 1.0), v(1.0, -1.0, 1.0, 0.0)]
}

/// Vulkan has no `GL_QUADS`: the quad is two triangles sharing the diagonal 0–2.
const QUAD_INDICES: [u32; 6] = [0, 1, 2, 0, 2, 3];

/// A UV transform about the texture's centre: scale, then rotate (degrees), then shift.
pub fn uv_transform(scale: f32, rotate_deg: f32, shift: Vec2) -> Mat3 {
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
pub fn render(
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
    let set = DescriptorSet::new(
        device,
        "lesson 01 set",
        &[Binding::Texture { view: tex.view, sampler: sampler.raw, stages: vk::ShaderStageFlags::FRAGMENT }],
    )?;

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
pub fn orientation_texture() -> image::RgbaImage {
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
pub fn noise_texture(width: u32, height: u32) -> image::RgbaImage {
    lesson::noise_texture(width, height, 0xC2B2_AE3D)
}

/// The 1:1 case: a W×H texture on a W×H target, the quad filling the target exactly.
pub fn render_one_to_one(
    device: &Arc<Device>,
    texture: &image::RgbaImage,
    sampler: SamplerDesc,
) -> Result<image::RgbaImage> {
    render(device, texture, sampler, &slide_quad(1.0), Mat3::IDENTITY, texture.dimensions())
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let out = &args.common.out;
    let sampler = match args.filter.as_str() {
        "linear" => SamplerDesc::LINEAR,
        _ => SamplerDesc::NEAREST,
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
