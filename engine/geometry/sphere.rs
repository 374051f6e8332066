//! A UV sphere: the Earth's mesh, tessellated just finely enough for the image it is drawn in.
//!
//! **Parameterisation.** Texture coordinate u runs from 0 at longitude −180° to 1 at +180°,
//! v from 0 at the north pole (+y) to 1 at the south pole, like the equirectangular Earth
//! images. The point at latitude φ, longitude λ is
//! (cos φ·sin λ, sin φ, cos φ·cos λ): longitude 0 faces +z, east is +x there, north is +y.
//! On a unit sphere the outward normal *is* the position.
//!
//! **Seam and poles.** The column at u = 0 is duplicated at u = 1 (same position, different
//! u), so no triangle interpolates u from 0.99 back to 0.01 across the date line. Each pole is
//! one vertex per segment, at the segment's middle u, so the pole triangles are textured with
//! the right longitude.
//!
//! **How fine.** A flat triangle cuts inside the sphere, so the mesh's silhouette lies inside
//! the true circle. [`segments_for_view`] picks the smallest segment count whose silhouette is
//! within half a pixel of the true one (a pixel is the smallest thing the image can show, and
//! half a pixel is where a coverage decision can flip), for the sphere's size on screen: more
//! triangles would cost time and change nothing visible.
//!
//! **Vertex layout.** A [`VertexLayout`] holds only the attributes the shader reads: position
//! and normal always (in that order), texture coordinates only to sample textures, and a
//! MikkTSpace tangent ([`SphereMesh::generate_mikktspace_tangents`]) only for the variant that
//! uses it. A sphere takes any of the layouts made of those four attributes in that order.

use glam::{DVec2, DVec3, Vec2, Vec3, Vec4};

use crate::error::{Error, Result};
use crate::geometry::vertex::Attribute;
pub use crate::geometry::vertex::VertexLayout;

/// The point of the unit sphere at latitude `lat` and longitude `lon` (radians).
pub fn lat_lon_to_dir(lat: f64, lon: f64) -> DVec3 {
    DVec3::new(lat.cos() * lon.sin(), lat.sin(), lat.cos() * lon.cos())
}

/// Latitude and longitude (radians) of a direction; longitude in (−π, π].
pub fn dir_to_lat_lon(d: DVec3) -> (f64, f64) {
    let d = d.normalize();
    (d.y.clamp(-1.0, 1.0).asin(), d.x.atan2(d.z))
}

/// Texture coordinates of a direction, in the mesh's parameterisation.
pub fn dir_to_uv(d: DVec3) -> (f64, f64) {
    let (lat, lon) = dir_to_lat_lon(d);
    (lon / std::f64::consts::TAU + 0.5, 0.5 - lat / std::f64::consts::PI)
}

/// The exact east and north unit vectors at direction `d` (east = increasing u). At the
/// poles east is undefined; there the limit along the meridian λ = 0 is returned.
pub fn east_north(d: DVec3) -> (DVec3, DVec3) {
    let (_, lon) = dir_to_lat_lon(d);
    let east = DVec3::new(lon.cos(), 0.0, -lon.sin());
    let n = d.normalize();
    (east, n.cross(east))
}

/// Where the ray `origin + t·dir` (t > 0) first hits the unit sphere at the origin.
pub fn ray_unit_sphere(origin: DVec3, dir: DVec3) -> Option<DVec3> {
    let dir = dir.normalize();
    let b = origin.dot(dir);
    let c = origin.length_squared() - 1.0;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t > 0.0).then(|| origin + dir * t)
}

/// A UV sphere of radius 1 with interleaved vertices in a [`VertexLayout`] and u32 indices.
#[derive(Clone, Debug)]
pub struct SphereMesh {
    /// Segments around the equator (columns of quads).
    pub segments: u32,
    /// Rings from pole to pole (rows of quads); always `segments / 2`, so quads are square
    /// at the equator.
    pub rings: u32,
    /// The vertex layout of `vertices`.
    pub layout: VertexLayout,
    /// Interleaved vertex data, `layout.floats()` floats per vertex.
    pub vertices: Vec<f32>,
    /// Three indices per counter-clockwise (seen from outside) triangle.
    pub indices: Vec<u32>,
}

