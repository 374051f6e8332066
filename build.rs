//! Compiles every GLSL shader in `shaders-glsl/` to SPIR-V at build time and embeds the words
//! in a generated Rust module (`OUT_DIR/shaders.rs`, included by `engine/vulkan/shaders.rs`).
//!
//! The work is done by `parvo-shader-build` (`shader-build/`), the same helper a student's
//! crate calls from its own `build.rs`, so both follow one set of rules: the stage from the
//! extension, `#include` next to the file and then in `shaders-glsl/include/`,
//! `// @variant NAME DEFINE[=VALUE] ...` lines, `&[u32]` constants such as
//! `TEXTURE_QUAD_VERT` and `BICUBIC_FRAG_BSPLINE4`, and glslang's `file:line: error: ...` on a
//! GLSL error. No GLSL is compiled at run time and no `.spv` file is ever written to the source
//! tree.

fn main() -> std::process::ExitCode {
    parvo_shader_build::build("shaders-glsl")
}
