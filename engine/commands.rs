//! Small safe wrappers for the draw commands lessons record inside a render pass.

use ash::vk;

use crate::buffer::Buffer;
use crate::device::Device;

/// `vkCmdDraw`: `vertices` vertices, one instance.
pub fn draw(device: &Device, cmd: vk::CommandBuffer, vertices: u32) {
    // SAFETY: `cmd` is recording inside rendering with a bound graphics pipeline.
    unsafe { device.raw.cmd_draw(cmd, vertices, 1, 0, 0) };
}

/// Binds `vertices` at binding 0 and `indices` (u32) and draws `index_count` indices.
pub fn draw_indexed(device: &Device, cmd: vk::CommandBuffer, vertices: &Buffer, indices: &Buffer, index_count: u32) {
    // SAFETY: both buffers are live; the pipeline's vertex layout matches `vertices`.
    unsafe {
        device.raw.cmd_bind_vertex_buffers(cmd, 0, &[vertices.raw], &[0]);
        device.raw.cmd_bind_index_buffer(cmd, indices.raw, 0, vk::IndexType::UINT32);
        device.raw.cmd_draw_indexed(cmd, index_count, 1, 0, 0, 0);
    }
}

/// Like [`draw_indexed`], adding `vertex_offset` to every index (several meshes in one buffer).
pub fn draw_indexed_from(
    device: &Device,
    cmd: vk::CommandBuffer,
    vertices: &Buffer,
    indices: &Buffer,
    index_count: u32,
    vertex_offset: i32,
) {
    // SAFETY: both buffers are live; the caller keeps `vertex_offset + index` inside `vertices`.
    unsafe {
        device.raw.cmd_bind_vertex_buffers(cmd, 0, &[vertices.raw], &[0]);
        device.raw.cmd_bind_index_buffer(cmd, indices.raw, 0, vk::IndexType::UINT32);
        device.raw.cmd_draw_indexed(cmd, index_count, 1, 0, vertex_offset, 0);
    }
}
