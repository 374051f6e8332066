//! Lesson 02's scene: an icosphere with no texture coordinates of its own, given them two
//! ways (slides Part 1, topic 4, "Projected texture coordinates"):
//!
//! - **on the CPU**: every vertex gets (u, v) from a planar, cylindrical or spherical
//!   projection ([`crate::geometry::uv_projection`]), with the seam's vertices duplicated
//!   (`split_seam`) so no triangle interpolates u from 0.99 back to 0.01. The vertex layout
//!   is written out by hand here (position and uv), as lesson 02 teaches it;
//! - **per pixel**: the fragment shader computes (u, v) from the interpolated direction
//!   (`shaders-glsl/sphere_projected.frag`), in three variants: naive `texture()` (a line of
//!   the smallest mip along the seam), `textureGrad` with the derivatives of a continuous
//!   parameter, and Tarini's two-u trick ([`PerPixel`]).
//!
//! A level-coded texture (each mip level one flat colour, [`LEVEL_COLOURS`]) shows which
//! level every pixel read. [`ProjectionPass`] records either into a pass the caller owns:
//! lesson 02 draws its labelled pictures (in a window or as PNGs) from it, panel by panel;
//! [`ProjectionScene`] draws one per-pixel view into a target of its own, for the seam counts
//! of the lesson and the texture-coordinate report, which also times each variant.

use std::sync::Arc;

use ash::vk;
use glam::{Vec2, Vec3};

use crate::error::Result;
use crate::geometry::camera::Camera;
use crate::geometry::icosphere::Icosphere;
use crate::geometry::uv_projection::{project_all, split_seam, Projection};
use crate::geometry::vertex::VertexLayout;
use crate::texture::{self, mip_chain::FilterMode};
use crate::vulkan::buffer::Buffer;
use crate::vulkan::commands::draw_indexed;
use crate::vulkan::descriptors::{Binding, DescriptorSet};
use crate::vulkan::device::Device;
use crate::vulkan::image::ImageDesc;
use crate::vulkan::offscreen::OffscreenTarget;
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::sampler::{Sampler, SamplerDesc};
use crate::vulkan::shaders;

/// The per-pixel variants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PerPixel {
    /// `texture()` with u from atan2: the seam line.
    Naive,
    /// `textureGrad()` with derivatives of the direction.
    Grad,
    /// Tarini's two-u trick.
    Tarini,
}

impl PerPixel {
    /// All variants.
    pub const ALL: [PerPixel; 3] = [PerPixel::Naive, PerPixel::Grad, PerPixel::Tarini];
    fn shader(self) -> &'static [u32] {
        match self {
            PerPixel::Naive => shaders::SPHERE_PROJECTED_FRAG_NAIVE,
            PerPixel::Grad => shaders::SPHERE_PROJECTED_FRAG_GRAD,
            PerPixel::Tarini => shaders::SPHERE_PROJECTED_FRAG_TARINI,
        }
    }
}

/// A 256×256 "UV grid": 8×8 cells, hue from u, brightness alternating, thin light lines.
pub fn grid_texture() -> image::RgbaImage {
    image::RgbaImage::from_fn(256, 256, |x, y| {
        // Light lines through the cell centres (not on the cell borders, so that u = 0, the
        // seam, is an ordinary colour boundary and the seam artefact is not mistaken for a line).
        if x % 32 == 16 || y % 32 == 16 {
            return image::Rgba([235, 235, 235, 255]);
        }
        let hue = (x / 32) as f32 / 8.0;
        let dark = ((x / 32) + (y / 32)) % 2 == 0;
        let k = if dark { 0.55 } else { 1.0 };
        let c = |phase: f32| {
            let v = 0.5 + 0.5 * (std::f32::consts::TAU * (hue + phase)).cos();
            (255.0 * k * (0.25 + 0.75 * v)) as u8
        };
        image::Rgba([c(0.0), c(1.0 / 3.0), c(2.0 / 3.0), 255])
    })
}

/// Colours of mip levels 0..=8 for the level-coded texture. The red channel is 28·level, so a
/// test can read the level back from a pixel; green and blue make neighbours distinct.
pub const LEVEL_COLOURS: [[u8; 3]; 9] = [
    [0, 90, 200],
    [28, 170, 230],
    [56, 200, 120],
    [84, 230, 40],
    [112, 170, 20],
    [140, 110, 10],
    [168, 60, 60],
    [196, 20, 140],
    [224, 224, 224],
];

