//! The GPU's sampler against parvo's CPU reference sampler (`engine/texture/reference_sampler.rs`).
//!
//! Each case is a full-screen draw whose fragment shader samples at
//! `coord = origin + dx·x + dy·y` (`shaders-glsl/sample_affine.frag`), so the coordinate
//! derivatives, and with them the LOD, are known exactly. The texture is 8-bit UNORM noise
//! with an exact mip chain; the target is `R32G32B32A32_SFLOAT`, so the only rounding is
//! the sampler's own.
//!
//! ## The tolerance, derived from the device's limits
//! A GPU may keep only `subTexelPrecisionBits` (lavapipe: 8) bits of each linear-filter
//! weight and `mipmapPrecisionBits` (4) bits of the LOD. Following the Khronos CTS, a pixel
//! passes if some texel coordinate within ±2^−8 texel on each axis and some LOD within
//! ±2^−4 reproduces it: [`ReferenceSampler::bounds`] evaluates the reference at those corner
//! points (filtering is linear between them, so their min and max bound every choice inside).
//! On top of that the filter arithmetic may round: lavapipe filters 8-bit texels in 8-bit
//! fixed point, and each lerp (one per image axis, one between mip levels) may round its
//! result to 1/255. So the tolerance outside the bounds is `lerps / 255` (+10^−5 for the
//! float conversion); nearest filtering with one level has no lerp and must be exact.
//! The derivatives are axis-aligned, where every scale-factor approximation the spec
//! allows agrees with the exact length (so no √2 slack is needed).

use std::sync::Arc;

use parvo::measure::screenshot::{assert_clean, lavapipe};
use parvo::scenes::affine::AffinePush;
use parvo::texture::mip_chain::{level_count, FilterMode, MipChain};
use parvo::texture::reference_sampler::{RefImage, ReferenceSampler};
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, DescriptorSet, Device, GraphicsDesc, GraphicsPipeline, Image, ImageDesc};
use parvo::{OffscreenTarget, Sampler, SamplerDesc};

/// Target size: 64×64 pixels is 4096 checked samples per case and a few ms on lavapipe.
const SIZE: u32 = 64;

/// Deterministic 8-bit noise (the same hash as lesson 01), `count` RGBA texels.
fn noise(count: u32, seed: u32) -> Vec<u8> {
    (0..count)
        .flat_map(|i| {
            let mut h = i.wrapping_mul(0x9E37_79B1) ^ seed.wrapping_mul(0x85EB_CA77) ^ 0xC2B2_AE3D;
            h ^= h >> 15;
            h = h.wrapping_mul(0x2C1B_3C6D);
            h ^= h >> 12;
            h.to_le_bytes()
        })
        .collect()
}

/// A texture of `dims` dimensions with an exact mip chain, on the GPU and for the reference.
struct TestTexture {
    image: Arc<Image>,
    reference: RefImage,
    dims: usize,
}

fn test_texture(device: &Arc<Device>, dims: usize, extent: [u32; 3]) -> TestTexture {
    let [w, h, d] = extent;
    let chain = MipChain::build(&noise(w * h * d, dims as u32), extent, FilterMode::Unorm).unwrap();
    let levels = chain.to_bytes();
    let slices: Vec<&[u8]> = levels.iter().map(|l| l.as_slice()).collect();
    let dimension = [vk::ImageType::TYPE_1D, vk::ImageType::TYPE_2D, vk::ImageType::TYPE_3D][dims - 1];
    let desc = ImageDesc {
        dimension,
        extent: vk::Extent3D { width: w, height: h, depth: d },
        mip_levels: level_count(w, h, d),
        ..ImageDesc::new_2d(&format!("{dims}D noise"), w, h, vk::Format::R8G8B8A8_UNORM, vk::ImageUsageFlags::SAMPLED)
    };
    let image = texture::upload(device, desc, &slices).unwrap();
    TestTexture { image, reference: RefImage::from_unorm8(dims, extent, &levels), dims }
}

