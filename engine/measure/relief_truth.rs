//! Height fields on the sphere whose slopes are known exactly, and the error a slope
//! [`Stencil`] makes on them: the truth `report_stencils` and the stencil tests measure with.
//!
//! The Earth's own height map has no known slopes, so the stencils are compared on analytic
//! fields sampled on the same 2048×1024 grid ([`GRID`]), either as `f32` heights or, like
//! `earth-topology.png`, as 8-bit grey levels (the field's range in 255 steps: quantisation
//! noise). Two kinds, each at several latitudes and feature sizes L (in north-south texels,
//! one texel being πR/1024 of arc):
//!
//! * a **bump**, a Gaussian of the straight-line distance from its centre, σ = L/4 (so its
//!   visible width, ±2σ, is L); its gradient points away from the centre;
//! * a **ripple**, sin(2π·y/L)·sin(m·λ): wavelength L to the north and, with m the whole
//!   number of waves that fits the parallel, the same physical wavelength to the east at the
//!   ripple's latitude (the "ripple of equal physical wavelength in both directions").
//!
//! Both are scaled so their steepest slope is [`STEEPEST_SLOPE`] (about 27°), like relief at
//! Task #6's exaggeration. The error at a texel is the angle between the normal made from the
//! stencil's slopes and the exact normal, and separately the error of the east-west tilt
//! atan(∂h/∂x) and the north-south tilt atan(∂h/∂y): an isotropic stencil has the two equal.

use glam::DVec3;

use crate::error::Result;
use crate::geometry::sphere;
use crate::shading::normal_map::{texel_lat_lon, HeightMap, EARTH_RADIUS_M};
use crate::shading::stencil::Stencil;

/// The grid the fields are sampled on: that of the Earth's height map.
pub const GRID: (u32, u32) = (2048, 1024);

/// The steepest slope of every field (dh/ds), about 27°.
pub const STEEPEST_SLOPE: f64 = 0.5;

/// Stencils reach at most two rows north and south; rows this far outside a field's band are
/// computed too, so every stencil inside the band sees the real field.
const MARGIN_ROWS: f64 = 3.0;

/// The shape of a test field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FieldKind {
    /// A Gaussian bump, σ = L/4.
    Bump,
    /// A ripple of wavelength L in both directions.
    Ripple,
}

impl FieldKind {
    /// The name in the report.
    pub fn name(self) -> &'static str {
        match self {
            FieldKind::Bump => "bump",
            FieldKind::Ripple => "ripple",
        }
    }
}

/// How the heights are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Precision {
    /// `f32` metres, as `HeightMap::from_fn` gives them.
    F32,
    /// 8-bit grey levels over the field's range, as a height-map PNG stores them.
    Gray8,
}

impl Precision {
    /// The name in the report.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::Gray8 => "8bit",
        }
    }
}

/// One analytic field: its kind, the latitude of its centre (degrees) and its feature size L
/// (north-south texels of [`GRID`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TestField {
    /// Bump or ripple.
    pub kind: FieldKind,
    /// Latitude of the centre, degrees (90 = a bump on the north pole).
    pub lat_deg: f64,
    /// Feature size L in texels: the ripple's wavelength, four σ of the bump.
    pub size: f64,
}

/// A bump's longitude: not on a texel centre or edge, nor on the date line.
const BUMP_LON: f64 = 0.37;

impl TestField {
    /// One north-south texel of [`GRID`], in metres.
    fn texel_m() -> f64 {
        std::f64::consts::PI * EARTH_RADIUS_M / f64::from(GRID.1)
    }

    fn lat0(&self) -> f64 {
        self.lat_deg.to_radians()
    }

    /// The bump's σ, in metres.
    fn sigma_m(&self) -> f64 {
        self.size / 4.0 * Self::texel_m()
    }

    /// The ripple's wavelength, in metres.
    fn wavelength_m(&self) -> f64 {
        self.size * Self::texel_m()
    }

    /// The ripple's number of waves around the parallel of its centre.
    fn waves(&self) -> f64 {
        (std::f64::consts::TAU * EARTH_RADIUS_M * self.lat0().cos() / self.wavelength_m()).round().max(1.0)
    }

