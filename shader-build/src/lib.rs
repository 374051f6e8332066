//! # parvo-shader-build: GLSL to SPIR-V in a build script
//!
//! parvo compiles its shaders when the crate is built, never at run time, and embeds the
//! SPIR-V words in the program. This crate is that build step, so a crate of your own compiles
//! its GLSL exactly as parvo compiles `shaders-glsl/` (parvo's own `build.rs` is one call to
//! [`build`]):
//!
//! ```no_run
//! // build.rs (with `parvo-shader-build` under [build-dependencies])
//! fn main() -> std::process::ExitCode {
//!     parvo_shader_build::build("shaders")
//! }
//! ```
//!
//! ```text
//! // src/main.rs: the constants land in one generated module
//! mod shaders {
//!     include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
//! }
//! // shaders::QUAD_FRAG is the SPIR-V of shaders/quad.frag, a &'static [u32]
//! ```
//!
//! The rules:
//! * Every `.vert`, `.frag` and `.comp` file directly in the folder is a shader; the extension
//!   names the stage (vertex, fragment, compute).
//! * `#include "x.glsl"` is looked up next to the including file, then in the folder's
//!   `include/` subfolder, then in any folder added with [`Shaders::include_dir`].
//! * A line `// @variant NAME DEFINE[=VALUE] ...` compiles the shader once per such line, with
//!   those macros defined; a file with variants is compiled only as its variants.
//! * Names: `texture_quad.vert` becomes the constant `TEXTURE_QUAD_VERT`; variant `bspline4`
//!   of `bicubic.frag` becomes `BICUBIC_FRAG_BSPLINE4`.
//! * Each constant is a `&[u32]`. SPIR-V is a stream of 32-bit words and Vulkan reads it as
//!   such, so the code must be 4-byte aligned: a `&[u32]` is, by construction, while the
//!   `&[u8]` of `include_bytes!("x.spv")` has no alignment guarantee.
//! * The target is Vulkan 1.2 (SPIR-V 1.5), optimised for performance, with debug information
//!   (source names in RenderDoc captures and in validation messages).
//! * A GLSL error fails the build with glslang's `file:line: error: ...` message, the path
//!   relative to the crate root; every failing shader is reported, not only the first.
//!
//! Linking glslang: the `shaderc` crate either links a prebuilt glslang or builds it from
//! source (cmake, python3, several minutes). parvo's `.cargo/config.toml`, which
//! `make new-crate` copies into a new crate, links Debian's static libraries instead.

#![warn(missing_docs)]

use std::cell::RefCell;
use std::fmt::{self, Write as _};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Compiles the shaders in `dir` (relative to the crate root) into `OUT_DIR/shaders.rs`, the
/// whole job of a build script. On failure it prints the error (with `file:line` for GLSL) and
/// returns a failing exit code, which stops the build.
pub fn build(dir: impl AsRef<Path>) -> ExitCode {
    match Shaders::new(dir).and_then(|shaders| shaders.write_module("shaders.rs")) {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// A macro definition, `NAME` or `NAME=VALUE`, as `-D` on a compiler's command line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Define {
    /// The macro's name.
    pub name: String,
    /// Its value; `None` defines it empty (enough for `#ifdef`).
    pub value: Option<String>,
}

impl fmt::Display for Define {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.value {
            Some(v) => write!(f, "{}={v}", self.name),
            None => f.write_str(&self.name),
        }
    }
}

/// One compiled shader, or one variant of a shader.
#[derive(Clone, Debug)]
pub struct Spirv {
    /// The Rust constant it becomes, e.g. `TEXTURE_QUAD_VERT`.
    pub constant: String,
    /// The source file, relative to the crate root (as in messages).
    pub source: String,
    /// The variant's macro definitions; empty for a shader without variants.
    pub defines: Vec<Define>,
    /// The SPIR-V code.
    pub words: Vec<u32>,
    /// glslang's warnings (empty if none).
    pub warnings: String,
}

/// What compiling a folder produced.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The shaders in file-name order, variants in the order of their lines.
    pub shaders: Vec<Spirv>,
    /// Every file and folder read, so that cargo reruns the build script when one changes.
    pub inputs: Vec<PathBuf>,
}

