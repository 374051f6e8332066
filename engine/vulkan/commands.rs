//! Small safe wrappers for the draw commands lessons record inside a render pass.

use ash::vk;

use crate::vulkan::buffer::Buffer;
use crate::vulkan::device::Device;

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

/// A global memory barrier: everything `src` (stage, access) wrote becomes visible to `dst`.
/// Tests use it with `dst = (HOST, HOST_READ)` before reading a storage buffer a compute
/// shader wrote: a fence wait alone orders the work but does not make the writes visible to
/// the host.
pub fn memory_barrier(
    device: &Device,
    cmd: vk::CommandBuffer,
    src: (vk::PipelineStageFlags2, vk::AccessFlags2),
    dst: (vk::PipelineStageFlags2, vk::AccessFlags2),
) {
    let barrier = [vk::MemoryBarrier2::default()
        .src_stage_mask(src.0)
        .src_access_mask(src.1)
        .dst_stage_mask(dst.0)
        .dst_access_mask(dst.1)];
    let dep = vk::DependencyInfo::default().memory_barriers(&barrier);
    // SAFETY: `cmd` is recording; a barrier only orders work and changes no resource.
    unsafe { device.raw.cmd_pipeline_barrier2(cmd, &dep) };
}

/// Sets the viewport and scissor to the rectangle `area` of the target (inside a render pass):
/// several panels of one picture drawn side by side in one pass.
pub fn set_viewport(device: &Device, cmd: vk::CommandBuffer, area: vk::Rect2D) {
    let viewport = vk::Viewport {
        x: area.offset.x as f32,
        y: area.offset.y as f32,
        width: area.extent.width as f32,
        height: area.extent.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    // SAFETY: `cmd` is recording; viewport and scissor are dynamic in every parvo pipeline.
    unsafe {
        device.raw.cmd_set_viewport(cmd, 0, &[viewport]);
        device.raw.cmd_set_scissor(cmd, 0, &[area]);
    }
}