    /// The amplitude that makes the steepest slope [`STEEPEST_SLOPE`]: a Gaussian is steepest
    /// at σ from its centre, A/(σ·√e); a sine of wavelength L at its zeros, 2πA/L.
    fn amplitude(&self) -> f64 {
        match self.kind {
            FieldKind::Bump => STEEPEST_SLOPE * self.sigma_m() * std::f64::consts::E.sqrt(),
            FieldKind::Ripple => STEEPEST_SLOPE * self.wavelength_m() / std::f64::consts::TAU,
        }
    }

    /// The range of heights, for the 8-bit encoding.
    fn range(&self) -> (f64, f64) {
        match self.kind {
            FieldKind::Bump => (0.0, self.amplitude()),
            FieldKind::Ripple => (-self.amplitude(), self.amplitude()),
        }
    }

    /// The height in metres at (`lat`, `lon`), radians.
    pub fn height(&self, lat: f64, lon: f64) -> f64 {
        let a = self.amplitude();
        match self.kind {
            FieldKind::Bump => {
                // |P − P0|² = 2R²(1 − p·p0) for points P = R·p on the sphere.
                let p0 = sphere::lat_lon_to_dir(self.lat0(), BUMP_LON);
                let p = sphere::lat_lon_to_dir(lat, lon);
                let r = EARTH_RADIUS_M;
                a * (-(r * r) * (1.0 - p.dot(p0)) / self.sigma_m().powi(2)).exp()
            }
            FieldKind::Ripple => {
                let y = EARTH_RADIUS_M * (lat - self.lat0());
                a * (std::f64::consts::TAU * y / self.wavelength_m()).sin() * (self.waves() * lon).sin()
            }
        }
    }

    /// The exact slopes (dh/ds to the east, dh/ds to the north) at (`lat`, `lon`).
    pub fn slope(&self, lat: f64, lon: f64) -> (f64, f64) {
        let r = EARTH_RADIUS_M;
        match self.kind {
            FieldKind::Bump => {
                // dh/ds along a unit tangent t is h·(R/σ²)·(t·p0): the derivative of p·p0 along
                // the surface is t·p0 / R.
                let p0 = sphere::lat_lon_to_dir(self.lat0(), BUMP_LON);
                let p = sphere::lat_lon_to_dir(lat, lon);
                let (east, north) = sphere::east_north(p);
                let g = self.height(lat, lon) * r / self.sigma_m().powi(2);
                (g * east.dot(p0), g * north.dot(p0))
            }
            FieldKind::Ripple => {
                let (a, k, m) = (self.amplitude(), std::f64::consts::TAU / self.wavelength_m(), self.waves());
                let y = r * (lat - self.lat0());
                let east = a * (k * y).sin() * m * (m * lon).cos() / (r * lat.cos());
                let north = a * k * (k * y).cos() * (m * lon).sin();
                (east, north)
            }
        }
    }

    /// Whether the error is measured at (`lat`, `lon`): within 3σ of a bump's centre, or within
    /// one wavelength north or south of a ripple's latitude.
    pub fn covers(&self, lat: f64, lon: f64) -> bool {
        match self.kind {
            FieldKind::Bump => {
                let p0 = sphere::lat_lon_to_dir(self.lat0(), BUMP_LON);
                let chord = EARTH_RADIUS_M * (2.0 * (1.0 - sphere::lat_lon_to_dir(lat, lon).dot(p0))).max(0.0).sqrt();
                chord <= 3.0 * self.sigma_m()
            }
            FieldKind::Ripple => (EARTH_RADIUS_M * (lat - self.lat0())).abs() <= self.wavelength_m(),
        }
    }

    /// Half the latitude band (radians) the field is measured in.
    fn half_band(&self) -> f64 {
        let m = match self.kind {
            FieldKind::Bump => 3.0 * self.sigma_m(),
            FieldKind::Ripple => self.wavelength_m(),
        };
        m / EARTH_RADIUS_M
    }

    /// Whether row `row` of a `height`-row grid is needed: in the band, or within
    /// [`MARGIN_ROWS`] of it (a band that reaches a pole reaches the other side too, which is
    /// the same rows).
    fn needs_row(&self, height: u32, row: u32) -> bool {
        let (lat, _) = texel_lat_lon(2, height, 0, row);
        let margin = MARGIN_ROWS * std::f64::consts::PI / f64::from(height);
        (lat - self.lat0()).abs() <= self.half_band() + margin
            || (self.lat0() + self.half_band() + margin > std::f64::consts::FRAC_PI_2
                && lat >= std::f64::consts::PI - self.lat0() - self.half_band() - margin)
            || (self.lat0() - self.half_band() - margin < -std::f64::consts::FRAC_PI_2
                && lat <= -std::f64::consts::PI - self.lat0() + self.half_band() + margin)
    }

