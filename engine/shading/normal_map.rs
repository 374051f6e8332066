//! Normal maps from height maps on a sphere ("карта нормалей", slide part 2).
//!
//! A **height map** stores one height per texel; a **normal map** stores the direction the
//! surface faces at each texel, in *tangent space*: a frame that sits on the surface, here
//! with **x pointing east** (increasing u), **y pointing north** (decreasing v, towards the
//! top of the image) and **z pointing up**, away from the planet. A flat texel is (0, 0, 1).
//!
//! For a height field h(x, y) the surface normal is proportional to (−∂h/∂x, −∂h/∂y, 1):
//! a slope rising to the east tilts the normal to the west. The slopes are found by central
//! differences, and the one thing that makes a sphere different from a plane is the
//! **spacing** of the samples: on an equirectangular map every row has the same number of
//! texels, but the circle of latitude φ has circumference 2πR·cos φ, so the east-west
//! distance between neighbours shrinks with cos φ and vanishes at the poles. Dividing by
//! that spacing naively blows up near the poles (and divides by zero on them), so
//! [`NormalMap::from_height_map`] treats them explicitly:
//!
//! * **North-south**: neighbours are one row apart, 2R·sin(Δφ) along the straight line
//!   (chord) between them. Past the pole the next texel is on the *opposite meridian*
//!   (column + width/2), still Δφ away: walking north over the pole you come down the
//!   other side. No clamping, no special value.
//! * **East-west**: samples along the row, s columns either side, with s chosen so the
//!   baseline 2R·cos φ·sin(sΔλ) is as long as the north-south one: a stencil that is the same
//!   size in both directions smooths the relief the same way in both (the [`Stencil`]s and
//!   their measured errors are in [`crate::shading::stencil`]). Towards the poles s grows, and
//!   within a few texels of the pole it reaches a quarter turn (the two samples are then a
//!   whole parallel's diameter apart). Texel centres never lie on the pole (the nearest is
//!   half a texel away), so cos φ > 0 always.
//!
//! Dividing by the chord (the samples' real straight-line distance) and not by the arc makes
//! a symmetric difference *exact* for any height that varies linearly across the tangent
//! plane: both samples are symmetric about the texel, so their offsets along the other two
//! axes cancel.
//!
//! The **relief strength** is a vertical exaggeration: real heights in metres over the real
//! Earth radius give slopes of at most a few percent at this resolution, far too subtle to
//! see, so relief maps exaggerate them (the default is [`DEFAULT_EXAGGERATION`]).
//!
//! **Encoding.** A unit normal's components lie in [−1, 1]; an 8-bit texel holds [0, 1]. So
//! (R, G, B) = ((x, y, z) + 1) / 2 and back (x, y, z) = (R, G, B)·2 − 1. The slide writes the
//! first formula as ((x, y, z) − 1) / 2, which maps into [−1, 0]; that is the erratum. A normal
//! map is *data*, not colour: it is stored and sampled as UNORM, never sRGB (an sRGB view would
//! "linearise" the numbers and bend every normal).
//!
//! **Why normal maps are blue**: most of a surface is nearly flat, so z (stored in blue) is
//! close to 1 → B ≈ 255, while x and y (red, green) stay near 0 → R, G ≈ 128: a light blue.
//! [`NormalMap::mean_blue`] measures it.

use glam::{DVec3, Vec3};

use crate::error::{Error, Result};
use crate::shading::stencil::Stencil;

/// The Earth's mean radius in metres (IUGG), the spacing scale of the Earth height map.
pub const EARTH_RADIUS_M: f64 = 6_371_000.0;

/// Metres per grey level of `assets/earth/earth-topology.png`.
///
/// The file maps sea level to 0 and the highest land (Everest, 8848 m) to 248; its scale is
/// not documented, so parvo assumes it is linear: 8848 / 248 ≈ 35.7 m per level.
pub const EARTH_TOPOLOGY_METRES_PER_LEVEL: f64 = 8848.0 / 248.0;