/// One draw: a sampler and the affine coordinate mapping.
#[derive(Clone, Copy, Debug)]
struct Case {
    name: &'static str,
    desc: SamplerDesc,
    origin: [f32; 3],
    dx: [f32; 3],
    dy: [f32; 3],
}

/// Result of one case.
struct Outcome {
    /// Largest |GPU − exact reference| over all pixels and channels.
    max_dev: f64,
    /// Largest distance of a GPU value outside the accepted range.
    max_excess: f64,
    /// Pixels outside the accepted range (bounds + lerp rounding).
    failures: usize,
    /// The tolerance beyond the bounds that was applied.
    tolerance: f64,
}

/// Linear-interpolation steps that may each round to 8 bits.
fn lerps(desc: &SamplerDesc, dims: usize) -> u32 {
    let filtering = desc.mag_filter == vk::Filter::LINEAR || desc.min_filter == vk::Filter::LINEAR;
    let axes = if filtering { dims as u32 } else { 0 };
    let mip = u32::from(desc.mipmap_mode == vk::SamplerMipmapMode::LINEAR && desc.max_lod > 0.0);
    axes + mip
}

fn render_case(
    device: &Arc<Device>,
    tex: &TestTexture,
    pipeline: &GraphicsPipeline,
    target: &OffscreenTarget,
    case: &Case,
) -> Vec<f32> {
    let sampler = Sampler::new(device, case.name, case.desc).unwrap();
    let set = DescriptorSet::new(device, case.name, &[Binding::fragment_texture(&tex.image, &sampler)]).unwrap();
    let v4 = |v: [f32; 3]| [v[0], v[1], v[2], 0.0];
    let push = AffinePush { origin: v4(case.origin), dx: v4(case.dx), dy: v4(case.dy) };
    target
        .render(case.name, [0.0; 4], |cmd| {
            pipeline.bind(cmd, Some(set.set));
            pipeline.push(cmd, &push);
            parvo::vulkan::commands::draw(device, cmd, 3);
            Ok(())
        })
        .unwrap();
    target.read_f32().unwrap()
}

/// Compares a GPU image with the reference sampler for `case`, the reference shifted by
/// `shift` (in normalised coordinates; zero for the real check, half a texel for the
/// deliberately wrong reference).
fn compare(tex: &TestTexture, case: &Case, gpu: &[f32], limits: (u32, u32), shift: [f64; 3]) -> Outcome {
    let reference = ReferenceSampler::new(case.desc);
    let tolerance = f64::from(lerps(&case.desc, tex.dims)) / 255.0 + 1e-5;
    let f = |v: [f32; 3]| v.map(f64::from);
    let (o, dx, dy) = (f(case.origin), f(case.dx), f(case.dy));
    let mut out = Outcome { max_dev: 0.0, max_excess: 0.0, failures: 0, tolerance };
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (px, py) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let c: [f64; 3] = std::array::from_fn(|a| o[a] + dx[a] * px + dy[a] * py);
            let c = [c[0] + shift[0], c[1] + shift[1], c[2] + shift[2]];
            let exact = reference.sample(&tex.reference, c, dx, dy);
            let (lo, hi) = reference.bounds(&tex.reference, c, dx, dy, limits.0, limits.1);
            let g = &gpu[((y * SIZE + x) * 4) as usize..][..4];
            let mut bad = false;
            for ch in 0..4 {
                let v = f64::from(g[ch]);
                out.max_dev = out.max_dev.max((v - exact[ch]).abs());
                let excess = (lo[ch] - v).max(v - hi[ch]).max(0.0);
                out.max_excess = out.max_excess.max(excess);
                bad |= excess > tolerance;
            }
            out.failures += usize::from(bad);
        }
    }
    out
}

