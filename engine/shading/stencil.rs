//! Slope stencils: how [`NormalMap::from_height_map_with`](crate::shading::normal_map::NormalMap::from_height_map_with) estimates the two slopes of an
//! equirectangular height map, texel by texel ("карта нормалей", slide part 2).
//!
//! Every row of an equirectangular map has the same number of texels, but the circle of
//! latitude φ is only cos φ as long as the equator. One row apart is always Δφ of arc to the
//! north; one column apart is only cos φ·Δλ of arc to the east. A stencil that takes the
//! east-west slope over a fixed number of columns therefore measures it over a baseline that
//! shrinks towards the poles, and one that widens in whole columns measures it over a baseline
//! that jumps. The north-south slope is always taken one row either side; a stencil is
//! **isotropic** when its east-west baseline is the same length as that.
//!
//! | [`Stencil`] | east-west samples | north-south samples | exact for linear heights |
//! | --- | --- | --- | --- |
//! | [`Stencil::WideK`] (before issue 13) | ±k columns, the smallest k whose baseline is at least the equator's one-column baseline | ±1 row | yes |
//! | [`Stencil::NearestK`] | ±k columns, the k whose baseline is closest to the north-south one | ±1 row | yes |
//! | [`Stencil::Matched`] | ±s columns, s fractional so the baseline *equals* the north-south one (cubic interpolation along the row) | ±1 row | to the interpolation's accuracy |
//! | [`Stencil::Scharr`] | Scharr's 3×3 derivative (weights 3, 10, 3 across), each row at its own matched offset | the same, across ±s columns | no: it averages neighbouring rows |
//! | [`Stencil::FivePoint`] | ±s and ±2s columns, fourth-order central difference | ±1 and ±2 rows | to the interpolation's accuracy |
//!
//! **Why today's rule was anisotropic.** [`Stencil::WideK`] asks cos φ·sin(kΔλ) ≥ sin Δλ.
//! With an even number of rows no texel centre lies on the equator (the nearest is half a row
//! away, where cos φ is just below 1), so k = 1 never qualifies: k = 2 from the equator up to
//! 59.85°, and the east-west slope is taken over 2.0× (equator), 1.73× (30°, the Himalaya) and
//! 1.41× (45°) the north-south distance. A wider central difference smooths more: a ripple of
//! wavelength λ measured over ±h keeps sin(2πh/λ)/(2πh/λ) of its slope, 94 % at h = 1 and
//! 10-texel ripples but 76 % at h = 2. `report_stencils` measures every stencil against exact
//! slopes ([`crate::measure::relief_truth`]).
//!
//! **Pairs.** Every stencil is written as pairs of texels, each pair contributing
//! `weight · (h(a) − h(b))`: a constant height gives exactly zero slope, whatever the
//! rounding of the weights. A fractional offset s is the cubic Lagrange interpolation of the
//! four texels around it; as it is applied to both members of a symmetric pair, the pair
//! becomes four pairs of whole texels.
//!
//! **Chords.** A pair symmetric about the texel along its row (or its meridian) is divided by
//! the chord between the two points, 2R·cos φ·sin(sΔλ) (or 2R·sin Δφ), not by the arc: the two
//! points' offsets along the other axes cancel, so the difference is exact for any height that
//! varies linearly across the tangent plane.

use crate::shading::normal_map::{texel_lat_lon, HeightMap};

/// A slope estimator on the equirectangular grid (see the module docs for each).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Stencil {
    /// The rule before issue 13: central differences over ±k columns with k the smallest
    /// count whose baseline cos φ·sin(kΔλ) is at least the equator's sin Δλ.
    #[cfg_attr(feature = "cli", value(name = "wide_k"))]
    WideK,
    /// Central differences over ±k whole columns, k chosen so the east-west baseline is the
    /// closest (in ratio) to the north-south one.
    #[cfg_attr(feature = "cli", value(name = "nearest_k"))]
    NearestK,
    /// Central differences whose east-west baseline equals the north-south one: a fractional
    /// column offset, interpolated along the row with a cubic.
    Matched,
    /// Scharr's 3×3 derivative filter (smoothing weights 3, 10, 3 across the derivative) on the
    /// sphere's real spacing: each of the three rows at its own matched offset.
    Scharr,
    /// A fourth-order central difference (±1 and ±2 baselines) in both directions, the
    /// east-west baselines matched to the north-south ones.
    #[cfg_attr(feature = "cli", value(name = "five_point"))]
    FivePoint,
}

