//! Image error metrics for the speed-against-error reports: NVIDIA FLIP and PSNR.
//!
//! FLIP (Andersson et al. 2020) models how visible a difference is to a viewer at a given
//! distance: 0 is identical, 1 the largest difference. PSNR is the classic signal-to-noise
//! figure in decibels (higher is better; each 6 dB halves the RMS error). FLIP sees
//! structure (aliasing, moiré, blur) the way a person does; PSNR counts only squared error.

/// The per-pixel FLIP error map of `actual` against `reference` (same size), at FLIP's
/// default viewing conditions (67 pixels per degree: a 24" monitor 0.7 m away). Alpha is
/// ignored: every lesson image is opaque.
pub fn flip_map(reference: &image::RgbaImage, actual: &image::RgbaImage) -> nv_flip::FlipImageFloat {
    let rgb = |img: &image::RgbaImage| -> Vec<u8> { img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect() };
    let (w, h) = actual.dimensions();
    nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(reference)),
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(actual)),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    )
}

/// Mean FLIP error of `actual` against `reference` (same size): 0 identical, 1 maximally
/// different.
pub fn flip_mean(reference: &image::RgbaImage, actual: &image::RgbaImage) -> f32 {
    nv_flip::FlipPool::from_image(&flip_map(reference, actual)).mean()
}

/// Mean FLIP error of `actual` against `reference` over the pixels (x, y) where `keep` is
/// true: for a planet on black space, the disc, so the empty sky does not dilute the error.
/// FLIP still sees the whole image (its filters look across the mask's edge). NaN if `keep`
/// holds nowhere.
pub fn flip_mean_where(
    reference: &image::RgbaImage,
    actual: &image::RgbaImage,
    keep: impl Fn(u32, u32) -> bool,
) -> f64 {
    let w = actual.width();
    let (mut sum, mut n) = (0.0f64, 0usize);
    for (i, v) in flip_map(reference, actual).to_vec().into_iter().enumerate() {
        if keep(i as u32 % w, i as u32 / w) {
            sum += f64::from(v);
            n += 1;
        }
    }
    sum / n as f64
}

/// PSNR in dB of the RGB channels of `actual` against `reference`, peak 255; infinite for
/// identical images.
pub fn psnr_db(reference: &image::RgbaImage, actual: &image::RgbaImage) -> f64 {
    let mut sum = 0.0f64;
    let mut n = 0u64;
    for (a, b) in reference.pixels().zip(actual.pixels()) {
        for c in 0..3 {
            let d = f64::from(a[c]) - f64::from(b[c]);
            sum += d * d;
            n += 1;
        }
    }
    let mse = sum / n.max(1) as f64;
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    }
}
