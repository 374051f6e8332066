//! Projected texture coordinates: instead of storing a (u, v) per vertex, project the object
//! onto a plane, a cylinder or a sphere and use the projection's coordinates.
//!
//! Conventions match [`crate::geometry::sphere`] (and the equirectangular Earth images): y is up,
//! longitude λ = atan2(x, z) is 0 towards +z and grows towards +x; u = λ/2π + 0.5 runs from 0
//! at λ = −180° to 1 at +180°, so the **seam** (u jumps from 1 back to 0) is the half-plane
//! x = 0, z < 0. v runs from 0 at the top to 1 at the bottom.

use glam::{Vec2, Vec3};

use crate::error::{Error, Result};
use crate::geometry::sphere::dir_to_uv;

/// The three projections of the slide.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Planar: (u, v) = (x, y) mapped from `[min, max]` to [0, 1] (v down).
    Planar {
        /// Lower-left corner (x, y) of the projected rectangle.
        min: Vec2,
        /// Upper-right corner.
        max: Vec2,
    },
    /// Cylindrical around y: u = longitude (φ), v = height from `y_max` (top) to `y_min`.
    Cylindrical {
        /// Height at the bottom (v = 1).
        y_min: f32,
        /// Height at the top (v = 0).
        y_max: f32,
    },
    /// Spherical: u = longitude (φ), v = polar angle θ / π from the north pole.
    Spherical,
}

/// The texture coordinates of point `p` under `projection`.
pub fn project(p: Vec3, projection: Projection) -> Vec2 {
    match projection {
        Projection::Planar { min, max } => Vec2::new((p.x - min.x) / (max.x - min.x), (max.y - p.y) / (max.y - min.y)),
        Projection::Cylindrical { y_min, y_max } => {
            let u = p.x.atan2(p.z) / std::f32::consts::TAU + 0.5;
            Vec2::new(u, (y_max - p.y) / (y_max - y_min))
        }
        Projection::Spherical => {
            // The centre itself has no direction; give it the north pole's coordinates.
            if p.length_squared() == 0.0 {
                return Vec2::new(0.5, 0.0);
            }
            let (u, v) = dir_to_uv(p.as_dvec3());
            Vec2::new(u as f32, v as f32)
        }
    }
}

/// Projects every position; the result has one (u, v) per vertex.
pub fn project_all(positions: &[Vec3], projection: Projection) -> Vec<Vec2> {
    positions.iter().map(|&p| project(p, projection)).collect()
}

/// Fixes the seam of a cylindrical or spherical projection on an indexed mesh.
///
/// A triangle that straddles the seam gets u ≈ 0.98 at one vertex and u ≈ 0.02 at another,
/// and interpolating between them squeezes the whole texture backwards into one thin
/// triangle. If a triangle's u values span more than half the texture, its vertices with
/// u < 0.5 are replaced by **duplicates** with u + 1 (same position; with REPEAT addressing
/// u = 1.02 reads the same texel as 0.02). Duplicates are shared between triangles. Returns
/// the number of vertices added.
///
/// What duplication cannot fix: a triangle that *contains* a pole has vertices all around it,
/// so its u values span more than half the texture even after the split (the usual remedy is
/// a vertex at the pole duplicated per triangle, with u the mean of the other two, as
/// [`crate::geometry::sphere`] builds its poles). Fails if the arrays' lengths disagree or an index is
/// out of range.
pub fn split_seam(positions: &mut Vec<Vec3>, uvs: &mut Vec<Vec2>, indices: &mut [u32]) -> Result<usize> {
    if positions.len() != uvs.len() || !indices.len().is_multiple_of(3) {
        return Err(Error::invalid(
            "mesh for split_seam",
            format!(
                "{} positions, {} uvs, {} indices (need equal lengths and whole triangles)",
                positions.len(),
                uvs.len(),
                indices.len()
            ),
        ));
    }
    if let Some(bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
        return Err(Error::invalid(
            "mesh for split_seam",
            format!("index {bad} out of range for {} vertices", positions.len()),
        ));
    }
    let before = positions.len();
    let mut duplicate_of: std::collections::HashMap<u32, u32> = std::collections::HashMap::new();
    for tri in indices.chunks_exact_mut(3) {
        let us = [uvs[tri[0] as usize].x, uvs[tri[1] as usize].x, uvs[tri[2] as usize].x];
        let span = us.iter().fold(f32::MIN, |a, &b| a.max(b)) - us.iter().fold(f32::MAX, |a, &b| a.min(b));
        if span <= 0.5 {
            continue;
        }
        for (corner, &u) in tri.iter_mut().zip(&us) {
            if u < 0.5 {
                let old = *corner;
                *corner = *duplicate_of.entry(old).or_insert_with(|| {
                    positions.push(positions[old as usize]);
                    uvs.push(uvs[old as usize] + Vec2::X);
                    (positions.len() - 1) as u32
                });
            }
        }
    }
    Ok(positions.len() - before)
}