fn pipeline_for(
    device: &Arc<Device>,
    tex: &TestTexture,
    target: &OffscreenTarget,
) -> (GraphicsPipeline, Arc<Sampler>, DescriptorSet) {
    let frag =
        [shaders::SAMPLE_AFFINE_FRAG_D1, shaders::SAMPLE_AFFINE_FRAG_D2, shaders::SAMPLE_AFFINE_FRAG_D3][tex.dims - 1];
    pipeline_with(device, tex, target, frag)
}

fn pipeline_with(
    device: &Arc<Device>,
    tex: &TestTexture,
    target: &OffscreenTarget,
    frag: &[u32],
) -> (GraphicsPipeline, Arc<Sampler>, DescriptorSet) {
    let sampler = Sampler::new(device, "layout", SamplerDesc::NEAREST).unwrap();
    let set = DescriptorSet::new(device, "layout", &[Binding::fragment_texture(&tex.image, &sampler)]).unwrap();
    let pipeline = GraphicsPipeline::new(
        device,
        &GraphicsDesc {
            set_layouts: &[set.layout],
            push_constant_bytes: std::mem::size_of::<AffinePush>() as u32,
            ..GraphicsDesc::new("sample affine", shaders::FULLSCREEN_TRIANGLE_VERT, frag, target.color.desc.format)
        },
    )
    .unwrap();
    (pipeline, sampler, set)
}

const ADDRESS_MODES: [(&str, vk::SamplerAddressMode); 5] = [
    ("repeat", vk::SamplerAddressMode::REPEAT),
    ("mirrored-repeat", vk::SamplerAddressMode::MIRRORED_REPEAT),
    ("clamp-edge", vk::SamplerAddressMode::CLAMP_TO_EDGE),
    ("clamp-border", vk::SamplerAddressMode::CLAMP_TO_BORDER),
    ("mirror-clamp-edge", vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE),
];