/// Reads the mip level back from a pixel of the level-coded image.
pub fn level_of(pixel: image::Rgba<u8>) -> u32 {
    ((f32::from(pixel[0]) / 28.0).round() as u32).min(8)
}

/// The colour format of every projection picture: the level-coded texture must reach the
/// image as stored (a test reads the level back from the red channel), so no sRGB encoding.
pub const PROJECTION_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The three CPU projections of lesson 02, in the order of its picture.
pub fn projections() -> [Projection; 3] {
    [
        Projection::Planar { min: Vec2::splat(-1.0), max: Vec2::splat(1.0) },
        Projection::Cylindrical { y_min: -1.0, y_max: 1.0 },
        Projection::Spherical,
    ]
}

/// An icosphere with CPU-projected UVs on the GPU: positions and (u, v) interleaved.
struct CpuMesh {
    vertices: Buffer,
    indices: Buffer,
    count: u32,
}

/// The lesson's GPU resources, made once: the two textures, the CPU-UV pipeline and the three
/// per-pixel ones, the icosphere's positions for the per-pixel path and, for each of the three
/// projections, its mesh with and without the seam split. Records into a pass the caller
/// owns ([`ProjectionPass::record_cpu`], [`ProjectionPass::record_per_pixel`]) over a
/// [`PROJECTION_FORMAT`] target with depth, so lesson 02's window and its PNGs draw the same.
pub struct ProjectionPass {
    // Drop order: pipelines, then sets (which keep the samplers and images alive), then buffers.
    mesh_pipeline: GraphicsPipeline,
    per_pixel: Vec<GraphicsPipeline>,
    grid_set: DescriptorSet,
    level_set: DescriptorSet,
    /// The icosphere's positions and indices, for the per-pixel path (which reads nothing else).
    sphere_positions: Buffer,
    sphere_indices: Buffer,
    sphere_index_count: u32,
    /// Per projection of [`projections`]: the mesh with the seam split (`[0]`) and without (`[1]`).
    cpu: Vec<[CpuMesh; 2]>,
    device: Arc<Device>,
}

/// Push constants of the lesson's shaders.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    clip_from_object: [[f32; 4]; 4],
    light: [f32; 4],
}

/// The light direction (world = object space: the spheres are not rotated): upper left, in
/// front of the default view.
const LIGHT: [f32; 3] = [-0.4, 0.6, 0.7];

/// Where the CPU-projection pictures are seen from: in front and above, so the north pole shows.
pub const PROJECTION_EYE: Vec3 = Vec3::new(0.0, 1.6, 2.6);

/// Where the per-pixel pictures are seen from: behind the sphere (−z), where the seam is.
pub const SEAM_EYE: Vec3 = Vec3::new(0.0, 1.0, -2.8);

/// The seam view's roll: the GPU takes derivatives per 2×2 pixel quad, so a seam that runs
/// exactly along a quad boundary hides the problem; slanted by 12°, it crosses quads at every size.
const SEAM_ROLL_DEG: f32 = 12.0;

/// The lesson's camera at `eye`, looking at the sphere's centre with `up`, for an image of
/// `aspect` (width over height).
pub fn camera(eye: Vec3, up: Vec3, aspect: f32) -> Camera {
    Camera { eye, target: Vec3::ZERO, up, fov_y: 0.75, aspect, near: 0.1, far: 10.0 }
}

/// The "up" of the seam view, rolled by 12°.
pub fn seam_up() -> Vec3 {
    let roll = SEAM_ROLL_DEG.to_radians();
    Vec3::new(roll.sin(), roll.cos(), 0.0)
}

/// The camera of the per-pixel pictures: behind the sphere, where the seam is, rolled by 12°.
pub fn seam_camera(aspect: f32) -> Camera {
    camera(SEAM_EYE, seam_up(), aspect)
}

