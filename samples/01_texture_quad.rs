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
//! ## In a window
//! `--window` shows the quad live: drag moves the texture on the quad and the wheel zooms
//! into it down to single texels (watch `f` switch nearest and linear at a texel's edge);
//! `↑`/`↓` rotate and `+`/`-` scale the UV matrix; `←`/`→` step through the three pictures.
//!
//! ## Try this
//! - `--rotate 90 --scale 1` and check which corner the white cell moves to.
//! - `--scale 4` to tile the texture 4×4 times; `--scale 0.5` to zoom into its centre.
//! - `--filter linear` and compare the cell edges with nearest.

use std::process::ExitCode;
use std::sync::Arc;

use glam::{Mat3, Vec2};
use parvo::geometry::pan_zoom::PanZoom;
use parvo::lesson::{self, save_png, CommonArgs, WindowArgs};
use parvo::scene::{render_headless, Frame, Key, Pointer, Scene, TargetDesc};
use parvo::vulkan::commands::draw_indexed;
use parvo::vulkan::offscreen::Load;
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, Buffer, DescriptorSet, Device, GraphicsDesc, GraphicsPipeline};
use parvo::{OffscreenTarget, Result, Sampler, SamplerDesc};

/// Lesson 01: the slide's textured quad, a UV transform, and a 1:1 texel-to-pixel copy.
#[derive(clap::Parser, Debug)]
#[command(about = "Lesson 01: texture coordinates, pixels and texels")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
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

/// The lesson's draw: the vertex data with its UVs, the sampler, the descriptor that hands
/// texture and sampler to the shader, and the pipeline; the UV matrix is given per draw.
/// Everything this lesson is about is here.
struct TexturedQuad {
    pipeline: GraphicsPipeline,
    // The set keeps the texture and the sampler alive.
    set: DescriptorSet,
    vertices: Buffer,
    indices: Buffer,
    device: Arc<Device>,
}

/// UNORM everywhere: texel bytes pass through unchanged, so the 1:1 copy can be exact.
/// (Colour-correct sRGB textures come in the sampling lessons.)
const FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

impl TexturedQuad {
    /// Uploads `texture` and `quad` and builds the sampler, descriptor set and pipeline.
    fn new(device: &Arc<Device>, texture: &image::RgbaImage, sampler: SamplerDesc, quad: &[Vertex; 4]) -> Result<Self> {
        let tex = texture::upload_rgba8(device, "lesson 01 texture", texture, FORMAT)?;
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
            vk::VertexInputAttributeDescription {
                location: 0,
                binding: 0,
                format: vk::Format::R32G32_SFLOAT,
                offset: 0,
            },
            vk::VertexInputAttributeDescription {
                location: 1,
                binding: 0,
                format: vk::Format::R32G32_SFLOAT,
                offset: 8,
            },
        ];
        let pipeline = GraphicsPipeline::new(
            device,
            &GraphicsDesc {
                vertex_bindings: &bindings,
                vertex_attributes: &attributes,
                set_layouts: &[set.layout],
                push_constant_bytes: std::mem::size_of::<Push>() as u32,
                ..GraphicsDesc::new("textured quad", shaders::TEXTURE_QUAD_VERT, shaders::TEXTURE_QUAD_FRAG, FORMAT)
            },
        )?;
        Ok(TexturedQuad { pipeline, set, vertices, indices, device: device.clone() })
    }

    /// Binds, pushes the UV matrix and draws, inside a pass.
    fn draw(&self, cmd: vk::CommandBuffer, uv_matrix: Mat3) {
        self.pipeline.bind(cmd, Some(self.set.set));
        self.pipeline.push(cmd, &Push::new(uv_matrix));
        draw_indexed(&self.device, cmd, &self.vertices, &self.indices, QUAD_INDICES.len() as u32);
    }
}

/// The background around the quad: mid grey.
const BACKGROUND: [f32; 4] = [0.25, 0.25, 0.25, 1.0];

