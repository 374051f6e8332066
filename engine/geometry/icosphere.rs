//! An icosphere: a unit sphere made by subdividing an icosahedron. Unlike a UV sphere it has
//! no seam and no poles of its own, so it is the mesh on which projected texture coordinates
//! show their seam and pole problems.

use glam::Vec3;

use crate::error::{Error, Result};

/// Positions (unit length; on a unit sphere also the normals) and triangle indices.
#[derive(Clone, Debug)]
pub struct Icosphere {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Three indices per triangle, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

impl Icosphere {
    /// The largest subdivision level accepted: 20·4^8 ≈ 1.3 million triangles.
    pub const MAX_LEVELS: u32 = 8;

    /// The icosahedron subdivided `levels` times (each level splits a triangle into four):
    /// 20·4^levels triangles. Fails above [`Icosphere::MAX_LEVELS`].
    pub fn new(levels: u32) -> Result<Self> {
        if levels > Self::MAX_LEVELS {
            return Err(Error::invalid(
                "icosphere levels",
                format!("{levels}: at most {} (20·4^levels triangles)", Self::MAX_LEVELS),
            ));
        }
        let t = (1.0 + 5f32.sqrt()) / 2.0;
        #[rustfmt::skip]
        let corners = [
            (-1.0, t, 0.0), (1.0, t, 0.0), (-1.0, -t, 0.0), (1.0, -t, 0.0),
            (0.0, -1.0, t), (0.0, 1.0, t), (0.0, -1.0, -t), (0.0, 1.0, -t),
            (t, 0.0, -1.0), (t, 0.0, 1.0), (-t, 0.0, -1.0), (-t, 0.0, 1.0),
        ];
        let mut positions: Vec<Vec3> = corners.iter().map(|&(x, y, z)| Vec3::new(x, y, z).normalize()).collect();
        #[rustfmt::skip]
        let mut indices: Vec<u32> = vec![
            0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
            3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1,
        ];
        for _ in 0..levels {
            let mut midpoint: std::collections::HashMap<(u32, u32), u32> = std::collections::HashMap::new();
            let mut mid = |a: u32, b: u32, positions: &mut Vec<Vec3>| {
                *midpoint.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    positions.push(((positions[a as usize] + positions[b as usize]) * 0.5).normalize());
                    (positions.len() - 1) as u32
                })
            };
            let mut next = Vec::with_capacity(indices.len() * 4);
            for tri in indices.chunks_exact(3) {
                let (a, b, c) = (tri[0], tri[1], tri[2]);
                let (ab, bc, ca) = (mid(a, b, &mut positions), mid(b, c, &mut positions), mid(c, a, &mut positions));
                next.extend_from_slice(&[a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca]);
            }
            indices = next;
        }
        Ok(Icosphere { positions, indices })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_unit_length() {
        let s = Icosphere::new(3).unwrap();
        assert!(Icosphere::new(Icosphere::MAX_LEVELS + 1).is_err());
        assert_eq!(s.indices.len() / 3, 20 * 64);
        // V = 10·4^n + 2 for a subdivided icosahedron.
        assert_eq!(s.positions.len(), 10 * 64 + 2);
        assert!(s.positions.iter().all(|p| (p.length() - 1.0).abs() < 1e-6));
        // Outward winding: the normal of every triangle points away from the centre.
        for t in s.indices.chunks(3) {
            let (a, b, c) = (s.positions[t[0] as usize], s.positions[t[1] as usize], s.positions[t[2] as usize]);
            assert!((b - a).cross(c - a).dot(a + b + c) > 0.0);
        }
    }
}