/// The fix for large texture-coordinate offsets: drop the integer part **in f64**, then
/// convert the remaining fraction, a number in [0, 1), to float32.
///
/// float32 keeps 24 significant bits, so a UV of 2^16 has only 2^−7 of resolution left; the
/// fraction keeps all 24 bits below 1. With `REPEAT` addressing the picture is unchanged,
/// because the sampler only ever uses the fractional part. (−3.75 becomes 0.25.)
pub fn reduce_offset(offset: f64) -> f32 {
    (offset - offset.floor()) as f32
}

#[cfg(test)]
mod tests {
    #[test]
    fn reduce_offset_keeps_the_fraction() {
        assert_eq!(super::reduce_offset(65536.0 + 0.25), 0.25);
        assert_eq!(super::reduce_offset(-3.75), 0.25);
        assert_eq!(super::reduce_offset(2f64.powi(40) + 0.5), 0.5);
        // float32 could not even tell 2^40 + 0.5 from 2^40:
        assert_eq!((2f64.powi(40) + 0.5) as f32, 2f32.powi(40));
    }

    use super::*;

    #[test]
    fn spherical_at_known_points() {
        let s = |p: Vec3| project(p, Projection::Spherical);
        assert_eq!(s(Vec3::Z), Vec2::new(0.5, 0.5), "longitude 0 on the equator is the image centre");
        assert_eq!(s(Vec3::X), Vec2::new(0.75, 0.5), "90° east");
        assert_eq!(s(Vec3::Y).y, 0.0, "north pole at the top");
        assert_eq!(s(-Vec3::Y).y, 1.0, "south pole at the bottom");
        // Just either side of the seam (x = 0, z < 0): u near 1 and near 0.
        assert!(s(Vec3::new(1e-4, 0.0, -1.0)).x > 0.9999);
        assert!(s(Vec3::new(-1e-4, 0.0, -1.0)).x < 0.0001);
    }

    #[test]
    fn cylindrical_and_planar_at_known_points() {
        let c = |p: Vec3| project(p, Projection::Cylindrical { y_min: -1.0, y_max: 1.0 });
        assert_eq!(c(Vec3::new(0.0, 1.0, 1.0)), Vec2::new(0.5, 0.0));
        assert_eq!(c(Vec3::new(-1.0, -1.0, 0.0)), Vec2::new(0.25, 1.0));
        let p = |q: Vec3| project(q, Projection::Planar { min: Vec2::splat(-1.0), max: Vec2::splat(1.0) });
        assert_eq!(p(Vec3::new(-1.0, 1.0, 5.0)), Vec2::new(0.0, 0.0), "z is ignored");
        assert_eq!(p(Vec3::new(1.0, -1.0, 0.0)), Vec2::new(1.0, 1.0));
    }

    #[test]
    fn seam_split_duplicates_only_straddling_vertices() {
        // Two triangles: one straddles the seam, one does not.
        let mut pos = vec![Vec3::ZERO; 5];
        let mut uv = vec![
            Vec2::new(0.95, 0.5),
            Vec2::new(0.05, 0.5),
            Vec2::new(0.97, 0.6),
            Vec2::new(0.4, 0.5),
            Vec2::new(0.45, 0.6),
        ];
        let mut idx = vec![0, 1, 2, 1, 3, 4];
        assert_eq!(split_seam(&mut pos, &mut uv, &mut idx).unwrap(), 1);
        assert_eq!(idx, vec![0, 5, 2, 1, 3, 4]);
        assert!((uv[5].x - 1.05).abs() < 1e-6);
        for tri in idx.chunks(3) {
            let us: Vec<f32> = tri.iter().map(|&i| uv[i as usize].x).collect();
            let span = us.iter().cloned().fold(f32::MIN, f32::max) - us.iter().cloned().fold(f32::MAX, f32::min);
            assert!(span < 0.5);
        }
        // Bad input is an error, not a panic.
        assert!(split_seam(&mut pos, &mut uv, &mut [0, 1, 99]).is_err());
        assert!(split_seam(&mut vec![Vec3::ZERO], &mut uv, &mut idx).is_err());
    }
}
