//! Triangulating a polygon by ear clipping, so that concave polygons come out right.
//!
//! The GPU draws triangles, but an OBJ face may have any number of corners. The easy way,
//! a *fan* from the first corner (`0,1,2`, `0,2,3`, ...), is only correct for convex
//! polygons: on a concave one (an L-shaped wall, a star, the outline of a house with a
//! chimney) some fan triangles lie outside the polygon and overlap others, so the surface
//! grows and light and texture land where there is no surface. tobj triangulates this way.
//!
//! *Ear clipping* is correct for every simple polygon. An *ear* is a corner whose triangle
//! with its two neighbours turns the same way as the polygon (a convex corner) and contains
//! no other corner. Every simple polygon with more than three corners has at least two ears
//! (Meisters' "two ears" theorem), so cutting off one ear at a time always finishes, with
//! exactly `n - 2` triangles whose areas add up to the polygon's area.
//!
//! A face in 3D is rarely exactly planar, so the corners are first projected onto the
//! polygon's best-fit plane. Its normal is the *Newell normal*, the sum of
//! `(p_i - p_0) × (p_{i+1} - p_0)` over the edges: for a planar polygon its length is twice the
//! area and its direction follows the corner order (counter-clockwise seen from the tip),
//! and it stays stable for concave and slightly bent polygons, where the cross product of
//! two edges at one corner may point the wrong way.

use glam::{DVec2, DVec3};

/// The largest *concave* polygon parvo triangulates. Ear clipping costs O(n²) per
/// polygon; convex polygons (checked in O(n)) take a fan and have no limit.
pub const MAX_CONCAVE_CORNERS: usize = 4096;

/// What [`triangulate`] did with a polygon.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Triangulation {
    /// Triangles as corner numbers into the input slice (`0..n`), each in the polygon's own
    /// winding, so front faces stay front faces.
    pub triangles: Vec<[u32; 3]>,
    /// The Newell normal (not normalised): twice the area times the unit normal.
    pub newell: DVec3,
    /// How the polygon was cut.
    pub method: Method,
}

/// How a polygon was triangulated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// A triangle, taken as it is.
    #[default]
    Triangle,
    /// Convex: a fan from the first corner, which is correct for convex polygons.
    ConvexFan,
    /// Concave: ear clipping.
    EarClipping,
    /// The polygon has no area (all corners on one line or one point): a fan of zero-area
    /// triangles, harmless to draw.
    Degenerate,
    /// Self-intersecting (no ear could be found at some step): the remaining corners were
    /// cut as well as possible. The triangle count is still `n - 2`, the area may differ.
    SelfIntersecting,
}

/// The Newell normal of a closed polygon: twice its area times its unit normal.
pub fn newell_normal(points: &[DVec3]) -> DVec3 {
    let Some(&origin) = points.first() else { return DVec3::ZERO };
    let mut n = DVec3::ZERO;
    for i in 1..points.len().saturating_sub(1) {
        // Relative to the first corner: the same sum, but without cancellation of large
        // coordinates far from the origin.
        n += (points[i] - origin).cross(points[i + 1] - origin);
    }
    n
}

/// Signed doubled area of the 2D triangle `a, b, c`: positive when it turns left.
fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// Cuts the polygon `points` (corners in order, at least three) into `n - 2` triangles.
///
/// Fewer than three corners give no triangles. The triangles always use corner numbers of
/// the input, so attributes (UVs, normals) follow without interpolation.
pub fn triangulate(points: &[DVec3]) -> Triangulation {
    let mut t = Triangulator::default();
    let (newell, method) = t.run(points);
    Triangulation { triangles: t.triangles, newell, method }
}

/// [`triangulate`] with its working memory kept between polygons, so a file of a million
/// quads allocates nothing per face. The triangles of the last polygon are in
/// `triangles`.
#[derive(Debug, Default)]
pub(crate) struct Triangulator {
    pub triangles: Vec<[u32; 3]>,
    p2: Vec<DVec2>,
    prev: Vec<usize>,
    next: Vec<usize>,
}

