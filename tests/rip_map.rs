//! RIP maps sampled in a shader against mipmaps (slides Part 1, topic 10: anisotropic
//! filtering explained as "bilinear or trilinear filtering plus RIP mapping"), on the tilted
//! plane of lessons 06 and 07 against its supersampled ground truth.

use parvo::measure::metrics::flip_mean;
use parvo::measure::screenshot::{assert_clean, lavapipe};
use parvo::scenes::plane::{ground_truth, plane_texture, plane_texture_image, PlaneCamera, PlaneScene, Shading};
use parvo::texture::rip_map::RipMap;
use parvo::texture::{self, mip_chain, MipGen};
use parvo::{vk, Sampler, SamplerDesc};

const SIZE: (u32, u32) = (256, 192);

/// The plane's footprints are long along v and short along u, which is what a RIP map is
/// for: it is measured closer to the truth than trilinear mipmapping, for three times the
/// memory (4× level 0 against 4/3×). Not as close as anisotropic filtering with ×16 samples,
/// whose footprint follows the view, not the texture's axes.
#[test]
fn rip_map_beats_trilinear_on_the_plane() {
    let device = lavapipe();
    let tex = plane_texture(256);
    let truth = ground_truth(&PlaneCamera::CLASSIC, &tex, SIZE);
    let repeat = vk::SamplerAddressMode::REPEAT;
    let mips = plane_texture_image(&device, MipGen::Exact).unwrap();
    let scene = PlaneScene::new(&device, &mips, SIZE, PlaneCamera::CLASSIC).unwrap();
    let trilinear = Sampler::new(&device, "trilinear", SamplerDesc::LINEAR_MIPMAP_LINEAR.with_address(repeat)).unwrap();
    let tri = flip_mean(&truth, &scene.render(&trilinear, Shading::Hardware).unwrap());
    let aniso = flip_mean(&truth, &scene.render(&trilinear, Shading::ShaderAnisotropic(16)).unwrap());

    let rip = RipMap::build(&tex).unwrap();
    let atlas = texture::upload_rgba8(&device, "rip atlas", &rip.atlas, vk::Format::R8G8B8A8_SRGB).unwrap();
    let rip_scene = PlaneScene::new(&device, &atlas, SIZE, PlaneCamera::CLASSIC).unwrap();
    let nearest = Sampler::new(&device, "unused", SamplerDesc::NEAREST).unwrap();
    let rip_err = flip_mean(&truth, &rip_scene.render(&nearest, Shading::RipMap).unwrap());
    eprintln!("FLIP against the truth: trilinear {tri:.4}, RIP map {rip_err:.4}, shader anisotropy x16 {aniso:.4}");
    assert!(rip_err < 0.9 * tri, "RIP map {rip_err} against trilinear {tri}");
    assert!(aniso < rip_err, "anisotropy x16 {aniso} against RIP map {rip_err}");
    let (mip_bytes, rip_bytes) = (mip_chain::memory(256, 256, 1, 4).chain_bytes, rip.bytes());
    assert_eq!(rip_bytes, mip_chain::rip_map_bytes(256, 256, 4));
    let ratio = rip_bytes as f64 / mip_bytes as f64;
    assert!((2.9..3.1).contains(&ratio), "RIP map / mip chain memory {ratio}");
    assert_clean(&device);
}
