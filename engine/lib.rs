//! # parvo: a low-level Vulkan teaching engine
//!
//! *Multum in parvo*, "much in little", is where the MIP in mipmap comes from. parvo is the
//! engine behind a set of numbered lessons (`samples/`) on textures, filtering, mipmaps,
//! normal mapping and OBJ import. Lessons render headlessly to PNG files, so they run on any
//! Linux machine with Mesa's lavapipe software driver, and screenshot tests check them.
//!
//! The engine hides what is not the lesson's topic: instance and device creation
//! ([`Device`]), memory ([`Buffer`], [`Image`] through gpu-allocator), uploads
//! ([`texture::upload`]), render targets and readback ([`OffscreenTarget`]), GPU timing
//! ([`GpuTimer`]). Every owner frees its Vulkan objects in `Drop` and holds an `Arc<Device>`,
//! so the device is destroyed last.

#![warn(missing_docs)]

pub mod error;
pub mod geometry;
pub mod lesson;
pub mod measure;
pub mod mesh_obj;
pub mod scene;
pub mod scenes;
pub mod shading;
pub mod texture;
pub mod vulkan;
#[cfg(feature = "window")]
pub mod window;

pub use ash::vk;
pub use error::{Error, Result};
pub use mesh_obj::gpu_mesh::GpuMesh;
pub use mesh_obj::{MeshObjFile, ObjOptions, ObjWarning};
pub use texture::mip_chain::{FilterMode, MipChain};
pub use texture::reference_sampler::ReferenceSampler;
pub use vulkan::buffer::{Buffer, MemoryLocation};
pub use vulkan::descriptors::{Binding, DescriptorSet};
pub use vulkan::device::{Device, DeviceConfig};
pub use vulkan::image::{Image, ImageDesc};
pub use vulkan::image_view::ImageView;
pub use vulkan::instance::Validation;
pub use vulkan::offscreen::OffscreenTarget;
pub use vulkan::pipeline::{ComputePipeline, GraphicsDesc, GraphicsPipeline};
pub use vulkan::sampler::{Sampler, SamplerDesc};
pub use vulkan::timer::GpuTimer;
