//! The ground truth for bicubic magnification: the cubic B-spline convolution evaluated in
//! f64 on the CPU, and the error in 8-bit levels (LSB) of a GPU result against it. Lesson 08
//! and the texture-coordinate report measure the filters of
//! [`crate::scenes::magnifier`] with it.

/// The cubic B-spline convolution of `tex` evaluated in f64 at every pixel centre of a
/// `width`×`height` image (clamp to edge): the continuous kernel, the ground truth.
pub fn bspline_reference(tex: &image::RgbaImage, (width, height): (u32, u32)) -> Vec<f64> {
    let weights = |t: f64| {
        let (t2, t3) = (t * t, t * t * t);
        [
            (1.0 - t).powi(3) / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ]
    };
    let (tw, th) = (tex.width() as i64, tex.height() as i64);
    let mut out = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height {
        for x in 0..width {
            let px = (f64::from(x) + 0.5) / f64::from(width) * tw as f64 - 0.5;
            let py = (f64::from(y) + 0.5) / f64::from(height) * th as f64 - 0.5;
            let (ix, iy) = (px.floor() as i64, py.floor() as i64);
            let (wx, wy) = (weights(px - px.floor()), weights(py - py.floor()));
            let mut sum = [0.0f64; 4];
            for (j, wyj) in wy.iter().enumerate() {
                for (i, wxi) in wx.iter().enumerate() {
                    let tx = (ix + i as i64 - 1).clamp(0, tw - 1) as u32;
                    let ty = (iy + j as i64 - 1).clamp(0, th - 1) as u32;
                    let p = tex.get_pixel(tx, ty);
                    for (c, s) in sum.iter_mut().enumerate() {
                        *s += wxi * wyj * f64::from(p[c]) / 255.0;
                    }
                }
            }
            out.extend_from_slice(&sum);
        }
    }
    out
}

/// Largest and mean absolute difference of the RGB channels, in 8-bit levels (1 LSB = 1/255).
pub fn error_lsb(a: &[f32], b: impl Fn(usize) -> f64) -> (f64, f64) {
    let (mut max, mut sum, mut n) = (0.0f64, 0.0f64, 0usize);
    for (i, &v) in a.iter().enumerate() {
        if i % 4 == 3 {
            continue; // alpha is 1 everywhere
        }
        let e = (f64::from(v) - b(i)).abs() * 255.0;
        max = max.max(e);
        sum += e;
        n += 1;
    }
    (max, sum / n.max(1) as f64)
}