/// Draws `quad` textured with `texture` through `sampler` into a `width`×`height` image.
fn render(
    device: &Arc<Device>,
    texture: &image::RgbaImage,
    sampler: SamplerDesc,
    quad: &[Vertex; 4],
    uv_matrix: Mat3,
    (width, height): (u32, u32),
) -> Result<image::RgbaImage> {
    let draw = TexturedQuad::new(device, texture, sampler, quad)?;
    let target = OffscreenTarget::new(device, "lesson 01 target", width, height, FORMAT, false)?;
    let gpu_ms = target.render("draw quad", BACKGROUND, |cmd| {
        draw.draw(cmd, uv_matrix);
        Ok(())
    })?;
    // GPU timestamps around the pass; the first draw also pays lavapipe's shader JIT.
    eprintln!("drew {width}x{height} in {gpu_ms:.3} GPU ms");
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

/// The lesson's three pictures, in the order `←`/`→` steps through them.
const PICTURES: [&str; 3] = ["01_texture_quad", "01_texture_quad_transformed", "01_texture_quad_1to1"];

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("f", "nearest / linear filtering"),
    ("↑/↓", "rotate the UVs by ±15°"),
    ("+/-", "scale the UVs by 1.25 (more or fewer repeats)"),
    ("r", "back to the picture's own UVs and view"),
    ("drag", "move the texture on the quad"),
    ("wheel", "zoom into the texture, down to single texels"),
];

/// The quad of picture `index`: the slide's at 80 % of the target, or filling it (1:1).
fn picture_quad(index: usize) -> [Vertex; 4] {
    slide_quad(if index == 2 { 1.0 } else { 0.8 })
}

/// The lesson as one scene: which picture, its filter and UV matrix, and a pan/zoom view of
/// the texture (applied before the lesson's UV matrix, so zooming inspects its texels).
struct QuadScene {
    args: (f32, f32, Filter),
    picture: usize,
    filter: Filter,
    scale: f32,
    rotate: f32,
    quad: TexturedQuad,
    view: PanZoom,
    size: (u32, u32),
    device: Arc<Device>,
}

impl QuadScene {
    fn new(device: &Arc<Device>, scale: f32, rotate: f32, filter: Filter) -> Result<Self> {
        let quad = TexturedQuad::new(device, &orientation_texture(), sampler_desc(filter), &picture_quad(0))?;
        let view = PanZoom::new(64.0, [0.0, 0.0, 1.0, 1.0]);
        let mut scene = QuadScene {
            args: (scale, rotate, filter),
            picture: 0,
            filter,
            scale,
            rotate,
            quad,
            view,
            size: (1, 1),
            device: device.clone(),
        };
        scene.show_picture(0)?;
        Ok(scene)
    }

    /// The texture of the current picture.
    fn texture(&self) -> image::RgbaImage {
        if self.picture == 2 {
            noise_texture(253, 131)
        } else {
            orientation_texture()
        }
    }

    /// The UV matrix of the current picture and setting.
    fn uv_matrix(&self) -> Mat3 {
        match self.picture {
            0 => Mat3::IDENTITY,
            1 => uv_transform(self.scale, self.rotate, Vec2::new(0.1, 0.0)),
            _ => Mat3::IDENTITY,
        }
    }

    /// Points the pan/zoom view at the quad: it acts on the quad's own coordinates (0…1
    /// across it), which cover the middle 80 % of the target, or all of it for the 1:1 picture.
    fn fit_view(&mut self) {
        let f = if self.picture == 2 { 1.0 } else { 0.8 };
        let (w, h) = (f64::from(self.size.0), f64::from(self.size.1));
        let texels = if self.picture == 2 { 253.0 } else { 64.0 };
        self.view.set_view([w * (1.0 - f) / 2.0, h * (1.0 - f) / 2.0, w * f, h * f], texels);
    }

    fn rebuild(&mut self) -> Result<()> {
        self.fit_view();
        // The 1:1 picture reads texel centres exactly: always nearest, as the lesson draws it.
        let filter = if self.picture == 2 { Filter::Nearest } else { self.filter };
        self.quad =
            TexturedQuad::new(&self.device, &self.texture(), sampler_desc(filter), &picture_quad(self.picture))?;
        Ok(())
    }
}