impl SphereMesh {
    /// Builds the sphere with `segments` (even, 4 or more) around the equator. A layout with a
    /// tangent gets MikkTSpace tangents.
    pub fn new(segments: u32, layout: VertexLayout) -> Result<Self> {
        if segments < 4 || !segments.is_multiple_of(2) || segments > 8192 {
            return Err(Error::invalid("sphere segments", format!("{segments}: must be even, 4 to 8192")));
        }
        let (uv, tangent) = (layout.has(Attribute::Uv), layout.has(Attribute::Tangent));
        let known =
            [VertexLayout::POSITION_NORMAL, VertexLayout::POSITION_NORMAL_UV, VertexLayout::POSITION_NORMAL_UV_TANGENT];
        if !known.contains(&layout) {
            return Err(Error::invalid(
                "sphere vertex layout",
                format!("{:?}: a sphere has position, normal, then optionally uv, then optionally a tangent (which needs uv)", layout.attributes()),
            ));
        }
        let rings = segments / 2;
        let columns = segments + 1; // the seam column is duplicated
        let mut positions = Vec::with_capacity(((rings + 1) * columns) as usize);
        let mut uvs = Vec::with_capacity(positions.capacity());
        for r in 0..=rings {
            let v = f64::from(r) / f64::from(rings);
            for s in 0..=segments {
                // Pole vertices take their segment's middle u (the last column's is unused).
                let pole = r == 0 || r == rings;
                let u = (f64::from(s) + if pole { 0.5 } else { 0.0 }) / f64::from(segments);
                let (lat, lon) = crate::shading::normal_map::uv_to_lat_lon(u, v);
                positions.push(lat_lon_to_dir(lat, lon).as_vec3());
                uvs.push(Vec2::new(u as f32, v as f32));
            }
        }
        let mut indices = Vec::new();
        for r in 0..rings {
            for s in 0..segments {
                for t in quad_triangles(segments, r, s) {
                    indices.extend(t);
                }
            }
        }
        let mut mesh = SphereMesh { segments, rings, layout, vertices: Vec::new(), indices };
        let tangents = if tangent { mesh.generate_mikktspace_tangents(&positions, &uvs)? } else { Vec::new() };
        mesh.vertices.reserve(positions.len() * layout.floats() as usize);
        for (i, p) in positions.iter().enumerate() {
            mesh.vertices.extend(p.to_array()); // position
            mesh.vertices.extend(p.to_array()); // normal = position on a unit sphere
            if uv {
                mesh.vertices.extend(uvs[i].to_array());
            }
            if tangent {
                mesh.vertices.extend(tangents[i].to_array());
            }
        }
        Ok(mesh)
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> u32 {
        self.indices.len() as u32 / 3
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.vertices.len() / self.layout.floats() as usize
    }

    /// Per-vertex tangents from MikkTSpace (the `bevy_mikktspace` crate, a byte-exact port of
    /// Morten Mikkelsen's reference code that Blender, Substance and glTF use).
    ///
    /// MikkTSpace assumes OpenGL's texture convention, v growing *up* the image. parvo's v
    /// grows down (row 0 of a PNG is the top, the north), so it is given (u, 1 − v): then its
    /// bitangent points up the image, to the north, which is the normal map's +y.
    pub fn generate_mikktspace_tangents(&self, positions: &[Vec3], uvs: &[Vec2]) -> Result<Vec<Vec4>> {
        struct Geometry<'a> {
            positions: &'a [Vec3],
            uvs: &'a [Vec2],
            indices: &'a [u32],
            tangents: Vec<Option<Vec4>>,
            conflict: bool,
        }
        impl bevy_mikktspace::Geometry for Geometry<'_> {
            fn num_faces(&self) -> usize {
                self.indices.len() / 3
            }
            fn num_vertices_of_face(&self, _face: usize) -> usize {
                3
            }
            fn position(&self, face: usize, vert: usize) -> [f32; 3] {
                self.positions[self.indices[face * 3 + vert] as usize].to_array()
            }
            fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
                self.position(face, vert) // unit sphere: normal = position
            }
            fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
                let uv = self.uvs[self.indices[face * 3 + vert] as usize];
                [uv.x, 1.0 - uv.y]
            }
            fn set_tangent(&mut self, tangent: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
                let i = self.indices[face * 3 + vert] as usize;
                let t = tangent.map(|t| Vec4::from_array(t.tangent_encoded()));
                // An indexed mesh has one tangent per vertex; MikkTSpace could in principle
                // give a shared vertex different tangents on different faces (then the mesh
                // would need splitting). Detect that instead of silently keeping one.
                if let (Some(old), Some(new)) = (self.tangents[i], t) {
                    if (old - new).abs().max_element() > 1e-5 {
                        self.conflict = true;
                    }
                }
                self.tangents[i] = t.or(self.tangents[i]);
            }
        }
        let mut g =
            Geometry { positions, uvs, indices: &self.indices, tangents: vec![None; positions.len()], conflict: false };
        bevy_mikktspace::generate_tangents(&mut g)
            .map_err(|e| Error::invalid("MikkTSpace tangents", format!("{e:?}")))?;
        if g.conflict {
            return Err(Error::invalid("MikkTSpace tangents", "a shared vertex got different tangents"));
        }
        // Vertices no triangle uses (the last column of each pole row) get none; any unit
        // vector does for them.
        Ok(g.tangents.into_iter().map(|t| t.unwrap_or(Vec4::new(1.0, 0.0, 0.0, 1.0))).collect())
    }
}

