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
//!
//! ## Features
//! The Vulkan core (everything but the two below) has no optional dependency. Both are on by
//! default, because parvo's own lessons, tests and reports need them; a crate of your own
//! turns them off with `default-features = false` and names what it uses (`make new-crate`
//! writes such a crate):
//! - `cli`: [`lesson::CommonArgs`], the `--device` and `--out` options of every lesson (clap).
//! - `report`: [`measure::metrics`] (FLIP, PSNR) and [`measure::plot`] (PNG plots); these
//!   build NVIDIA's C++ FLIP and plotters.
//!
//! GLSL is compiled at build time by `parvo-shader-build` (`shader-build/`), which a crate of
//! your own can call from its `build.rs` as well.

#![warn(missing_docs)]

pub mod error;
pub mod geometry;
pub mod lesson;
pub mod measure;
pub mod mesh_obj;
pub mod scene;
pub mod scenes;
pub mod shading;
pub mod text;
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
