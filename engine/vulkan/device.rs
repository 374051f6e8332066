//! The logical device: which GPU we use, its queue, its memory allocator, one-shot command
//! submission and debug names.
//!
//! Every other engine object holds an `Arc<Device>`, so the device is destroyed last, after
//! every buffer, image and pipeline made from it.

use std::ffi::{c_char, CStr, CString};
use std::mem::ManuallyDrop;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use gpu_allocator::AllocationSizes;

use crate::error::{Error, Result, VkContext};
use crate::vulkan::instance::{Instance, Validation};

/// How to choose the device.
#[derive(Clone, Debug, Default)]
pub struct DeviceConfig {
    /// A name fragment (case-insensitive, `lavapipe` also matches `llvmpipe`) or an index
    /// from the list parvo prints. `None`: `PARVO_DEVICE`, else the best device by type
    /// (discrete GPU, then integrated, then virtual, then CPU such as lavapipe).
    pub device: Option<String>,
    /// Whether to load the validation layer.
    pub validation: Option<Validation>,
    /// Print the chosen device on stderr (lessons do; tests stay quiet).
    pub quiet: bool,
}

/// The chosen physical device and the logical device made from it.
pub struct Device {
    /// The instance; held so it outlives the device.
    pub instance: Arc<Instance>,
    /// The physical device (the GPU or lavapipe).
    pub physical: vk::PhysicalDevice,
    /// The logical device and its function table.
    pub raw: ash::Device,
    /// The one queue parvo uses, for graphics, compute and transfer.
    pub queue: vk::Queue,
    /// Its family index.
    pub queue_family: u32,
    /// Name, limits and type of the physical device.
    pub properties: vk::PhysicalDeviceProperties,
    /// Whether `samplerAnisotropy` is enabled.
    pub anisotropy_supported: bool,
    /// Whether `samplerMirrorClampToEdge` (Vulkan 1.2) is enabled, which
    /// `SamplerAddressMode::MIRROR_CLAMP_TO_EDGE` needs.
    pub mirror_clamp_supported: bool,
    /// Whether `VK_KHR_swapchain` is enabled (devices made by [`Device::with_presentation`]).
    pub swapchain_enabled: bool,
    debug_utils: Option<ash::ext::debug_utils::Device>,
    // Dropped by hand in `Drop`, before the device it allocates from.
    allocator: ManuallyDrop<Mutex<Allocator>>,
    // Counted by every engine wrapper that creates a Vulkan object or allocates memory; see
    // `creation_counts`. Atomics, so counting needs no `&mut` and no lock.
    created_objects: AtomicU64,
    allocations: AtomicU64,
}

/// How many Vulkan objects and memory allocations the engine has made on a device so far.
///
/// A real-time frame loop should create nothing per frame: every buffer, image, pipeline,
/// descriptor set, fence and semaphore is made once (or when the window is resized) and reused.
/// `--window --frames N` prints the difference of two snapshots to show it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CreationCounts {
    /// `vkCreate*` and `vkAllocate{CommandBuffers,DescriptorSets}` calls made by the engine.
    pub objects: u64,
    /// Device-memory allocations requested from gpu-allocator (each buffer or image).
    pub allocations: u64,
}

impl std::ops::Sub for CreationCounts {
    type Output = CreationCounts;
    fn sub(self, earlier: CreationCounts) -> CreationCounts {
        CreationCounts {
            objects: self.objects.saturating_sub(earlier.objects),
            allocations: self.allocations.saturating_sub(earlier.allocations),
        }
    }
}

/// Whether `physical` offers the device extension `name`.
fn has_device_extension(instance: &Instance, physical: vk::PhysicalDevice, name: &CStr) -> bool {
    // SAFETY: plain query on a physical device of this instance.
    let exts = unsafe { instance.raw.enumerate_device_extension_properties(physical) }.unwrap_or_default();
    exts.iter().any(|e| e.extension_name_as_c_str().ok() == Some(name))
}

/// A short description of a physical device for listings and error messages.
fn describe(props: &vk::PhysicalDeviceProperties) -> String {
    let name = props.device_name_as_c_str().map(|c| c.to_string_lossy().into_owned()).unwrap_or_default();
    let kind = match props.device_type {
        vk::PhysicalDeviceType::DISCRETE_GPU => "discrete GPU",
        vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated GPU",
        vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual GPU",
        vk::PhysicalDeviceType::CPU => "CPU",
        _ => "other",
    };
    format!(
        "{name} ({kind}, Vulkan {}.{})",
        vk::api_version_major(props.api_version),
        vk::api_version_minor(props.api_version)
    )
}