    /// The field sampled at every texel centre of a `width`×`height` grid in `precision`. Only
    /// the rows a stencil inside the band can reach are computed; the others hold 0, which lies
    /// in the field's range and is never read by a measured texel.
    pub fn height_map(&self, width: u32, height: u32, precision: Precision) -> Result<HeightMap> {
        let (lo, hi) = self.range();
        let step = (hi - lo) / 255.0;
        let mut metres = vec![0.0f32; width as usize * height as usize];
        for row in (0..height).filter(|&r| self.needs_row(height, r)) {
            for col in 0..width {
                let (lat, lon) = texel_lat_lon(width, height, col, row);
                let h = self.height(lat, lon);
                let h = match precision {
                    Precision::F32 => h,
                    Precision::Gray8 => lo + ((h - lo) / step).round().clamp(0.0, 255.0) * step,
                };
                metres[(row * width + col) as usize] = h as f32;
            }
        }
        HeightMap::new(width, height, metres)
    }

    /// The error of `stencil` on this field sampled as `heights` (made by
    /// [`TestField::height_map`]).
    pub fn errors(&self, heights: &HeightMap, stencil: Stencil) -> SlopeErrors {
        let (w, h) = (heights.width, heights.height);
        let (mut angle, mut east, mut north) = (Vec::new(), Vec::new(), Vec::new());
        for row in (0..h).filter(|&r| self.needs_row(h, r)) {
            let row_stencil = stencil.row(w, h, row, EARTH_RADIUS_M);
            for col in 0..w {
                let (lat, lon) = texel_lat_lon(w, h, col, row);
                if !self.covers(lat, lon) {
                    continue;
                }
                let (ge, gn) = self.slope(lat, lon);
                let (se, sn) = row_stencil.slopes(heights, col, row);
                let want = DVec3::new(-ge, -gn, 1.0).normalize();
                let got = DVec3::new(-se, -sn, 1.0).normalize();
                angle.push(got.cross(want).length().atan2(got.dot(want)).to_degrees());
                east.push((se.atan() - ge.atan()).abs().to_degrees());
                north.push((sn.atan() - gn.atan()).abs().to_degrees());
            }
        }
        SlopeErrors { texels: angle.len(), angle: Spread::of(angle), east: Spread::of(east), north: Spread::of(north) }
    }
}

/// Mean, 95th percentile and maximum of a set of angles, in degrees.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

impl Spread {
    fn of(mut v: Vec<f64>) -> Self {
        if v.is_empty() {
            return Spread::default();
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        Spread {
            mean: v.iter().sum::<f64>() / n as f64,
            p95: v[((n - 1) as f64 * 0.95).round() as usize],
            max: v[n - 1],
        }
    }
}

/// A stencil's error on one field.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SlopeErrors {
    /// Texels measured.
    pub texels: usize,
    /// Angle between the estimated and the exact normal.
    pub angle: Spread,
    /// Error of the east-west tilt, |atan(estimated ∂h/∂x) − atan(exact ∂h/∂x)|.
    pub east: Spread,
    /// Error of the north-south tilt.
    pub north: Spread,
}

/// The fields of the comparison: bumps at the equator, 15°, 30°, 45°, 59° (just below the old
/// rule's switch at 59.85°), 75°, 85° and on the pole, ripples from the equator to 75° (a
/// ripple needs whole waves around its parallel), each at feature sizes 5, 10, 20 and 40
/// texels.
pub fn fields() -> Vec<TestField> {
    let mut out = Vec::new();
    for size in [5.0, 10.0, 20.0, 40.0] {
        for lat_deg in [0.0, 15.0, 30.0, 45.0, 59.0, 75.0, 85.0, 90.0] {
            out.push(TestField { kind: FieldKind::Bump, lat_deg, size });
        }
        for lat_deg in [0.0, 15.0, 30.0, 45.0, 59.0, 75.0] {
            out.push(TestField { kind: FieldKind::Ripple, lat_deg, size });
        }
    }
    out
}

