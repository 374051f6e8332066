//! # Task #7: MeshObjFile, the cube, the sphere and the house
//!
//! **Slides:** Part 3, "Mesh import" [Импорт mesh-ей], and its assignment, Task #7
//! [Задача #7]: "make a class `MeshObjFile` whose constructor takes the path of an `.obj`
//! file and loads it; load three objects: a cube, a sphere and a house."
//!
//! `MeshObjFile::new(path)` (in `engine/mesh_obj/mod.rs`) reads the file, checks every line,
//! cuts polygons into triangles (ear clipping, correct for concave ones), computes missing
//! normals and turns each distinct position/uv/normal triple into one GPU vertex. This
//! lesson loads `assets/cube.obj`, `assets/sphere.obj` and `assets/house.obj`, prints each
//! file's statistics, uploads them ([`parvo::GpuMesh`]) and draws them side by side, lit by
//! a directional light (Lambert diffuse plus Blinn-Phong specular, per pixel) and textured
//! with each material's `map_Kd`, with a depth buffer so near surfaces hide far ones.
//!
//! ## Output
//! - `out/task7_mesh_obj.png`: the cube (24 vertices for 8 positions), the sphere (its
//!   seam, the red prime meridian, shows no smeared strip; its poles no twist) and the
//!   house (the door is cut out of the concave front wall; bricks tiled by `-s 8 8`).
//! - `--render FILE`: `out/task7_mesh_obj_<name>.png`, any `.obj`, framed by its bounds.
//! - `--info FILE...`: one line of JSON per file (counts, bounds, surface area, warnings),
//!   or an error naming the file and line and exit status 1.
//!
//! ## In a window
//! `--window` shows the meshes live: drag turns the camera around them, the wheel comes
//! closer; `1`, `2`, `3` show the cube, the sphere or the house alone (framed as `--render`
//! frames one file), `0` the three again. `--render FILE --window` shows any `.obj`.
//!
//! ## Erratum
//! The slide lists the face form without texture coordinates as `f v1//vt1 ...`; the index
//! after `//` is a **normal** index: `f v1//vn1 v2//vn2 v3//vn3`.
//!
//! ## Try this
//! - `--info tests/obj/concave_l.obj`: `surface_area` is 3; tobj's fan would give 4.
//! - `--render tests/obj/star.obj`, then `--crease 0` on the sphere (`--render
//!   assets/sphere.obj` keeps its file normals; try `tests/obj/crease.obj`).
//! - Delete the `vn` lines of `assets/cube.obj` into a copy and `--render` it: the crease
//!   angle keeps the cube's edges sharp; `--crease 180` rounds them off.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use glam::{Mat4, Vec3, Vec4};
use parvo::geometry::orbit::Orbit;
use parvo::lesson::{self, save_png, CommonArgs, WindowArgs};
use parvo::mesh_obj::gpu_mesh::{load_srgb_texture_with_mips, upload_srgb_with_mips};
use parvo::mesh_obj::{MeshObjFile, ObjOptions};
use parvo::scene::{render_headless, Key, Pointer, Scene, TargetDesc};
use parvo::vulkan::commands::update_uniforms;
use parvo::vulkan::offscreen::Load;
use parvo::vulkan::shaders;
use parvo::{vk, Binding, Buffer, DescriptorSet, Device, GpuMesh, GraphicsDesc, GraphicsPipeline, Image};
use parvo::{OffscreenTarget, Result, Sampler, SamplerDesc};

/// Task #7: load OBJ meshes with MeshObjFile and draw them lit and textured.
#[derive(clap::Parser, Debug)]
#[command(about = "Task #7: MeshObjFile, the cube, the sphere and the house")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
    /// Print one line of JSON per file (statistics) and exit; non-zero if any file fails.
    #[arg(long, value_name = "FILE", num_args = 1.., conflicts_with = "render")]
    info: Vec<PathBuf>,
    /// Render this `.obj` file alone, framed by its bounds.
    #[arg(long, value_name = "FILE")]
    render: Option<PathBuf>,
    /// Crease angle in degrees for computed normals (files without smoothing groups).
    #[arg(long, default_value_t = 60.0)]
    crease: f32,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1200, value_parser = clap::value_parser!(u32).range(16..=8192))]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 450, value_parser = clap::value_parser!(u32).range(16..=8192))]
    height: u32,
}

