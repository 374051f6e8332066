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
    set_viewport_and_scissor(device, cmd, area, area);
}

/// Sets the viewport to `area` and the scissor to `scissor` (a part of it that lies inside
/// the target: Vulkan leaves drawing outside the render area undefined).
pub fn set_viewport_and_scissor(device: &Device, cmd: vk::CommandBuffer, area: vk::Rect2D, scissor: vk::Rect2D) {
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
        device.raw.cmd_set_scissor(cmd, 0, &[scissor]);
    }
}

/// Replaces the start of the uniform buffer `buffer` (made with `TRANSFER_DST` usage) by
/// `value`, inside the command buffer and outside a render pass, with the two barriers that
/// make it safe: after the previous frame's vertex and fragment shaders have read the old
/// block, and before this frame's read the new one. Because the update travels in the command
/// stream, one buffer serves every frame in flight; a CPU write into mapped memory would race
/// the frame the GPU is still drawing. At most 65,536 bytes (`vkCmdUpdateBuffer`'s limit).
pub fn update_uniforms<T: bytemuck::Pod>(device: &Device, cmd: vk::CommandBuffer, buffer: &Buffer, value: &T) {
    let shaders = vk::PipelineStageFlags2::VERTEX_SHADER | vk::PipelineStageFlags2::FRAGMENT_SHADER;
    // Write-after-read: the previous frame's shaders must have read the old block before the
    // update overwrites it (an execution dependency; nothing needs to be made visible).
    memory_barrier(
        device,
        cmd,
        (shaders, vk::AccessFlags2::NONE),
        (vk::PipelineStageFlags2::ALL_TRANSFER, vk::AccessFlags2::TRANSFER_WRITE),
    );
    let bytes = bytemuck::bytes_of(value);
    let size = (bytes.len() as u64).min(buffer.size);
    // SAFETY: `cmd` is recording outside a render pass; the caller made `buffer` with
    // TRANSFER_DST usage; at most the buffer's size is written (the update's size must be a
    // multiple of 4, which every std140 block is).
    unsafe { device.raw.cmd_update_buffer(cmd, buffer.raw, 0, &bytes[..size as usize]) };
    // Read-after-write: the update (a transfer) must land before this frame's shaders read it.
    memory_barrier(
        device,
        cmd,
        (vk::PipelineStageFlags2::ALL_TRANSFER, vk::AccessFlags2::TRANSFER_WRITE),
        (shaders, vk::AccessFlags2::UNIFORM_READ),
    );
}
