//! GPU timestamps: how many milliseconds the GPU spent between two points in a command buffer.

use std::sync::Arc;

use ash::vk;

use crate::error::{Result, VkContext};
use crate::vulkan::device::Device;

/// A query pool of two timestamps (start, end) for one pass.
pub struct GpuTimer {
    pool: vk::QueryPool,
    period_ns: f64,
    valid: bool,
    device: Arc<Device>,
}

impl GpuTimer {
    /// Creates the query pool.
    pub fn new(device: &Arc<Device>, name: &str) -> Result<Self> {
        let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(2);
        // SAFETY: plain creation; destroyed in Drop.
        let pool = unsafe { device.raw.create_query_pool(&info, None) }.vk(format!("vkCreateQueryPool({name})"))?;
        device.note_created(1);
        device.set_name(pool, name);
        let limits = device.limits();
        // timestampPeriod: nanoseconds per tick (1.0 on lavapipe). A queue family with
        // timestampValidBits == 0 cannot time at all; we then report NaN.
        // SAFETY: plain query on our physical device.
        let families = unsafe { device.instance.raw.get_physical_device_queue_family_properties(device.physical) };
        let valid = families.get(device.queue_family as usize).is_some_and(|f| f.timestamp_valid_bits > 0);
        Ok(GpuTimer { pool, period_ns: f64::from(limits.timestamp_period), valid, device: device.clone() })
    }

    /// Records "reset, then the start timestamp" (call before the pass).
    pub fn start(&self, cmd: vk::CommandBuffer) {
        // SAFETY: `cmd` is recording outside a render pass; the pool has two queries.
        unsafe {
            self.device.raw.cmd_reset_query_pool(cmd, self.pool, 0, 2);
            self.device.raw.cmd_write_timestamp2(cmd, vk::PipelineStageFlags2::TOP_OF_PIPE, self.pool, 0);
        }
    }

    /// Records the end timestamp, once every earlier command has finished (call after the pass).
    pub fn stop(&self, cmd: vk::CommandBuffer) {
        // SAFETY: `cmd` is recording; query 1 was reset by `start`.
        unsafe { self.device.raw.cmd_write_timestamp2(cmd, vk::PipelineStageFlags2::BOTTOM_OF_PIPE, self.pool, 1) };
    }

    /// Milliseconds between start and stop of the last submitted pass (after it completed).
    pub fn millis(&self) -> Result<f64> {
        if !self.valid {
            return Ok(f64::NAN);
        }
        let mut ticks = [0u64; 2];
        // SAFETY: both queries were written by a submission that has completed (WAIT flag).
        unsafe {
            self.device.raw.get_query_pool_results(
                self.pool,
                0,
                &mut ticks,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .vk("vkGetQueryPoolResults")?;
        Ok(ticks[1].wrapping_sub(ticks[0]) as f64 * self.period_ns / 1e6)
    }
}

impl Drop for GpuTimer {
    fn drop(&mut self) {
        // SAFETY: the GPU is idle.
        unsafe { self.device.raw.destroy_query_pool(self.pool, None) };
    }
}