/// The three files of Task #7, under the repository's `assets/`.
const ASSETS: [&str; 3] = ["cube.obj", "sphere.obj", "house.obj"];

/// Loads a file with `MeshObjFile` (the task's constructor, plus the crease option).
fn load(path: &Path, crease_angle_degrees: f32) -> Result<MeshObjFile> {
    let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
    MeshObjFile::with_options(path, &ObjOptions { material_dir: Some(dir), crease_angle_degrees, ..Default::default() })
}

/// A JSON string literal.
fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// One line of JSON with the statistics of `mesh`.
fn info_json(mesh: &MeshObjFile) -> String {
    let s = mesh.stats();
    let v = |v: Vec3| format!("[{},{},{}]", v.x, v.y, v.z);
    format!(
        "{{\"file\":{},\"positions\":{},\"texcoords\":{},\"normals\":{},\"faces\":{},\"vertices\":{},\"triangles\":{},\
         \"objects\":{},\"groups\":{},\"materials\":{},\"concave_faces\":{},\"warnings\":{},\"surface_area\":{},\
         \"bounds_min\":{},\"bounds_max\":{},\"load_ms\":{:.3}}}",
        json_string(mesh.name()),
        s.positions,
        s.texcoords,
        s.normals,
        s.faces,
        s.vertices,
        s.triangles,
        s.objects,
        s.groups,
        mesh.materials().len(),
        s.concave_faces,
        mesh.warnings().len(),
        s.surface_area,
        v(s.bounds_min),
        v(s.bounds_max),
        s.load_time.as_secs_f64() * 1e3
    )
}

/// `--info`: a JSON line per file on stdout, an error per failing file on stderr.
/// Returns whether every file loaded.
fn print_info(files: &[PathBuf], crease: f32) -> bool {
    let mut ok = true;
    for f in files {
        match load(f, crease) {
            Ok(mesh) => {
                for w in mesh.warnings() {
                    eprintln!("{w}");
                }
                println!("{}", info_json(&mesh));
            }
            Err(e) => {
                eprintln!("error: {e}");
                ok = false;
            }
        }
    }
    ok
}

/// The camera and light, as `mesh_common.glsl`'s `Frame` block (std140: four-float rows).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct FrameBlock {
    view_proj: [[f32; 4]; 4],
    camera_position: [f32; 4],
    light_direction: [f32; 4],
    light_color: [f32; 4],
}

/// The per-draw push constants (128 bytes, see `mesh_common.glsl`).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    model: [[f32; 4]; 4],
    diffuse: [f32; 4],
    specular: [f32; 4],
    uv_transform: [f32; 4],
    flags: [u32; 4],
}

/// A material ready to draw: its descriptor set (frame block + texture) and constants.
struct DrawMaterial {
    set: DescriptorSet,
    diffuse: [f32; 4],
    specular: [f32; 4],
    uv_transform: [f32; 4],
    textured: bool,
}

/// Where each mesh goes: centred, scaled so its largest side is 1.4 long (it then fits a
/// slot even when turned), turned by `yaw` degrees about the vertical, and placed in slot
/// `i` of `n` from left to right.
fn model_matrix(mesh: &MeshObjFile, i: usize, n: usize, yaw: f32) -> Mat4 {
    let s = mesh.stats();
    let centre = (s.bounds_min + s.bounds_max) * 0.5;
    let radius = ((s.bounds_max - s.bounds_min).max_element() / 1.4).max(1e-6);
    let x = (i as f32 - (n as f32 - 1.0) * 0.5) * 2.3;
    Mat4::from_translation(Vec3::new(x, 0.0, 0.0))
        * Mat4::from_rotation_y(yaw.to_radians())
        * Mat4::from_scale(Vec3::splat(1.0 / radius))
        * Mat4::from_translation(-centre)
}

