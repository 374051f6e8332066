//! Frames in flight: what one frame needs on the CPU side, twice, so the CPU records frame
//! N + 1 while the GPU still draws frame N.
//!
//! With one set the CPU and the GPU would take turns (record, submit, wait, record…); with
//! two they overlap; more would only add latency between input and picture. Each slot owns:
//!
//! * a command pool and command buffer: reset and re-recorded each time the slot comes round,
//!   which is allowed only once the GPU has finished the slot's last submission;
//! * the **in-flight fence**, signalled by that submission: the CPU waits on it before it
//!   touches anything of the slot (the command buffer, the acquire semaphore, per-slot
//!   buffers a scene or the overlay writes);
//! * the **image-available semaphore**, passed to `vkAcquireNextImageKHR` and waited on by the
//!   slot's submission before its blit writes the swapchain image. It is per slot, not per
//!   image, because we must name it *before* we know which image we get; it is free again
//!   when the fence says the submission that waited on it has run;
//! * a timestamp query pool, read after the fence: the GPU time of the slot's last frame.
//!
//! The render-finished semaphores are per swapchain image and live in the swapchain (see
//! `Swapchain::render_finished` for why).

use std::sync::Arc;

use ash::vk;

use crate::error::{Result, VkContext};
use crate::vulkan::device::Device;
use crate::vulkan::timer::GpuTimer;

/// How many frames the CPU may be ahead of the GPU.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// One frame slot (see the module docs).
struct Slot {
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    in_flight: vk::Fence,
    image_available: vk::Semaphore,
    timer: GpuTimer,
    // Whether the slot's timer holds a finished frame's timestamps (reading a query that was
    // never written would wait for ever).
    timed: bool,
}

/// The frame slots, used in turn.
pub struct Frames {
    slots: Vec<Slot>,
    device: Arc<Device>,
}

impl Frames {
    /// Creates [`FRAMES_IN_FLIGHT`] slots.
    pub fn new(device: &Arc<Device>) -> Result<Self> {
        let mut frames = Frames { slots: Vec::new(), device: device.clone() };
        for i in 0..FRAMES_IN_FLIGHT {
            let pool_info = vk::CommandPoolCreateInfo::default().queue_family_index(device.queue_family);
            // SAFETY: plain creation; every handle made here is destroyed in Drop (a slot that
            // fails half-way is pushed only when complete, so the loop frees what it made).
            let pool = unsafe { device.raw.create_command_pool(&pool_info, None) }
                .vk(format!("vkCreateCommandPool(frame {i})"))?;
            device.note_created(1);
            let alloc = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let made = (|| {
                // SAFETY: the pool is ours; the buffer is freed with it.
                let cmd = unsafe { device.raw.allocate_command_buffers(&alloc) }
                    .vk(format!("vkAllocateCommandBuffers(frame {i})"))?[0];
                device.note_created(1);
                // Created signalled: the first wait on a fresh slot returns at once.
                let fence_info = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
                // SAFETY: plain creation.
                let in_flight =
                    unsafe { device.raw.create_fence(&fence_info, None) }.vk(format!("vkCreateFence(frame {i})"))?;
                device.note_created(1);
                // SAFETY: plain creation.
                let image_available = match unsafe { device.raw.create_semaphore(&Default::default(), None) } {
                    Ok(s) => s,
                    Err(result) => {
                        // SAFETY: the fence was never used.
                        unsafe { device.raw.destroy_fence(in_flight, None) };
                        return Err(crate::error::Error::Vulkan { call: "vkCreateSemaphore".into(), result });
                    }
                };
                device.note_created(1);
                Ok((cmd, in_flight, image_available))
            })();
            let (cmd, in_flight, image_available) = match made {
                Ok(m) => m,
                Err(e) => {
                    // SAFETY: nothing from this pool was submitted.
                    unsafe { device.raw.destroy_command_pool(pool, None) };
                    return Err(e);
                }
            };
            let timer = match GpuTimer::new(device, &format!("frame {i} timer")) {
                Ok(t) => t,
                Err(e) => {
                    // SAFETY: none of these were used.
                    unsafe {
                        device.raw.destroy_semaphore(image_available, None);
                        device.raw.destroy_fence(in_flight, None);
                        device.raw.destroy_command_pool(pool, None);
                    }
                    return Err(e);
                }
            };
            device.set_name(cmd, &format!("frame {i}"));
            device.set_name(in_flight, &format!("frame {i} in flight"));
            device.set_name(image_available, &format!("frame {i} image available"));
            frames.slots.push(Slot { pool, cmd, in_flight, image_available, timer, timed: false });
        }
        Ok(frames)
    }