/// The lesson's sampler for `filter`. REPEAT: coordinates outside [0, 1] wrap around, so a UV
/// scale of 2 tiles the texture.
fn sampler_desc(filter: Filter) -> SamplerDesc {
    match filter {
        Filter::Nearest => SamplerDesc::NEAREST,
        Filter::Linear => SamplerDesc::LINEAR,
    }
    .with_address(vk::SamplerAddressMode::REPEAT)
}

impl Scene for QuadScene {
    fn name(&self) -> &str {
        "01_texture_quad"
    }

    fn status(&self) -> String {
        let filter = if self.picture == 2 { Filter::Nearest } else { self.filter };
        let uvs = if self.picture == 1 {
            format!("UVs scaled {:.2}, rotated {:.0}°", self.scale, self.rotate)
        } else {
            "the slide's UVs".to_string()
        };
        format!("{}: {uvs}, {filter:?} filtering, zoom {:.1}×", PICTURES[self.picture], self.view.zoom)
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            Key::Char('f') => {
                self.filter = if self.filter == Filter::Nearest { Filter::Linear } else { Filter::Nearest };
                self.rebuild()?;
            }
            // The UV matrix belongs to the transformed picture: these keys switch to it.
            Key::Up | Key::Down | Key::Plus | Key::Minus if self.picture != 1 => {
                self.picture = 1;
                self.rebuild()?;
                return self.key(key);
            }
            Key::Up => self.rotate += 15.0,
            Key::Down => self.rotate -= 15.0,
            Key::Plus => self.scale *= 1.25,
            Key::Minus => self.scale /= 1.25,
            Key::Char('r') => {
                (self.scale, self.rotate, self.filter) = self.args;
                self.view.reset();
                self.rebuild()?;
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        self.view.pointer(input)
    }

    fn pictures(&self) -> &'static [&'static str] {
        &PICTURES
    }

    fn show_picture(&mut self, index: usize) -> Result<()> {
        self.picture = index.min(2);
        (self.scale, self.rotate, self.filter) = self.args;
        self.view.reset();
        self.rebuild()
    }

    fn picture(&self) -> Option<usize> {
        let own = (self.scale, self.rotate, self.filter) == self.args && self.view.is_identity();
        own.then_some(self.picture)
    }

    fn target(&self) -> TargetDesc {
        TargetDesc { format: FORMAT, depth: false }
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.size = (width, height);
        self.fit_view();
        Ok(())
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        // The view's zoom applies to the quad's coordinates first, then the lesson's matrix.
        let m = self.uv_matrix() * self.view.matrix();
        let quad = &self.quad;
        frame.target.record_pass(frame.cmd, Load::Clear(BACKGROUND), |cmd| {
            quad.draw(cmd, m);
            Ok(())
        })
    }
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let out = &args.common.out;
    let size = (args.size, args.size);
    // The two quad pictures, drawn by the scene the window shows.
    let mut scene = QuadScene::new(&device, args.scale, args.rotate, args.filter)?;
    for index in [0, 1] {
        scene.show_picture(index)?;
        save_png(&out.join(format!("{}.png", PICTURES[index])), &render_headless(&device, &mut scene, size, 0.0)?)?;
    }
    drop(scene);

    let noise = noise_texture(253, 131);
    let copy = render_one_to_one(&device, &noise, SamplerDesc::NEAREST)?;
    let same = copy.as_raw() == noise.as_raw();
    save_png(&out.join("01_texture_quad_1to1.png"), &copy)?;
    println!("1:1 copy of a 253x131 texture is {}", if same { "bit-exact" } else { "NOT bit-exact" });
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args: Args = lesson::parse(CONTROLS);
    let (window, common, size) = (args.window.clone(), args.common.clone(), (args.size, args.size));
    let (scale, rotate, filter) = (args.scale, args.rotate, args.filter);
    lesson::run(window, common, size, |device| QuadScene::new(device, scale, rotate, filter), || run(args))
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