/// Every case for an image of `dims` dimensions whose level 0 is `n` texels per axis.
fn cases(dims: usize, n: f32, mirror_clamp: bool) -> Vec<Case> {
    let leak = |s: String| -> &'static str { Box::leak(s.into_boxed_str()) };
    let axis = |v: [f32; 3]| -> [f32; 3] { std::array::from_fn(|a| if a < dims { v[a] } else { 0.0 }) };
    // Magnification: 0.3 and 0.4 texels per pixel (LOD −1.7 and −1.3), starting outside [0, 1]
    // so every address mode's out-of-range rule shows at the left and top.
    let mag = (axis([-0.2, -0.15, -0.1]), axis([0.3 / n, 0.0, 0.0]), axis([0.0, 0.4 / n, 0.35 / n]));
    // Minification: 2.6 texels per pixel across and 1.7 down (LOD 1.38), and 6.5/4.1 (LOD
    // 2.70), spanning several repeats of the texture.
    let min1 = (axis([-1.3, -0.9, -0.6]), axis([2.6 / n, 0.0, 0.0]), axis([0.0, 1.7 / n, 1.2 / n]));
    let min2 = (axis([-2.1, -1.4, -1.0]), axis([6.5 / n, 0.0, 0.0]), axis([0.0, 4.1 / n, 3.3 / n]));
    let case = |name: String, desc: SamplerDesc, (origin, dx, dy): ([f32; 3], [f32; 3], [f32; 3])| Case {
        name: leak(name),
        desc,
        origin,
        dx,
        dy,
    };
    let mut v = Vec::new();
    let filters = [("nearest", vk::Filter::NEAREST), ("linear", vk::Filter::LINEAR)];
    for (an, mode) in ADDRESS_MODES {
        if mode == vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE && !mirror_clamp {
            continue;
        }
        for (fname, f) in filters {
            let desc = SamplerDesc {
                mag_filter: f,
                min_filter: f,
                border: vk::BorderColor::FLOAT_OPAQUE_WHITE,
                ..SamplerDesc::NEAREST.with_address(mode)
            };
            v.push(case(format!("{dims}D mag {fname} {an}"), desc, mag));
            v.push(case(
                format!("{dims}D min {fname} {an} trilinear"),
                SamplerDesc { mipmap_mode: vk::SamplerMipmapMode::LINEAR, max_lod: vk::LOD_CLAMP_NONE, ..desc },
                min1,
            ));
        }
    }
    let repeat = vk::SamplerAddressMode::REPEAT;
    let modes = [
        ("nearest-mipmap-nearest", SamplerDesc::NEAREST_MIPMAP_NEAREST),
        ("linear-mipmap-nearest", SamplerDesc::LINEAR_MIPMAP_NEAREST),
        ("nearest-mipmap-linear", SamplerDesc::NEAREST_MIPMAP_LINEAR),
        ("linear-mipmap-linear", SamplerDesc::LINEAR_MIPMAP_LINEAR),
        ("nearest no mips", SamplerDesc::NEAREST),
        ("linear no mips", SamplerDesc::LINEAR),
    ];
    for (mname, desc) in modes {
        for (lname, geo) in [("lod 1.4", min1), ("lod 2.7", min2)] {
            v.push(case(format!("{dims}D {mname} {lname}"), desc.with_address(repeat), geo));
        }
    }
    let tri = SamplerDesc::LINEAR_MIPMAP_LINEAR.with_address(repeat);
    v.push(case(format!("{dims}D trilinear bias +1.3"), SamplerDesc { lod_bias: 1.3, ..tri }, min1));
    v.push(case(format!("{dims}D trilinear bias -0.7"), SamplerDesc { lod_bias: -0.7, ..tri }, min2));
    v.push(case(format!("{dims}D trilinear min_lod 1.6"), SamplerDesc { min_lod: 1.6, ..tri }, min1));
    v.push(case(format!("{dims}D trilinear max_lod 1.2"), SamplerDesc { max_lod: 1.2, ..tri }, min2));
    v.push(case(format!("{dims}D trilinear bias -2 (magnified)"), SamplerDesc { lod_bias: -2.0, ..tri }, min1));
    // Magnified by the clamp: λ = 0 ≤ 0 selects magFilter although the pixel covers 2.6 texels.
    let mixed = SamplerDesc { mag_filter: vk::Filter::NEAREST, min_filter: vk::Filter::LINEAR, ..tri };
    v.push(case(format!("{dims}D mag nearest min linear, max_lod 0"), SamplerDesc { max_lod: 0.0, ..mixed }, min1));
    v.push(case(format!("{dims}D mag nearest min linear, mipmapped"), mixed, min1));
    v
}

/// Runs every case for one texture and returns the outcomes (printed as a table).
fn run_all(device: &Arc<Device>, dims: usize, extent: [u32; 3]) -> Vec<(Case, Outcome)> {
    let tex = test_texture(device, dims, extent);
    let target =
        OffscreenTarget::new(device, "reference target", SIZE, SIZE, vk::Format::R32G32B32A32_SFLOAT, false).unwrap();
    let (pipeline, _s, _set) = pipeline_for(device, &tex, &target);
    let limits = device.limits();
    let bits = (limits.sub_texel_precision_bits, limits.mipmap_precision_bits);
    let mut out = Vec::new();
    for case in cases(dims, extent[0] as f32, device.mirror_clamp_supported) {
        let gpu = render_case(device, &tex, &pipeline, &target, &case);
        let o = compare(&tex, &case, &gpu, bits, [0.0; 3]);
        println!(
            "{:<48} max |gpu-ref| {:.5}  outside bounds by {:.5} (tolerance {:.5})  failing pixels {}",
            case.name, o.max_dev, o.max_excess, o.tolerance, o.failures
        );
        out.push((case, o));
    }
    out
}