impl ProjectionPass {
    /// Uploads the textures (with full mip chains), builds the pipelines and the meshes.
    pub fn new(device: &Arc<Device>) -> Result<Self> {
        let unorm = PROJECTION_FORMAT;
        // The grid with its full mip chain; UNORM, so each level is a plain average.
        let (grid_image, _) = texture::upload_with_mips(
            device,
            "uv grid",
            &grid_texture(),
            unorm,
            FilterMode::Unorm,
            vk::ImageUsageFlags::empty(),
        )?;
        // 9 levels for 256×256: 256, 128, ..., 1. The level-coded texture has as many, each
        // filled with its own colour.
        let levels_n = grid_image.desc.mip_levels;
        let desc = ImageDesc {
            mip_levels: levels_n,
            ..ImageDesc::new_2d("level-coded", 256, 256, unorm, vk::ImageUsageFlags::SAMPLED)
        };
        let coded: Vec<Vec<u8>> = (0..levels_n)
            .map(|l| {
                let side = (256 >> l) as usize;
                let [r, g, b] = LEVEL_COLOURS[l as usize];
                [r, g, b, 255].repeat(side * side)
            })
            .collect();
        let level_image = texture::upload(device, desc, &coded.iter().map(|l| l.as_slice()).collect::<Vec<_>>())?;
        // Trilinear with REPEAT: u = 1.02 (a duplicated seam vertex) reads u = 0.02.
        let trilinear = Sampler::new(
            device,
            "trilinear repeat",
            SamplerDesc::LINEAR_MIPMAP_LINEAR.with_address(vk::SamplerAddressMode::REPEAT),
        )?;
        // The level-coded texture must show one level per pixel: nearest level, nearest texel.
        let nearest = Sampler::new(
            device,
            "nearest level",
            SamplerDesc::NEAREST_MIPMAP_NEAREST.with_address(vk::SamplerAddressMode::REPEAT),
        )?;
        let frag = vk::ShaderStageFlags::FRAGMENT;
        let grid_set = DescriptorSet::new(
            device,
            "grid",
            &[Binding::Texture { image: grid_image.clone(), sampler: trilinear.clone(), stages: frag }],
        )?;
        let level_set = DescriptorSet::new(
            device,
            "levels",
            &[Binding::Texture { image: level_image.clone(), sampler: nearest.clone(), stages: frag }],
        )?;

        let base = |name, vs, fs| GraphicsDesc {
            set_layouts: std::slice::from_ref(&grid_set.layout),
            push_constant_bytes: std::mem::size_of::<Push>() as u32,
            depth_format: Some(OffscreenTarget::DEPTH_FORMAT),
            cull_mode: vk::CullModeFlags::BACK,
            ..GraphicsDesc::new(name, vs, fs, unorm)
        };
        let mesh_pipeline = GraphicsPipeline::new(
            device,
            &GraphicsDesc {
                // The CPU-projected meshes: position and uv, interleaved ([f32; 5] per vertex).
                vertex_layout: Some(VertexLayout::POSITION_UV),
                ..base("mesh with CPU uvs", shaders::MESH_UV_VERT, shaders::MESH_UV_FRAG)
            },
        )?;
        // The per-pixel path reads only the position: no uv attribute at all.
        let per_pixel = PerPixel::ALL
            .iter()
            .map(|v| {
                GraphicsPipeline::new(
                    device,
                    &GraphicsDesc {
                        vertex_layout: Some(VertexLayout::POSITION),
                        ..base("per-pixel spherical uv", shaders::SPHERE_PROJECTED_VERT, v.shader())
                    },
                )
            })
            .collect::<Result<Vec<_>>>()?;
        let sphere = Icosphere::new(4)?;
        let positions: Vec<f32> = sphere.positions.iter().flat_map(|p| p.to_array()).collect();
        let sphere_positions =
            Buffer::with_data(device, "icosphere positions", vk::BufferUsageFlags::VERTEX_BUFFER, &positions)?;
        let sphere_indices =
            Buffer::with_data(device, "icosphere indices", vk::BufferUsageFlags::INDEX_BUFFER, &sphere.indices)?;
        let cpu = projections()
            .iter()
            .map(|&p| Ok([cpu_mesh(device, &sphere, p, true)?, cpu_mesh(device, &sphere, p, false)?]))
            .collect::<Result<Vec<_>>>()?;
        Ok(ProjectionPass {
            mesh_pipeline,
            per_pixel,
            grid_set,
            level_set,
            sphere_positions,
            sphere_indices,
            sphere_index_count: sphere.indices.len() as u32,
            cpu,
            device: device.clone(),
        })
    }

    fn push(camera: &Camera, lit: bool) -> Push {
        // The light comes from the camera's side of the sphere (upper left of the view), so
        // the back views of the seam are lit too.
        let l = Vec3::from(LIGHT);
        let l = if camera.eye.z < 0.0 { Vec3::new(-l.x, l.y, -l.z) } else { l }.normalize();
        Push {
            clip_from_object: camera.view_proj().to_cols_array_2d(),
            light: [l.x, l.y, l.z, if lit { 1.0 } else { 0.0 }],
        }
    }

