//! [`GpuMesh`]: a [`MeshObjFile`] in GPU buffers, one vertex buffer and one index buffer,
//! with its draw calls (one per object/group/material run) and its material textures.
//!
//! The vertex layout holds only the attributes the file has: position and normal always
//! (normals are computed when missing), the texture coordinate only if the file has UVs.
//! A pipeline for such a mesh must therefore be built from [`GpuMesh::layout`], which lists
//! exactly what the buffer holds; a shader reading a location that is not in the layout is a
//! validation error.

use std::path::Path;
use std::sync::Arc;

use ash::vk;

use crate::error::{Error, Result};
use crate::geometry::vertex::{Attribute, VertexLayout};
use crate::mesh_obj::{Interleaved, MeshObjFile, MeshPart};
use crate::texture;
use crate::texture::mip_chain::FilterMode;
use crate::vulkan::buffer::Buffer;
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;

/// The vertex and index buffers of one mesh, and its draw calls.
pub struct GpuMesh {
    /// Interleaved vertices (see [`Interleaved`]).
    pub vertices: Buffer,
    /// `u32` indices, three per triangle.
    pub indices: Buffer,
    /// What each vertex holds: [`VertexLayout::POSITION_NORMAL`], or
    /// [`VertexLayout::POSITION_NORMAL_UV`] when the file has texture coordinates.
    pub layout: VertexLayout,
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
        let layout = if uv_offset.is_some() { VertexLayout::POSITION_NORMAL_UV } else { VertexLayout::POSITION_NORMAL };
        // The interleaving and the layout must agree byte for byte, or the shader reads garbage.
        if layout.stride() != stride || uv_offset.is_some_and(|o| Some(o) != layout.offset_of(Attribute::Uv)) {
            return Err(Error::invalid(
                format!("vertex layout of {}", mesh.name()),
                format!("stride {stride} and uv offset {uv_offset:?} do not match {:?}", layout.attributes()),
            ));
        }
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
        Ok(GpuMesh { vertices, indices, layout, parts: mesh.parts().to_vec(), index_count })
    }

    /// Whether the vertices carry a texture coordinate (location 2).
    pub fn has_uvs(&self) -> bool {
        self.layout.has(Attribute::Uv)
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
pub fn load_srgb_texture_with_mips(device: &Arc<Device>, path: &Path) -> Result<Arc<Image>> {
    let img = texture::load_rgba8(path)?;
    upload_srgb_with_mips(device, &path.display().to_string(), &img)
}

/// Uploads an sRGB picture with its full mip chain, averaged in linear light by the exact
/// area filter of [`crate::texture::mip_chain`].
pub fn upload_srgb_with_mips(device: &Arc<Device>, name: &str, img: &image::RgbaImage) -> Result<Arc<Image>> {
    let (image, _ms) = texture::upload_with_mips(
        device,
        name,
        img,
        vk::Format::R8G8B8A8_SRGB,
        FilterMode::Srgb,
        vk::ImageUsageFlags::empty(),
    )?;
    Ok(image)
}