impl Triangulator {
    /// Triangulates `points` into `self.triangles`; returns the Newell normal and the method.
    pub fn run(&mut self, points: &[DVec3]) -> (DVec3, Method) {
        let n = points.len();
        let newell = newell_normal(points);
        self.triangles.clear();
        if n < 3 {
            return (newell, Method::Triangle);
        }
        if n == 3 {
            self.triangles.push([0, 1, 2]);
            return (newell, Method::Triangle);
        }
        let fan = |t: &mut Vec<[u32; 3]>| {
            t.clear();
            t.extend((1..n - 1).map(|i| [0, i as u32, i as u32 + 1]));
        };

        // Scale for the tolerances: the square of the polygon's size.
        let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let size2 = (hi - lo).length_squared();
        let len = newell.length();
        if !len.is_finite() || len <= 1e-12 * size2 {
            fan(&mut self.triangles);
            return (newell, Method::Degenerate);
        }

        if n == 4 && clearly_convex_quad(points, newell, len, 1e-12 * size2) {
            fan(&mut self.triangles);
            return (newell, Method::ConvexFan);
        }

        // Project onto the best-fit plane with a basis (u, v) where u × v is the unit normal,
        // so the polygon runs counter-clockwise in 2D.
        let normal = newell / len;
        let u = normal.any_orthonormal_vector();
        let v = normal.cross(u);
        self.p2.clear();
        self.p2.extend(points.iter().map(|p| *p - points[0]).map(|d| DVec2::new(d.dot(u), d.dot(v))));
        let eps = 1e-12 * size2;

        if is_convex(&self.p2, eps) {
            fan(&mut self.triangles);
            return (newell, Method::ConvexFan);
        }
        if n > MAX_CONCAVE_CORNERS {
            // Callers check this limit first and report it; a fan keeps this function total.
            fan(&mut self.triangles);
            return (newell, Method::SelfIntersecting);
        }
        let method = ear_clip(&self.p2, eps, &mut self.prev, &mut self.next, &mut self.triangles);
        (newell, method)
    }
}

/// Whether a quad is convex by a wide margin, tested in 3D: the turn at a corner in the
/// projected plane (the 2D cross product of its two edges, which `is_convex` compares with
/// `eps`) is exactly `n̂ · (e0 × e1)` for the unit normal n̂, by the Binet–Cauchy identity.
/// Computed here without the projection, it differs from the projected value by rounding,
/// some 1e-15 of |e0| |e1|; with a margin of 1e-9 of that, a quad accepted here is one the
/// projection would accept too, and the fan is the same. Most quads of a modelled mesh are
/// accepted, which saves the projection (divisions, a basis, eight dot products); the rest
/// take the full test.
fn clearly_convex_quad(p: &[DVec3], newell: DVec3, len: f64, eps: f64) -> bool {
    let e = [p[1] - p[0], p[2] - p[1], p[3] - p[2], p[0] - p[3]];
    (0..4).all(|i| {
        let (a, b) = (e[if i == 0 { 3 } else { i - 1 }], e[i]);
        let margin = 1e-9 * 0.5 * (a.length_squared() + b.length_squared());
        newell.dot(a.cross(b)) > (eps + margin) * len
    })
}