    /// Inside a pass: the icosphere whose UVs come from projection `index` of
    /// [`projections`] on the CPU, seam vertices duplicated if `split` (a plane does not wrap
    /// around, so its two meshes are the same), lit, seen by `camera`.
    pub fn record_cpu(&self, cmd: vk::CommandBuffer, index: usize, split: bool, camera: &Camera) {
        let mesh = &self.cpu[index.min(self.cpu.len() - 1)][usize::from(!split)];
        self.mesh_pipeline.bind(cmd, Some(self.grid_set.set));
        self.mesh_pipeline.push(cmd, &Self::push(camera, true));
        draw_indexed(&self.device, cmd, &mesh.vertices, &mesh.indices, mesh.count);
    }

    /// Inside a pass: the icosphere with its spherical (u, v) computed per pixel by `variant`;
    /// with `level_coded` the texture shows which mip level each pixel read, unlit.
    pub fn record_per_pixel(&self, cmd: vk::CommandBuffer, variant: PerPixel, level_coded: bool, camera: &Camera) {
        let pipeline = &self.per_pixel[PerPixel::ALL.iter().position(|&v| v == variant).unwrap_or(0)];
        let set = if level_coded { &self.level_set } else { &self.grid_set };
        pipeline.bind(cmd, Some(set.set));
        pipeline.push(cmd, &Self::push(camera, !level_coded));
        draw_indexed(&self.device, cmd, &self.sphere_positions, &self.sphere_indices, self.sphere_index_count);
    }
}

/// The icosphere with UVs from `projection`, its seam split if `split` (except the plane's).
fn cpu_mesh(device: &Arc<Device>, sphere: &Icosphere, projection: Projection, split: bool) -> Result<CpuMesh> {
    let mut positions = sphere.positions.clone();
    let mut indices = sphere.indices.clone();
    let mut uvs: Vec<Vec2> = project_all(&positions, projection);
    // A plane does not wrap around, so it has no seam to split.
    if split && !matches!(projection, Projection::Planar { .. }) {
        split_seam(&mut positions, &mut uvs, &mut indices)?;
    }
    let vertices: Vec<f32> = positions.iter().zip(&uvs).flat_map(|(p, t)| [p.x, p.y, p.z, t.x, t.y]).collect();
    Ok(CpuMesh {
        vertices: Buffer::with_data(device, "icosphere vertices", vk::BufferUsageFlags::VERTEX_BUFFER, &vertices)?,
        indices: Buffer::with_data(device, "icosphere indices", vk::BufferUsageFlags::INDEX_BUFFER, &indices)?,
        count: indices.len() as u32,
    })
}

/// The per-pixel pictures one at a time, into a square target of their own: what the seam
/// measurements read (lesson 02's counts, the texture-coordinate report), unlabelled.
pub struct ProjectionScene {
    // Drop order: the target, then the pass.
    target: OffscreenTarget,
    pass: ProjectionPass,
}

impl ProjectionScene {
    /// The pass and a `size`×`size` target.
    pub fn new(device: &Arc<Device>, size: u32) -> Result<Self> {
        let target = OffscreenTarget::new(device, "lesson 02 target", size, size, PROJECTION_FORMAT, true)?;
        Ok(ProjectionScene { target, pass: ProjectionPass::new(device)? })
    }

    /// The camera of the per-pixel views (see [`seam_camera`]) for this target.
    pub fn seam_camera(&self) -> Camera {
        let (w, h) = self.target.size();
        seam_camera(w as f32 / h as f32)
    }

    /// The per-pixel spherical projection seen from behind (−z), where the seam is; with
    /// `level_coded` the texture shows which mip level each pixel read, unlit. Returns the
    /// image and the GPU milliseconds of the pass.
    pub fn draw_per_pixel(&self, variant: PerPixel, level_coded: bool) -> Result<(image::RgbaImage, f64)> {
        let camera = self.seam_camera();
        // Background alpha 0 marks "not the sphere" for the LOD counts.
        let ms = self.target.render("per-pixel projection", [0.1, 0.1, 0.12, 0.0], |cmd| {
            self.pass.record_per_pixel(cmd, variant, level_coded, &camera);
            Ok(())
        })?;
        Ok((self.target.read_rgba8()?, ms))
    }
}