fn assert_all_pass(results: &[(Case, Outcome)]) {
    let failed: Vec<String> = results
        .iter()
        .filter(|(_, o)| o.failures > 0)
        .map(|(c, o)| format!("{}: {} pixels, {:.5} beyond the bounds", c.name, o.failures, o.max_excess))
        .collect();
    assert!(failed.is_empty(), "GPU outside the reference's precision bounds:\n{}", failed.join("\n"));
    // Nearest filtering is discontinuous: at a texel boundary a 1/256-texel difference picks
    // the neighbour, so |GPU − exact| there is a whole texel difference, inside the bounds.
    // The telling figures are the distance outside the bounds, and |GPU − exact| where the
    // result is continuous (linear filters within and between levels).
    let excess = results.iter().map(|(_, o)| o.max_excess).fold(0.0, f64::max);
    let linear = |d: &SamplerDesc| d.mag_filter == vk::Filter::LINEAR && d.min_filter == vk::Filter::LINEAR;
    let dev = results.iter().filter(|(c, _)| linear(&c.desc)).map(|(_, o)| o.max_dev).fold(0.0, f64::max);
    println!(
        "largest distance outside the precision bounds: {excess:.5} ({:.2} of an 8-bit step); \
         largest |GPU - exact reference| with linear filters: {dev:.5} ({:.2} steps)",
        excess * 255.0,
        dev * 255.0
    );
}

/// 2D: every address mode with nearest and linear, magnified and minified; every mip mode
/// at two LODs; LOD bias, min/max LOD clamps, and the magnify-by-clamp rule.
#[test]
fn gpu_matches_reference_2d() {
    let device = lavapipe();
    let results = run_all(&device, 2, [32, 32, 1]);
    assert_all_pass(&results);
    assert_clean(&device);
}

/// 3D (a 16³ volume) and 1D (64 texels): the same cases, with all three or one coordinate.
#[test]
fn gpu_matches_reference_3d_and_1d() {
    let device = lavapipe();
    let mut results = run_all(&device, 3, [16, 16, 16]);
    results.extend(run_all(&device, 1, [64, 1, 1]));
    assert_all_pass(&results);
    assert_clean(&device);
}

/// The comparison is not blind: the same GPU images against a reference shifted by half a
/// texel (the classic `u·w` versus `u·w − ½` mistake) fail in most pixels, for a magnified
/// linear case and a minified trilinear case.
#[test]
fn half_texel_shifted_reference_fails() {
    let device = lavapipe();
    let dims = 2;
    let tex = test_texture(&device, dims, [32, 32, 1]);
    let target =
        OffscreenTarget::new(&device, "reference target", SIZE, SIZE, vk::Format::R32G32B32A32_SFLOAT, false).unwrap();
    let (pipeline, _s, _set) = pipeline_for(&device, &tex, &target);
    let bits = (device.limits().sub_texel_precision_bits, device.limits().mipmap_precision_bits);
    let all = cases(dims, 32.0, false);
    for name in ["2D mag linear repeat", "2D linear-mipmap-linear lod 1.4"] {
        let case = all.iter().find(|c| c.name == name).unwrap();
        let gpu = render_case(&device, &tex, &pipeline, &target, case);
        let right = compare(&tex, case, &gpu, bits, [0.0; 3]);
        assert_eq!(right.failures, 0, "{name} must pass unshifted");
        // Half a texel of the 32-texel level 0, in normalised coordinates.
        let half = [0.5 / 32.0, 0.0, 0.0];
        let wrong = compare(&tex, case, &gpu, bits, half);
        println!("{name}: half-texel-shifted reference fails in {} of {} pixels", wrong.failures, SIZE * SIZE);
        assert!(wrong.failures > (SIZE * SIZE / 2) as usize, "{name}: only {} pixels failed", wrong.failures);
    }
    assert_clean(&device);
}