/// The default vertical exaggeration for the Earth.
///
/// With real heights the steepest texel-to-texel slope of the 2048×1024 map (about 20 km
/// per texel) is the Himalaya's front, roughly 3 km over 20 km: a normal tilted by about 8°,
/// the rest of the land by well under 1°. Relief maps of whole continents use exaggerations
/// of 10 to 50; at 30 the Tibetan plateau's edges tilt the normal by tens of degrees and the
/// relief is plain at a grazing sun, while plains stay smooth.
pub const DEFAULT_EXAGGERATION: f64 = 30.0;

/// A height field on an equirectangular grid: longitude −180°…180° from left to right,
/// latitude +90° (north) in row 0 down to −90° in the last row. Texel centres sit at
/// ((col + 0.5)/width, (row + 0.5)/height) in texture coordinates.
#[derive(Clone, Debug)]
pub struct HeightMap {
    /// Columns (longitudes); must be even so each column has an opposite meridian.
    pub width: u32,
    /// Rows (latitudes).
    pub height: u32,
    /// Heights in metres, row-major, row 0 at the north.
    pub metres: Vec<f32>,
}

impl HeightMap {
    /// Checks the size and wraps `metres`.
    pub fn new(width: u32, height: u32, metres: Vec<f32>) -> Result<Self> {
        if width < 4 || height < 2 || !width.is_multiple_of(2) {
            return Err(Error::invalid(
                "height map size",
                format!("{width}x{height}: need an even width of at least 4 and a height of at least 2"),
            ));
        }
        if metres.len() != width as usize * height as usize {
            return Err(Error::invalid(
                "height map data",
                format!("{} heights for {width}x{height} texels", metres.len()),
            ));
        }
        if let Some(bad) = metres.iter().find(|h| !h.is_finite()) {
            return Err(Error::invalid("height map data", format!("height {bad} is not a finite number")));
        }
        Ok(HeightMap { width, height, metres })
    }

    /// Converts an 8-bit grey image, `metres_per_level` metres for each grey level.
    pub fn from_gray8(img: &image::GrayImage, metres_per_level: f64) -> Result<Self> {
        let metres = img.as_raw().iter().map(|&g| (f64::from(g) * metres_per_level) as f32).collect();
        Self::new(img.width(), img.height(), metres)
    }

    /// Samples `height(latitude, longitude)` (radians) at every texel centre; tests use it to
    /// build surfaces whose slope is known exactly.
    pub fn from_fn(width: u32, height: u32, f: impl Fn(f64, f64) -> f64) -> Result<Self> {
        let mut metres = Vec::with_capacity(width as usize * height as usize);
        for row in 0..height {
            for col in 0..width {
                let (lat, lon) = texel_lat_lon(width, height, col, row);
                metres.push(f(lat, lon) as f32);
            }
        }
        Self::new(width, height, metres)
    }

    /// The height at (`col`, `row`) with the sphere's neighbourhood: columns wrap around
    /// the date line, and a row past a pole continues on the opposite meridian.
    pub fn at(&self, col: i64, row: i64) -> f32 {
        let (w, h) = (i64::from(self.width), i64::from(self.height));
        let (mut col, mut row) = (col, row);
        if row < 0 {
            // Over the north pole: row −1 is row 0 on the meridian 180° away, −2 is row 1, …
            row = -row - 1;
            col += w / 2;
        } else if row >= h {
            row = 2 * h - row - 1;
            col += w / 2;
        }
        let col = col.rem_euclid(w);
        self.metres[(row * w + col) as usize]
    }

    /// The height `dcol` columns east and `drow` rows south of texel (`col`, `row`), continued
    /// over the poles. Past a pole the neighbourhood comes down the opposite meridian, where
    /// increasing longitude points the other way (seen from above the pole, the meridian is
    /// one straight line and the two parallels circle the same way), so the column offset is
    /// mirrored there: what is east of the texel stays east of it.
    pub fn around(&self, col: u32, row: u32, dcol: i64, drow: i64) -> f32 {
        let (c, r) = (i64::from(col), i64::from(row) + drow);
        if r < 0 || r >= i64::from(self.height) {
            self.at(c - dcol, r)
        } else {
            self.at(c + dcol, r)
        }
    }
}