/// Why shaders could not be built. The messages name the file (and line) and what to do.
#[derive(Debug)]
pub enum Error {
    /// A variable that cargo sets for build scripts is missing: not called from `build.rs`.
    NotInBuildScript(&'static str),
    /// A file or folder could not be read or written.
    Io {
        /// What was being done.
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// glslang could not be started.
    Compiler(String),
    /// A file name or a `// @variant` line gives no usable constant name, or two give the same.
    Name {
        /// The file, relative to the crate root, with `:line` where a line is at fault.
        at: String,
        /// What is wrong and how to fix it.
        message: String,
    },
    /// GLSL that did not compile: one entry per failing shader or variant, each holding
    /// glslang's `file:line: error: ...` messages.
    Glsl(Vec<String>),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NotInBuildScript(var) => {
                write!(
                    f,
                    "{var} is not set: call parvo_shader_build from a build script (build.rs), where cargo sets it"
                )
            }
            Error::Io { action, path, source } => write!(f, "{action} {}: {source}", path.display()),
            Error::Compiler(message) => {
                write!(f, "cannot start the GLSL compiler (glslang through shaderc): {message}")
            }
            Error::Name { at, message } => write!(f, "{at}: {message}"),
            Error::Glsl(failures) => {
                for failure in failures {
                    writeln!(f, "{failure}\n")?;
                }
                write!(f, "{} shader(s) failed to compile; fix the GLSL above (file:line) and rebuild", failures.len())
            }
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// A folder of GLSL shaders to compile, and where its includes are found.
#[derive(Clone, Debug)]
pub struct Shaders {
    root: PathBuf,
    dir: PathBuf,
    include_dirs: Vec<PathBuf>,
}

impl Shaders {
    /// The shaders in `dir`, relative to the crate root (`CARGO_MANIFEST_DIR`), with includes
    /// searched in `dir/include/` (if it exists). Fails outside a build script.
    pub fn new(dir: impl AsRef<Path>) -> Result<Self, Error> {
        let root = std::env::var_os("CARGO_MANIFEST_DIR").ok_or(Error::NotInBuildScript("CARGO_MANIFEST_DIR"))?;
        Ok(Shaders::in_root(root, dir))
    }

    /// As [`Shaders::new`], for a crate root given explicitly (tests, tools).
    pub fn in_root(root: impl Into<PathBuf>, dir: impl AsRef<Path>) -> Self {
        let root = root.into();
        let dir = root.join(dir);
        let include = dir.join("include");
        let include_dirs = if include.is_dir() { vec![include] } else { Vec::new() };
        Shaders { root, dir, include_dirs }
    }

    /// Also looks up `#include` files in `dir` (relative to the crate root), after the others.
    pub fn include_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.include_dirs.push(self.root.join(dir));
        self
    }

    /// A path as messages show it: relative to the crate root where it is inside it.
    fn shown(&self, path: &Path) -> String {
        path.strip_prefix(&self.root).unwrap_or(path).display().to_string()
    }

    /// Compiles every shader and variant. All GLSL errors are collected before failing.
    pub fn compile(&self) -> Result<Compiled, Error> {
        let compiler = shaderc::Compiler::new().map_err(|e| Error::Compiler(e.to_string()))?;
        let inputs = RefCell::new(vec![self.dir.clone()]);
        inputs.borrow_mut().extend(self.include_dirs.iter().cloned());

        let mut sources: Vec<PathBuf> = std::fs::read_dir(&self.dir)
            .map_err(|source| Error::Io { action: "cannot list the shader folder", path: self.dir.clone(), source })?
            .filter_map(|entry| entry.ok().map(|e| e.path()))
            .filter(|p| p.is_file() && stage_of(p).is_some())
            .collect();
        sources.sort();

        let mut shaders: Vec<Spirv> = Vec::new();
        let mut failures = Vec::new();
        for path in &sources {
            inputs.borrow_mut().push(path.clone());
            let shown = self.shown(path);
            let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
                action: "cannot read shader",
                path: path.clone(),
                source,
            })?;
            let kind = stage_of(path).ok_or_else(|| Error::Name {
                at: shown.clone(),
                message: "not a shader stage (.vert, .frag, .comp)".into(),
            })?;
            let file_name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            let base = constant_name(file_name).ok_or_else(|| Error::Name {
                at: shown.clone(),
                message: format!(
                    "the file name does not make a Rust constant name; rename it to letters, digits, `_` and `-` \
                         (starting with a letter), e.g. `{}`",
                    suggest_file_name(file_name)
                ),
            })?;
            let variants = parse_variants(&text, &shown)?;
            let jobs: Vec<(String, Vec<Define>)> = if variants.is_empty() {
                vec![(base, Vec::new())]
            } else {
                variants
                    .into_iter()
                    .map(|(name, defines)| (format!("{base}_{}", name.to_uppercase()), defines))
                    .collect()
            };

            for (constant, defines) in jobs {
                if let Some(other) = shaders.iter().find(|s| s.constant == constant) {
                    return Err(Error::Name {
                        at: shown,
                        message: format!("gives the constant {constant}, as {} does; rename one of them", other.source),
                    });
                }
                let mut options = shaderc::CompileOptions::new().map_err(|e| Error::Compiler(e.to_string()))?;
                options.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_2 as u32);
                options.set_source_language(shaderc::SourceLanguage::GLSL);
                options.set_optimization_level(shaderc::OptimizationLevel::Performance);
                options.set_generate_debug_info();
                for d in &defines {
                    options.add_macro_definition(&d.name, d.value.as_deref());
                }
                options.set_include_callback(|requested, _kind, requester, _depth| {
                    let found = self.resolve_include(requested, requester)?;
                    inputs.borrow_mut().push(found.0);
                    Ok(found.1)
                });
                match compiler.compile_into_spirv(&text, kind, &shown, "main", Some(&options)) {
                    Ok(artifact) => shaders.push(Spirv {
                        constant,
                        source: shown.clone(),
                        defines,
                        words: artifact.as_binary().to_vec(),
                        warnings: if artifact.get_num_warnings() > 0 {
                            artifact.get_warning_messages()
                        } else {
                            String::new()
                        },
                    }),
                    // glslang's messages already read `shaders/x.frag:12: error: ...`.
                    Err(shaderc::Error::CompilationError(_, messages)) => {
                        failures.push(format!("GLSL error in {shown} (constant {constant}):\n{}", messages.trim_end()))
                    }
                    Err(e) => failures.push(format!("glslang failed on {shown} (constant {constant}): {e}")),
                }
            }
        }
        if !failures.is_empty() {
            return Err(Error::Glsl(failures));
        }
        Ok(Compiled { shaders, inputs: inputs.into_inner() })
    }

    /// Finds an `#include`: next to the including file, then in the include folders. Returns
    /// the file's path and what glslang needs (its shown name and text).
    fn resolve_include(&self, requested: &str, requester: &str) -> Result<(PathBuf, shaderc::ResolvedInclude), String> {
        let beside = self.root.join(requester).parent().map(|d| d.join(requested));
        for candidate in beside.into_iter().chain(self.include_dirs.iter().map(|d| d.join(requested))) {
            if let Ok(content) = std::fs::read_to_string(&candidate) {
                let resolved_name = self.shown(&candidate);
                return Ok((candidate, shaderc::ResolvedInclude { resolved_name, content }));
            }
        }
        let searched: Vec<String> = self.include_dirs.iter().map(|d| format!("{}/", self.shown(d))).collect();
        Err(format!(
            "#include \"{requested}\" not found next to {requester}{}{}",
            if searched.is_empty() { "" } else { " or in " },
            searched.join(", ")
        ))
    }

    /// Compiles the shaders and writes the Rust module to `OUT_DIR/file_name`, telling cargo
    /// to rerun the build script when a shader or include changes. Returns the module's path.
    pub fn write_module(&self, file_name: &str) -> Result<PathBuf, Error> {
        let out_dir = std::env::var_os("OUT_DIR").ok_or(Error::NotInBuildScript("OUT_DIR"))?;
        let compiled = self.compile()?;
        for input in &compiled.inputs {
            println!("cargo:rerun-if-changed={}", input.display());
        }
        for s in compiled.shaders.iter().filter(|s| !s.warnings.is_empty()) {
            println!("cargo:warning={} ({}): {}", s.source, s.constant, s.warnings.trim().replace('\n', " | "));
        }
        let path = PathBuf::from(out_dir).join(file_name);
        // Written beside and renamed, so an interrupted build never leaves half a module.
        let partial = path.with_extension("rs.partial");
        std::fs::write(&partial, rust_module(&compiled, &self.shown(&self.dir))).map_err(|source| Error::Io {
            action: "cannot write",
            path: partial.clone(),
            source,
        })?;
        std::fs::rename(&partial, &path).map_err(|source| Error::Io {
            action: "cannot write",
            path: path.clone(),
            source,
        })?;
        Ok(path)
    }
}