/// Convex and winding once: every turn is a left turn (or straight) and the turns add up
/// to one full circle (a pentagram turns left everywhere but winds twice).
fn is_convex(p: &[DVec2], eps: f64) -> bool {
    let n = p.len();
    // The edges into and out of corner i (no `%`: an integer division per use is slow).
    let turn = |i: usize| {
        let a = p[if i == 0 { n - 1 } else { i - 1 }];
        let c = p[if i + 1 == n { 0 } else { i + 1 }];
        (p[i] - a, c - p[i])
    };
    // Where every turn is clearly to the left (each between 0 and π), the turns add up to
    // 2π times the number of times the edge direction passes the +x direction, which is
    // when an edge pointing down (y < 0) is followed by one pointing up. So no `atan2` is
    // needed (one per corner, for nearly every face of a file): only polygons with a
    // nearly straight corner have their angles added up.
    let (mut all_left, mut passes) = (true, 0);
    for i in 0..n {
        let (e0, e1) = turn(i);
        let cross = e0.perp_dot(e1);
        if cross < -eps {
            return false;
        }
        all_left &= cross > eps;
        passes += usize::from(e0.y < 0.0 && e1.y >= 0.0);
    }
    if all_left {
        return passes == 1;
    }
    let mut total_angle = 0.0;
    for i in 0..n {
        let (e0, e1) = turn(i);
        total_angle += e0.perp_dot(e1).atan2(e0.dot(e1));
    }
    (total_angle - std::f64::consts::TAU).abs() < 1e-6
}

/// Ear clipping on a counter-clockwise 2D polygon; appends `n - 2` triangles to `out` and
/// says whether the polygon was simple (`EarClipping`) or crossed itself.
fn ear_clip(p: &[DVec2], eps: f64, prev: &mut Vec<usize>, next: &mut Vec<usize>, out: &mut Vec<[u32; 3]>) -> Method {
    let n = p.len();
    let mut method = Method::EarClipping;
    // A doubly linked ring of the corners not yet cut off.
    prev.clear();
    prev.extend((0..n).map(|i| (i + n - 1) % n));
    next.clear();
    next.extend((0..n).map(|i| (i + 1) % n));
    let mut remaining = n;
    let mut start = 0;
    while remaining > 3 {
        let mut ear = None;
        let mut collinear = None;
        let mut best_convex: Option<(usize, f64)> = None;
        let mut i = start;
        for _ in 0..remaining {
            let (a, c) = (prev[i], next[i]);
            let turn = orient(p[a], p[i], p[c]);
            if turn > eps {
                if best_convex.is_none_or(|(_, t)| turn > t) {
                    best_convex = Some((i, turn));
                }
                if !any_corner_inside(p, next, c, a, [a, i, c], eps) {
                    ear = Some(i);
                    break;
                }
            } else if turn.abs() <= eps && collinear.is_none() {
                collinear = Some(i);
            }
            i = next[i];
        }
        // A proper ear if there is one; else a straight corner (a zero-area triangle, which
        // keeps the count at n - 2 and the area unchanged); else the polygon crosses itself
        // and we cut its most convex corner.
        let chosen = match (ear, collinear, best_convex) {
            (Some(e), _, _) => e,
            (None, Some(c), _) => c,
            (None, None, Some((b, _))) => {
                method = Method::SelfIntersecting;
                b
            }
            (None, None, None) => {
                method = Method::SelfIntersecting;
                i
            }
        };
        let (a, c) = (prev[chosen], next[chosen]);
        out.push([a as u32, chosen as u32, c as u32]);
        next[a] = c;
        prev[c] = a;
        remaining -= 1;
        start = c;
    }
    let a = start;
    out.push([prev[a] as u32, a as u32, next[a] as u32]);
    method
}