/// Whether `physical` offers pageable device memory, and the device extensions that enable it.
fn pageable_memory(instance: &Instance, physical: vk::PhysicalDevice) -> Result<(bool, Vec<*const c_char>)> {
    // SAFETY: plain query on a physical device of this instance.
    let offered = unsafe { instance.raw.enumerate_device_extension_properties(physical) }
        .vk("vkEnumerateDeviceExtensionProperties")?;
    let has = |name: &CStr| offered.iter().any(|e| e.extension_name_as_c_str().ok() == Some(name));
    let (pageable, priority) = (ash::ext::pageable_device_local_memory::NAME, ash::ext::memory_priority::NAME);
    if !(has(pageable) && has(priority)) {
        return Ok((false, Vec::new()));
    }
    let mut feature = vk::PhysicalDevicePageableDeviceLocalMemoryFeaturesEXT::default();
    let mut features = vk::PhysicalDeviceFeatures2::default().push_next(&mut feature);
    // SAFETY: `physical` came from this instance; the chain points at locals.
    unsafe { instance.raw.get_physical_device_features2(physical, &mut features) };
    if feature.pageable_device_local_memory == vk::TRUE {
        Ok((true, vec![pageable.as_ptr(), priority.as_ptr()]))
    } else {
        Ok((false, Vec::new()))
    }
}

/// The sizes of the memory blocks gpu-allocator carves allocations from.
///
/// It makes 256 MiB blocks for device memory and 64 MiB blocks for host-visible memory. On a
/// device whose device-local memory is all host-visible (lavapipe, most integrated GPUs)
/// textures land in the 64 MiB blocks too: Task #6's 43 MiB colour chain and its 43 MiB
/// staging buffer do not fit in one, so each upload allocates a block that is freed right
/// after and allocated again for the next upload (the layer's NVIDIA check
/// `AllocateMemory-ReuseAllocations`). There, host-visible blocks get the device size.
fn block_sizes(instance: &Instance, physical: vk::PhysicalDevice) -> AllocationSizes {
    const DEVICE_BLOCK: u64 = 256 << 20;
    const HOST_BLOCK: u64 = 64 << 20;
    // SAFETY: plain query on a physical device of this instance.
    let memory = unsafe { instance.raw.get_physical_device_memory_properties(physical) };
    let types = &memory.memory_types[..(memory.memory_type_count as usize).min(memory.memory_types.len())];
    let local = vk::MemoryPropertyFlags::DEVICE_LOCAL;
    let unified = types
        .iter()
        .filter(|t| t.property_flags.contains(local))
        .all(|t| t.property_flags.contains(vk::MemoryPropertyFlags::HOST_VISIBLE));
    AllocationSizes::new(DEVICE_BLOCK, if unified { DEVICE_BLOCK } else { HOST_BLOCK })
}

/// The queue family parvo would use on `pd`: one with graphics and compute, on a device that
/// offers Vulkan 1.3 (dynamic rendering and synchronization2 are core there). `None`: parvo
/// cannot use the device.
fn usable_queue_family(
    instance: &Instance,
    pd: vk::PhysicalDevice,
    props: &vk::PhysicalDeviceProperties,
) -> Option<u32> {
    if props.api_version < vk::API_VERSION_1_3 {
        return None;
    }
    // SAFETY: `pd` came from this instance.
    let families = unsafe { instance.raw.get_physical_device_queue_family_properties(pd) };
    let wanted = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
    families.iter().position(|f| f.queue_flags.contains(wanted)).map(|i| i as u32)
}

/// A device the Vulkan loader reports, named as parvo names it in its device list.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeviceSummary {
    /// Its index in the loader's list: what `--device INDEX` and `PARVO_DEVICE` accept.
    pub index: usize,
    /// The driver's name for it, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub name: String,
    /// Discrete, integrated or virtual GPU, or a CPU implementation such as lavapipe.
    pub device_type: vk::PhysicalDeviceType,
    /// Whether parvo can use it (Vulkan 1.3 and a graphics+compute queue).
    pub usable: bool,
    /// The description parvo prints: name, type and Vulkan version.
    pub description: String,
}