/// The Rust source of the generated module: one documented `pub const NAME: &[u32]` per shader.
pub fn rust_module(compiled: &Compiled, from: &str) -> String {
    let mut out = format!("// Generated by parvo-shader-build from {from}/. Do not edit.\n\n");
    for s in &compiled.shaders {
        let defines: Vec<String> = s.defines.iter().map(Define::to_string).collect();
        let with = if defines.is_empty() { String::new() } else { format!(" with `{}`", defines.join(" ")) };
        let _ = writeln!(out, "/// SPIR-V of `{}`{with}.", s.source);
        let _ = write!(out, "pub const {}: &[u32] = &[", s.constant);
        for (i, w) in s.words.iter().enumerate() {
            if i % 8 == 0 {
                out.push_str("\n    ");
            }
            let _ = write!(out, "0x{w:08x}, ");
        }
        out.push_str("\n];\n\n");
    }
    out
}

/// The stage a file's extension names.
fn stage_of(path: &Path) -> Option<shaderc::ShaderKind> {
    match path.extension()?.to_str()? {
        "vert" => Some(shaderc::ShaderKind::Vertex),
        "frag" => Some(shaderc::ShaderKind::Fragment),
        "comp" => Some(shaderc::ShaderKind::Compute),
        _ => None,
    }
}