/// The mean over fields (each field counts once, whatever its texel count) of the mean
/// angle, the mean east-west error and the mean north-south error.
pub fn mean_of_means(errors: &[SlopeErrors]) -> (f64, f64, f64) {
    let n = errors.len().max(1) as f64;
    let sum = |f: fn(&SlopeErrors) -> f64| errors.iter().map(f).sum::<f64>() / n;
    (sum(|e| e.angle.mean), sum(|e| e.east.mean), sum(|e| e.north.mean))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_slopes_match_finite_differences_of_the_heights() {
        // The analytic gradients against a tiny central difference of the analytic heights.
        let r = EARTH_RADIUS_M;
        for field in [
            TestField { kind: FieldKind::Bump, lat_deg: 30.0, size: 10.0 },
            TestField { kind: FieldKind::Ripple, lat_deg: 45.0, size: 10.0 },
        ] {
            let (lat, lon) = (field.lat0() + 0.002, if field.kind == FieldKind::Bump { BUMP_LON - 0.003 } else { 0.1 });
            let d = 1e-7;
            let north = (field.height(lat + d, lon) - field.height(lat - d, lon)) / (2.0 * r * d);
            let east = (field.height(lat, lon + d) - field.height(lat, lon - d)) / (2.0 * r * lat.cos() * d);
            let (ge, gn) = field.slope(lat, lon);
            assert!(
                (ge - east).abs() < 1e-5 && (gn - north).abs() < 1e-5,
                "{field:?}: ({ge}, {gn}) vs ({east}, {north})"
            );
            assert!(ge.abs() > 0.01 && gn.abs() > 0.01, "{field:?}: a point with both slopes");
        }
    }

    /// Issue 13's acceptance: on the ripples and the bumps below 60° latitude the default
    /// stencil's mean angular error is at least 30 % below the old rule's, and its east-west and
    /// north-south errors are within a factor of 1.3 of each other, for f32 and for 8-bit
    /// heights alike.
    #[test]
    fn the_default_stencil_is_isotropic_and_more_accurate_than_the_old_rule() {
        let (w, h) = GRID;
        let fields: Vec<TestField> = fields().into_iter().filter(|f| f.lat_deg < 60.0).collect();
        for precision in [Precision::F32, Precision::Gray8] {
            let (mut old, mut new) = (Vec::new(), Vec::new());
            for f in &fields {
                let heights = f.height_map(w, h, precision).unwrap();
                old.push(f.errors(&heights, Stencil::WideK));
                new.push(f.errors(&heights, Stencil::DEFAULT));
            }
            let (old_mean, old_east, old_north) = mean_of_means(&old);
            let (new_mean, new_east, new_north) = mean_of_means(&new);
            eprintln!(
                "{}: wide_k mean {old_mean:.4}° (east {old_east:.4}°, north {old_north:.4}°); {} mean {new_mean:.4}° (east {new_east:.4}°, north {new_north:.4}°)",
                precision.name(),
                Stencil::DEFAULT.name()
            );
            assert!(new_mean <= 0.7 * old_mean, "{}: {new_mean} is not 30 % below {old_mean}", precision.name());
            let ratio = new_east.max(new_north) / new_east.min(new_north);
            assert!(ratio <= 1.3, "{}: east {new_east} against north {new_north}", precision.name());
        }
    }

    /// Every stencil's normals are finite and within a bound of the truth on every field,
    /// the pole bumps included: the test that replaces exactness for Scharr's stencil, which
    /// averages rows of different spacing.
    #[test]
    fn every_stencil_stays_close_on_every_field_including_the_poles() {
        let (w, h) = GRID;
        for f in [
            TestField { kind: FieldKind::Bump, lat_deg: 90.0, size: 20.0 },
            TestField { kind: FieldKind::Bump, lat_deg: 85.0, size: 10.0 },
            TestField { kind: FieldKind::Ripple, lat_deg: 30.0, size: 10.0 },
        ] {
            let heights = f.height_map(w, h, Precision::F32).unwrap();
            for stencil in Stencil::ALL {
                let e = f.errors(&heights, stencil);
                eprintln!("{} {:?}: {e:?}", stencil.name(), f);
                assert!(e.texels > 100 && e.angle.max.is_finite());
                // Measured on these three fields: means up to 2.28° (Scharr on the ripple, whose
                // smoothing across the derivative costs most there), maxima up to 4.37°
                // (wide_k's east-west smoothing of the ripple's crests). A stencil that read the
                // wrong texels, or the wrong side over a pole, would miss by tens of degrees.
                assert!(e.angle.mean < 3.0 && e.angle.max < 6.0, "{} on {f:?}: {e:?}", stencil.name());
            }
        }
    }
}