impl Stencil {
    /// Every stencil, in the order of the report.
    pub const ALL: [Stencil; 5] =
        [Stencil::WideK, Stencil::NearestK, Stencil::Matched, Stencil::Scharr, Stencil::FivePoint];

    /// What [`NormalMap::from_height_map`] uses: the most accurate one on the analytic
    /// fields of `report_stencils` (the docs give the numbers).
    ///
    /// [`NormalMap::from_height_map`]: crate::shading::normal_map::NormalMap::from_height_map
    pub const DEFAULT: Stencil = Stencil::FivePoint;

    /// The name on the command line and in the report.
    pub fn name(self) -> &'static str {
        match self {
            Stencil::WideK => "wide_k",
            Stencil::NearestK => "nearest_k",
            Stencil::Matched => "matched",
            Stencil::Scharr => "scharr",
            Stencil::FivePoint => "five_point",
        }
    }

    /// Whether the stencil reproduces any height linear across the tangent plane exactly
    /// (whole-column offsets only; the interpolating ones do to about 1e-5 of the slope).
    pub fn exact_for_linear_heights(self) -> bool {
        matches!(self, Stencil::WideK | Stencil::NearestK)
    }

    /// The stencil laid out for row `row` of a `width`×`height` map on a sphere of `radius`:
    /// every texel of a row uses the same pairs.
    pub fn row(self, width: u32, height: u32, row: u32, radius: f64) -> RowStencil {
        let g = Grid { width, height, radius };
        let r = i64::from(row);
        let mut pairs = Vec::new();
        match self {
            Stencil::WideK | Stencil::NearestK | Stencil::Matched => {
                let s = match self {
                    Stencil::WideK => g.wide_k(r) as f64,
                    Stencil::NearestK => g.nearest_k(r) as f64,
                    _ => g.matched(r),
                };
                g.east_pair(&mut pairs, 0, s, 1.0 / (2.0 * g.east_half_chord(r, s)));
                g.north_pair(&mut pairs, 0.0, 1, 1.0 / (2.0 * g.north_half_chord(1)));
            }
            Stencil::Scharr => {
                // Scharr's smoothing weights across the derivative: 3, 10, 3 (out of 16).
                for (dr, w) in [(-1i64, 3.0 / 16.0), (0, 10.0 / 16.0), (1, 3.0 / 16.0)] {
                    let s = g.matched(r + dr);
                    g.east_pair(&mut pairs, dr, s, w / (2.0 * g.east_half_chord(r + dr, s)));
                }
                let s = g.matched(r);
                let north = 1.0 / (2.0 * g.north_half_chord(1));
                for (dc, w) in [(-s, 3.0 / 16.0), (0.0, 10.0 / 16.0), (s, 3.0 / 16.0)] {
                    g.north_pair(&mut pairs, dc, 1, w * north);
                }
            }
            Stencil::FivePoint => {
                // Two symmetric differences D1 (half-chord x1) and D2 (x2) of a height whose odd
                // part is g·x + c·x³: g = (D1·x2³ − D2·x1³) / (2·x1·x2·(x2² − x1²)). For x2 = 2·x1
                // this is the classic (8·D1 − D2) / (12·x1).
                let weights = |x1: f64, x2: f64| {
                    let d = x2 * x2 - x1 * x1;
                    (x2 * x2 / (2.0 * x1 * d), -x1 * x1 / (2.0 * x2 * d))
                };
                let s = g.matched(r);
                if 2.0 * s > g.quarter() {
                    // The outer pair would pass a quarter turn, where sin(sΔλ) turns back: only
                    // the row next to each pole (cos φ < 1/256 on the Earth's grid). There the
                    // plain difference over the widest baseline is the least noisy estimate.
                    g.east_pair(&mut pairs, 0, s, 1.0 / (2.0 * g.east_half_chord(r, s)));
                } else {
                    let (w1, w2) = weights(g.east_half_chord(r, s), g.east_half_chord(r, 2.0 * s));
                    g.east_pair(&mut pairs, 0, s, w1);
                    g.east_pair(&mut pairs, 0, 2.0 * s, w2);
                }
                let (w1, w2) = weights(g.north_half_chord(1), g.north_half_chord(2));
                g.north_pair(&mut pairs, 0.0, 1, w1);
                g.north_pair(&mut pairs, 0.0, 2, w2);
            }
        }
        RowStencil { pairs }
    }
}

