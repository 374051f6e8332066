//! Tangent frames: the (T, B, N) basis that turns a normal-map texel into a surface normal,
//! written in Rust exactly as `shaders-glsl/include/tangent_frames.glsl` writes it in GLSL,
//! so tests can check the compiled shader against this reference.
//!
//! A normal map stores n_tex in tangent space; the surface normal is
//! n = normalize(n_tex.x·T + n_tex.y·B + n_tex.z·N). N is the interpolated vertex normal. The
//! choice of T (and B) is what the variants differ in, and it matters: the map's x axis
//! means "east" (the direction of increasing u), so T must follow the texture's u direction,
//! or the relief is lit from the wrong side.
//!
//! | variant | T from | problem |
//! | --- | --- | --- |
//! | [`TangentFrame::Slide`] | cross(N, (1,1,1)) | NaN where N ∥ ±(1,1,1)/√3; T unrelated to u |
//! | [`TangentFrame::StableOnb`] | Duff et al. 2017 basis of N | finite everywhere; T still unrelated to u |
//! | [`TangentFrame::Analytic`] | ∂p/∂u of the sphere, east | exact, but only for this shape |
//! | [`TangentFrame::MikkTSpace`] | per-vertex attribute | needs a precomputed tangent per vertex |
//! | [`TangentFrame::Derivatives`] | screen-space dp/dx, duv/dx | per pixel, no attribute; faceted per triangle |

use glam::{Vec2, Vec3, Vec4};

/// The five ways the lesson builds a tangent frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum TangentFrame {
    /// The slide's `t = normalize(cross(n, vec3(1,1,1)))`, `b = cross(n, t)`.
    Slide,
    /// The same idea (a basis from N alone) without a singular direction in practice:
    /// Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017.
    #[cfg_attr(feature = "cli", value(name = "stable_onb"))]
    StableOnb,
    /// The sphere's own parameterisation: T = east = ∂p/∂u, B = north.
    Analytic,
    /// A per-vertex tangent computed with MikkTSpace, passed as a vertex attribute.
    #[cfg_attr(feature = "cli", value(name = "mikktspace"))]
    MikkTSpace,
    /// Per pixel from screen-space derivatives of position and UV (Christian Schüler,
    /// "Normal Mapping Without Precomputed Tangents", 2013), adapted to Vulkan.
    Derivatives,
}

impl TangentFrame {
    /// Every variant, in the order of the report.
    pub const ALL: [TangentFrame; 5] = [
        TangentFrame::Slide,
        TangentFrame::StableOnb,
        TangentFrame::Analytic,
        TangentFrame::MikkTSpace,
        TangentFrame::Derivatives,
    ];

    /// The name used on the command line, in shader variant names and in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            TangentFrame::Slide => "slide",
            TangentFrame::StableOnb => "stable_onb",
            TangentFrame::Analytic => "analytic",
            TangentFrame::MikkTSpace => "mikktspace",
            TangentFrame::Derivatives => "derivatives",
        }
    }

    /// The variant called `name` (also accepts `-` for `_`).
    pub fn from_name(name: &str) -> Option<Self> {
        let name = name.replace('-', "_");
        Self::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// Parsing a command-line value (`--frame mikktspace`); the error lists the valid names.
impl std::str::FromStr for TangentFrame {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        TangentFrame::from_name(s).ok_or_else(|| {
            let names: Vec<&str> = TangentFrame::ALL.iter().map(|f| f.name()).collect();
            format!("unknown tangent frame {s:?}; one of: {}", names.join(", "))
        })
    }
}

/// A tangent frame: T (east, the map's x), B (north, the map's y), N (up, the map's z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Tangent: where the map's +x points on the surface.
    pub t: Vec3,
    /// Bitangent: where the map's +y points.
    pub b: Vec3,
    /// Normal: where the map's +z points.
    pub n: Vec3,
}