impl Device {
    /// Lists every device the Vulkan loader reports, in loader order, without opening any (and
    /// without validation): what `make gpu-check` uses to find a GPU beside lavapipe.
    pub fn list() -> Result<Vec<DeviceSummary>> {
        let instance = Instance::new(Validation::Off)?;
        // SAFETY: plain query on a live instance.
        let physicals = unsafe { instance.raw.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
        Ok(physicals
            .iter()
            .enumerate()
            .map(|(index, &pd)| {
                // SAFETY: `pd` came from this instance.
                let props = unsafe { instance.raw.get_physical_device_properties(pd) };
                DeviceSummary {
                    index,
                    name: props.device_name_as_c_str().map(|c| c.to_string_lossy().into_owned()).unwrap_or_default(),
                    device_type: props.device_type,
                    usable: usable_queue_family(&instance, pd, &props).is_some(),
                    description: describe(&props),
                }
            })
            .collect())
    }

    /// Creates the instance and the device, following `config`.
    pub fn new(config: &DeviceConfig) -> Result<Arc<Self>> {
        Self::create(config, &[], false)
    }

    /// Like [`Device::new`], for a device that presents to a window: the instance also gets
    /// `surface_extensions` (`VK_KHR_surface` and the window system's own, as
    /// `ash_window::enumerate_required_extensions` lists them) and the device
    /// `VK_KHR_swapchain`. Only devices that offer the swapchain extension are candidates.
    pub fn with_presentation(config: &DeviceConfig, surface_extensions: &[&CStr]) -> Result<Arc<Self>> {
        Self::create(config, surface_extensions, true)
    }

    fn create(config: &DeviceConfig, instance_extensions: &[&CStr], swapchain: bool) -> Result<Arc<Self>> {
        let validation = config.validation.unwrap_or(Validation::Auto);
        let instance = Arc::new(Instance::with_extensions(validation, instance_extensions)?);
        // SAFETY: plain query on a live instance.
        let physicals = unsafe { instance.raw.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
        let candidates: Vec<(usize, vk::PhysicalDevice, vk::PhysicalDeviceProperties, u32)> = physicals
            .iter()
            .enumerate()
            .filter_map(|(i, &pd)| {
                // SAFETY: `pd` came from this instance.
                let props = unsafe { instance.raw.get_physical_device_properties(pd) };
                // A window also needs VK_KHR_swapchain.
                let presents = !swapchain || has_device_extension(&instance, pd, ash::khr::swapchain::NAME);
                usable_queue_family(&instance, pd, &props).filter(|_| presents).map(|family| (i, pd, props, family))
            })
            .collect();
        let listing = physicals
            .iter()
            .enumerate()
            // SAFETY: `pd` came from this instance.
            .map(|(i, &pd)| format!("{i}: {}", describe(&unsafe { instance.raw.get_physical_device_properties(pd) })))
            .collect::<Vec<_>>()
            .join(", ");
        if candidates.is_empty() {
            return Err(Error::NoDevice(if physicals.is_empty() {
                "the Vulkan loader found no device".into()
            } else {
                let and_swapchain = if swapchain { " and VK_KHR_swapchain (presentation to a window)" } else { "" };
                format!("none of [{listing}] offers Vulkan 1.3 with a graphics+compute queue{and_swapchain}")
            }));
        }

        let wanted = config.device.clone().or_else(|| std::env::var("PARVO_DEVICE").ok()).filter(|s| !s.is_empty());
        let chosen = match &wanted {
            Some(w) => {
                let needle = w.to_lowercase().replace("lavapipe", "llvmpipe");
                // A number is an index and only an index ("1" must not match "Vulkan 1.3").
                match needle.parse::<usize>() {
                    Ok(index) => candidates.iter().find(|(i, _, _, _)| *i == index),
                    Err(_) => candidates.iter().find(|(_, _, p, _)| describe(p).to_lowercase().contains(&needle)),
                }
            }
            None => candidates.iter().min_by_key(|(_, _, p, _)| match p.device_type {
                vk::PhysicalDeviceType::DISCRETE_GPU => 0,
                vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
                vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
                vk::PhysicalDeviceType::CPU => 3,
                _ => 4,
            }),
        };
        let Some(&(_, physical, properties, queue_family)) = chosen else {
            return Err(Error::DeviceNotFound { wanted: wanted.unwrap_or_default(), available: listing });
        };
        if !config.quiet {
            eprintln!(
                "parvo: using {} (validation {})",
                describe(&properties),
                match (instance.validation_on(), instance.best_practices_on()) {
                    (true, true) => "on, with best practices",
                    (true, false) => "on",
                    (false, _) => "off",
                }
            );
        }

        // SAFETY: `physical` came from this instance.
        let supported = unsafe { instance.raw.get_physical_device_features(physical) };
        let anisotropy_supported = supported.sampler_anisotropy == vk::TRUE;
        let mut supported12 = vk::PhysicalDeviceVulkan12Features::default();
        let mut supported2 = vk::PhysicalDeviceFeatures2::default().push_next(&mut supported12);
        // SAFETY: `physical` came from this instance; the chain points at locals.
        unsafe { instance.raw.get_physical_device_features2(physical, &mut supported2) };
        let mirror_clamp_supported = supported12.sampler_mirror_clamp_to_edge == vk::TRUE;
        let mut v12 =
            vk::PhysicalDeviceVulkan12Features::default().sampler_mirror_clamp_to_edge(mirror_clamp_supported);
        let features = vk::PhysicalDeviceFeatures::default()
            .sampler_anisotropy(anisotropy_supported)
            .fill_mode_non_solid(supported.fill_mode_non_solid == vk::TRUE);
        // Dynamic rendering (no VkRenderPass/VkFramebuffer objects) and synchronization2
        // (one readable barrier struct) are core in Vulkan 1.3 and keep lessons short.
        let mut v13 = vk::PhysicalDeviceVulkan13Features::default().dynamic_rendering(true).synchronization2(true);
        let priorities = [1.0f32];
        let queue_info =
            [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
        // Where the driver offers it, let it page device memory out under pressure by its own
        // priorities (VK_EXT_pageable_device_local_memory, which needs VK_EXT_memory_priority):
        // gpu-allocator cannot give each allocation a priority itself.
        let (pageable, mut extensions) = pageable_memory(&instance, physical)?;
        if swapchain {
            // Presentation to a window (only devices offering it were candidates).
            extensions.push(ash::khr::swapchain::NAME.as_ptr());
        }
        let mut pageable_features =
            vk::PhysicalDevicePageableDeviceLocalMemoryFeaturesEXT::default().pageable_device_local_memory(true);
        let mut info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_info)
            .enabled_extension_names(&extensions)
            .enabled_features(&features)
            .push_next(&mut v13)
            .push_next(&mut v12);
        if pageable {
            info = info.push_next(&mut pageable_features);
        }
        // SAFETY: `info` points at locals that outlive the call.
        let raw = unsafe { instance.raw.create_device(physical, &info, None) }.vk("vkCreateDevice")?;
        // SAFETY: queue 0 of a family we created.
        let queue = unsafe { raw.get_device_queue(queue_family, 0) };

        let allocator = match Allocator::new(&AllocatorCreateDesc {
            instance: instance.raw.clone(),
            device: raw.clone(),
            physical_device: physical,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: block_sizes(&instance, physical),
        }) {
            Ok(a) => a,
            Err(source) => {
                // SAFETY: nothing was created from the device yet.
                unsafe { raw.destroy_device(None) };
                return Err(Error::Allocation { what: "the allocator".into(), source });
            }
        };
        let debug_utils =
            instance.debug_utils.as_ref().map(|_| ash::ext::debug_utils::Device::new(&instance.raw, &raw));
        Ok(Arc::new(Device {
            instance,
            physical,
            raw,
            queue,
            queue_family,
            properties,
            anisotropy_supported,
            mirror_clamp_supported,
            swapchain_enabled: swapchain,
            debug_utils,
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            created_objects: AtomicU64::new(0),
            allocations: AtomicU64::new(0),
        }))
    }

    /// Counts `count` Vulkan objects just created (engine wrappers call this at every
    /// `vkCreate*`; code that creates objects through `device.raw` itself may call it too).
    pub fn note_created(&self, count: u64) {
        self.created_objects.fetch_add(count, Ordering::Relaxed);
    }

    /// Counts one device-memory allocation (engine wrappers call this at every allocation).
    pub fn note_allocation(&self) {
        self.allocations.fetch_add(1, Ordering::Relaxed);
    }

    /// Objects and allocations made on this device so far (see [`CreationCounts`]).
    pub fn creation_counts(&self) -> CreationCounts {
        CreationCounts {
            objects: self.created_objects.load(Ordering::Relaxed),
            allocations: self.allocations.load(Ordering::Relaxed),
        }
    }

    /// The device's name, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub fn name(&self) -> String {
        self.properties.device_name_as_c_str().map(|c| c.to_string_lossy().into_owned()).unwrap_or_default()
    }

    /// Whether this is a CPU implementation such as lavapipe.
    pub fn is_cpu(&self) -> bool {
        self.properties.device_type == vk::PhysicalDeviceType::CPU
    }

    /// The device's limits (precision bits, maximum sizes, timestamp period...).
    pub fn limits(&self) -> &vk::PhysicalDeviceLimits {
        &self.properties.limits
    }

    /// Locks the memory allocator.
    pub fn allocator(&self) -> MutexGuard<'_, Allocator> {
        // A panic while the lock was held leaves the allocator usable; take it anyway.
        self.allocator.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Gives `handle` a name that validation messages and RenderDoc show.
    pub fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        let (Some(du), Ok(name)) = (&self.debug_utils, CString::new(name)) else { return };
        let info = vk::DebugUtilsObjectNameInfoEXT::default().object_handle(handle).object_name(&name);
        // SAFETY: `handle` belongs to this device; naming is best-effort, so errors are ignored.
        let _ = unsafe { du.set_debug_utils_object_name(&info) };
    }