/// Parsing a command-line value without clap (`"five_point"`, also with `-`).
impl std::str::FromStr for Stencil {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let name = s.replace('-', "_");
        Stencil::ALL.into_iter().find(|t| t.name() == name).ok_or_else(|| {
            let names: Vec<&str> = Stencil::ALL.iter().map(|t| t.name()).collect();
            format!("unknown stencil {s:?}; one of: {}", names.join(", "))
        })
    }
}

/// One pair of a stencil: `east · (h(a) − h(b))` adds to the east slope and
/// `north · (h(a) − h(b))` to the north slope. `a` and `b` are (columns east, rows south) of
/// the texel, continued over the poles as [`HeightMap::around`] does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair {
    /// The first texel's offset (columns east, rows south).
    pub a: (i64, i64),
    /// The second texel's offset.
    pub b: (i64, i64),
    /// Weight in the east slope (1 / metres).
    pub east: f64,
    /// Weight in the north slope (1 / metres).
    pub north: f64,
}

/// A stencil laid out for one row ([`Stencil::row`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RowStencil {
    /// The pairs; the slopes are their weighted differences.
    pub pairs: Vec<Pair>,
}

impl RowStencil {
    /// The (east, north) slopes, in height units per metre, at texel (`col`, `row`).
    pub fn slopes(&self, heights: &HeightMap, col: u32, row: u32) -> (f64, f64) {
        let (mut east, mut north) = (0.0, 0.0);
        for p in &self.pairs {
            let d = f64::from(heights.around(col, row, p.a.0, p.a.1) - heights.around(col, row, p.b.0, p.b.1));
            east += p.east * d;
            north += p.north * d;
        }
        (east, north)
    }

    /// The (east, north) slopes of every texel of row `row`, west to east: the same sums as
    /// [`RowStencil::slopes`], in the same order (so bit for bit the same), with each pair's two
    /// texels resolved to a row and a column shift once for the whole row instead of once per
    /// texel. This is what makes the wide stencils affordable on a 2048×1024 map.
    pub fn row_slopes(&self, heights: &HeightMap, row: u32) -> Vec<(f64, f64)> {
        let (w, h) = (i64::from(heights.width), i64::from(heights.height));
        // The texel `dc` columns east and `dr` rows south, as (start of its row, column shift
        // in 0..w): past a pole the row reflects and the column moves half a turn, mirrored
        // (exactly what `HeightMap::around` does texel by texel).
        let resolve = |(dc, dr): (i64, i64)| {
            let r = i64::from(row) + dr;
            let (r, dc) = if r < 0 {
                (-r - 1, w / 2 - dc)
            } else if r >= h {
                (2 * h - r - 1, w / 2 - dc)
            } else {
                (r, dc)
            };
            ((r * w) as usize, dc.rem_euclid(w) as usize)
        };
        let pairs: Vec<_> = self.pairs.iter().map(|p| (resolve(p.a), resolve(p.b), p.east, p.north)).collect();
        let (w, m) = (w as usize, &heights.metres);
        let at = |col: usize, (start, shift): (usize, usize)| {
            let c = col + shift;
            m[start + if c >= w { c - w } else { c }]
        };
        (0..w)
            .map(|col| {
                let (mut east, mut north) = (0.0, 0.0);
                for &(a, b, we, wn) in &pairs {
                    let d = f64::from(at(col, a) - at(col, b));
                    east += we * d;
                    north += wn * d;
                }
                (east, north)
            })
            .collect()
    }