/// The triangles (vertex indices, counter-clockwise seen from outside) of quad (`ring`,
/// `segment`) of a sphere with `segments` segments: two, or one next to a pole.
pub fn quad_triangles(segments: u32, ring: u32, segment: u32) -> Vec<[u32; 3]> {
    let (rings, columns) = (segments / 2, segments + 1);
    let at = |r: u32, s: u32| r * columns + s;
    let (r, s) = (ring, segment);
    // a (top-left), b (bottom-left), c (bottom-right), d (top-right): v grows to the south,
    // u to the east, so a→b→c is counter-clockwise seen from outside.
    let (a, b, c, d) = (at(r, s), at(r + 1, s), at(r + 1, s + 1), at(r, s + 1));
    if r == 0 {
        vec![[a, b, c]] // a is the north pole vertex of segment s
    } else if r == rings - 1 {
        vec![[a, b, d]] // b is the south pole vertex of segment s
    } else {
        vec![[a, b, c], [a, c, d]]
    }
}

impl SphereMesh {
    /// Where the ray `origin + t·dir` first meets the *mesh* (not the sphere), with the
    /// texture coordinates interpolated there, as the rasteriser's perspective-correct
    /// interpolation gives them: barycentric weights of the 3D hit point. The mesh must have
    /// texture coordinates. Only the quads around the sphere hit are tested, which is where
    /// the mesh hit must be (the mesh lies within [`max_depth`] of the sphere).
    pub fn ray_hit(&self, origin: DVec3, dir: DVec3) -> Option<(DVec3, DVec2)> {
        let f = self.layout.floats() as usize;
        let vertex = |i: u32| {
            let v = &self.vertices[i as usize * f..];
            (
                DVec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2])),
                DVec2::new(f64::from(v[6]), f64::from(v[7])),
            )
        };
        // The mesh lies inside the sphere: a ray that misses the sphere misses the mesh.
        let on_sphere = ray_unit_sphere(origin, dir)?;
        let (u, v) = dir_to_uv(on_sphere);
        let s0 = (u * f64::from(self.segments)).floor() as i64;
        let r0 = (v * f64::from(self.rings)).floor() as i64;
        let dir = dir.normalize();
        let mut best: Option<(f64, DVec3, DVec2)> = None;
        for r in (r0 - 2).max(0)..=(r0 + 2).min(i64::from(self.rings) - 1) {
            for ds in -2..=2 {
                let s = (s0 + ds).rem_euclid(i64::from(self.segments)) as u32;
                for t in quad_triangles(self.segments, r as u32, s) {
                    let [(p0, uv0), (p1, uv1), (p2, uv2)] = t.map(vertex);
                    // Möller-Trumbore.
                    let (e1, e2) = (p1 - p0, p2 - p0);
                    let pv = dir.cross(e2);
                    let det = e1.dot(pv);
                    if det.abs() < 1e-14 {
                        continue;
                    }
                    let tv = origin - p0;
                    let b1 = tv.dot(pv) / det;
                    let qv = tv.cross(e1);
                    let b2 = dir.dot(qv) / det;
                    let dist = e2.dot(qv) / det;
                    let inside = (-1e-9..=1.0 + 1e-9).contains(&b1) && b2 >= -1e-9 && b1 + b2 <= 1.0 + 1e-9;
                    if inside && dist > 0.0 && best.is_none_or(|(d, _, _)| dist < d) {
                        let uv = uv0 * (1.0 - b1 - b2) + uv1 * b1 + uv2 * b2;
                        best = Some((dist, origin + dir * dist, uv));
                    }
                }
            }
        }
        best.map(|(_, p, uv)| (p, uv))
    }
}

