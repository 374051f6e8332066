//! The Vulkan instance: the loader, the validation layer and the debug messenger.
//!
//! Validation is on whenever `VK_LAYER_KHRONOS_validation` is installed, with synchronization
//! validation (it catches missing or wrong barriers, the most common Vulkan mistake). Every
//! error or warning the layer reports is printed and counted; [`Instance::validation_counts`]
//! lets a lesson or test fail on any of them.
//!
//! **Best practices** ([`Validation::BestPractices`], or `PARVO_BEST_PRACTICES=1` for any
//! program) adds the layer's portability and performance advice: barriers whose access masks
//! do not fit the layouts, stage masks wider than needed, clears a GPU cannot compress. Its
//! NVIDIA and AMD checks stand in for those GPUs while parvo runs on lavapipe; layer 1.3.239
//! takes them only from the environment, so set
//! `VK_LAYER_ENABLES=`[`VENDOR_CHECKS`] as well. Messages that do not apply to parvo are in
//! `validation-allow.txt` ([`crate::vulkan::allow_list`]): printed, marked allowed, not counted.

use std::ffi::{c_char, c_void, CStr};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Arc;

use ash::vk;

use crate::error::{Error, Result, VkContext};
use crate::vulkan::allow_list::{self, AllowList};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// The value of `VK_LAYER_ENABLES` that turns on the validation layer's NVIDIA and AMD
/// best-practices checks, with best practices itself. Layer 1.3.239 has no API for the vendor
/// checks (`VK_EXT_layer_settings` came later), so they are set in the environment of the
/// program, before it starts: `tests/best_practices.rs` does this for every lesson.
pub const VENDOR_CHECKS: &str = "VK_VALIDATION_FEATURE_ENABLE_BEST_PRACTICES_EXT:\
VALIDATION_CHECK_ENABLE_VENDOR_SPECIFIC_NVIDIA:VALIDATION_CHECK_ENABLE_VENDOR_SPECIFIC_AMD";

/// Whether to load the validation layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Validation {
    /// On if installed (the default for lessons); `PARVO_VALIDATION=0` turns it off,
    /// `PARVO_VALIDATION=1` makes it required.
    Auto,
    /// Fail with [`Error::NoValidationLayer`] if the layer is missing (tests use this).
    Required,
    /// Never load it (benchmarks, to measure the driver and not the layer).
    Off,
    /// Required, with the layer's best-practices checks on as well (see the module docs).
    BestPractices,
}

impl Validation {
    /// Applies the environment: `PARVO_BEST_PRACTICES=1` turns `Auto` and `Required` into
    /// `BestPractices`; otherwise `PARVO_VALIDATION` applies to `Auto`. `Off` stays off (it
    /// is chosen in code, by programs that time the driver).
    pub fn from_env(self) -> Self {
        let var = |name| std::env::var(name).ok();
        match (self, var("PARVO_BEST_PRACTICES").as_deref(), var("PARVO_VALIDATION").as_deref()) {
            (Validation::Auto | Validation::Required, Some("1"), _) => Validation::BestPractices,
            (Validation::Auto, _, Some("0")) => Validation::Off,
            (Validation::Auto, _, Some("1")) => Validation::Required,
            (v, _, _) => v,
        }
    }
}

/// Errors and warnings reported by the validation layer so far, and the allow list that
/// decides which warnings do not count.
#[derive(Debug, Default)]
pub struct ValidationCounters {
    errors: AtomicU32,
    warnings: AtomicU32,
    allowed: AtomicU32,
    allow: AllowList,
}

/// The loaded Vulkan library and the `VkInstance`, with the debug messenger if validation is on.
pub struct Instance {
    /// The function loader (keeps `libvulkan.so.1` open).
    pub entry: ash::Entry,
    /// The instance and its function table.
    pub raw: ash::Instance,
    /// `VK_EXT_debug_utils` functions, present when the extension is available.
    pub debug_utils: Option<ash::ext::debug_utils::Instance>,
    messenger: vk::DebugUtilsMessengerEXT,
    validation_on: bool,
    best_practices: bool,
    // The messenger's callback reads this through a raw pointer: it must outlive the messenger,
    // which `Drop` destroys first.
    counters: Arc<ValidationCounters>,
}

impl Instance {
    /// Loads Vulkan and creates an instance for Vulkan 1.3.
    pub fn new(validation: Validation) -> Result<Self> {
        Self::with_extensions(validation, &[])
    }