    /// The largest slope magnitude this row can produce from heights that differ by at most
    /// `max_dh`: every pair difference is at most `max_dh`, so the slopes are bounded by the
    /// sums of the absolute weights.
    pub fn slope_bound(&self, max_dh: f64) -> f64 {
        let east: f64 = self.pairs.iter().map(|p| p.east.abs()).sum();
        let north: f64 = self.pairs.iter().map(|p| p.north.abs()).sum();
        max_dh * east.hypot(north)
    }
}

/// The grid's geometry, for laying out stencils.
struct Grid {
    width: u32,
    height: u32,
    radius: f64,
}

impl Grid {
    fn d_lat(&self) -> f64 {
        std::f64::consts::PI / f64::from(self.height)
    }

    fn d_lon(&self) -> f64 {
        std::f64::consts::TAU / f64::from(self.width)
    }

    /// The widest east-west offset, a quarter turn: there the two samples are a whole
    /// parallel's diameter apart, and sin(sΔλ) peaks.
    fn quarter(&self) -> f64 {
        (f64::from(self.width) / 4.0).max(1.0)
    }

    /// cos φ of row `r`, continued over the poles (row −1 is row 0 on the far side).
    fn cos_lat(&self, r: i64) -> f64 {
        let h = i64::from(self.height);
        let r = if r < 0 {
            -r - 1
        } else if r >= h {
            2 * h - r - 1
        } else {
            r
        };
        texel_lat_lon(self.width, self.height, 0, r as u32).0.cos()
    }

    /// Half the chord between the two points ±s columns from row `r`'s texel.
    fn east_half_chord(&self, r: i64, s: f64) -> f64 {
        self.radius * self.cos_lat(r) * (s * self.d_lon()).sin()
    }

    /// Half the chord between the two points ±`rows` rows from a texel along its meridian.
    fn north_half_chord(&self, rows: i64) -> f64 {
        self.radius * (rows as f64 * self.d_lat()).sin()
    }

    /// The fractional offset whose east-west chord equals the north-south chord of one row:
    /// cos φ·sin(sΔλ) = sin Δφ, at most a quarter turn (where sin(sΔλ) reaches 1).
    fn matched(&self, r: i64) -> f64 {
        let ratio = self.d_lat().sin() / self.cos_lat(r);
        if ratio >= 1.0 {
            self.quarter()
        } else {
            (ratio.asin() / self.d_lon()).clamp(1.0, self.quarter())
        }
    }

    /// The rule before issue 13: the smallest k with cos φ·sin(kΔλ) ≥ sin Δλ.
    fn wide_k(&self, r: i64) -> i64 {
        let quarter = i64::from(self.width / 4).max(1);
        let ratio = self.d_lon().sin() / self.cos_lat(r);
        if ratio >= 1.0 {
            quarter
        } else {
            ((ratio.asin() / self.d_lon()).ceil() as i64).clamp(1, quarter)
        }
    }

    /// The whole k whose east-west chord is closest in ratio to the north-south one.
    fn nearest_k(&self, r: i64) -> i64 {
        let s = self.matched(r);
        let want = self.north_half_chord(1);
        let miss = |k: i64| (self.east_half_chord(r, k as f64) / want).ln().abs();
        let (lo, hi) = ((s.floor() as i64).max(1), (s.ceil() as i64).min(i64::from(self.width / 4).max(1)));
        if miss(lo) <= miss(hi) {
            lo
        } else {
            hi
        }
    }

    /// Adds `weight · (h(row r + dr, +s columns) − h(row r + dr, −s columns))`, with a fractional
    /// `s` interpolated by the cubic through the four nearest columns (pairs of whole texels).
    fn east_pair(&self, pairs: &mut Vec<Pair>, dr: i64, s: f64, weight: f64) {
        for (dc, w) in cubic_taps(s) {
            pairs.push(Pair { a: (dc, dr), b: (-dc, dr), east: weight * w, north: 0.0 });
        }
    }

