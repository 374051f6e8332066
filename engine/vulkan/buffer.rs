//! A `VkBuffer` with its memory from gpu-allocator.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
pub use gpu_allocator::MemoryLocation;

use crate::error::{Error, Result, VkContext};
use crate::vulkan::device::Device;

/// A buffer and the memory bound to it; both are freed on `Drop`.
pub struct Buffer {
    /// The buffer handle.
    pub raw: vk::Buffer,
    /// Its size in bytes.
    pub size: u64,
    allocation: Option<Allocation>,
    name: String,
    device: Arc<Device>,
}

impl Buffer {
    /// Creates a buffer of `size` bytes. `CpuToGpu` and `GpuToCpu` buffers are mapped, so
    /// [`Buffer::write`] and [`Buffer::read`] work on them.
    pub fn new(
        device: &Arc<Device>,
        name: &str,
        size: u64,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
    ) -> Result<Self> {
        if size == 0 {
            return Err(Error::invalid(format!("size of buffer {name}"), "must be at least 1 byte"));
        }
        let info = vk::BufferCreateInfo::default().size(size).usage(usage).sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: plain creation on our device; destroyed in Drop (or below on failure).
        let raw = unsafe { device.raw.create_buffer(&info, None) }.vk(format!("vkCreateBuffer({name})"))?;
        device.note_created(1);
        device.set_name(raw, name);
        // SAFETY: `raw` is a live buffer of this device.
        let requirements = unsafe { device.raw.get_buffer_memory_requirements(raw) };
        let allocation = device.allocator().allocate(&AllocationCreateDesc {
            name,
            requirements,
            location,
            linear: true,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        });
        let allocation = match allocation {
            Ok(a) => {
                device.note_allocation();
                a
            }
            Err(source) => {
                // SAFETY: the buffer was never used.
                unsafe { device.raw.destroy_buffer(raw, None) };
                return Err(Error::Allocation { what: format!("buffer {name} ({size} bytes)"), source });
            }
        };
        // SAFETY: memory and offset come from an allocation made for these requirements.
        let bound = unsafe { device.raw.bind_buffer_memory(raw, allocation.memory(), allocation.offset()) };
        let buffer = Buffer { raw, size, allocation: Some(allocation), name: name.to_string(), device: device.clone() };
        bound.vk(format!("vkBindBufferMemory({name})"))?;
        Ok(buffer)
    }

    /// Creates a host-visible buffer holding `data`.
    pub fn with_data<T: bytemuck::Pod>(
        device: &Arc<Device>,
        name: &str,
        usage: vk::BufferUsageFlags,
        data: &[T],
    ) -> Result<Self> {
        let bytes: &[u8] = bytemuck::cast_slice(data);
        let mut buffer = Self::new(device, name, bytes.len() as u64, usage, MemoryLocation::CpuToGpu)?;
        buffer.write(0, bytes)?;
        Ok(buffer)
    }

    /// Copies `bytes` into the mapped buffer at `offset`.
    pub fn write(&mut self, offset: u64, bytes: &[u8]) -> Result<()> {
        let name = self.name.clone();
        let slice = self
            .allocation
            .as_mut()
            .and_then(|a| a.mapped_slice_mut())
            .ok_or_else(|| Error::invalid(format!("write to buffer {name}"), "it is not host-visible"))?;
        let start = offset as usize;
        let end = start.checked_add(bytes.len()).filter(|&e| e <= slice.len()).ok_or_else(|| {
            Error::invalid(
                format!("write to buffer {name}"),
                format!("{} bytes at {offset} overflow {} bytes", bytes.len(), slice.len()),
            )
        })?;
        slice[start..end].copy_from_slice(bytes);
        Ok(())
    }

    /// The mapped contents (after the GPU has finished writing them).
    pub fn read(&self) -> Result<&[u8]> {
        let slice = self
            .allocation
            .as_ref()
            .and_then(|a| a.mapped_slice())
            .ok_or_else(|| Error::invalid(format!("read from buffer {}", self.name), "it is not host-visible"))?;
        Ok(&slice[..self.size as usize])
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        // SAFETY: lessons wait for the GPU before dropping resources (submit_once waits), so the
        // buffer is idle; the buffer goes before its memory.
        unsafe { self.device.raw.destroy_buffer(self.raw, None) };
        if let Some(a) = self.allocation.take() {
            let _ = self.device.allocator().free(a);
        }
    }
}