    /// Waits until the GPU has finished slot `slot`'s last frame and returns that frame's GPU
    /// milliseconds (`None` for a slot not used yet). After this the slot's command buffer,
    /// acquire semaphore and per-slot data may be reused.
    pub fn wait(&mut self, slot: usize) -> Result<Option<f64>> {
        let s = &mut self.slots[slot];
        // SAFETY: waiting on our own fence.
        unsafe { self.device.raw.wait_for_fences(&[s.in_flight], true, u64::MAX) }.vk("vkWaitForFences(frame)")?;
        if !s.timed {
            return Ok(None);
        }
        s.timed = false;
        s.timer.millis().map(Some)
    }

    /// The semaphore to pass to `vkAcquireNextImageKHR` for slot `slot`.
    pub fn image_available(&self, slot: usize) -> vk::Semaphore {
        self.slots[slot].image_available
    }

    /// Starts recording slot `slot` (after [`Frames::wait`]): resets its pool, begins its
    /// command buffer and writes the frame's start timestamp.
    pub fn begin(&mut self, slot: usize) -> Result<vk::CommandBuffer> {
        let s = &self.slots[slot];
        // SAFETY: the fence wait in `wait` proved the GPU is done with this pool's buffer.
        unsafe { self.device.raw.reset_command_pool(s.pool, vk::CommandPoolResetFlags::empty()) }
            .vk("vkResetCommandPool(frame)")?;
        let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: the buffer was reset with its pool.
        unsafe { self.device.raw.begin_command_buffer(s.cmd, &begin) }.vk("vkBeginCommandBuffer(frame)")?;
        s.timer.start(s.cmd);
        Ok(s.cmd)
    }

    /// Ends slot `slot`'s recording and submits it: it waits on the slot's image-available
    /// semaphore before any transfer (the blit into the swapchain image), signals
    /// `render_finished` (the acquired image's semaphore, waited on by the present) and the
    /// slot's fence.
    pub fn submit(&mut self, slot: usize, render_finished: vk::Semaphore) -> Result<()> {
        let s = &mut self.slots[slot];
        s.timer.stop(s.cmd);
        // SAFETY: recording began in `begin`.
        unsafe { self.device.raw.end_command_buffer(s.cmd) }.vk("vkEndCommandBuffer(frame)")?;
        // Only the blit touches the swapchain image, so only transfers wait for the image to
        // be free: the scene's own drawing runs while the presentation engine lets go of it.
        let waits = [vk::SemaphoreSubmitInfo::default()
            .semaphore(s.image_available)
            .stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)];
        // Signalled once every command of the frame has run, the image's final layout
        // transition included: then it may be presented.
        let signals = [vk::SemaphoreSubmitInfo::default()
            .semaphore(render_finished)
            .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(s.cmd)];
        let submit = [vk::SubmitInfo2::default()
            .wait_semaphore_infos(&waits)
            .command_buffer_infos(&cmds)
            .signal_semaphore_infos(&signals)];
        // Reset only now, just before the submission that will signal it again: had anything
        // failed between `wait` and here, the fence stays signalled and the next wait returns.
        // SAFETY: the fence is signalled and no submission is pending on it.
        unsafe { self.device.raw.reset_fences(&[s.in_flight]) }.vk("vkResetFences(frame)")?;
        // SAFETY: the command buffer is recorded; the semaphores are in the states the
        // comments above describe.
        unsafe { self.device.raw.queue_submit2(self.device.queue, &submit, s.in_flight) }
            .vk("vkQueueSubmit2(frame)")?;
        s.timed = true;
        Ok(())
    }
}

impl Drop for Frames {
    fn drop(&mut self) {
        // SAFETY: the App waits for the device to be idle before dropping the frames, so no
        // submission uses these; the buffers go with their pools.
        unsafe {
            for s in &self.slots {
                self.device.raw.destroy_semaphore(s.image_available, None);
                self.device.raw.destroy_fence(s.in_flight, None);
                self.device.raw.destroy_command_pool(s.pool, None);
            }
        }
    }
}
