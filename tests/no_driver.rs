//! A machine with the Vulkan loader but no driver gets the install hint, not a panic.
//!
//! This is its own test binary (its own process) because it points the loader at a driver
//! list that does not exist, which would break every other test running beside it.

use parvo::{Device, DeviceConfig, Error, Validation};

#[test]
fn no_driver_gives_the_install_hint() {
    // SAFETY (of the environment change): this binary runs only this one test, so no other
    // thread reads the environment while we write it.
    std::env::set_var("VK_ICD_FILENAMES", "/nonexistent/parvo-no-driver.json");
    std::env::set_var("VK_DRIVER_FILES", "/nonexistent/parvo-no-driver.json");
    let err = Device::new(&DeviceConfig { device: None, validation: Some(Validation::Off), quiet: true })
        .err()
        .expect("with no driver, Device::new must fail");
    let msg = err.to_string();
    assert!(matches!(err, Error::NoDevice(_)), "{msg}");
    assert!(msg.contains("mesa-vulkan-drivers"), "the message must say what to install: {msg}");
}