/// The camera of the picture: 30° vertical field of view, far enough back that `n` unit
/// spheres side by side (2.3 apart) fit both across and up, looking slightly down; or, once
/// the window's orbit has moved, from the orbit. Returns the block and the eye's distance.
fn frame_block(n: usize, (width, height): (u32, u32), orbit: Option<&Orbit>) -> FrameBlock {
    let fov = 30f32.to_radians();
    let aspect = width as f32 / height as f32;
    let half_w = (n as f32 - 1.0) * 1.15 + 1.1;
    let distance = (1.15 / (fov * 0.5).tan()).max(half_w / ((fov * 0.5).tan() * aspect)) + 1.0;
    let (eye, d) = match orbit {
        Some(o) => (o.eye(Vec3::ZERO), o.distance as f32),
        None => (Vec3::new(0.0, 0.35, 1.0).normalize() * distance, distance),
    };
    let view = glam::camera::rh::view::look_at_mat4(eye, Vec3::ZERO, Vec3::Y);
    // glam's Vulkan projection: depth 0..1 and y pointing down, as Vulkan's clip space. The
    // near and far planes follow the eye's distance, so a closer orbit still sees everything.
    let proj = glam::camera::rh::proj::vulkan::perspective(fov, aspect, d * 0.2, d * 3.0);
    FrameBlock {
        view_proj: (proj * view).to_cols_array_2d(),
        camera_position: eye.extend(1.0).to_array(),
        // Towards the light: from the upper left, in front.
        light_direction: Vec3::new(-0.45, 0.75, 0.5).normalize().extend(0.0).to_array(),
        light_color: Vec4::new(1.0, 0.97, 0.92, 0.18).to_array(),
    }
}

/// The orbit that starts where [`frame_block`]'s picture camera is.
fn picture_orbit(n: usize, size: (u32, u32)) -> Orbit {
    let eye = Vec3::from_slice(&frame_block(n, size, None).camera_position[..3]);
    let pitch = f64::from(eye.y.atan2(eye.z)).to_degrees();
    let d = f64::from(eye.length());
    Orbit::new(0.0, pitch, d, (0.3 * d, 3.0 * d))
}

/// The meshes on the GPU, ready to draw from any camera: the lesson's whole draw (materials,
/// textures, pipelines, model matrices), made once.
struct MeshDraw {
    gpu: Vec<(GpuMesh, Vec<DrawMaterial>)>,
    pipelines: Vec<(bool, GraphicsPipeline)>,
    models: Vec<Mat4>,
    frame_buffer: Arc<Buffer>,
    count: usize,
    device: Arc<Device>,
}

/// The sky behind the meshes.
const SKY: [f32; 4] = [0.55, 0.62, 0.7, 1.0];