/// Latitude and longitude (radians) of texel (`col`, `row`)'s centre.
pub fn texel_lat_lon(width: u32, height: u32, col: u32, row: u32) -> (f64, f64) {
    let u = (f64::from(col) + 0.5) / f64::from(width);
    let v = (f64::from(row) + 0.5) / f64::from(height);
    uv_to_lat_lon(u, v)
}

/// Texture coordinates to latitude and longitude in radians (u = 0 at −180°, v = 0 at +90°).
pub fn uv_to_lat_lon(u: f64, v: f64) -> (f64, f64) {
    ((0.5 - v) * std::f64::consts::PI, (u - 0.5) * std::f64::consts::TAU)
}

/// How strongly heights become slopes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relief {
    /// Radius of the sphere the map wraps, in the same unit as the heights (metres).
    pub radius: f64,
    /// Vertical exaggeration: 1 = true slopes; 0 = a flat map.
    pub exaggeration: f64,
}

impl Default for Relief {
    /// The Earth at [`DEFAULT_EXAGGERATION`].
    fn default() -> Self {
        Relief { radius: EARTH_RADIUS_M, exaggeration: DEFAULT_EXAGGERATION }
    }
}

/// A tangent-space normal map (x east, y north, z up), one unit vector per texel.
#[derive(Clone, Debug)]
pub struct NormalMap {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Unit normals, row-major, row 0 at the north.
    pub normals: Vec<Vec3>,
}

impl NormalMap {
    /// Builds the normal map of `heights` wrapped on a sphere with the default stencil,
    /// [`Stencil::DEFAULT`] (see the module docs for the spacing and the poles).
    pub fn from_height_map(heights: &HeightMap, relief: &Relief) -> Result<Self> {
        Self::from_height_map_with(heights, relief, Stencil::DEFAULT)
    }

    /// Builds the normal map of `heights` with the slopes estimated by `stencil`.
    pub fn from_height_map_with(heights: &HeightMap, relief: &Relief, stencil: Stencil) -> Result<Self> {
        if !(relief.radius > 0.0 && relief.radius.is_finite()) {
            return Err(Error::invalid("relief radius", format!("{} must be positive", relief.radius)));
        }
        if !(relief.exaggeration >= 0.0 && relief.exaggeration.is_finite()) {
            return Err(Error::invalid(
                "relief exaggeration",
                format!("{} must be zero or positive (0 = flat)", relief.exaggeration),
            ));
        }
        let (w, h) = (heights.width, heights.height);
        let s = relief.exaggeration;
        let mut normals = Vec::with_capacity(w as usize * h as usize);
        for row in 0..h {
            for (dh_east, dh_north) in stencil.row(w, h, row, relief.radius).row_slopes(heights, row) {
                normals.push(DVec3::new(-s * dh_east, -s * dh_north, 1.0).normalize().as_vec3());
            }
        }
        Ok(NormalMap { width: w, height: h, normals })
    }

    /// The normal of texel (`col`, `row`).
    pub fn at(&self, col: u32, row: u32) -> Vec3 {
        self.normals[(row * self.width + col) as usize]
    }

    /// The map as an 8-bit RGBA image, (R, G, B) = ((x, y, z) + 1) / 2, alpha 255. Upload it
    /// as `R8G8B8A8_UNORM`.
    pub fn to_rgba8(&self) -> image::RgbaImage {
        let mut img = image::RgbaImage::new(self.width, self.height);
        for (p, n) in img.pixels_mut().zip(&self.normals) {
            let [r, g, b] = encode(*n);
            *p = image::Rgba([r, g, b, 255]);
        }
        img
    }

    /// The mean of the encoded blue channel as a fraction of 255 (1.0 = every texel flat).
    pub fn mean_blue(&self) -> f64 {
        let sum: f64 = self.normals.iter().map(|n| f64::from(encode(*n)[2])).sum();
        sum / (self.normals.len() as f64 * 255.0)
    }
}

