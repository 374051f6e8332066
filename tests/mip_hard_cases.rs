//! Mip chains at their hard cases: the slide's non-square chain, odd and one-texel-wide
//! sizes down to the last level, a one-texel bright column through an odd-width chain, and
//! an sRGB checker that must average in linear light. The GPU blit chain is
//! `parvo::texture::blit_chain`, the loop lesson 06 teaches; the slide's 256×64 chain is
//! tested beside lesson 06.

use parvo::measure::screenshot::{assert_clean, lavapipe};
use parvo::texture::blit_chain;
use parvo::texture::mip_chain::{self, area_reference, level_extents, FilterMode, MipChain, MipLevel};
use parvo::vk;

/// Odd and one-texel-wide chains reach 1×1 with the right sizes; the exact filter keeps the
/// mean in every level and its 1×1 level equals the f64 area reference; the GPU blit chain
/// builds the same number of levels and keeps a constant colour constant in every one.
#[test]
fn odd_and_thin_chains_are_right_to_the_last_level() {
    let cases: [([u32; 2], Vec<[u32; 2]>); 3] = [
        ([255, 63], vec![[255, 63], [127, 31], [63, 15], [31, 7], [15, 3], [7, 1], [3, 1], [1, 1]]),
        ([1, 37], vec![[1, 37], [1, 18], [1, 9], [1, 4], [1, 2], [1, 1]]),
        ([37, 1], vec![[37, 1], [18, 1], [9, 1], [4, 1], [2, 1], [1, 1]]),
    ];
    let device = lavapipe();
    for ([w, h], expected) in cases {
        let sizes: Vec<[u32; 2]> = level_extents(w, h, 1).iter().map(|e| [e[0], e[1]]).collect();
        assert_eq!(sizes, expected, "{w}x{h}");
        // A ramp, so that every level's values are distinct and positions matter.
        let level0: Vec<u8> =
            (0..w * h).flat_map(|i| [(i * 7 % 256) as u8, (i * 13 % 256) as u8, (i % 256) as u8, 255]).collect();
        let chain = MipChain::build(&level0, [w, h, 1], FilterMode::Unorm).unwrap();
        assert_eq!(chain.levels.len(), expected.len());
        // The exact filter's invariant: every level has the same mean as level 0 (each source
        // texel contributes in proportion to its area, nothing is lost or counted twice), so
        // the 1×1 level *is* the mean of level 0, exactly the f64 area reference there.
        let mean = |t: &[[f32; 4]]| -> [f64; 4] {
            std::array::from_fn(|c| t.iter().map(|x| f64::from(x[c])).sum::<f64>() / t.len() as f64)
        };
        let mean0 = mean(&chain.levels[0].texels);
        for (l, level) in chain.levels.iter().enumerate() {
            assert_eq!([level.extent[0], level.extent[1]], expected[l]);
            let m = mean(&level.texels);
            for c in 0..4 {
                assert!((m[c] - mean0[c]).abs() < 1e-5, "{w}x{h} level {l} channel {c}: mean {} != {}", m[c], mean0[c]);
            }
        }
        let last = chain.levels.len() - 1;
        let reference = area_reference(&level0, [w, h, 1], FilterMode::Unorm, last as u32);
        for (&got, &want) in chain.levels[last].texels[0].iter().zip(&reference[0]) {
            assert!((f64::from(got) - want).abs() < 1e-5, "{w}x{h} 1x1 level: {got} != {want}");
        }
        // The GPU chain: same levels, and a constant texture stays exactly constant.
        let constant: Vec<u8> = (0..w * h).flat_map(|_| [200u8, 100, 50, 255]).collect();
        let image =
            blit_chain::upload_with_blits(&device, "thin", &constant, (w, h), vk::Format::R8G8B8A8_UNORM).unwrap();
        assert_eq!(image.desc.mip_levels as usize, expected.len());
        for (l, e) in expected.iter().enumerate() {
            let bytes =
                mip_chain::read_level(&device, &image, l as u32, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL).unwrap();
            assert_eq!(bytes.len() as u32, e[0] * e[1] * 4);
            assert!(bytes.chunks_exact(4).all(|t| t == [200, 100, 50, 255]), "{w}x{h} level {l} not constant");
        }
    }
    assert_clean(&device);
}

/// The total brightness of the column (its value times its width in level-0 texels) in every
/// level: `Σ_x value(x) · 255 / width_level`, averaged over rows. The true value is 1.
fn column_weight(values: &[f32], width: u32, height: u32) -> f64 {
    let sum: f64 = values.iter().map(|&v| f64::from(v)).sum();
    sum * 255.0 / f64::from(width) / f64::from(height)
}

