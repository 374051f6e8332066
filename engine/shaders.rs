//! SPIR-V of every shader in `shaders-glsl/`, compiled by `build.rs` with glslang (shaderc).
//!
//! `quad.vert` becomes [`QUAD_VERT`]-style constants; variants declared in a shader with
//! `// @variant NAME DEFINES` become `FILE_EXT_NAME`. Each constant is a `&[u32]`.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
