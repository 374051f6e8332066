//! Vulkan plumbing: everything between "open the GPU" and "a frame is drawn", each owner in
//! its own file. Lessons use these types to write their own topic out in full (a sampler's
//! fields, a blit loop, a pipeline's vertex layout) without repeating the setup around it.
//!
//! Ownership: every owner holds an `Arc<Device>` and frees its handles in `Drop`, so the
//! device is always destroyed last.

pub mod allow_list;
pub mod buffer;
pub mod commands;
pub mod descriptors;
pub mod device;
pub mod image;
pub mod image_view;
pub mod instance;
pub mod offscreen;
pub mod pipeline;
pub mod sampler;
pub mod shaders;
pub mod timer;