/// Samples an encoded normal map at (u, v) the way a `LINEAR` sampler with u `REPEAT` and
/// v `CLAMP_TO_EDGE` does (texel centres at +0.5, four texels weighted bilinearly), decodes
/// and renormalises, in f64. This is the CPU reference for what the shader's
/// `normalize(texture(map, uv).rgb * 2.0 - 1.0)` returns (the GPU keeps only 8 fraction bits
/// of the weights, a difference of at most 1/512 of one texel step).
pub fn sample_bilinear(img: &image::RgbaImage, u: f64, v: f64) -> DVec3 {
    let (w, h) = (i64::from(img.width()), i64::from(img.height()));
    let x = u * w as f64 - 0.5;
    let y = v * h as f64 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |cx: i64, cy: i64| {
        let p = img.get_pixel(cx.rem_euclid(w) as u32, cy.clamp(0, h - 1) as u32);
        decode([p[0], p[1], p[2]]).as_dvec3()
    };
    let (x0, y0) = (x0 as i64, y0 as i64);
    let top = texel(x0, y0) * (1.0 - fx) + texel(x0 + 1, y0) * fx;
    let bottom = texel(x0, y0 + 1) * (1.0 - fx) + texel(x0 + 1, y0 + 1) * fx;
    (top * (1.0 - fy) + bottom * fy).normalize()
}

/// Encodes a unit normal as 8-bit RGB: ((x, y, z) + 1) / 2, rounded to the nearest level.
pub fn encode(n: Vec3) -> [u8; 3] {
    let c = |x: f32| (((x.clamp(-1.0, 1.0) + 1.0) * 0.5 * 255.0).round()) as u8;
    [c(n.x), c(n.y), c(n.z)]
}