    /// Adds `weight · (h(`rows` north, dc columns) − h(`rows` south, dc columns))`, a fractional
    /// `dc` interpolated along both rows.
    fn north_pair(&self, pairs: &mut Vec<Pair>, dc: f64, rows: i64, weight: f64) {
        for (c, w) in cubic_taps(dc) {
            pairs.push(Pair { a: (c, -rows), b: (c, rows), east: 0.0, north: weight * w });
        }
    }
}

/// The whole-column offsets and weights that interpolate a height at fractional offset `s`
/// along a row: cubic Lagrange through the four nearest columns (exact for cubics, so its
/// error is of fourth order in the spacing). A whole `s` is the texel itself. The weights of
/// −s are the same, mirrored, which is what makes every pair symmetric.
pub fn cubic_taps(s: f64) -> Vec<(i64, f64)> {
    let base = s.floor();
    let t = s - base;
    let base = base as i64;
    if t < 1e-12 {
        return vec![(base, 1.0)];
    }
    let w = [
        -t * (t - 1.0) * (t - 2.0) / 6.0,
        (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0,
        -(t + 1.0) * t * (t - 2.0) / 2.0,
        (t + 1.0) * t * (t - 1.0) / 6.0,
    ];
    (0..4).map(|i| (base - 1 + i as i64, w[i])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_old_rule_never_gives_one_column() {
        // 2048×1024: no texel centre on the equator, so cos φ < 1 and k = 1 never suffices;
        // k = 2 holds up to 59.85°.
        let (w, h) = (2048, 1024);
        let g = Grid { width: w, height: h, radius: 1.0 };
        let mut last_two = 0.0f64;
        for row in 0..h / 2 {
            let k = g.wide_k(i64::from(row));
            assert!(k >= 2, "row {row}: k = {k}");
            if k == 2 {
                last_two = last_two.max(texel_lat_lon(w, h, 0, row).0.to_degrees());
            }
        }
        assert!((last_two - 59.85).abs() < 0.1, "k = 2 up to {last_two}°");
        // The matched stencil's baseline equals the north-south one wherever it can.
        for row in [300u32, 511, 700] {
            let r = i64::from(row);
            let s = g.matched(r);
            assert!((g.east_half_chord(r, s) / g.north_half_chord(1) - 1.0).abs() < 1e-12, "row {row}");
        }
    }

    #[test]
    fn cubic_taps_interpolate_cubics_exactly() {
        for s in [0.0, 0.25, 1.5, 2.75, 7.0] {
            let taps = cubic_taps(s);
            let sum: f64 = taps.iter().map(|t| t.1).sum();
            assert!((sum - 1.0).abs() < 1e-12);
            let f = |x: f64| 0.3 * x * x * x - x * x + 2.0 * x - 5.0;
            let got: f64 = taps.iter().map(|&(c, w)| w * f(c as f64)).sum();
            assert!((got - f(s)).abs() < 1e-9, "s = {s}: {got} != {}", f(s));
        }
    }

    #[test]
    fn the_row_path_equals_the_texel_path_bit_for_bit() {
        let (w, h) = (64u32, 32u32);
        let values: Vec<f32> = (0..w * h).map(|i| ((i * 7919) % 1013) as f32 * 0.37).collect();
        let heights = HeightMap::new(w, h, values).unwrap();
        for stencil in Stencil::ALL {
            for row in [0, 1, 2, 15, h - 2, h - 1] {
                let rs = stencil.row(w, h, row, 1000.0);
                let fast = rs.row_slopes(&heights, row);
                for col in 0..w {
                    let slow = rs.slopes(&heights, col, row);
                    assert_eq!(fast[col as usize], slow, "{} row {row} col {col}", stencil.name());
                }
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for s in Stencil::ALL {
            assert_eq!(s.name().parse::<Stencil>(), Ok(s));
        }
        assert!("sobel".parse::<Stencil>().is_err());
    }
}