/// Whether a remaining corner other than the ear's own lies inside or on the triangle
/// `tri`. Only corners from `from` round to `to` (the ones between the ear's neighbours)
/// are tested. A corner at the very same place as one of the triangle's (polygons with a
/// "bridge" to a hole repeat positions) does not count.
fn any_corner_inside(p: &[DVec2], next: &[usize], from: usize, to: usize, tri: [usize; 3], eps: f64) -> bool {
    let [a, b, c] = tri.map(|i| p[i]);
    let mut j = next[from];
    while j != to {
        let q = p[j];
        if q != a
            && q != b
            && q != c
            // Convex corners cannot block an ear; only straight or reflex ones are tested.
            && orient(a, b, q) >= -eps
            && orient(b, c, q) >= -eps
            && orient(c, a, q) >= -eps
        {
            return true;
        }
        j = next[j];
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(points: &[DVec3], t: &Triangulation) -> DVec3 {
        t.triangles
            .iter()
            .map(|&[a, b, c]| {
                let (a, b, c) = (points[a as usize], points[b as usize], points[c as usize]);
                (b - a).cross(c - a) * 0.5
            })
            .sum()
    }

    fn xy(pts: &[(f64, f64)]) -> Vec<DVec3> {
        pts.iter().map(|&(x, y)| DVec3::new(x, y, 0.0)).collect()
    }

    #[test]
    fn concave_l_shape_keeps_area_and_orientation() {
        // An L of area 3 (three unit squares), counter-clockwise.
        let pts = xy(&[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)]);
        let t = triangulate(&pts);
        assert_eq!(t.method, Method::EarClipping);
        assert_eq!(t.triangles.len(), 4);
        // Every triangle faces +z (same winding as the polygon) and the areas add up.
        for &[a, b, c] in &t.triangles {
            let n = (pts[b as usize] - pts[a as usize]).cross(pts[c as usize] - pts[a as usize]);
            assert!(n.z >= 0.0, "triangle {a} {b} {c} is flipped");
        }
        assert!((area(&pts, &t) - DVec3::new(0.0, 0.0, 3.0)).length() < 1e-12);
    }

    #[test]
    fn a_fan_would_flip_a_triangle_where_ear_clipping_does_not() {
        // The L started at (2, 0): that corner cannot see (1, 2), so the fan's second
        // triangle lies outside the polygon, flipped; the fan's unsigned area is 4, not 3.
        let pts = xy(&[(2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0), (0.0, 0.0)]);
        let fan_unsigned: f64 = (1..5).map(|i| ((pts[i] - pts[0]).cross(pts[i + 1] - pts[0]).z * 0.5).abs()).sum();
        assert!((fan_unsigned - 4.0).abs() < 1e-12);
        let t = triangulate(&pts);
        let unsigned: f64 = t
            .triangles
            .iter()
            .map(|&[a, b, c]| {
                let n = (pts[b as usize] - pts[a as usize]).cross(pts[c as usize] - pts[a as usize]);
                assert!(n.z > 0.0, "triangle {a} {b} {c} is flipped or empty");
                n.z * 0.5
            })
            .sum();
        assert!((unsigned - 3.0).abs() < 1e-12);
    }

    #[test]
    fn convex_polygons_take_a_fan_and_degenerate_ones_do_not_fail() {
        let hex: Vec<DVec3> = (0..6)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 6.0;
                DVec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        let t = triangulate(&hex);
        assert_eq!(t.method, Method::ConvexFan);
        assert_eq!(t.triangles.len(), 4);
        let line = xy(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)]);
        let t = triangulate(&line);
        assert_eq!(t.method, Method::Degenerate);
        assert_eq!(t.triangles.len(), 2);
    }

    /// The convexity test without angles must decide as the one that adds up `atan2` turns
    /// (the test before issue 12), on random polygons of every kind: convex, star-shaped,
    /// winding twice, with straight corners, with repeated corners, tiny and huge.
    #[test]
    fn convexity_without_angles_decides_as_with_angles() {
        fn by_angles(p: &[DVec2], eps: f64) -> bool {
            let n = p.len();
            let mut total = 0.0;
            for i in 0..n {
                let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
                let (e0, e1) = (b - a, c - b);
                let cross = e0.perp_dot(e1);
                if cross < -eps {
                    return false;
                }
                total += cross.atan2(e0.dot(e1));
            }
            (total - std::f64::consts::TAU).abs() < 1e-6
        }
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut unit = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut convex, mut not) = (0, 0);
        for k in 0..20_000 {
            let n = 4 + k % 9;
            let scale = [1e-6, 1.0, 1e6][k % 3];
            let winding = if k % 7 == 0 { 2.0 } else { 1.0 };
            let mut angles: Vec<f64> = (0..n).map(|_| unit() * std::f64::consts::TAU * winding).collect();
            if k % 5 != 0 {
                angles.sort_by(f64::total_cmp);
            }
            let mut p: Vec<DVec2> = angles
                .iter()
                .map(|a| {
                    let r = if k % 4 == 1 { 0.5 + unit() } else { 1.0 };
                    DVec2::new(a.cos(), a.sin()) * r * scale
                })
                .collect();
            if k % 11 == 0 {
                // A straight corner: the midpoint of the next edge.
                let m = (p[1] + p[2]) * 0.5;
                p.insert(2, m);
            }
            if k % 13 == 0 {
                p.insert(1, p[0]);
            }
            let eps = 1e-12 * scale * scale;
            let expected = by_angles(&p, eps);
            assert_eq!(is_convex(&p, eps), expected, "{p:?}");
            if expected {
                convex += 1;
            } else {
                not += 1;
            }
        }
        assert!(convex > 2000 && not > 2000, "{convex} convex, {not} not");
    }

    /// The 3D shortcut for quads must only ever accept quads the projected test accepts:
    /// random quads in random planes, convex, concave, crossed, nearly flat corners,
    /// nearly degenerate, tiny and huge.
    #[test]
    fn the_quad_shortcut_accepts_only_what_the_projection_accepts() {
        let mut state = 0x1234_5678_9abc_def1u64;
        let mut unit = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let (mut accepted, mut convex) = (0, 0);
        for k in 0..50_000 {
            let scale = [1e-5, 1.0, 1e5][k % 3];
            let mut q: Vec<DVec2> = (0..4).map(|_| DVec2::new(unit(), unit())).collect();
            if k % 4 == 0 {
                // A square, with its corners jittered by a little or a lot.
                let j = [1e-13, 1e-7, 1e-2][k % 3];
                q = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
                    .map(|(x, y)| DVec2::new(x + j * unit(), y + j * unit()))
                    .to_vec();
            }
            let (a, b) = (DVec3::new(unit(), unit(), unit()).normalize(), DVec3::new(unit(), unit(), unit()));
            let c = a.cross(b).normalize_or(DVec3::Z);
            let d = c.cross(a);
            let offset = DVec3::new(unit(), unit(), unit()) * 10.0;
            let bend = if k % 5 == 0 { 1e-3 } else { 0.0 };
            let points: Vec<DVec3> =
                q.iter().map(|p| (a * p.x + d * p.y + c * bend * unit() + offset) * scale).collect();
            let newell = newell_normal(&points);
            let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
            let size2 = (hi - lo).length_squared();
            let len = newell.length();
            if !len.is_finite() || len <= 1e-12 * size2 {
                continue;
            }
            let normal = newell / len;
            let (u, v) = (normal.any_orthonormal_vector(), normal.cross(normal.any_orthonormal_vector()));
            let p2: Vec<DVec2> =
                points.iter().map(|p| *p - points[0]).map(|e| DVec2::new(e.dot(u), e.dot(v))).collect();
            let projected = is_convex(&p2, 1e-12 * size2);
            let shortcut = clearly_convex_quad(&points, newell, len, 1e-12 * size2);
            assert!(!shortcut || projected, "{points:?}");
            accepted += usize::from(shortcut);
            convex += usize::from(projected);
        }
        assert!(accepted > 5000 && accepted > convex * 9 / 10, "{accepted} accepted of {convex} convex");
    }

    #[test]
    fn pentagram_is_not_taken_for_convex() {
        let star: Vec<DVec3> = (0..5)
            .map(|i| {
                let a = (i * 2) as f64 * std::f64::consts::TAU / 5.0;
                DVec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        let t = triangulate(&star);
        assert_ne!(t.method, Method::ConvexFan);
        assert_eq!(t.triangles.len(), 3);
    }
}
