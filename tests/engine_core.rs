//! Engine foundations: validation really counts mistakes, bad input gives clear errors.

use parvo::measure::screenshot::{assert_clean, lavapipe};
use parvo::{texture, vk, Device, DeviceConfig, Error, OffscreenTarget, Sampler, SamplerDesc, Validation};

/// The validation counter is not blind: a barrier that names the wrong old layout (the image
/// is UNDEFINED, we claim SHADER_READ_ONLY_OPTIMAL) is reported when the commands run.
#[test]
fn validation_counts_a_real_mistake() {
    let device = lavapipe();
    let target = OffscreenTarget::new(&device, "mistake", 8, 8, vk::Format::R8G8B8A8_UNORM, false).unwrap();
    device
        .submit_once("wrong layout", |cmd| {
            target.color.barrier(
                cmd,
                target.color.full_range(),
                (vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, vk::ImageLayout::TRANSFER_SRC_OPTIMAL),
                (vk::PipelineStageFlags2::ALL_COMMANDS, vk::AccessFlags2::MEMORY_WRITE),
                (vk::PipelineStageFlags2::ALL_COMMANDS, vk::AccessFlags2::MEMORY_READ),
            );
            Ok(())
        })
        .unwrap();
    let (errors, _) = device.instance.validation_counts();
    assert!(errors >= 1, "the validation layer did not report the wrong layout");
    assert!(matches!(device.instance.check_validation(), Err(Error::Validation { .. })));
}

#[test]
fn unknown_device_lists_the_devices() {
    let err = Device::new(&DeviceConfig {
        device: Some("no-such-gpu".into()),
        validation: Some(Validation::Required),
        quiet: true,
    })
    .err()
    .expect("a device named no-such-gpu must not be found");
    let msg = err.to_string();
    assert!(matches!(err, Error::DeviceNotFound { .. }), "{msg}");
    assert!(msg.contains("llvmpipe") && msg.contains("--device"), "{msg}");
}

#[test]
fn absurd_sizes_are_rejected_clearly() {
    let device = lavapipe();
    for (w, h) in [(0, 16), (16, 0), (100_000, 16)] {
        let err = OffscreenTarget::new(&device, "absurd", w, h, vk::Format::R8G8B8A8_UNORM, true).err().unwrap();
        assert!(matches!(err, Error::Invalid { .. }), "{err}");
        assert!(err.to_string().contains(&format!("{w}x{h}")), "{err}");
    }
    assert_clean(&device);
}

#[test]
fn anisotropy_above_the_limit_is_rejected_before_vulkan() {
    let device = lavapipe();
    let limit = device.limits().max_sampler_anisotropy;
    let err = Sampler::new(&device, "too much", SamplerDesc { anisotropy: Some(limit * 2.0), ..SamplerDesc::LINEAR })
        .err()
        .unwrap();
    assert!(err.to_string().contains("maxSamplerAnisotropy"), "{err}");
    assert_clean(&device);
}

#[test]
fn missing_and_corrupt_images_name_the_file() {
    let missing = std::path::Path::new("tests/does-not-exist.png");
    let err = texture::load_rgba8(missing).err().unwrap();
    assert!(err.to_string().contains("tests/does-not-exist.png"), "{err}");

    let dir = std::env::temp_dir().join(format!("parvo-corrupt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let corrupt = dir.join("corrupt.png");
    // A PNG signature followed by garbage: the decoder must fail, not panic.
    std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\nthis is not a png").unwrap();
    let err = texture::load_rgba8(&corrupt).err().unwrap();
    assert!(matches!(err, Error::Image { .. }) && err.to_string().contains("corrupt.png"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn float_readback_returns_the_clear_colour() {
    let device = lavapipe();
    let target = OffscreenTarget::new(&device, "float", 5, 3, vk::Format::R32G32B32A32_SFLOAT, true).unwrap();
    let ms = target.render("clear", [0.125, -2.5, 1e6, 1.0], |_| Ok(())).unwrap();
    assert!(ms.is_finite() && ms >= 0.0, "GPU time {ms}");
    let data = target.read_f32().unwrap();
    assert_eq!(data.len(), 5 * 3 * 4);
    assert!(data.chunks(4).all(|p| p == [0.125, -2.5, 1e6, 1.0]));
    assert_clean(&device);
}

/// Synchronization validation is really on: two writes to one buffer with no barrier between
/// them are a write-after-write hazard, which only synchronization validation reports.
#[test]
fn synchronization_validation_reports_a_missing_barrier() {
    let device = lavapipe();
    let buffer =
        parvo::Buffer::new(&device, "hazard", 256, vk::BufferUsageFlags::TRANSFER_DST, parvo::MemoryLocation::GpuOnly)
            .unwrap();
    device
        .submit_once("two fills, no barrier", |cmd| {
            // SAFETY: a deliberate synchronization mistake on a live buffer; both fills are
            // valid commands on their own, only their ordering is missing.
            unsafe {
                device.raw.cmd_fill_buffer(cmd, buffer.raw, 0, 256, 1);
                device.raw.cmd_fill_buffer(cmd, buffer.raw, 0, 256, 2);
            }
            Ok(())
        })
        .unwrap();
    let (errors, _) = device.instance.validation_counts();
    assert!(errors >= 1, "synchronization validation did not report the write-after-write hazard");
}