impl Frame {
    /// n = normalize(x·T + y·B + z·N), the slide's "resulting normal".
    pub fn apply(&self, n_tex: Vec3) -> Vec3 {
        normalize(self.t * n_tex.x + self.b * n_tex.y + self.n * n_tex.z)
    }
}

/// GLSL's `normalize`: v / |v|, NaN for the zero vector (0 · ∞).
fn normalize(v: Vec3) -> Vec3 {
    v * (1.0 / v.dot(v).sqrt())
}

/// The slide's frame, from `calcNormalFromNormalMap`.
pub fn slide(local_normal: Vec3) -> Frame {
    let n = normalize(local_normal);
    let t = normalize(n.cross(Vec3::ONE));
    let b = n.cross(t);
    Frame { t, b, n }
}

/// The slide's whole `calcNormalFromNormalMap`, given the texel's RGB in [0, 1] (what
/// `texture(textureNormalMap, uv).rgb` returns).
pub fn calc_normal_from_normal_map(local_normal: Vec3, texel_rgb: Vec3) -> Vec3 {
    let frame = slide(local_normal);
    let normal = normalize(texel_rgb * 2.0 - 1.0);
    frame.apply(normal)
}

/// Duff et al. 2017: an orthonormal basis from a unit normal with no division by a quantity
/// that can vanish except at n.z = −1 exactly, which the sign choice avoids.
pub fn stable_onb(normal: Vec3) -> Frame {
    let n = normalize(normal);
    // Not GLSL's sign(): it returns 0 for 0, and the basis needs ±1.
    let sign = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    let t = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let bt = Vec3::new(b, sign + n.y * n.y * a, -n.y);
    Frame { t, b: bt, n }
}

/// The sphere's east/north frame at texture coordinate `uv`: east is
/// (cos λ, 0, −sin λ) with λ = 2π(u − 0.5), which exists even at the poles; it is made
/// orthogonal to the interpolated normal (Gram-Schmidt) and B = N × T points north.
pub fn analytic(normal: Vec3, uv: Vec2) -> Frame {
    let n = normalize(normal);
    let lon = std::f32::consts::TAU * (uv.x - 0.5);
    let east = Vec3::new(lon.cos(), 0.0, -lon.sin());
    let t = normalize(east - n * n.dot(east));
    Frame { t, b: n.cross(t), n }
}

/// A MikkTSpace tangent (xyz, and the bitangent's sign in w), made orthogonal to the
/// interpolated normal: T = normalize(t − N(N·t)), B = w · (N × T).
pub fn mikktspace(normal: Vec3, tangent: Vec4) -> Frame {
    let n = normalize(normal);
    let t = normalize(tangent.truncate() - n * n.dot(tangent.truncate()));
    Frame { t, b: n.cross(t) * tangent.w, n }
}

