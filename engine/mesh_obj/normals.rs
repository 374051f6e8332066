//! Computing vertex normals where the file gives none (or a zero-length one).
//!
//! A vertex normal is the area-weighted average of the normals of the faces around the
//! vertex's position: big faces count more than slivers, because each face's Newell vector
//! is twice its area times its unit normal. Averaging over *every* face at a position
//! would round off the edges of a cube, so faces only share a normal when
//!
//! * they are in the same smoothing group (`s 1`, `s 2`, ...; `s off` means flat), or,
//! * with no `s` statement in the file, the angle between their face normals is at most
//!   the *crease angle* (60° by default): a sphere's neighbouring faces (a few degrees
//!   apart) blend, a cube's (90°) and a roof ridge's stay sharp.

use glam::{DVec3, Vec3};

use crate::mesh_obj::parse::{Face, RawObj, MISSING, SMOOTH_DEFAULT};

/// For every corner, an index into the returned normal table: the file's normals first
/// (unit length), then the computed ones.
pub(crate) fn corner_normals(raw: &RawObj, newell: &[DVec3], crease_angle_degrees: f32) -> (Vec<Vec3>, Vec<u32>) {
    let mut table: Vec<Vec3> = raw.normals.iter().map(|n| Vec3::from_array(*n)).collect();
    let needs = |vn: u32| vn == MISSING || table_is_zero(&raw.normals, vn);
    let mut ids: Vec<u32> = raw.corners.iter().map(|c| c.vn).collect();
    if !raw.corners.iter().any(|c| needs(c.vn)) {
        return (table, ids);
    }

    // Faces around each position, as one flat list (compressed rows): the faces at
    // position p are around[start[p]..start[p + 1]].
    let np = raw.positions.len();
    let mut start = vec![0u32; np + 1];
    for c in &raw.corners {
        start[c.v as usize + 1] += 1;
    }
    for p in 0..np {
        start[p + 1] += start[p];
    }
    let mut fill = start.clone();
    let mut around = vec![0u32; raw.corners.len()];
    for (fi, f) in raw.faces.iter().enumerate() {
        for c in corners(raw, f) {
            around[fill[c.v as usize] as usize] = fi as u32;
            fill[c.v as usize] += 1;
        }
    }

    let unit: Vec<DVec3> = newell.iter().map(|n| n.normalize_or_zero()).collect();
    let cos_crease = f64::from(crease_angle_degrees.clamp(0.0, 180.0)).to_radians().cos();
    // Computed normals are shared between corners at the same position with the same
    // result, so the GPU vertex count does not grow needlessly.
    let mut dedup: std::collections::HashMap<(u32, [u32; 3]), u32> = std::collections::HashMap::new();
    for (fi, f) in raw.faces.iter().enumerate() {
        for ci in f.first..f.first + f.count {
            let c = raw.corners[ci as usize];
            if !needs(c.vn) {
                continue;
            }
            let own = unit[fi];
            let n = if f.smoothing == 0 {
                own
            } else {
                let faces = &around[start[c.v as usize] as usize..start[c.v as usize + 1] as usize];
                let mut sum = DVec3::ZERO;
                let mut last = u32::MAX;
                for &g in faces {
                    // A face that uses one position twice is listed twice; count it once.
                    if g == last {
                        continue;
                    }
                    last = g;
                    let other = &raw.faces[g as usize];
                    let same_group = other.smoothing == f.smoothing;
                    let within_crease = f.smoothing != SMOOTH_DEFAULT
                        || own == DVec3::ZERO
                        || own.dot(unit[g as usize]) >= cos_crease - 1e-9;
                    if same_group && within_crease {
                        sum += newell[g as usize];
                    }
                }
                sum.normalize_or(own)
            };
            // A face with no area and no neighbours has no direction at all; any unit
            // vector is as good as another and keeps the normal unit length.
            let n = if n == DVec3::ZERO { Vec3::Z } else { n.as_vec3().normalize_or(Vec3::Z) };
            let key = (c.v, n.to_array().map(f32::to_bits));
            let id = *dedup.entry(key).or_insert_with(|| {
                table.push(n);
                (table.len() - 1) as u32
            });
            ids[ci as usize] = id;
        }
    }
    (table, ids)
}

fn table_is_zero(normals: &[[f32; 3]], vn: u32) -> bool {
    normals.get(vn as usize).is_none_or(|n| *n == [0.0; 3])
}

fn corners<'a>(raw: &'a RawObj, f: &Face) -> &'a [crate::mesh_obj::parse::Corner] {
    &raw.corners[f.first as usize..(f.first + f.count) as usize]
}
