//! A starter crate on parvo: it opens a Vulkan device (a GPU, or lavapipe on the CPU), draws
//! one textured quad with this crate's own shaders (`shaders/quad.vert`, `shaders/quad.frag`,
//! compiled to SPIR-V by `build.rs`) and writes the picture to a PNG, with no window.
//!
//! Run it with `cargo run --release` (writes `out/quad.png`) or
//! `cargo run --release -- FILE.png`. `PARVO_DEVICE=lavapipe` (or a GPU's name, or an index
//! from the list parvo prints) picks the device; the validation layer is on whenever it is
//! installed, and any message it reports makes the program fail.
//!
//! The texture is drawn one texel per pixel in the middle of a target twice its size, so the
//! middle of `out/quad.png` is `assets/texture.png` exactly. Start your own task from here:
//! change the shaders, the vertex data, the texture.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use parvo::geometry::vertex::VertexLayout;
use parvo::vulkan::commands::draw_indexed;
use parvo::{lesson, texture, vk, Binding, Buffer, DescriptorSet, Device, DeviceConfig, Error};
use parvo::{GraphicsDesc, GraphicsPipeline, OffscreenTarget, Result, Sampler, SamplerDesc};

/// The SPIR-V of `shaders/`, compiled by `build.rs`: `QUAD_VERT` and `QUAD_FRAG`.
mod shaders {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

/// One corner of the quad, as `shaders/quad.vert` reads it.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    /// Clip-space position: x right, y down (Vulkan), −1 to 1 across the target.
    position: [f32; 2],
    /// Texture coordinate: u right, v down, 0 to 1 across the texture.
    uv: [f32; 2],
}

/// The quad covers the middle half of the target (clip space −0.5 to 0.5), corners in the
/// order top left, bottom left, bottom right, top right.
const QUAD: [Vertex; 4] = [
    Vertex { position: [-0.5, -0.5], uv: [0.0, 0.0] },
    Vertex { position: [-0.5, 0.5], uv: [0.0, 1.0] },
    Vertex { position: [0.5, 0.5], uv: [1.0, 1.0] },
    Vertex { position: [0.5, -0.5], uv: [1.0, 0.0] },
];

/// Vulkan draws no quads: two triangles that share the diagonal 0–2.
const INDICES: [u32; 6] = [0, 1, 2, 0, 2, 3];

fn main() -> ExitCode {
    lesson::main(run)
}

fn run() -> Result<()> {
    let out = output_path()?;
    // Found from the crate's folder, so the program runs from any working directory.
    let texture_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/texture.png");

    let device = Device::new(&DeviceConfig::default())?;
    let picture = texture::load_rgba8(&texture_path)?;
    let (width, height) = picture.dimensions();

    // UNORM: the texel bytes pass through unchanged, so the quad shows the texture exactly.
    // (For colour-correct lighting use R8G8B8A8_SRGB, as parvo's sampling lessons do.)
    let format = vk::Format::R8G8B8A8_UNORM;
    let tex = texture::upload_rgba8(&device, "starter texture", &picture, format)?;
    // Nearest: each pixel shows one texel. Drawn 1:1, a linear filter would give the same.
    let sampler = Sampler::new(&device, "starter sampler", SamplerDesc::NEAREST)?;
    let set = DescriptorSet::new(&device, "starter set", &[Binding::fragment_texture(&tex, &sampler)])?;
    let vertices = Buffer::with_data(&device, "quad vertices", vk::BufferUsageFlags::VERTEX_BUFFER, &QUAD)?;
    let indices = Buffer::with_data(&device, "quad indices", vk::BufferUsageFlags::INDEX_BUFFER, &INDICES)?;

    // The vertex layout says where the shader's inputs are in a `Vertex`: the engine's QUAD
    // layout is location 0 = position (2 floats), location 1 = uv (2 floats), 16 bytes apart.
    debug_assert_eq!(VertexLayout::QUAD.stride() as usize, std::mem::size_of::<Vertex>());
    let pipeline = GraphicsPipeline::new(
        &device,
        &GraphicsDesc {
            vertex_layout: Some(VertexLayout::QUAD),
            set_layouts: &[set.layout],
            ..GraphicsDesc::new("starter quad", shaders::QUAD_VERT, shaders::QUAD_FRAG, format)
        },
    )?;

    // Twice the texture's size: the quad's half of it is one pixel per texel.
    let target = OffscreenTarget::new(&device, "starter target", 2 * width, 2 * height, format, false)?;
    let black = [0.0, 0.0, 0.0, 1.0];
    target.render("draw the quad", black, |cmd| {
        pipeline.bind(cmd, Some(set.set));
        draw_indexed(&device, cmd, &vertices, &indices, INDICES.len() as u32);
        Ok(())
    })?;
    lesson::save_png(&out, &target.read_rgba8()?)?;
    lesson::finish(&device)
}

/// The one optional argument: the PNG to write (default `out/quad.png`).
fn output_path() -> Result<PathBuf> {
    let mut args = std::env::args_os().skip(1);
    let path = args.next().map(PathBuf::from).unwrap_or_else(|| PathBuf::from("out/quad.png"));
    let flag = path.to_str().is_some_and(|s| s.starts_with('-'));
    if flag || args.next().is_some() || path.extension().is_none_or(|e| e != "png") {
        return Err(Error::invalid("command line", "usage: cargo run --release -- [FILE.png] (default out/quad.png)"));
    }
    Ok(path)
}