    /// Like [`Instance::new`], also enabling the instance extensions `extra` (a window needs
    /// `VK_KHR_surface` and the one for its window system, e.g. `VK_KHR_xlib_surface`). An
    /// extension the loader does not offer is an error that names it.
    pub fn with_extensions(validation: Validation, extra: &[&CStr]) -> Result<Self> {
        // SAFETY: loading the system Vulkan loader runs its initialisers; we trust libvulkan1.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| Error::NoLoader(e.to_string()))?;

        // SAFETY: plain query with no pointers of ours.
        let layers = unsafe { entry.enumerate_instance_layer_properties() }.vk("vkEnumerateInstanceLayerProperties")?;
        let have_layer = layers.iter().any(|l| l.layer_name_as_c_str().ok() == Some(VALIDATION_LAYER));
        let validation = validation.from_env();
        let validation_on = match validation {
            Validation::Off => false,
            Validation::Auto => have_layer,
            Validation::Required | Validation::BestPractices if have_layer => true,
            Validation::Required | Validation::BestPractices => return Err(Error::NoValidationLayer),
        };
        // Instance extensions come from the loader and drivers, and also from layers: the
        // validation layer provides VK_EXT_validation_features (and debug_utils).
        // SAFETY: plain queries.
        let mut exts = unsafe { entry.enumerate_instance_extension_properties(None) }
            .vk("vkEnumerateInstanceExtensionProperties")?;
        if validation_on {
            // SAFETY: as above, for the layer we are about to enable.
            exts.extend(
                unsafe { entry.enumerate_instance_extension_properties(Some(VALIDATION_LAYER)) }
                    .vk("vkEnumerateInstanceExtensionProperties(validation layer)")?,
            );
        }
        let has = |name: &CStr| exts.iter().any(|e| e.extension_name_as_c_str().ok() == Some(name));
        let have_debug_utils = has(ash::ext::debug_utils::NAME);
        let have_features = validation_on && has(ash::ext::validation_features::NAME);
        let required = matches!(validation, Validation::Required | Validation::BestPractices);
        if validation_on && !have_debug_utils && required {
            // Without a messenger nothing would be counted, and "zero errors" would mean nothing.
            return Err(Error::NoValidationLayer);
        }
        let best_practices = validation == Validation::BestPractices;
        if best_practices && !have_features {
            // Best practices can only be asked for through VK_EXT_validation_features.
            return Err(Error::NoValidationLayer);
        }

        let app = vk::ApplicationInfo::default()
            .application_name(c"parvo")
            .engine_name(c"parvo")
            .api_version(vk::API_VERSION_1_3);
        let layer_names = if validation_on { vec![VALIDATION_LAYER.as_ptr()] } else { Vec::new() };
        let mut ext_names = Vec::new();
        if have_debug_utils {
            ext_names.push(ash::ext::debug_utils::NAME.as_ptr());
        }
        if have_features {
            ext_names.push(ash::ext::validation_features::NAME.as_ptr());
        }
        for &name in extra {
            if !has(name) {
                return Err(Error::Unsupported {
                    what: format!("the instance extension {}", name.to_string_lossy()),
                    device: "this Vulkan loader".into(),
                    fix: "install a Vulkan driver with window-system support (`sudo apt-get install mesa-vulkan-drivers`)"
                        .into(),
                });
            }
            // SAFETY: every pointer in `ext_names` is a NUL-terminated 'static name.
            if !ext_names.iter().any(|&p| unsafe { CStr::from_ptr(p) } == name) {
                ext_names.push(name.as_ptr());
            }
        }

        let counters = Arc::new(ValidationCounters { allow: AllowList::builtin()?, ..Default::default() });
        let messenger_info = || {
            vk::DebugUtilsMessengerCreateInfoEXT::default()
                .message_severity(
                    vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
                )
                .message_type(
                    vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                        | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                        | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
                )
                .pfn_user_callback(Some(debug_callback))
                .user_data(Arc::as_ptr(&counters) as *mut c_void)
        };
        // One copy is chained into vkCreateInstance (so messages from instance creation are
        // counted); the messenger itself is created from a second copy with no pNext chain.
        let mut instance_messenger_info = messenger_info();
        // Synchronization validation checks every read and write against the barriers we
        // recorded; without it, a missing barrier usually "works" on lavapipe and breaks on a GPU.
        // Best practices, when asked for, checks what is valid but slow or unportable.
        let mut enables = vec![vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        if best_practices {
            enables.push(vk::ValidationFeatureEnableEXT::BEST_PRACTICES);
        }
        let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);

        let mut info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_layer_names(&layer_names)
            .enabled_extension_names(&ext_names);
        if have_features {
            info = info.push_next(&mut features);
        }
        if validation_on && have_debug_utils {
            // Chained here too, so messages from vkCreateInstance itself are counted.
            info = info.push_next(&mut instance_messenger_info);
        }
        // SAFETY: every pointer in `info` refers to locals that outlive this call.
        let raw = unsafe { entry.create_instance(&info, None) }.map_err(|result| match result {
            vk::Result::ERROR_INCOMPATIBLE_DRIVER => {
                Error::NoDevice("the Vulkan loader found no driver (ERROR_INCOMPATIBLE_DRIVER)".into())
            }
            result => Error::Vulkan { call: "vkCreateInstance".into(), result },
        })?;

        let debug_utils = have_debug_utils.then(|| ash::ext::debug_utils::Instance::new(&entry, &raw));
        let messenger = match (&debug_utils, validation_on) {
            // SAFETY: `messenger_info` points at `counters`, which this Instance keeps alive
            // until after the messenger is destroyed in `Drop`.
            (Some(du), true) => match unsafe { du.create_debug_utils_messenger(&messenger_info(), None) } {
                Ok(m) => m,
                Err(result) => {
                    // SAFETY: nothing else was created from the instance yet.
                    unsafe { raw.destroy_instance(None) };
                    return Err(Error::Vulkan { call: "vkCreateDebugUtilsMessengerEXT".into(), result });
                }
            },
            _ => vk::DebugUtilsMessengerEXT::null(),
        };
        Ok(Instance { entry, raw, debug_utils, messenger, validation_on, best_practices, counters })
    }

