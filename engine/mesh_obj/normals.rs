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
//!
//! This is the expensive step for scanned meshes (positions and triangles only), so it
//! keeps little per face (the Newell vector and one over its length) and finds equal
//! normals at a position by walking a short list per position instead of a hash map.

use glam::{DVec3, Vec3};

use crate::mesh_obj::raw::{RawObj, MISSING, SMOOTH_DEFAULT};

/// Each face's Newell vector, and one over its length (0 where it has none), so its unit
/// normal is `newell * rcp` without a square root per use.
pub(crate) struct FaceNormals {
    pub newell: Vec<DVec3>,
    rcp: Vec<f64>,
}

impl FaceNormals {
    pub fn with_capacity(n: usize) -> Self {
        FaceNormals { newell: Vec::with_capacity(n), rcp: Vec::with_capacity(n) }
    }

    #[inline]
    pub fn push(&mut self, n: DVec3) {
        // As glam's `normalize_or_zero`: the same bits for the unit vector below.
        let rcp = n.length_recip();
        self.newell.push(n);
        self.rcp.push(if rcp.is_finite() && rcp > 0.0 { rcp } else { 0.0 });
    }

    /// The face's unit normal, or zero for a face without area.
    #[inline]
    fn unit(&self, f: usize) -> DVec3 {
        let r = self.rcp[f];
        if r == 0.0 {
            DVec3::ZERO
        } else {
            self.newell[f] * r
        }
    }
}

/// Whether a corner needs a computed normal: none in the file, or a zero-length one.
#[inline]
fn needs(raw: &RawObj, vn: u32) -> bool {
    vn == MISSING || raw.normals.get(vn as usize).is_none_or(|n| *n == [0.0; 3])
}

/// Whether some corner needs a computed normal (then [`corner_normals`] needs the faces'
/// Newell vectors).
pub(crate) fn any_needed(raw: &RawObj) -> bool {
    let vn = raw.corners.vn_list();
    vn.is_empty() || vn.iter().any(|&i| needs(raw, i))
}

