//! SPIR-V of every shader in `shaders-glsl/`, compiled by `build.rs` with glslang (shaderc).
//!
//! `texture_quad.vert` becomes [`TEXTURE_QUAD_VERT`]; variants declared in a shader with
//! `// @variant NAME DEFINES` become `FILE_EXT_NAME` (e.g. [`BICUBIC_FRAG_BSPLINE4`]). Each
//! constant is a `&[u32]`.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