    /// Whether the validation layer is loaded.
    pub fn validation_on(&self) -> bool {
        self.validation_on
    }

    /// Whether the layer's best-practices checks are on.
    pub fn best_practices_on(&self) -> bool {
        self.best_practices
    }

    /// `(errors, warnings)` reported by the validation layer so far, not counting the
    /// warnings that `validation-allow.txt` allows.
    pub fn validation_counts(&self) -> (u32, u32) {
        (self.counters.errors.load(Ordering::SeqCst), self.counters.warnings.load(Ordering::SeqCst))
    }

    /// Warnings reported so far that `validation-allow.txt` allows (printed, not counted).
    pub fn allowed_count(&self) -> u32 {
        self.counters.allowed.load(Ordering::SeqCst)
    }

    /// `Err(Error::Validation)` if any error or warning was reported.
    pub fn check_validation(&self) -> Result<()> {
        match self.validation_counts() {
            (0, 0) => Ok(()),
            (errors, warnings) => Err(Error::Validation { errors, warnings }),
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the Device (which holds an Arc<Instance>) is gone, so no child object remains;
        // the messenger goes before the instance that created it.
        unsafe {
            if let (Some(du), false) = (&self.debug_utils, self.messenger == vk::DebugUtilsMessengerEXT::null()) {
                du.destroy_debug_utils_messenger(self.messenger, None);
            }
            self.raw.destroy_instance(None);
        }
    }
}

/// Prints every warning and error from the validation layer and counts it, unless the allow
/// list allows it (a warning only: errors always count).
unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: `user` is the `Arc<ValidationCounters>` pointer the Instance keeps alive; `data`
    // is valid for the duration of the callback, as the spec guarantees.
    let (counters, id, message) = unsafe {
        let counters = &*(user as *const ValidationCounters);
        let text = |p: *const c_char| if p.is_null() { None } else { Some(CStr::from_ptr(p).to_string_lossy()) };
        let (id, message) =
            if data.is_null() { (None, None) } else { (text((*data).p_message_id_name), text((*data).p_message)) };
        (counters, id.unwrap_or_default(), message.unwrap_or_else(|| "(no message)".into()))
    };
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        counters.errors.fetch_add(1, Ordering::SeqCst);
        eprintln!("[vulkan validation error] {message}");
    } else if counters.allow.find(&id, &message).is_some() {
        counters.allowed.fetch_add(1, Ordering::SeqCst);
        eprintln!("[vulkan validation warning, allowed by {}] {message}", allow_list::FILE);
    } else {
        counters.warnings.fetch_add(1, Ordering::SeqCst);
        eprintln!("[vulkan validation warning] {message}");
    }
    vk::FALSE
}