/// Decodes 8-bit RGB as the shader does: (R, G, B)/255 · 2 − 1 (not renormalised).
pub fn decode(rgb: [u8; 3]) -> Vec3 {
    Vec3::new(f32::from(rgb[0]), f32::from(rgb[1]), f32::from(rgb[2])) / 255.0 * 2.0 - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: u32 = 64;
    const H: u32 = 32;

    fn relief(exaggeration: f64) -> Relief {
        Relief { radius: 1000.0, exaggeration }
    }

    #[test]
    fn a_plane_gives_flat_blue_texels() {
        let heights = HeightMap::from_fn(W, H, |_, _| 123.0).unwrap();
        for stencil in Stencil::ALL {
            // Every stencil is made of pairs of differences, so a constant gives exactly zero.
            let map = NormalMap::from_height_map_with(&heights, &relief(50.0), stencil).unwrap();
            assert!(map.normals.iter().all(|n| *n == Vec3::Z), "{}", stencil.name());
        }
        let map = NormalMap::from_height_map(&heights, &relief(50.0)).unwrap();
        let img = map.to_rgba8();
        // 0.5 * 255 = 127.5 rounds to 128: 8 bits cannot store exactly 0.5.
        assert!(img.pixels().all(|p| p.0 == [128, 128, 255, 255]));
        assert_eq!(map.mean_blue(), 1.0);
        let back = decode([128, 128, 255]);
        assert!((back - Vec3::Z).abs().max_element() <= 1.0 / 255.0 + 1e-6);
    }

    #[test]
    fn a_north_south_ramp_gives_its_analytic_slope_at_every_latitude() {
        // h = a·R·sin(φ): the height along the meridian; in the tangent plane its slope to
        // the north is dh/ds = a·cos φ (s = R φ). Central differences over the chord are exact
        // for sin: (sin(φ+Δ) − sin(φ−Δ)) / (2 sin Δ) = cos φ, for Δ one row and two rows alike,
        // and every stencil's north-south part is made of such differences (Scharr's three
        // columns see the same values, its weights add up to 1).
        let (a, s) = (0.01, 20.0);
        let r = relief(s);
        let heights = HeightMap::from_fn(W, H, |lat, _| a * r.radius * lat.sin()).unwrap();
        for stencil in Stencil::ALL {
            let map = NormalMap::from_height_map_with(&heights, &r, stencil).unwrap();
            // Every row, the pole rows too: their neighbour over the pole (opposite meridian,
            // same latitude) is exactly where sin(φ) continues on the great circle.
            for row in 0..H {
                let (lat, _) = texel_lat_lon(W, H, 0, row);
                let want = DVec3::new(0.0, -s * a * lat.cos(), 1.0).normalize().as_vec3();
                for col in 0..W {
                    let got = map.at(col, row);
                    assert!((got - want).length() < 2e-6, "{} row {row} col {col}: {got} != {want}", stencil.name());
                }
            }
        }
    }

    #[test]
    fn an_east_west_ramp_gives_its_analytic_slope() {
        // h = A·sin λ: slope to the east dh/ds = A·cos λ / (R cos φ), which grows towards the
        // poles; the chord baseline reproduces it exactly for every whole-column offset k.
        // The matched and five-point stencils interpolate fractional offsets with a cubic,
        // which misses A·sin by at most A·(9/16)·Δλ⁴/4! per value (Lagrange's remainder; the
        // fourth derivative of sin is at most 1 and |(t+1)t(t−1)(t−2)| ≤ 9/16 on [0, 1]):
        // their bound is what the row's weights make of that. Scharr averages three rows of
        // different cos φ and is not exact here; its bound is the analytic fields' test in
        // `parvo::measure::relief_truth`.
        let (amp, s) = (2.0, 3.0);
        let r = relief(s);
        let heights = HeightMap::from_fn(W, H, |_, lon| amp * lon.sin()).unwrap();
        let d_lon = std::f64::consts::TAU / f64::from(W);
        let interpolation = amp * 9.0 / 16.0 * d_lon.powi(4) / 24.0;
        for stencil in [Stencil::WideK, Stencil::NearestK, Stencil::Matched, Stencil::FivePoint] {
            let map = NormalMap::from_height_map_with(&heights, &r, stencil).unwrap();
            for row in 0..H {
                let (lat, _) = texel_lat_lon(W, H, 0, row);
                let bound = stencil.row(W, H, row, r.radius).slope_bound(2.0 * interpolation);
                for col in 0..W {
                    let (_, lon) = texel_lat_lon(W, H, col, row);
                    let slope = amp * lon.cos() / (r.radius * lat.cos());
                    let got = map.at(col, row);
                    let east_slope = -f64::from(got.x / got.z) / s;
                    let tolerance = if stencil.exact_for_linear_heights() {
                        1e-5 * slope.abs().max(1e-3)
                    } else {
                        bound + 1e-5 * slope.abs().max(1e-3)
                    };
                    assert!(
                        (east_slope - slope).abs() < tolerance,
                        "{} row {row} col {col}: {east_slope} != {slope} (tolerance {tolerance})",
                        stencil.name()
                    );
                    // sin λ has no single value at the poles (every longitude meets there), so
                    // rows whose stencil reaches over a pole (two rows for the five-point one)
                    // see a north-south difference there; elsewhere it is zero.
                    let pole = !(2..H - 2).contains(&row);
                    if !pole {
                        assert!(got.y.abs() < 1e-6, "{} row {row} col {col}: {got}", stencil.name());
                    }
                }
            }
        }
    }

    #[test]
    fn poles_give_finite_unit_normals_even_for_noisy_heights() {
        // A pseudo-random field, worst case for the tiny east-west spacing near the poles.
        let mut state = 12345u32;
        let mut next = || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            f64::from(state >> 8) / f64::from(1u32 << 24)
        };
        let values: Vec<f32> = (0..W * H).map(|_| (next() * 50.0) as f32).collect();
        let heights = HeightMap::new(W, H, values).unwrap();
        let (r, max_dh) = (relief(1.0).radius, 50.0);
        // A naive one-column stencil at the pole row: a baseline of 2R·cos φ0·sin Δλ with φ0
        // half a row from the pole, about 10 times shorter than the north-south one on this
        // grid, so tilts about 10 times steeper.
        let d_lat = std::f64::consts::PI / f64::from(H);
        let naive = max_dh / (2.0 * r * (d_lat / 2.0).sin() * (std::f64::consts::TAU / f64::from(W)).sin());
        for stencil in Stencil::ALL {
            let map = NormalMap::from_height_map_with(&heights, &relief(1.0), stencil).unwrap();
            for (i, n) in map.normals.iter().enumerate() {
                assert!(
                    n.is_finite() && (n.length() - 1.0).abs() < 1e-6 && n.z > 0.0,
                    "{} texel {i}: {n}",
                    stencil.name()
                );
            }
            // Heights differ by at most 50 m, so each pair differs by at most that: the sums of
            // the row's absolute weights bound the tilt. Every stencil widens towards the pole
            // (a quarter turn, a whole parallel's diameter, at the pole row), so the bound stays
            // well below the naive one.
            for row in [0, 1, H - 2, H - 1] {
                let limit = stencil.row(W, H, row, r).slope_bound(max_dh);
                if row == 0 || row == H - 1 {
                    assert!(limit < naive / 3.0, "{} row {row}: bound {limit} against naive {naive}", stencil.name());
                }
                for col in 0..W {
                    let n = map.at(col, row);
                    let tan_tilt = f64::from((n.x * n.x + n.y * n.y).sqrt() / n.z);
                    assert!(
                        tan_tilt <= limit * (1.0 + 1e-5),
                        "{}: pole texel ({col},{row}) tilts {tan_tilt} > {limit}",
                        stencil.name()
                    );
                }
            }
        }
    }

    #[test]
    fn over_the_pole_east_stays_east() {
        // Seen from above the north pole, texel (c, 0) and its neighbour over the pole,
        // (c + W/2, 0), lie on one straight meridian; the direction of increasing longitude is
        // opposite on the two sides, so a step east from the far point is a step *down* in column.
        let heights = HeightMap::from_fn(W, H, |lat, lon| 1000.0 * lat + lon).unwrap();
        let (c, half) = (5u32, W as i64 / 2);
        assert_eq!(heights.around(c, 0, 2, -1), heights.at(c as i64 + half - 2, 0));
        assert_eq!(heights.around(c, H - 1, 3, 2), heights.at(c as i64 + half - 3, H as i64 - 2));
        assert_eq!(heights.around(c, 4, 3, 1), heights.at(c as i64 + 3, 5));
    }

    #[test]
    fn crossing_the_pole_continues_on_the_opposite_meridian() {
        let heights = HeightMap::from_fn(W, H, |_, lon| lon).unwrap();
        assert_eq!(heights.at(3, -1), heights.at(3 + W as i64 / 2, 0));
        assert_eq!(heights.at(5, H as i64), heights.at(5 + W as i64 / 2, H as i64 - 1));
        assert_eq!(heights.at(-1, 4), heights.at(W as i64 - 1, 4));
    }

    #[test]
    fn encoding_round_trips_within_half_a_level() {
        for n in [Vec3::X, -Vec3::X, Vec3::Y, Vec3::new(0.6, -0.48, 0.64)] {
            let back = decode(encode(n));
            assert!((back - n).abs().max_element() <= 1.0 / 255.0 + 1e-6, "{n} -> {back}");
        }
        // The slide's inverse formula ((x, y, z) − 1) / 2 would send every component into
        // [−1, 0]: the flat normal would be (−0.5, −0.5, 0), not a storable colour.
        assert_eq!(encode(Vec3::Z), [128, 128, 255]);
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(HeightMap::new(5, 4, vec![0.0; 20]).is_err());
        assert!(HeightMap::new(4, 4, vec![0.0; 15]).is_err());
        assert!(HeightMap::new(4, 2, vec![f32::NAN; 8]).is_err());
        let heights = HeightMap::new(4, 2, vec![0.0; 8]).unwrap();
        assert!(NormalMap::from_height_map(&heights, &Relief { radius: 0.0, exaggeration: 1.0 }).is_err());
        assert!(NormalMap::from_height_map(&heights, &Relief { radius: 1.0, exaggeration: -1.0 }).is_err());
    }
}
