//! [`GpuMesh`]: a [`MeshObjFile`] in GPU buffers, one vertex buffer and one index buffer,
//! with its draw calls (one per object/group/material run) and its material textures.
//!
//! The vertex layout holds only the attributes the file has: position and normal always
//! (normals are computed when missing), the texture coordinate only if the file has UVs.
//! A pipeline for such a mesh must therefore be built from [`GpuMesh::vertex_attributes`],
//! which lists exactly what the buffer holds; a shader reading a location that is not in
//! the layout is a validation error.

use std::path::Path;
use std::sync::Arc;

use ash::vk;

use crate::buffer::Buffer;
use crate::device::Device;
use crate::error::{Error, Result};
use crate::image::{Image, ImageDesc};
use crate::mesh_obj::{Interleaved, MeshObjFile, MeshPart};
use crate::texture;

/// The vertex and index buffers of one mesh, and its draw calls.
pub struct GpuMesh {
    /// Interleaved vertices (see [`Interleaved`]).
    pub vertices: Buffer,
    /// `u32` indices, three per triangle.
    pub indices: Buffer,
    /// Bytes per vertex.
    pub stride: u32,
    /// Whether the vertices carry a texture coordinate (at location 2).
    pub has_uvs: bool,
    /// The draw calls: index ranges with their material.
    pub parts: Vec<MeshPart>,
    /// Total number of indices.
    pub index_count: u32,
}

impl GpuMesh {
    /// Uploads `mesh`. Nothing is uploaded unless the whole mesh is consistent: the
    /// attribute arrays are checked by [`MeshObjFile::interleaved`] and every index is
    /// checked against the vertex count here.
    pub fn upload(device: &Arc<Device>, mesh: &MeshObjFile) -> Result<Self> {
        let Interleaved { data, stride, uv_offset } = mesh.interleaved()?;
        let vertex_count = mesh.positions().len();
        if let Some(bad) = mesh.indices().iter().find(|&&i| i as usize >= vertex_count) {
            return Err(Error::invalid(
                format!("index buffer of {}", mesh.name()),
                format!("index {bad} is not below the vertex count {vertex_count}"),
            ));
        }
        let index_count = u32::try_from(mesh.indices().len())
            .map_err(|_| Error::invalid(format!("mesh {}", mesh.name()), "more than 2^32 indices"))?;
        let name = mesh.name();
        let vertices =
            Buffer::with_data(device, &format!("{name} vertices"), vk::BufferUsageFlags::VERTEX_BUFFER, &data)?;
        let indices =
            Buffer::with_data(device, &format!("{name} indices"), vk::BufferUsageFlags::INDEX_BUFFER, mesh.indices())?;
        Ok(GpuMesh {
            vertices,
            indices,
            stride,
            has_uvs: uv_offset.is_some(),
            parts: mesh.parts().to_vec(),
            index_count,
        })
    }

    /// Binding 0: one vertex after another.
    pub fn vertex_bindings(&self) -> [vk::VertexInputBindingDescription; 1] {
        [vk::VertexInputBindingDescription { binding: 0, stride: self.stride, input_rate: vk::VertexInputRate::VERTEX }]
    }

    /// Location 0 position (`vec3`), 1 normal (`vec3`), and 2 uv (`vec2`) if present.
    pub fn vertex_attributes(&self) -> Vec<vk::VertexInputAttributeDescription> {
        let attr =
            |location, format, offset| vk::VertexInputAttributeDescription { location, binding: 0, format, offset };
        let mut v = vec![
            attr(0, vk::Format::R32G32B32_SFLOAT, Interleaved::POSITION_OFFSET),
            attr(1, vk::Format::R32G32B32_SFLOAT, Interleaved::NORMAL_OFFSET),
        ];
        if self.has_uvs {
            v.push(attr(2, vk::Format::R32G32_SFLOAT, 24));
        }
        v
    }