impl MeshDraw {
    /// Uploads `meshes` with their materials and textures and builds the pipelines, for a
    /// picture of `size` (the frame block's first contents).
    fn new(device: &Arc<Device>, meshes: &[&MeshObjFile], size: (u32, u32)) -> Result<Self> {
        let n = meshes.len().max(1);
        // TRANSFER_DST too: the window replaces the block every frame (`record`).
        let frame_buffer = Arc::new(Buffer::with_data(
            device,
            "task 7 frame",
            vk::BufferUsageFlags::UNIFORM_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            &[frame_block(n, size, None)],
        )?);
        // Repeat addressing: texture coordinates outside 0..1 tile (slides, Part 1, topic 5);
        // trilinear filtering, because tiled bricks are minified several times.
        let sampler = Sampler::new(
            device,
            "task 7 sampler",
            SamplerDesc::LINEAR_MIPMAP_LINEAR.with_address(vk::SamplerAddressMode::REPEAT),
        )?;
        let white = upload_srgb_with_mips(device, "white", &image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4])))?;

        // Textures, loaded once per file (the house's walls and chimney share one).
        let mut textures: Vec<(PathBuf, Arc<Image>)> = Vec::new();
        let mut gpu = Vec::new();
        for mesh in meshes {
            let mut materials = Vec::new();
            // Index len(): faces with no material (or an unknown one) draw in light grey.
            for m in mesh.materials().iter().map(Some).chain([None]) {
                let tex = m.and_then(|m| m.diffuse_texture.as_ref());
                let textured = tex.is_some() && mesh.uvs().is_some();
                let image = match tex.filter(|_| textured) {
                    Some(t) => {
                        if !textures.iter().any(|(p, _)| *p == t.path) {
                            let image = load_srgb_texture_with_mips(device, &t.path)?;
                            textures.push((t.path.clone(), image));
                        }
                        textures.iter().find(|(p, _)| *p == t.path).map_or(&white, |(_, i)| i)
                    }
                    None => &white,
                };
                let set = DescriptorSet::new(
                    device,
                    "task 7 material",
                    &[
                        Binding::Uniform {
                            buffer: frame_buffer.clone(),
                            stages: vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                        },
                        Binding::fragment_texture(image, &sampler),
                    ],
                )?;
                let default_kd = if textured { [1.0; 3] } else { [0.8; 3] };
                let kd = m.and_then(|m| m.diffuse).unwrap_or(default_kd);
                let ks = m.and_then(|m| m.specular).unwrap_or([0.2; 3]);
                let ns = m.and_then(|m| m.shininess).unwrap_or(32.0);
                let o = tex.map(|t| t.options.clone()).unwrap_or_default();
                materials.push(DrawMaterial {
                    set,
                    diffuse: [kd[0], kd[1], kd[2], 1.0],
                    specular: [ks[0], ks[1], ks[2], ns],
                    uv_transform: [o.scale[0], o.scale[1], o.offset[0], o.offset[1]],
                    textured,
                });
            }
            gpu.push((GpuMesh::upload(device, mesh)?, materials));
        }

        // One pipeline per vertex layout (with and without UVs). Every material's set has the
        // same bindings, so any of their layouts is compatible with the pipeline's.
        let mut pipelines: Vec<(bool, GraphicsPipeline)> = Vec::new();
        for (mesh, materials) in &gpu {
            if pipelines.iter().any(|(uv, _)| *uv == mesh.has_uvs()) {
                continue;
            }
            let Some(first) = materials.first() else { continue };
            let set_layouts = [first.set.layout];
            let vert = if mesh.has_uvs() { shaders::MESH_VERT_UV } else { shaders::MESH_VERT_NOUV };
            let desc = GraphicsDesc {
                vertex_layout: Some(mesh.layout),
                set_layouts: &set_layouts,
                push_constant_bytes: std::mem::size_of::<Push>() as u32,
                depth_format: Some(OffscreenTarget::DEPTH_FORMAT),
                // No culling: parvo's assets wind every face counter-clockwise seen from outside,
                // but files from elsewhere often mix windings (and `--render` takes any file). The
                // depth test hides the far side; mesh.frag lights back faces from their side.
                cull_mode: vk::CullModeFlags::NONE,
                ..GraphicsDesc::new("task 7 mesh", vert, shaders::MESH_FRAG, vk::Format::R8G8B8A8_SRGB)
            };
            pipelines.push((mesh.has_uvs(), GraphicsPipeline::new(device, &desc)?));
        }

        let yaws = |i: usize| if n == 3 { [-30.0, 200.0, -32.0][i] } else { -30.0 };
        let models: Vec<Mat4> = meshes.iter().enumerate().map(|(i, m)| model_matrix(m, i, n, yaws(i))).collect();
        Ok(MeshDraw { gpu, pipelines, models, frame_buffer, count: n, device: device.clone() })
    }

    /// Records, outside a render pass, the frame block replaced by `block` (in the command
    /// stream, so one buffer serves every frame in flight), then the pass that draws the meshes.
    fn record(&self, cmd: vk::CommandBuffer, target: &OffscreenTarget, block: &FrameBlock) -> Result<()> {
        update_uniforms(&self.device, cmd, &self.frame_buffer, block);
        let device = &self.device;
        target.record_pass(cmd, Load::Clear(SKY), |cmd| {
            // Draws grouped by pipeline, each pipeline bound once (the GPU vendors' advice: sort
            // draws by pipeline); a material change binds only its descriptor set. The surfaces
            // are opaque and depth-tested, so the order does not change the picture.
            for (has_uvs, pipeline) in &self.pipelines {
                pipeline.bind(cmd, None);
                for (i, (mesh, materials)) in
                    self.gpu.iter().enumerate().filter(|(_, (mesh, _))| mesh.has_uvs() == *has_uvs)
                {
                    mesh.bind(device, cmd);
                    for part in &mesh.parts {
                        let m = &materials[part.material.unwrap_or(materials.len() - 1)];
                        pipeline.bind_set(cmd, m.set.set);
                        pipeline.push(
                            cmd,
                            &Push {
                                model: self.models[i].to_cols_array_2d(),
                                diffuse: m.diffuse,
                                specular: m.specular,
                                uv_transform: m.uv_transform,
                                flags: [u32::from(m.textured), 0, 0, 0],
                            },
                        );
                        mesh.draw_part(device, cmd, part);
                    }
                }
            }
            Ok(())
        })
    }
}

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("0", "the three meshes side by side"),
    ("1/2/3", "the cube, the sphere or the house alone"),
    ("r", "back to the picture's camera"),
    ("drag", "turn the camera around the meshes"),
    ("wheel", "closer / further"),
];

