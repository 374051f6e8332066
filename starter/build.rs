//! Compiles every shader in `shaders/` to SPIR-V when the crate is built, into the module
//! that `src/main.rs` includes: `shaders/quad.frag` becomes `shaders::QUAD_FRAG`, a `&[u32]`.
//! `#include "x.glsl"` is found next to the shader or in `shaders/include/`; a GLSL error stops
//! the build with `file:line`.

fn main() -> std::process::ExitCode {
    parvo_shader_build::build("shaders")
}