    /// Binds the buffers (once per mesh, inside rendering).
    pub fn bind(&self, device: &Device, cmd: vk::CommandBuffer) {
        // SAFETY: both buffers are live; the bound pipeline's layout comes from this mesh.
        unsafe {
            device.raw.cmd_bind_vertex_buffers(cmd, 0, &[self.vertices.raw], &[0]);
            device.raw.cmd_bind_index_buffer(cmd, self.indices.raw, 0, vk::IndexType::UINT32);
        }
    }

    /// Draws one part (after [`GpuMesh::bind`]).
    pub fn draw_part(&self, device: &Device, cmd: vk::CommandBuffer, part: &MeshPart) {
        // SAFETY: the range was built from this mesh's indices, all below the vertex count.
        unsafe { device.raw.cmd_draw_indexed(cmd, part.index_count, 1, part.first_index, 0, 0) };
    }
}

/// Loads a colour texture (such as a `map_Kd`) with a full mip chain, averaged in linear
/// light (sRGB values are not linear: averaging them directly darkens fine detail), and
/// uploads it as `R8G8B8A8_SRGB`.
pub fn load_srgb_texture_with_mips(device: &Arc<Device>, path: &Path) -> Result<Image> {
    let img = texture::load_rgba8(path)?;
    upload_srgb_with_mips(device, &path.display().to_string(), &img)
}

/// Uploads an sRGB picture with a mip chain averaged in linear light (2×2 boxes; an odd
/// last row or column is folded into its neighbour).
pub fn upload_srgb_with_mips(device: &Arc<Device>, name: &str, img: &image::RgbaImage) -> Result<Image> {
    let to_linear = |c: u8| {
        let c = f32::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let to_srgb = |l: f32| {
        let s = if l <= 0.003_130_8 { l * 12.92 } else { 1.055 * l.powf(1.0 / 2.4) - 0.055 };
        (s.clamp(0.0, 1.0) * 255.0).round() as u8
    };
    let (mut w, mut h) = img.dimensions();
    let mut linear: Vec<[f32; 4]> =
        img.pixels().map(|p| [to_linear(p[0]), to_linear(p[1]), to_linear(p[2]), f32::from(p[3]) / 255.0]).collect();
    let mut levels: Vec<Vec<u8>> = vec![img.as_raw().clone()];
    while w > 1 || h > 1 {
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let mut next = vec![[0.0f32; 4]; (nw * nh) as usize];
        for y in 0..h {
            for x in 0..w {
                let (tx, ty) = ((x / 2).min(nw - 1), (y / 2).min(nh - 1));
                let src = linear[(y * w + x) as usize];
                let dst = &mut next[(ty * nw + tx) as usize];
                for c in 0..4 {
                    dst[c] += src[c];
                }
            }
        }
        // Each target texel received between 1 and 9 source texels; divide by the count.
        for ty in 0..nh {
            for tx in 0..nw {
                let cx = if tx == nw - 1 { w - 2 * tx } else { 2 }.min(w);
                let cy = if ty == nh - 1 { h - 2 * ty } else { 2 }.min(h);
                let n = (cx * cy) as f32;
                let d = &mut next[(ty * nw + tx) as usize];
                for c in d.iter_mut() {
                    *c /= n;
                }
            }
        }
        levels.push(
            next.iter()
                .flat_map(|p| [to_srgb(p[0]), to_srgb(p[1]), to_srgb(p[2]), (p[3] * 255.0).round() as u8])
                .collect(),
        );
        linear = next;
        (w, h) = (nw, nh);
    }
    let mut desc =
        ImageDesc::new_2d(name, img.width(), img.height(), vk::Format::R8G8B8A8_SRGB, vk::ImageUsageFlags::SAMPLED);
    desc.mip_levels = levels.len() as u32;
    let refs: Vec<&[u8]> = levels.iter().map(Vec::as_slice).collect();
    texture::upload(device, desc, &refs)
}