/// Task #7 as a scene: the loaded files, which of them is shown, and the camera.
struct MeshScene {
    meshes: Vec<MeshObjFile>,
    /// `None`: all of them side by side; `Some(i)`: file `i` alone.
    shown: Option<usize>,
    /// Whether the files are the three assets (so `1`..`3` pick one).
    assets: bool,
    draw: MeshDraw,
    /// `None` until the first drag or wheel: the picture's own camera.
    orbit: Option<Orbit>,
    size: (u32, u32),
    device: Arc<Device>,
}

impl MeshScene {
    fn new(device: &Arc<Device>, meshes: Vec<MeshObjFile>, assets: bool, size: (u32, u32)) -> Result<Self> {
        let refs: Vec<&MeshObjFile> = meshes.iter().collect();
        let draw = MeshDraw::new(device, &refs, size)?;
        Ok(MeshScene { meshes, shown: None, assets, draw, orbit: None, size, device: device.clone() })
    }

    fn rebuild(&mut self) -> Result<()> {
        let refs: Vec<&MeshObjFile> = match self.shown {
            Some(i) => vec![&self.meshes[i]],
            None => self.meshes.iter().collect(),
        };
        self.draw = MeshDraw::new(&self.device, &refs, self.size)?;
        self.orbit = None;
        Ok(())
    }
}

impl Scene for MeshScene {
    fn name(&self) -> &str {
        "task7_mesh_obj"
    }

    fn status(&self) -> String {
        // The files' names without folder and extension: "cube + sphere + house".
        let stem = |m: &MeshObjFile| {
            Path::new(m.name()).file_stem().map_or_else(|| m.name().to_string(), |s| s.to_string_lossy().into_owned())
        };
        let names: Vec<String> = match self.shown {
            Some(i) => vec![stem(&self.meshes[i])],
            None => self.meshes.iter().map(stem).collect(),
        };
        let camera = if self.orbit.is_some() { "your camera" } else { "the picture's camera" };
        format!("{}, {camera}", names.join(" + "))
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        let shown = match key {
            Key::Char('0') => None,
            Key::Char(c @ '1'..='3') if self.assets => Some(c as usize - '1' as usize),
            Key::Char('r') => {
                self.orbit = None;
                return Ok(true);
            }
            _ => return Ok(false),
        };
        self.shown = shown;
        self.rebuild()?;
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        let (n, size) = (self.draw.count, self.size);
        self.orbit.get_or_insert_with(|| picture_orbit(n, size)).pointer(input)
    }

    fn pictures(&self) -> &'static [&'static str] {
        if self.assets {
            &["task7_mesh_obj"]
        } else {
            &[]
        }
    }

    fn show_picture(&mut self, _index: usize) -> Result<()> {
        self.shown = None;
        self.rebuild()
    }

    fn picture(&self) -> Option<usize> {
        (self.assets && self.shown.is_none() && self.orbit.is_none()).then_some(0)
    }

    fn target(&self) -> TargetDesc {
        TargetDesc { format: vk::Format::R8G8B8A8_SRGB, depth: true }
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.size = (width, height);
        Ok(())
    }

    fn record(&mut self, frame: &mut parvo::scene::Frame<'_>) -> Result<()> {
        let block = frame_block(self.draw.count, frame.target.size(), self.orbit.as_ref());
        self.draw.record(frame.cmd, frame.target, &block)
    }
}

fn print_stats(mesh: &MeshObjFile) {
    let s = mesh.stats();
    println!(
        "{}: {} positions, {} texcoords, {} normals -> {} vertices, {} triangles, {} objects, {} materials; \
         bounds {:.2?}..{:.2?}; area {:.3}; loaded in {:.2} ms",
        mesh.name(),
        s.positions,
        s.texcoords,
        s.normals,
        s.vertices,
        s.triangles,
        s.objects,
        mesh.materials().len(),
        s.bounds_min.to_array(),
        s.bounds_max.to_array(),
        s.surface_area,
        s.load_time.as_secs_f64() * 1e3
    );
    for w in mesh.warnings() {
        eprintln!("{w}");
    }
}