/// A one-texel bright column in a 255-wide image: the exact area filter keeps its true weight
/// (1 texel of brightness 1) in every level down to 1×1; the GPU blit chain, one bilinear tap
/// per destination texel, does not, and the test prints by how much.
#[test]
fn bright_column_keeps_its_true_weight() {
    let (w, h) = (255u32, 4u32);
    let column = 127u32;
    let level0: Vec<[f32; 4]> =
        (0..w * h).map(|i| if i % w == column { [1.0, 1.0, 1.0, 1.0] } else { [0.0, 0.0, 0.0, 1.0] }).collect();
    let chain = MipChain::from_level0(MipLevel { extent: [w, h, 1], texels: level0.clone() }, FilterMode::Unorm);

    let device = lavapipe();
    // A float format, so the blit's result is not rounded to 8 bits and the miss is its own.
    let format = vk::Format::R32G32B32A32_SFLOAT;
    let bytes: Vec<u8> = level0.iter().flat_map(|t| t.iter().flat_map(|c| c.to_le_bytes())).collect();
    let image = blit_chain::upload_with_blits(&device, "bright column", &bytes, (w, h), format).unwrap();
    let mut worst_blit: f64 = 0.0;
    println!("level  size     exact   blit");
    for (l, level) in chain.levels.iter().enumerate() {
        let [lw, lh, _] = level.extent;
        let exact = column_weight(&level.texels.iter().map(|t| t[0]).collect::<Vec<_>>(), lw, lh);
        let raw = mip_chain::read_level(&device, &image, l as u32, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL).unwrap();
        let red: Vec<f32> = raw.chunks_exact(16).map(|t| f32::from_le_bytes([t[0], t[1], t[2], t[3]])).collect();
        let blit = column_weight(&red, lw, lh);
        println!("{l:>5}  {lw:>3}x{lh:<3}  {exact:.4}  {blit:.4}");
        assert!((exact - 1.0).abs() < 1e-5, "level {l}: exact filter gives weight {exact}");
        worst_blit = worst_blit.max((blit - 1.0).abs());
    }
    println!("the blit chain misses the column's true weight by up to a factor {:.1}", worst_blit + 1.0);
    // The comparison is meaningful: the blit chain is measurably wrong on this input.
    assert!(worst_blit > 0.05, "the blit chain was expected to miss the column, worst {worst_blit}");
    assert_clean(&device);
}

/// A one-texel black/white checker in sRGB averages to 50 % light, code 187 or 188, with the
/// exact filter in linear light and with lavapipe's sRGB blits; averaging the codes (the
/// mistake, `FilterMode::Unorm` on sRGB data) gives 128, so the check can fail.
#[test]
fn srgb_checker_averages_to_187_or_188() {
    let n = 8u32;
    let level0: Vec<u8> = (0..n * n)
        .flat_map(|i| if (i % n + i / n).is_multiple_of(2) { [0u8, 0, 0, 255] } else { [255, 255, 255, 255] })
        .collect();
    let right = MipChain::build(&level0, [n, n, 1], FilterMode::Srgb).unwrap().level_bytes(1);
    let wrong = MipChain::build(&level0, [n, n, 1], FilterMode::Unorm).unwrap().level_bytes(1);
    let codes = |b: &[u8]| -> Vec<u8> { b.chunks_exact(4).flat_map(|t| [t[0], t[1], t[2]]).collect() };
    assert!(codes(&right).iter().all(|&c| c == 187 || c == 188), "exact sRGB: {:?}", &codes(&right)[..6]);
    assert!(codes(&wrong).iter().all(|&c| c == 128), "gamma-space average: {:?}", &codes(&wrong)[..6]);
    println!("exact filter in linear light: code {}; averaging sRGB codes: {}", codes(&right)[0], codes(&wrong)[0]);

    let device = lavapipe();
    let image = blit_chain::upload_with_blits(&device, "checker", &level0, (n, n), vk::Format::R8G8B8A8_SRGB).unwrap();
    let blit = mip_chain::read_level(&device, &image, 1, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL).unwrap();
    assert!(codes(&blit).iter().all(|&c| c == 187 || c == 188), "sRGB blit: {:?}", &codes(&blit)[..6]);
    println!("lavapipe sRGB blit: code {}", codes(&blit)[0]);
    assert_clean(&device);
}

/// Normal-map mode averages the vectors and renormalises: two normals tilted ±45° about y
/// average to straight up (0, 0, 1) after renormalising, and the length before it, cos 45°,
/// is kept as the roughness measure.
#[test]
fn normal_map_mips_are_renormalised() {
    let enc = |v: f32| ((v + 1.0) * 0.5 * 255.0).round() as u8;
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let level0: Vec<u8> = (0..4)
        .flat_map(|i| {
            let x = if i % 2 == 0 { s } else { -s };
            [enc(x), enc(0.0), enc(s), 255]
        })
        .collect();
    let chain = MipChain::build(&level0, [2, 2, 1], FilterMode::NormalMap).unwrap();
    let top = chain.level_bytes(1);
    assert_eq!(&top[..3], &[128, 128, 255], "renormalised average");
    let len = chain.normal_lengths(1)[0];
    assert!((len - s).abs() < 0.01, "length before renormalising {len}");
}

/// RIP maps cost about 4 times level 0 against 4/3 for mipmaps (the slide's model of
/// anisotropic filtering and why GPUs sample along the footprint instead).
#[test]
fn rip_map_memory_against_mipmaps() {
    let base = 256u64 * 256 * 4;
    let rip = mip_chain::rip_map_bytes(256, 256, 4);
    assert_eq!(rip, 511 * 511 * 4, "(256 + 128 + ... + 1)^2 texels");
    let mip = mip_chain::memory(256, 256, 1, 4);
    assert_eq!(mip.chain_bytes, (0..9).map(|l| (256u64 >> l).pow(2) * 4).sum::<u64>());
    println!(
        "256x256 RGBA8: base {base} B, mip chain {} B (x{:.3}), RIP map {rip} B (x{:.3})",
        mip.chain_bytes,
        mip.ratio(),
        rip as f64 / base as f64
    );
    assert!(rip as f64 / base as f64 > 3.9);
}