/// The derivative frame (Schüler 2013). From screen-space derivatives of the position and of
/// uv, T = dp2perp·duv1.x + dp1perp·duv2.x is the surface gradient of u and B (with .y) that
/// of v, both times det = N·(dp1 × dp2).
///
/// Two changes to the original: (1) Schüler assumes OpenGL's window y pointing up, where det
/// is positive on front faces; Vulkan's dFdy points down, det is negative, and dropping its
/// sign would turn the relief upside down, so T and B are multiplied by sign(det). (2) His
/// common scale `inversesqrt(max(|T|², |B|²))` keeps the uv stretch, right for maps baked in
/// uv space; this map stores slopes per metre in an orthonormal east/north frame, so T and B
/// are normalised separately. v grows southwards, so B is negated to point north. Where the
/// derivatives are degenerate (zero uv area) it falls back to [`stable_onb`].
pub fn derivatives(normal: Vec3, dpdx: Vec3, dpdy: Vec3, duvdx: Vec2, duvdy: Vec2) -> Frame {
    let n = normalize(normal);
    let dp2perp = dpdy.cross(n);
    let dp1perp = n.cross(dpdx);
    let t = dp2perp * duvdx.x + dp1perp * duvdy.x;
    let b = dp2perp * duvdx.y + dp1perp * duvdy.y;
    // Compared with 1e-30, not 0: tiny derivatives square to denormals.
    if t.dot(t) < 1e-30 || b.dot(b) < 1e-30 {
        return stable_onb(n);
    }
    let det_sign = if n.dot(dpdx.cross(dpdy)) < 0.0 { -1.0 } else { 1.0 };
    Frame { t: normalize(t) * det_sign, b: normalize(b) * -det_sign, n }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_orthonormal(f: &Frame) {
        for (a, b) in [(f.t, f.b), (f.b, f.n), (f.n, f.t)] {
            assert!(a.dot(b).abs() < 1e-5, "{f:?} not orthogonal");
        }
        for v in [f.t, f.b, f.n] {
            assert!((v.length() - 1.0).abs() < 1e-5, "{f:?} not unit");
        }
        assert!(f.t.cross(f.b).dot(f.n) > 0.99, "{f:?} is left-handed");
    }

    #[test]
    fn slide_frame_is_nan_on_the_diagonal_and_fine_elsewhere() {
        let d = Vec3::ONE / 3f32.sqrt();
        assert!(slide(d).t.is_nan() && slide(-d).t.is_nan());
        assert!(calc_normal_from_normal_map(d, Vec3::new(0.5, 0.5, 1.0)).is_nan());
        assert_orthonormal(&slide(Vec3::new(0.2, -0.5, 0.8)));
    }

    #[test]
    fn stable_onb_is_orthonormal_at_the_hard_cases() {
        for n in [Vec3::Z, -Vec3::Z, Vec3::new(0.0, 1e-7, -1.0), Vec3::ONE, -Vec3::ONE, Vec3::X, Vec3::Y] {
            assert_orthonormal(&stable_onb(n));
        }
    }

    #[test]
    fn analytic_frame_points_east_and_north_also_at_the_poles() {
        let f = analytic(Vec3::Z, Vec2::new(0.5, 0.5));
        assert!((f.t - Vec3::X).length() < 1e-6 && (f.b - Vec3::Y).length() < 1e-6);
        for (n, v) in [(Vec3::Y, 0.0), (-Vec3::Y, 1.0)] {
            for u in [0.0, 0.3, 0.75] {
                assert_orthonormal(&analytic(n, Vec2::new(u, v)));
            }
        }
    }

    #[test]
    fn derivative_frame_recovers_east_and_north_in_vulkan_screen_space() {
        // A plane facing the viewer: screen x → world +x (east, u up), screen y (down in
        // Vulkan) → world −y (south, v up). det < 0, as on every Vulkan front face.
        let f = derivatives(Vec3::Z, Vec3::X, -Vec3::Y, Vec2::new(0.01, 0.0), Vec2::new(0.0, 0.02));
        assert!((f.t - Vec3::X).length() < 1e-6, "{f:?}");
        assert!((f.b - Vec3::Y).length() < 1e-6, "{f:?}");
        // Degenerate derivatives fall back to a finite basis.
        assert_orthonormal(&derivatives(Vec3::Z, Vec3::ZERO, Vec3::ZERO, Vec2::ZERO, Vec2::ZERO));
    }

    #[test]
    fn names_round_trip() {
        for f in TangentFrame::ALL {
            assert_eq!(TangentFrame::from_name(f.name()), Some(f));
        }
        assert_eq!(TangentFrame::from_name("stable-onb"), Some(TangentFrame::StableOnb));
        assert_eq!(TangentFrame::from_name("nope"), None);
        assert_eq!("stable-onb".parse(), Ok(TangentFrame::StableOnb));
        assert!("nope".parse::<TangentFrame>().is_err_and(|e| e.contains("analytic")));
    }
}