/// How far (in radii) the mesh with `segments` can lie inside the unit sphere.
///
/// Each triangle's vertices lie on the sphere, so its plane is √(1 − ρ²) from the centre,
/// with ρ the triangle's circumradius; no point of the triangle is deeper than 1 − √(1 − ρ²).
/// The mesh is the same in every segment, so one column of triangles decides.
pub fn max_depth(segments: u32) -> f64 {
    let rings = (segments / 2).max(2);
    let p = |r: u32, s: f64| {
        let (lat, lon) =
            crate::shading::normal_map::uv_to_lat_lon(s / f64::from(segments), f64::from(r) / f64::from(rings));
        lat_lon_to_dir(lat, lon)
    };
    let mut worst = 0.0f64;
    for r in 0..rings {
        let (a, b, c, d) = (p(r, 0.0), p(r + 1, 0.0), p(r + 1, 1.0), p(r, 1.0));
        let triangles: &[[DVec3; 3]] = if r == 0 {
            &[[p(0, 0.5), b, c]]
        } else if r == rings - 1 {
            &[[a, p(rings, 0.5), d]]
        } else {
            &[[a, b, c], [a, c, d]]
        };
        for t in triangles {
            let (x, y, z) = ((t[1] - t[0]).length(), (t[2] - t[1]).length(), (t[0] - t[2]).length());
            let area = (t[1] - t[0]).cross(t[2] - t[0]).length() / 2.0;
            let rho = x * y * z / (4.0 * area);
            worst = worst.max(1.0 - (1.0 - rho * rho).max(0.0).sqrt());
        }
    }
    worst
}

/// Radius in pixels of a sphere of radius `radius` seen from `distance` (centre to eye) with
/// a vertical field of view `fov_y` (radians) on an image `height_px` tall, when the sphere is
/// centred in the view: the silhouette's half-angle is asin(radius / distance).
pub fn projected_radius_px(radius: f64, distance: f64, fov_y: f64, height_px: f64) -> f64 {
    let half_angle = (radius / distance).clamp(-1.0, 1.0).asin();
    height_px / 2.0 * half_angle.tan() / (fov_y / 2.0).tan()
}

/// Largest distance in pixels between the mesh's silhouette and the true sphere's, for a unit
/// sphere centred in the view. The mesh lies between the unit sphere and the sphere of radius
/// 1 − [`max_depth`] (a convex mesh contains the ball its face planes touch), so its
/// silhouette lies between their two circles.
pub fn silhouette_error_px(segments: u32, distance: f64, fov_y: f64, height_px: f64) -> f64 {
    projected_radius_px(1.0, distance, fov_y, height_px)
        - projected_radius_px(1.0 - max_depth(segments), distance, fov_y, height_px)
}