/// For every corner, an index into the returned normal table: the file's normals first
/// (unit length), then the computed ones (numbered position by position).
///
/// The work is done one position at a time: the faces around it are gathered once, with
/// their normals, and every corner there that needs a normal sums over that short list.
/// (The caller numbers positions in the order the faces first use them, so the faces
/// around the next position are the ones just visited, still in the processor's cache.)
pub(crate) fn corner_normals(raw: &RawObj, faces: &FaceNormals, crease_angle_degrees: f32) -> (Vec<Vec3>, Vec<u32>) {
    let mut table: Vec<Vec3> = raw.normals.iter().map(|n| Vec3::from_array(*n)).collect();
    let corners = &raw.corners;
    let mut ids: Vec<u32> =
        if corners.vn_list().is_empty() { vec![MISSING; corners.len()] } else { corners.vn_list().to_vec() };
    if !any_needed(raw) {
        return (table, ids);
    }

    // The corners at each position, as one flat list (compressed rows): the corners at
    // position p are at[start[p]..start[p + 1]], in file order. First count into
    // start[p], sum up to the end of each row, then fill the rows from the back.
    let np = raw.positions.len();
    let mut start = vec![0u32; np + 1];
    for &v in &corners.v {
        start[v as usize] += 1;
    }
    let mut sum = 0;
    for s in start.iter_mut() {
        sum += *s;
        *s = sum;
    }
    let mut at = vec![0u32; corners.len()];
    for (c, &v) in corners.v.iter().enumerate().rev() {
        start[v as usize] -= 1;
        at[start[v as usize] as usize] = c as u32;
    }
    // The face of a corner: corner / 3 in a file of triangles, else a list.
    let mut face_list = Vec::new();
    if !raw.faces.all_triangles() {
        face_list = vec![0u32; corners.len()];
        for f in 0..raw.faces.len() {
            for c in raw.faces.range(f) {
                face_list[c] = f as u32;
            }
        }
    }
    let face_of = |c: u32| if face_list.is_empty() { c as usize / 3 } else { face_list[c as usize] as usize };

    // The smoothing group of every face, unless the whole file has one.
    let single = raw.faces.runs.iter().all(|r| r.1.smoothing == raw.faces.runs[0].1.smoothing);
    let mut per_face = Vec::new();
    if !single {
        per_face.reserve(raw.faces.len());
        raw.faces.for_each_state(|_, s| per_face.push(s.smoothing));
    }
    let constant = raw.faces.runs.first().map_or(SMOOTH_DEFAULT, |r| r.1.smoothing);
    let smoothing = |f: usize| if single { constant } else { per_face[f] };

    let crease = f64::from(crease_angle_degrees.clamp(0.0, 180.0)).to_radians();
    let cos_crease = crease.cos();
    // For the cone test below: half the crease angle, less a margin far above rounding.
    let half_crease = crease / 2.0 - 1e-6;
    let cos_half_crease = half_crease.cos();
    // The faces around the current position: (face, Newell vector, unit normal, group).
    let mut around: Vec<(usize, DVec3, DVec3, u32)> = Vec::new();
    // Normals computed at the current position (bits, table index): corners with the same
    // result share one, so the GPU vertex count does not grow needlessly.
    let mut made: Vec<([u32; 3], u32)> = Vec::new();
    // Normals already found at the current position by the set of faces summed: (faces
    // taking part, table index).
    let mut shared: Vec<(u64, u32)> = Vec::new();
    for p in 0..np {
        let here = &at[start[p] as usize..start[p + 1] as usize];
        if !here.iter().any(|&c| needs(raw, ids[c as usize])) {
            continue;
        }
        around.clear();
        for &c in here {
            let f = face_of(c);
            // A face that uses one position twice is listed twice, in a row; count it once.
            if around.last().is_none_or(|a| a.0 != f) {
                around.push((f, faces.newell[f], faces.unit(f), smoothing(f)));
            }
        }
        made.clear();
        shared.clear();
        // Where no `s` is given, a corner sums the faces within the crease angle of its own
        // face: k corners times k faces, k² dot products per position. But if every face
        // here lies within half the crease angle of their mean direction, every two of them
        // lie within the crease angle of each other (angles add up at most), so every
        // corner sums all of them: the test is done once, with k dot products. (A face
        // without area, or one with an `s` group, and the faces are tested one by one.)
        let cone = half_crease > 0.0 && around.iter().all(|a| a.3 == SMOOTH_DEFAULT && a.2 != DVec3::ZERO) && {
            let mean = around.iter().fold(DVec3::ZERO, |m, a| m + a.2).normalize_or_zero();
            mean != DVec3::ZERO && around.iter().all(|a| a.2.dot(mean) >= cos_half_crease)
        };
        let everything = if around.len() < 64 { (1u64 << around.len()) - 1 } else { 0 };
        for &c in here {
            if !needs(raw, ids[c as usize]) {
                continue;
            }
            let f = face_of(c);
            let (own, group) = (faces.unit(f), smoothing(f));
            let within = |unit: DVec3, other: u32| {
                // The same group, and within the crease angle where no `s` was given.
                other == group && (group != SMOOTH_DEFAULT || own == DVec3::ZERO || own.dot(unit) >= cos_crease - 1e-9)
            };
            // Up to 63 faces, on a smooth surface every corner here sums the same faces in
            // the same order, so the sum, its two normalisations (square roots and
            // divisions) and the search for an equal normal are done once per position:
            // `shared` keeps the result by the set of faces taking part. A sum of no length
            // falls back to the corner's own face, so it is not shared.
            let mask = (group != 0 && around.len() < 64).then(|| {
                if cone && group == SMOOTH_DEFAULT {
                    return everything;
                }
                let mut mask = 0u64;
                for (k, &(_, _, unit, other)) in around.iter().enumerate() {
                    if within(unit, other) {
                        mask |= 1 << k;
                    }
                }
                mask
            });
            if let Some(&(_, id)) = mask.and_then(|m| shared.iter().find(|s| s.0 == m)) {
                ids[c as usize] = id;
                continue;
            }
            let (n, share) = match mask {
                _ if group == 0 => (own, false),
                None => {
                    let mut sum = DVec3::ZERO;
                    for &(_, newell, unit, other) in &around {
                        if within(unit, other) {
                            sum += newell;
                        }
                    }
                    (sum.normalize_or(own), false)
                }
                Some(mask) => {
                    let mut sum = DVec3::ZERO;
                    for (k, a) in around.iter().enumerate() {
                        if mask & (1 << k) != 0 {
                            sum += a.1;
                        }
                    }
                    let n = sum.normalize_or_zero();
                    if n == DVec3::ZERO {
                        (own, false)
                    } else {
                        (n, true)
                    }
                }
            };
            // A face with no area and no neighbours has no direction at all; any unit
            // vector is as good as another and keeps the normal unit length.
            let n = if n == DVec3::ZERO { Vec3::Z } else { n.as_vec3().normalize_or(Vec3::Z) };
            let bits = n.to_array().map(f32::to_bits);
            let id = match made.iter().find(|m| m.0 == bits) {
                Some(m) => m.1,
                None => {
                    table.push(n);
                    made.push((bits, table.len() as u32 - 1));
                    table.len() as u32 - 1
                }
            };
            if share {
                if let Some(mask) = mask {
                    shared.push((mask, id));
                }
            }
            ids[c as usize] = id;
        }
    }
    (table, ids)
}