    /// Format properties, to check filtering, blit and attachment support before use.
    pub fn format_properties(&self, format: vk::Format) -> vk::FormatProperties {
        // SAFETY: plain query on our physical device.
        unsafe { self.instance.raw.get_physical_device_format_properties(self.physical, format) }
    }

    /// Records commands with `record`, submits them, and waits until the GPU has finished.
    ///
    /// Teaching code favours this simple pattern (one command buffer, one fence, wait) over
    /// frames in flight: every lesson renders a fixed set of images and reads them back.
    pub fn submit_once<T>(&self, what: &str, record: impl FnOnce(vk::CommandBuffer) -> Result<T>) -> Result<T> {
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(self.queue_family)
            .flags(vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: plain creation; destroyed below on every path.
        let pool =
            unsafe { self.raw.create_command_pool(&pool_info, None) }.vk(format!("vkCreateCommandPool({what})"))?;
        self.note_created(1);
        let result = self.record_and_wait(pool, what, record);
        // SAFETY: `record_and_wait` waited for the GPU (or never submitted), so the buffer is idle.
        unsafe { self.raw.destroy_command_pool(pool, None) };
        result
    }

    fn record_and_wait<T>(
        &self,
        pool: vk::CommandPool,
        what: &str,
        record: impl FnOnce(vk::CommandBuffer) -> Result<T>,
    ) -> Result<T> {
        let alloc = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool is ours; the buffer is freed with the pool.
        let cmd =
            unsafe { self.raw.allocate_command_buffers(&alloc) }.vk(format!("vkAllocateCommandBuffers({what})"))?[0];
        self.note_created(1);
        self.set_name(cmd, what);
        let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: a fresh command buffer.
        unsafe { self.raw.begin_command_buffer(cmd, &begin) }.vk(format!("vkBeginCommandBuffer({what})"))?;
        let value = record(cmd)?;
        // SAFETY: recording started above.
        unsafe { self.raw.end_command_buffer(cmd) }.vk(format!("vkEndCommandBuffer({what})"))?;

        // SAFETY: plain creation; destroyed below.
        let fence = unsafe { self.raw.create_fence(&vk::FenceCreateInfo::default(), None) }.vk("vkCreateFence")?;
        self.note_created(1);
        let cmds = [cmd];
        let submit = [vk::SubmitInfo::default().command_buffers(&cmds)];
        // SAFETY: the command buffer is fully recorded; the fence is unsignalled.
        let submitted =
            unsafe { self.raw.queue_submit(self.queue, &submit, fence) }.vk(format!("vkQueueSubmit({what})"));
        // SAFETY: waiting on our own fence.
        let waited = submitted.and_then(|_| {
            unsafe { self.raw.wait_for_fences(&[fence], true, u64::MAX) }.vk(format!("vkWaitForFences({what})"))
        });
        // SAFETY: the GPU is done with it (or it was never submitted).
        unsafe { self.raw.destroy_fence(fence, None) };
        waited.map(|_| value)
    }

    /// Waits until the device is idle.
    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: plain call on our device.
        unsafe { self.raw.device_wait_idle() }.vk("vkDeviceWaitIdle")
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: every object made from the device holds an Arc<Device>, so all are gone; the
        // allocator frees its memory blocks before the device that owns them is destroyed.
        unsafe {
            let _ = self.raw.device_wait_idle();
            ManuallyDrop::drop(&mut self.allocator);
            self.raw.destroy_device(None);
        }
    }
}