/// The smallest even segment count whose silhouette error is below `max_error_px` (parvo uses
/// half a pixel) for a unit sphere seen from `distance` with `fov_y` on `height_px` rows.
pub fn segments_for_view(distance: f64, fov_y: f64, height_px: f64, max_error_px: f64) -> Result<u32> {
    if distance.is_nan() || distance <= 1.0 {
        return Err(Error::invalid("camera distance", format!("{distance}: the eye must be outside the sphere (> 1)")));
    }
    (2..=4096)
        .map(|half| half * 2)
        .find(|&n| silhouette_error_px(n, distance, fov_y, height_px) < max_error_px)
        .ok_or_else(|| Error::invalid("sphere tessellation", "no segment count up to 8192 is fine enough"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertices_lie_on_the_sphere_with_outward_ccw_triangles() {
        let mesh = SphereMesh::new(16, VertexLayout::POSITION_NORMAL_UV).unwrap();
        assert_eq!(mesh.triangle_count(), 16 * (2 * 8 - 2));
        let f = mesh.layout.floats() as usize;
        let pos = |i: u32| Vec3::from_slice(&mesh.vertices[i as usize * f..]);
        for t in mesh.indices.chunks(3) {
            let (a, b, c) = (pos(t[0]), pos(t[1]), pos(t[2]));
            let n = (b - a).cross(c - a);
            assert!(n.length() > 1e-6, "degenerate triangle {t:?}");
            assert!(n.dot(a + b + c) > 0.0, "triangle {t:?} faces inwards");
        }
        for v in mesh.vertices.chunks(f) {
            assert!((Vec3::from_slice(v).length() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn uv_matches_the_equirectangular_images() {
        // u = 0.5 is longitude 0 (+z); v = 0 the north pole (+y); u = 0.75 is 90° east (+x).
        let d = |u: f64, v: f64| {
            let (lat, lon) = crate::shading::normal_map::uv_to_lat_lon(u, v);
            lat_lon_to_dir(lat, lon)
        };
        assert!((d(0.5, 0.5) - DVec3::Z).length() < 1e-12);
        assert!((d(0.75, 0.5) - DVec3::X).length() < 1e-12);
        assert!((d(0.3, 0.0) - DVec3::Y).length() < 1e-12);
        let (u, v) = dir_to_uv(DVec3::new(1.0, 1.0, 0.0));
        assert!((u - 0.75).abs() < 1e-12 && (v - 0.25).abs() < 1e-12);
        let (e, n) = east_north(DVec3::new(0.0, 0.0, 1.0));
        assert!((e - DVec3::X).length() < 1e-12 && (n - DVec3::Y).length() < 1e-12);
    }

    #[test]
    fn tessellation_keeps_the_silhouette_within_half_a_pixel() {
        for height in [64.0, 256.0, 800.0, 2048.0] {
            let (d, fov) = (3.0, 40f64.to_radians());
            let n = segments_for_view(d, fov, height, 0.5).unwrap();
            assert!(silhouette_error_px(n, d, fov, height) < 0.5);
            assert!(n == 4 || silhouette_error_px(n - 2, d, fov, height) >= 0.5, "{n} is not the smallest");
        }
        // The bound is honest: sample the mesh's surface and find nothing deeper.
        let mesh = SphereMesh::new(12, VertexLayout::POSITION_NORMAL).unwrap();
        let f = mesh.layout.floats() as usize;
        let pos = |i: u32| Vec3::from_slice(&mesh.vertices[i as usize * f..]).as_dvec3();
        let mut deepest = 0.0f64;
        for t in mesh.indices.chunks(3) {
            for i in 0..=20 {
                for j in 0..=20 - i {
                    let (a, b) = (f64::from(i) / 20.0, f64::from(j) / 20.0);
                    let p = pos(t[0]) * (1.0 - a - b) + pos(t[1]) * a + pos(t[2]) * b;
                    deepest = deepest.max(1.0 - p.length());
                }
            }
        }
        assert!(deepest <= max_depth(12) + 1e-7 && deepest > 0.8 * max_depth(12), "{deepest} vs {}", max_depth(12));
    }

    #[test]
    fn mikktspace_tangents_point_east_with_a_north_bitangent() {
        let mesh = SphereMesh::new(32, VertexLayout::POSITION_NORMAL_UV_TANGENT).unwrap();
        let f = mesh.layout.floats() as usize;
        let mut used = vec![false; mesh.vertex_count()];
        mesh.indices.iter().for_each(|&i| used[i as usize] = true);
        for (i, v) in mesh.vertices.chunks(f).enumerate() {
            let p = Vec3::from_slice(v).as_dvec3();
            if !used[i] || p.y.abs() > 0.999 {
                continue; // pole vertices: east is not defined there
            }
            let t = Vec4::from_slice(&v[8..]);
            let (east, _) = east_north(p);
            assert!(t.truncate().as_dvec3().dot(east) > 0.99, "vertex {i}: tangent {t} vs east {east}");
            assert_eq!(t.w, 1.0, "vertex {i}: the bitangent sign(n × t) must be +1 (north)");
        }
    }

    #[test]
    fn layouts_hold_only_what_they_name() {
        for (layout, floats) in [
            (VertexLayout::POSITION_NORMAL, 6),
            (VertexLayout::POSITION_NORMAL_UV, 8),
            (VertexLayout::POSITION_NORMAL_UV_TANGENT, 12),
        ] {
            let mesh = SphereMesh::new(8, layout).unwrap();
            assert_eq!(mesh.vertices.len(), mesh.vertex_count() * floats);
        }
        assert!(SphereMesh::new(7, VertexLayout::POSITION_NORMAL).is_err());
        let tangent_without_uv = VertexLayout::new(&[Attribute::Position, Attribute::Normal, Attribute::Tangent]);
        assert!(SphereMesh::new(8, tangent_without_uv).is_err());
    }

    #[test]
    fn rays_hit_the_sphere_where_expected() {
        let hit = ray_unit_sphere(DVec3::new(0.0, 0.0, 3.0), DVec3::new(0.0, 0.0, -1.0)).unwrap();
        assert!((hit - DVec3::Z).length() < 1e-12);
        assert!(ray_unit_sphere(DVec3::new(0.0, 2.0, 3.0), DVec3::new(0.0, 0.0, -1.0)).is_none());
    }
}