fn main() -> ExitCode {
    let args: Args = lesson::parse(CONTROLS);
    if !args.info.is_empty() {
        return if print_info(&args.info, args.crease) { ExitCode::SUCCESS } else { ExitCode::FAILURE };
    }
    let (files, out_name): (Vec<PathBuf>, String) = match &args.render {
        Some(f) => {
            let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "mesh".into());
            (vec![f.clone()], format!("task7_mesh_obj_{stem}.png"))
        }
        // Found from the crate root, so the program runs from any folder.
        None => (ASSETS.iter().map(|a| lesson::asset(a)).collect(), "task7_mesh_obj.png".into()),
    };
    let assets = args.render.is_none();
    let (window, common, size) = (args.window.clone(), args.common.clone(), (args.width, args.height));
    let crease = args.crease;
    let load_all = move || -> Result<Vec<MeshObjFile>> {
        let meshes = files.iter().map(|f| load(f, crease)).collect::<Result<Vec<_>>>()?;
        meshes.iter().for_each(print_stats);
        Ok(meshes)
    };
    let load_for_window = load_all.clone();
    lesson::run(
        window,
        common,
        size,
        |device| MeshScene::new(device, load_for_window()?, assets, size),
        || {
            let meshes = load_all()?;
            let device = args.common.open_device()?;
            let mut scene = MeshScene::new(&device, meshes, assets, size)?;
            save_png(&args.common.out.join(out_name), &render_headless(&device, &mut scene, size, 0.0)?)?;
            drop(scene);
            lesson::finish(&device)
        },
    )
}

#[cfg(test)]
mod tests {
    //! Task #7: the screenshot of the three assets, `--info`'s JSON, and validation.

    use super::*;
    use std::path::{Path, PathBuf};

    use parvo::measure::metrics::flip_mean;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::MeshObjFile;

    /// Draws `meshes` side by side into a `width`×`height` image (see the module docs).
    fn render(device: &Arc<Device>, meshes: &[&MeshObjFile], size: (u32, u32)) -> Result<image::RgbaImage> {
        let mut scene = MeshScene::new(device, meshes.iter().map(|m| (*m).clone()).collect(), false, size)?;
        render_headless(device, &mut scene, size, 0.0)
    }

