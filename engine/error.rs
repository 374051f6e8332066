//! The engine's one error type.
//!
//! Every fallible call in `engine/` returns [`Result`]. Each variant says what went wrong in
//! words a student can act on: which file, which object, which Vulkan call, and what to
//! install or change. Lessons print it with `{}` and exit with a non-zero status.

use std::path::PathBuf;

use ash::vk;

/// Everything that can go wrong in parvo.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The Vulkan loader (`libvulkan.so.1`) could not be opened.
    #[error(
        "no Vulkan loader found ({0}).\n  fix: install it, e.g. `sudo apt-get install libvulkan1 mesa-vulkan-drivers` \
         (or run `make deps`)"
    )]
    NoLoader(String),

    /// The loader works but no device offers Vulkan 1.3 with a graphics queue.
    #[error(
        "no usable Vulkan device: {0}.\n  fix: install a Vulkan driver; on any Linux machine the CPU driver \
         lavapipe works: `sudo apt-get install mesa-vulkan-drivers` (or run `make deps`)"
    )]
    NoDevice(String),

    /// `--device` / `PARVO_DEVICE` matched nothing.
    #[error("no Vulkan device matches {wanted:?}; devices present: {available}.\n  fix: pass a name fragment or index from that list with --device or PARVO_DEVICE")]
    DeviceNotFound {
        /// What the user asked for.
        wanted: String,
        /// The devices that exist, as `index: name (type)`.
        available: String,
    },

    /// Validation was required (tests, `PARVO_VALIDATION=1`) but the layer is not installed.
    #[error(
        "the Vulkan validation layer VK_LAYER_KHRONOS_validation is required but not installed.\n  fix: \
         `sudo apt-get install vulkan-validationlayers` (or run `make deps`)"
    )]
    NoValidationLayer,

    /// A Vulkan call failed.
    #[error("Vulkan call {call} failed: {result:?}")]
    Vulkan {
        /// The call and the object it was for, e.g. `vkCreateImage(earth colour)`.
        call: String,
        /// The result code.
        result: vk::Result,
    },

    /// A format, feature or limit the lesson needs is not offered by the device.
    #[error("{what} is not supported by {device}.\n  fix: {fix}")]
    Unsupported {
        /// What is missing, e.g. `linear blit from R8G8B8A8_SRGB`.
        what: String,
        /// The device's name.
        device: String,
        /// What the student can do.
        fix: String,
    },

    /// GPU memory allocation failed.
    #[error("GPU memory allocation for {what} failed: {source}")]
    Allocation {
        /// The object the memory was for.
        what: String,
        /// gpu-allocator's error.
        #[source]
        source: gpu_allocator::AllocationError,
    },

    /// A file could not be read or written.
    #[error("{action} {path}: {source}")]
    Io {
        /// `cannot read`, `cannot write`, ...
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },

    /// An image file exists but could not be decoded or encoded.
    #[error("image {path}: {message}")]
    Image {
        /// The file.
        path: PathBuf,
        /// What the decoder or encoder said, and what to do.
        message: String,
    },

    /// An argument is outside what makes sense (a zero or absurd size, a bad option).
    #[error("invalid {what}: {message}")]
    Invalid {
        /// The argument's name.
        what: String,
        /// Why, and the valid range.
        message: String,
    },

    /// An OBJ or MTL file is malformed: names the file, the line (1-based, when the problem
    /// sits on one line) and what is wrong, so a student can open the file at that line.
    #[error("{path}{}: {message}", line_suffix(*.line))]
    Obj {
        /// The file (or the name given to `MeshObjFile::from_bytes`, e.g. `<string>`).
        path: String,
        /// The 1-based line, or `None` for a problem with the whole file.
        line: Option<usize>,
        /// What is wrong and, where it helps, how to fix it.
        message: String,
    },

    /// `--window` was asked for, but there is no display to open a window on.
    #[error(
        "--window needs a display, and {0}.\n  fix: run it in a desktop session, or on a virtual X server: \
         `xvfb-run -a -s '-screen 0 1280x1024x24' cargo run --release --example 06_mipmaps -- --window` \
         (xvfb-run comes with `sudo apt-get install xvfb`, or `make deps`); without --window the lesson writes PNGs"
    )]
    NoDisplay(String),

    /// The validation layer reported errors or warnings during a run.
    #[error("{errors} Vulkan validation error(s) and {warnings} warning(s) were reported (see the messages above)")]
    Validation {
        /// Number of error messages.
        errors: u32,
        /// Number of warning messages.
        warnings: u32,
    },
}

/// `:LINE` for [`Error::Obj`] messages, empty when the problem has no single line.
fn line_suffix(line: Option<usize>) -> String {
    line.map(|l| format!(":{l}")).unwrap_or_default()
}

/// `Result` with parvo's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Adds the name of the failed Vulkan call to a `vk::Result`.
pub trait VkContext<T> {
    /// Turns `Err(vk::Result)` into [`Error::Vulkan`] naming `call`.
    fn vk(self, call: impl Into<String>) -> Result<T>;
}

impl<T> VkContext<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: impl Into<String>) -> Result<T> {
        self.map_err(|result| Error::Vulkan { call: call.into(), result })
    }
}

impl Error {
    /// Builds [`Error::Invalid`].
    pub fn invalid(what: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid { what: what.into(), message: message.into() }
    }
}