/// The N-sample anisotropic scheme written out in a shader (the one lessons 07 and the report
/// use, here in `sample_affine.frag`'s `D2_ANISO` variant) against the CPU anisotropic
/// reference, for a footprint 12 texels long and 1 wide: at maximum anisotropy 2, 4, 8 and
/// 16 it takes 2, 4, 8 and 12 samples. Tolerance: the bounds of each of the N trilinear
/// samples averaged, plus 3/255 (three lerps, each rounded to 8 bits; averaging cannot make
/// it worse). And the levels really differ from each other, unlike lavapipe's hardware path.
#[test]
fn shader_anisotropy_matches_the_anisotropic_reference() {
    let device = lavapipe();
    let tex = test_texture(&device, 2, [32, 32, 1]);
    let target =
        OffscreenTarget::new(&device, "aniso target", SIZE, SIZE, vk::Format::R32G32B32A32_SFLOAT, false).unwrap();
    let (pipeline, _s, _set) = pipeline_with(&device, &tex, &target, shaders::SAMPLE_AFFINE_FRAG_D2_ANISO);
    let bits = (device.limits().sub_texel_precision_bits, device.limits().mipmap_precision_bits);
    let tri = SamplerDesc::LINEAR_MIPMAP_LINEAR.with_address(vk::SamplerAddressMode::REPEAT);
    let (dx, dy) = ([12.0f32 / 32.0, 0.0, 0.0], [0.0f32, 1.0 / 32.0, 0.0]);
    let mut images = Vec::new();
    for max in [2u32, 4, 8, 16] {
        let mut case = Case { name: "shader aniso", desc: tri, origin: [-0.7, -0.4, 0.0], dx, dy };
        let gpu = {
            // origin.w carries the maximum anisotropy to the shader.
            let sampler = Sampler::new(&device, case.name, case.desc).unwrap();
            let set =
                DescriptorSet::new(&device, case.name, &[Binding::fragment_texture(&tex.image, &sampler)]).unwrap();
            let push = AffinePush {
                origin: [case.origin[0], case.origin[1], 0.0, max as f32],
                dx: [dx[0], dx[1], 0.0, 0.0],
                dy: [dy[0], dy[1], 0.0, 0.0],
            };
            target
                .render("shader aniso", [0.0; 4], |cmd| {
                    pipeline.bind(cmd, Some(set.set));
                    pipeline.push(cmd, &push);
                    parvo::vulkan::commands::draw(&device, cmd, 3);
                    Ok(())
                })
                .unwrap();
            target.read_f32().unwrap()
        };
        // The reference reads the maximum from the sampler description's anisotropy field.
        case.desc.anisotropy = Some(max as f32);
        let reference = ReferenceSampler::new(case.desc);
        let tolerance = 3.0 / 255.0 + 1e-5;
        let f = |v: [f32; 3]| v.map(f64::from);
        let (o, ddx, ddy) = (f(case.origin), f(dx), f(dy));
        let (mut worst, mut dev) = (0.0f64, 0.0f64);
        for y in 0..SIZE {
            for x in 0..SIZE {
                let (px, py) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                let c = [o[0] + ddx[0] * px, o[1] + ddy[1] * py, 0.0];
                let (lo, hi) = reference.anisotropic_bounds(&tex.reference, c, ddx, ddy, bits.0, bits.1);
                let exact = reference.sample_anisotropic(&tex.reference, c, ddx, ddy);
                for ch in 0..4 {
                    let v = f64::from(gpu[((y * SIZE + x) * 4) as usize + ch]);
                    worst = worst.max((lo[ch] - v).max(v - hi[ch]));
                    dev = dev.max((v - exact[ch]).abs());
                }
            }
        }
        println!("shader anisotropy x{max}: max |gpu-ref| {dev:.5}, outside bounds by {:.5}", worst.max(0.0));
        assert!(worst <= tolerance, "x{max}: {worst} outside the anisotropic reference's bounds");
        images.push(gpu);
    }
    for (i, j) in [(0, 1), (1, 2), (2, 3)] {
        let diff: f64 = images[i].iter().zip(&images[j]).map(|(a, b)| f64::from((a - b).abs())).sum::<f64>()
            / images[i].len() as f64;
        assert!(diff > 1e-3, "anisotropy levels {i} and {j} give the same image (mean difference {diff})");
    }
    assert_clean(&device);
}
