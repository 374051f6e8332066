//! `Sampler::new` checks every field against the device before Vulkan sees it.

use parvo::measure::screenshot::{assert_clean, lavapipe};
use parvo::{vk, Error, Sampler, SamplerDesc};

/// A LOD bias beyond `maxSamplerLodBias` is rejected with a message naming the limit; the
/// limit itself is accepted.
#[test]
fn lod_bias_is_checked_against_the_limit() {
    let device = lavapipe();
    let max = device.limits().max_sampler_lod_bias;
    assert!(Sampler::new(&device, "bias at the limit", SamplerDesc { lod_bias: max, ..SamplerDesc::LINEAR }).is_ok());
    let err = Sampler::new(&device, "bias too big", SamplerDesc { lod_bias: max + 1.0, ..SamplerDesc::LINEAR })
        .err()
        .expect("a bias above maxSamplerLodBias must be rejected");
    assert!(matches!(err, Error::Invalid { .. }) && err.to_string().contains("maxSamplerLodBias"), "{err}");
    assert_clean(&device);
}

/// MIRROR_CLAMP_TO_EDGE works where the device offers `samplerMirrorClampToEdge` (lavapipe
/// does; the device enables it), and is refused with a clear error where it does not.
#[test]
fn mirror_clamp_to_edge_follows_the_feature() {
    let device = lavapipe();
    let desc = SamplerDesc::LINEAR.with_address(vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE);
    match Sampler::new(&device, "mirror clamp", desc) {
        Ok(_) => assert!(device.mirror_clamp_supported, "created without the feature"),
        Err(e) => {
            assert!(!device.mirror_clamp_supported, "refused although supported: {e}");
            assert!(matches!(e, Error::Unsupported { .. }), "{e}");
        }
    }
    assert_clean(&device);
}

/// Every anisotropy level of the course (×2 to ×16) is accepted on lavapipe (limit 16).
#[test]
fn anisotropy_levels_of_the_course_are_accepted() {
    let device = lavapipe();
    for n in [2.0, 4.0, 8.0, 16.0] {
        let desc = SamplerDesc { anisotropy: Some(n), ..SamplerDesc::LINEAR_MIPMAP_LINEAR };
        Sampler::new(&device, "anisotropic", desc).unwrap_or_else(|e| panic!("x{n}: {e}"));
    }
    assert_clean(&device);
}