/// `texture_quad.vert` → `TEXTURE_QUAD_VERT`; `None` if that is not a Rust identifier.
fn constant_name(file_name: &str) -> Option<String> {
    let name = file_name.replace(['.', '-'], "_").to_uppercase();
    let first_ok = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    (first_ok && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')).then_some(name)
}

/// A file name close to `file_name` that [`constant_name`] accepts.
fn suggest_file_name(file_name: &str) -> String {
    let cleaned: String =
        file_name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '.' || c == '-' { c } else { '_' }).collect();
    if cleaned.starts_with(|c: char| c.is_ascii_alphabetic()) {
        cleaned
    } else {
        format!("s{cleaned}")
    }
}

/// The `// @variant NAME A=1 B` lines of a shader, in file order.
fn parse_variants(source: &str, shown: &str) -> Result<Vec<(String, Vec<Define>)>, Error> {
    let mut variants: Vec<(String, Vec<Define>)> = Vec::new();
    for (i, line) in source.lines().enumerate() {
        let Some(rest) = line.trim().strip_prefix("// @variant") else { continue };
        let at = format!("{shown}:{}", i + 1);
        let mut parts = rest.split_whitespace();
        let name = parts.next().unwrap_or_default();
        let name_ok = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !name_ok {
            return Err(Error::Name {
                at,
                message: format!(
                    "`// @variant` needs a name of letters, digits and `_` first (found `{name}`), e.g. \
                     `// @variant fast USE_FAST=1`"
                ),
            });
        }
        if variants.iter().any(|(n, _)| n.eq_ignore_ascii_case(name)) {
            return Err(Error::Name { at, message: format!("variant `{name}` is declared twice; rename one") });
        }
        let defines = parts
            .map(|d| match d.split_once('=') {
                Some((k, v)) => Define { name: k.to_string(), value: Some(v.to_string()) },
                None => Define { name: d.to_string(), value: None },
            })
            .collect();
        variants.push((name.to_string(), defines));
    }
    Ok(variants)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder under the system temporary folder, removed when dropped.
    struct TempCrate(PathBuf);

    impl TempCrate {
        fn new(name: &str, files: &[(&str, &str)]) -> Self {
            let root = std::env::temp_dir().join(format!("parvo-shader-build-{}-{name}", std::process::id()));
            let _ = std::fs::remove_dir_all(&root);
            for (path, text) in files {
                let path = root.join(path);
                std::fs::create_dir_all(path.parent().unwrap()).unwrap();
                std::fs::write(path, text).unwrap();
            }
            TempCrate(root)
        }
    }

    impl Drop for TempCrate {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    const SPIRV_MAGIC: u32 = 0x0723_0203;

    #[test]
    fn stages_includes_and_variants() {
        let krate = TempCrate::new(
            "ok",
            &[
                ("shaders/include/common.glsl", "vec4 grey(float v) { return vec4(v, v, v, 1.0); }\n"),
                ("shaders/local.glsl", "const float HALF = 0.5;\n"),
                (
                    "shaders/a.frag",
                    "#version 450\n#extension GL_GOOGLE_include_directive : require\n#include \"local.glsl\"\n\
                     #include \"common.glsl\"\nlayout(location = 0) out vec4 o;\nvoid main() { o = grey(HALF); }\n",
                ),
                (
                    "shaders/b-c.vert",
                    "#version 450\n// @variant one SCALE=1.0\n// @variant two SCALE=2.0 FLAG\n\
                     void main() { gl_Position = vec4(SCALE, 0.0, 0.0, 1.0); }\n",
                ),
                ("shaders/notes.txt", "not a shader"),
            ],
        );
        let compiled = Shaders::in_root(&krate.0, "shaders").compile().unwrap();
        let names: Vec<&str> = compiled.shaders.iter().map(|s| s.constant.as_str()).collect();
        assert_eq!(names, ["A_FRAG", "B_C_VERT_ONE", "B_C_VERT_TWO"]);
        for s in &compiled.shaders {
            assert_eq!(s.words[0], SPIRV_MAGIC, "{} is not SPIR-V", s.constant);
        }
        assert_ne!(compiled.shaders[1].words, compiled.shaders[2].words, "the variants' SCALE differs");
        assert_eq!(compiled.shaders[2].defines[1], Define { name: "FLAG".into(), value: None });
        for include in ["shaders/local.glsl", "shaders/include/common.glsl"] {
            assert!(compiled.inputs.contains(&krate.0.join(include)), "{include} missing from {:?}", compiled.inputs);
        }
        let module = rust_module(&compiled, "shaders");
        assert!(module
            .contains("/// SPIR-V of `shaders/b-c.vert` with `SCALE=2.0 FLAG`.\npub const B_C_VERT_TWO: &[u32] = &["));
    }

    #[test]
    fn glsl_errors_name_file_and_line_for_every_failing_shader() {
        let krate = TempCrate::new(
            "glsl",
            &[
                ("shaders/good.frag", "#version 450\nvoid main() {}\n"),
                ("shaders/bad.frag", "#version 450\n\nvoid main() {\n    float x = undefined_gain;\n}\n"),
                ("shaders/worse.vert", "#version 450\nvoid main() { gl_Position = 1; }\n"),
            ],
        );
        let err = Shaders::in_root(&krate.0, "shaders").compile().unwrap_err();
        let Error::Glsl(failures) = &err else { panic!("expected GLSL errors, got {err}") };
        assert_eq!(failures.len(), 2, "{err}");
        let text = err.to_string();
        assert!(text.contains("shaders/bad.frag:4: error: 'undefined_gain' : undeclared identifier"), "{text}");
        assert!(text.contains("shaders/worse.vert:2: error"), "{text}");
        assert!(text.contains("2 shader(s) failed to compile"), "{text}");
    }

    #[test]
    fn missing_include_says_where_it_looked() {
        let krate = TempCrate::new(
            "include",
            &[
                ("shaders/include/.keep", ""),
                (
                    "shaders/a.frag",
                    "#version 450\n#extension GL_GOOGLE_include_directive : require\n#include \"nope.glsl\"\n\
                     void main() {}\n",
                ),
            ],
        );
        let text = Shaders::in_root(&krate.0, "shaders").compile().unwrap_err().to_string();
        assert!(text.contains("shaders/a.frag:3: error"), "{text}");
        assert!(
            text.contains("#include \"nope.glsl\" not found next to shaders/a.frag or in shaders/include/"),
            "{text}"
        );
    }

    #[test]
    fn names_that_make_no_constant_are_rejected_with_a_fix() {
        let krate = TempCrate::new("name", &[("shaders/my shader.frag", "#version 450\nvoid main() {}\n")]);
        let text = Shaders::in_root(&krate.0, "shaders").compile().unwrap_err().to_string();
        assert!(text.starts_with("shaders/my shader.frag: the file name does not make"), "{text}");
        assert!(text.contains("`my_shader.frag`"), "{text}");

        let krate =
            TempCrate::new("variant", &[("shaders/a.frag", "#version 450\n// @variant 2x X=2\nvoid main() {}\n")]);
        let text = Shaders::in_root(&krate.0, "shaders").compile().unwrap_err().to_string();
        assert!(text.starts_with("shaders/a.frag:2: `// @variant` needs a name"), "{text}");

        let krate = TempCrate::new(
            "duplicate",
            &[
                ("shaders/a-b.frag", "#version 450\nvoid main() {}\n"),
                ("shaders/a_b.frag", "#version 450\nvoid main() {}\n"),
            ],
        );
        let text = Shaders::in_root(&krate.0, "shaders").compile().unwrap_err().to_string();
        assert!(text.contains("gives the constant A_B_FRAG, as shaders/a-b.frag does"), "{text}");
    }

    #[test]
    fn a_missing_folder_is_named() {
        let krate = TempCrate::new("missing", &[("Cargo.toml", "")]);
        let text = Shaders::in_root(&krate.0, "shaders").compile().unwrap_err().to_string();
        assert!(text.starts_with("cannot list the shader folder ") && text.contains("shaders"), "{text}");
    }
}
