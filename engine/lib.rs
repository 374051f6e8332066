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

pub mod buffer;
pub mod camera;
pub mod commands;
pub mod descriptors;
pub mod device;
pub mod error;
pub mod gpu_mesh;
pub mod icosphere;
pub mod image;
pub mod image_view;
pub mod instance;
pub mod lesson;
pub mod lod_check;
pub mod mesh_obj;
pub mod metrics;
pub mod mip_chain;
pub mod normal_map;
pub mod normal_truth;
pub mod offscreen;
pub mod pipeline;
pub mod plane_scene;
pub mod plot;
pub mod reference_sampler;
pub mod sampler;
pub mod shaders;
pub mod sphere;
pub mod sphere_pass;
pub mod tangent_frames;
pub mod texture;
pub mod textured_quad;
pub mod timer;
pub mod triangulate;
pub mod uv_projection;

pub use ash::vk;
pub use buffer::{Buffer, MemoryLocation};
pub use descriptors::{Binding, DescriptorSet};
pub use device::{Device, DeviceConfig};
pub use error::{Error, Result};
pub use gpu_mesh::GpuMesh;
pub use image::{Image, ImageDesc};
pub use image_view::ImageView;
pub use instance::Validation;
pub use mesh_obj::{MeshObjFile, ObjOptions, ObjWarning};
pub use mip_chain::{FilterMode, MipChain};
pub use offscreen::OffscreenTarget;
pub use pipeline::{ComputePipeline, GraphicsDesc, GraphicsPipeline};
pub use reference_sampler::ReferenceSampler;
pub use sampler::{Sampler, SamplerDesc};
pub use timer::GpuTimer;