    fn root() -> &'static Path {
        Path::new(env!("CARGO_MANIFEST_DIR"))
    }

    fn assets() -> Vec<MeshObjFile> {
        ASSETS.iter().map(|a| load(&lesson::asset(a), 60.0).unwrap()).collect()
    }

    /// The lesson's picture at its default size.
    ///
    /// Threshold: lit, textured, trilinear-filtered meshes on lavapipe, byte-identical run to
    /// run on one machine; other CPUs may differ by a few levels in a few pixels (REFERENCES.md),
    /// which a mean FLIP of 0.02 allows. A missing object, a flipped texture or broken normals
    /// change whole regions and give a mean above 0.05 (checked below with the objects swapped).
    #[test]
    fn screenshot() {
        let device = lavapipe();
        let meshes = assets();
        let refs: Vec<&MeshObjFile> = meshes.iter().collect();
        let img = render(&device, &refs, (1200, 450)).unwrap();
        let t = Thresholds { mean: 0.02, percentile: Some((0.99, 0.3)) };
        check_screenshot("task7_mesh_obj", &img, t);
        // The threshold is not blind: the house and the cube swapped is far above it.
        let swapped = [refs[2], refs[1], refs[0]];
        let other = render(&device, &swapped, (1200, 450)).unwrap();
        let m = flip_mean(&img, &other);
        assert!(m > 3.0 * t.mean, "swapping two meshes scores only {m}");
        assert_clean(&device);
    }

    /// The slide's sample quad, texture coordinates −5 to 5: with repeat addressing the brick
    /// texture tiles 10×10 over its two triangles. Threshold as above; the same quad with the
    /// coordinates clamped to 0..1 (one brick tile stretched over the quad) is far above it.
    #[test]
    fn tiled_quad() {
        let device = lavapipe();
        let quad = load(&lesson::asset("tiled_quad.obj"), 60.0).unwrap();
        let img = render(&device, &[&quad], (320, 320)).unwrap();
        let t = Thresholds { mean: 0.02, percentile: Some((0.99, 0.3)) };
        check_screenshot("task7_tiled_quad", &img, t);
        let text =
            std::fs::read_to_string(lesson::asset("tiled_quad.obj")).unwrap().replace("-5", "0").replace(" 5", " 1");
        let options =
            ObjOptions { material_dir: Some(lesson::asset("")), crease_angle_degrees: 60.0, ..Default::default() };
        let once = MeshObjFile::from_bytes(text.as_bytes(), "untiled quad", &options).unwrap();
        let m = flip_mean(&img, &render(&device, &[&once], (320, 320)).unwrap());
        assert!(m > 3.0 * t.mean, "one tile instead of ten scores only {m}");
        assert_clean(&device);
    }

    /// A cube with a real unwrap (`assets/unwrapped_cube.obj`, the six faces as a cross on one
    /// texture with its UV layout drawn over it): seen from above the front-right corner, the
    /// front shows one pip on red, the top three on green, the right two on orange. Threshold
    /// as above; the same cube with the v of every texture coordinate unflipped (the classic
    /// OBJ mistake: the top face then shows the bottom's four pips) is far above it.
    #[test]
    fn unwrapped_cube() {
        let device = lavapipe();
        let cube = load(&lesson::asset("unwrapped_cube.obj"), 60.0).unwrap();
        let img = render(&device, &[&cube], (320, 320)).unwrap();
        let t = Thresholds { mean: 0.02, percentile: Some((0.99, 0.3)) };
        check_screenshot("task7_unwrapped_cube", &img, t);
        let text = std::fs::read_to_string(lesson::asset("unwrapped_cube.obj")).unwrap();
        let unflipped: String = text
            .lines()
            .map(|l| match l.strip_prefix("vt ").map(|r| r.split(' ').collect::<Vec<_>>()) {
                Some(uv) => format!("vt {} {}\n", uv[0], 1.0 - uv[1].parse::<f32>().unwrap()),
                None => format!("{l}\n"),
            })
            .collect();
        let dir = lesson::asset("");
        let options = ObjOptions { material_dir: Some(dir), crease_angle_degrees: 60.0, ..Default::default() };
        let wrong = MeshObjFile::from_bytes(unflipped.as_bytes(), "unflipped cube", &options).unwrap();
        let wrong = render(&device, &[&wrong], (320, 320)).unwrap();
        let m = flip_mean(&img, &wrong);
        assert!(m > 3.0 * t.mean, "an unflipped v scores only {m}");
        assert_clean(&device);
    }

    /// Something is drawn where each mesh is, and the background stays where none is.
    #[test]
    fn each_mesh_covers_its_slot() {
        let device = lavapipe();
        let meshes = assets();
        let refs: Vec<&MeshObjFile> = meshes.iter().collect();
        let img = render(&device, &refs, (600, 225)).unwrap();
        let background = *img.get_pixel(2, 2);
        for x in [100, 300, 500] {
            assert_ne!(*img.get_pixel(x, 112), background, "nothing drawn at x = {x}");
        }
        assert_eq!(*img.get_pixel(300, 5), background);
        assert_clean(&device);
    }

    #[test]
    fn info_json_has_the_counts() {
        let m = load(&root().join("tests/obj/concave_l.obj"), 60.0).unwrap();
        let line = info_json(&m);
        for field in [
            "\"positions\":6",
            "\"texcoords\":0",
            "\"normals\":0",
            "\"vertices\":6",
            "\"triangles\":4",
            "\"objects\":1",
            "\"warnings\":0",
            "\"surface_area\":3,",
        ] {
            assert!(line.contains(field), "{field} missing in {line}");
        }
        assert!(!line.contains('\n'));
        let cube = load(&root().join("assets/cube.obj"), 60.0).unwrap();
        assert!(info_json(&cube).contains("\"vertices\":24,\"triangles\":12,\"objects\":1"));
    }

    #[test]
    fn info_reports_failure_for_a_bad_file() {
        let good = root().join("tests/obj/quad_lf.obj");
        assert!(print_info(std::slice::from_ref(&good), 60.0));
        let bad: Vec<PathBuf> = vec![good, root().join("tests/obj/bad/nan.obj")];
        assert!(!print_info(&bad, 60.0));
    }
}
