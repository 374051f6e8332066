//! From what the scanner read to what the GPU draws: triangles, normals, one vertex per
//! distinct (position, UV, normal) triple, index ranges per object/group/material, and the
//! statistics.
//!
//! An OBJ corner picks a position, a UV and a normal separately; a GPU vertex has one
//! index for all three, so every distinct triple becomes one vertex. The triples are found
//! without a hash map: the vertices already made at a position are kept as a short list
//! per position (one, or a few along a UV seam or a hard edge), and a corner is compared
//! with those only. A file whose corners are all bare `v` needs not even that: a computed
//! normal is already unique per position, so its number is the vertex number.

use std::collections::HashMap;
use std::time::Instant;

use glam::{DVec3, Vec2, Vec3};

use crate::error::{Error, Result};
use crate::mesh_obj::normals::{self, FaceNormals};
use crate::mesh_obj::raw::{RawObj, MISSING};
use crate::mesh_obj::text::Warnings;
use crate::mesh_obj::triangulate::{Method, Triangulator, MAX_CONCAVE_CORNERS};
use crate::mesh_obj::{LoadSteps, Material, MeshObjFile, MeshPart, ObjOptions, ObjStats};

/// Numbers the positions in the order the faces first use them (unused ones last, in file
/// order), and the corners with them. The mesh is the same: GPU vertices are numbered by
/// the corners anyway, and a position's number appears nowhere in the result. But a
/// scanned mesh lists its vertices in any order, so walking its faces jumps all over the
/// position list, one cache miss per corner; renumbered, the positions a face needs are
/// next to those of the faces before it. Normals are computed per position, in this order.
fn renumber_positions(raw: &mut RawObj) {
    let np = raw.positions.len();
    let mut new_of_old = vec![MISSING; np];
    let mut next = 0u32;
    for v in raw.corners.v.iter_mut() {
        let new = &mut new_of_old[*v as usize];
        if *new == MISSING {
            *new = next;
            next += 1;
        }
        *v = *new;
    }
    let mut positions = vec![[0.0f32; 3]; np];
    for (old, &new) in new_of_old.iter().enumerate() {
        let new = if new == MISSING {
            next += 1;
            next - 1
        } else {
            new
        };
        positions[new as usize] = raw.positions[old];
    }
    raw.positions = positions;
}

/// Triangulates, computes normals, builds GPU vertices and parts.
pub(crate) fn build(
    mut raw: RawObj,
    name: &str,
    materials: Vec<Material>,
    options: &ObjOptions,
    warnings: &mut Warnings,
    steps: &mut LoadSteps,
) -> Result<MeshObjFile> {
    // Which material each `usemtl` name means (the warnings for unknown names come later,
    // in the order the steps below have always given them).
    let material_of_name: HashMap<&str, usize> =
        materials.iter().enumerate().rev().map(|(i, m)| (m.name.as_str(), i)).collect();
    let resolved: Vec<Option<usize>> =
        raw.material_names.iter().map(|n| material_of_name.get(n.as_str()).copied()).collect();

    let need_normals = normals::any_needed(&raw);
    let started = Instant::now();
    if need_normals {
        renumber_positions(&mut raw);
    }
    let renumbered = started.elapsed();

    // Step 1: triangulate every face (corner numbers into raw.corners), keep its Newell
    // vector if normals are to be computed, and cut the index list into parts.
    let started = Instant::now();
    let nf = raw.faces.len();
    let mut face_normals = FaceNormals::with_capacity(if need_normals { nf } else { 0 });
    // In a file of triangles the index list is the corner list itself (corner i is index i),
    // so it is not written here: the corners' vertex numbers become the indices at the end,
    // and the memory peak (during the normals) is one list lower.
    let implicit = raw.faces.all_triangles();
    let mut indices: Vec<u32> = Vec::with_capacity(if implicit { 0 } else { 3 * (raw.corners.len() - 2 * nf) });
    let mut index_count = 0usize;
    let mut parts: Vec<MeshPart> = Vec::new();
    let (mut objects, mut groups) = (vec![false; raw.objects.len()], vec![false; raw.groups.len()]);
    let mut concave = 0;
    let mut points: Vec<DVec3> = Vec::new();
    let mut triangulator = Triangulator::default();
    let pos = |v: u32| Vec3::from_array(raw.positions[v as usize]).as_dvec3();
    let runs = &raw.faces.runs;
    for (k, (first_face, state)) in runs.iter().enumerate() {
        let end_face = runs.get(k + 1).map_or(nf, |r| r.0 as usize);
        let material = if state.material == MISSING { None } else { resolved[state.material as usize] };
        let (object, group) = (&raw.objects[state.object as usize], &raw.groups[state.group as usize]);
        let same = parts.last().is_some_and(|p| p.object == *object && p.group == *group && p.material == material);
        if !same {
            parts.push(MeshPart {
                object: object.clone(),
                group: group.clone(),
                material,
                first_index: index_count as u32,
                index_count: 0,
            });
        }
        objects[state.object as usize] = true;
        groups[state.group as usize] = true;
        let part_start = index_count;
        for f in *first_face as usize..end_face {
            let range = raw.faces.range(f);
            let base = range.start as u32;
            if range.len() == 3 {
                if need_normals {
                    let v = &raw.corners.v[range];
                    let (a, b, c) = (pos(v[0]), pos(v[1]), pos(v[2]));
                    face_normals.push((b - a).cross(c - a));
                }
                if !implicit {
                    indices.extend_from_slice(&[base, base + 1, base + 2]);
                }
                index_count += 3;
                continue;
            }
            points.clear();
            points.extend(raw.corners.v[range.clone()].iter().map(|&v| pos(v)));
            let (newell, method) = triangulator.run(&points);
            if range.len() > MAX_CONCAVE_CORNERS && !matches!(method, Method::ConvexFan | Method::Degenerate) {
                return Err(Error::Obj {
                    path: name.into(),
                    line: Some(raw.faces.line[f] as usize),
                    message: format!(
                        "a concave face of {} corners: parvo cuts concave faces of at most {MAX_CONCAVE_CORNERS}",
                        range.len()
                    ),
                });
            }
            match method {
                Method::EarClipping => concave += 1,
                Method::SelfIntersecting => {
                    concave += 1;
                    warnings.push(
                        name,
                        Some(raw.faces.line[f] as usize),
                        "the face crosses itself; it was cut as well as possible",
                    );
                }
                _ => {}
            }
            if need_normals {
                face_normals.push(newell);
            }
            indices.extend(triangulator.triangles.iter().flat_map(|t| t.map(|i| base + i)));
            index_count += 3 * triangulator.triangles.len();
        }
        if let Some(p) = parts.last_mut() {
            p.index_count += (index_count - part_start) as u32;
        }
    }
    steps.triangulate = started.elapsed();

    // Step 2: a normal for every corner: an index into `normal_table`.
    let started = Instant::now();
    let (normal_table, mut vertex_of_corner) = if need_normals {
        let r = normals::corner_normals(&raw, &face_normals, options.crease_angle_degrees);
        drop(face_normals);
        r
    } else {
        let table = raw.normals.iter().map(|n| Vec3::from_array(*n)).collect();
        (table, raw.corners.take_vn())
    };
    steps.normals = started.elapsed() + renumbered;

    // Step 3: UVs are kept only if some corner has one; corners without get (0, 0).
    let started = Instant::now();
    let vt = raw.corners.vt_list();
    let with_uv = vt.iter().filter(|&&t| t != MISSING).count();
    let has_uvs = with_uv > 0;
    if has_uvs && with_uv < raw.corners.len() {
        let line = (0..nf).find(|&f| raw.faces.range(f).any(|c| vt[c] == MISSING)).map(|f| raw.faces.line[f] as usize);
        warnings.push(
            name,
            line,
            format!(
                "{} of {} corners have no texture coordinate; they get (0, 0)",
                raw.corners.len() - with_uv,
                raw.corners.len()
            ),
        );
    }

    // Step 4: one GPU vertex per distinct (position, uv, normal) triple; `vertex_of_corner`
    // turns from each corner's normal number into its vertex number.
    let file_normals = raw.normals.len() as u32;
    let mut positions: Vec<Vec3> = Vec::new();
    let mut vertex_normals: Vec<Vec3> = Vec::new();
    let mut uvs: Vec<Vec2> = Vec::new();
    if !has_uvs && vertex_of_corner.iter().all(|&n| n >= file_normals) {
        // Only computed normals, which are unique per position: each is one vertex, numbered
        // in the order the corners first use them.
        let count = normal_table.len() - file_normals as usize;
        let mut vertex_of_normal = vec![MISSING; count];
        positions.reserve_exact(count);
        vertex_normals.reserve_exact(count);
        for (c, id) in vertex_of_corner.iter_mut().enumerate() {
            let k = (*id - file_normals) as usize;
            if vertex_of_normal[k] == MISSING {
                vertex_of_normal[k] = positions.len() as u32;
                positions.push(Vec3::from_array(raw.positions[raw.corners.v[c] as usize]));
                vertex_normals.push(normal_table[*id as usize]);
            }
            *id = vertex_of_normal[k];
        }
    } else {
        // first[p]: the newest vertex at position p; next[k]: the one made before vertex k
        // at the same position; key[k]: vertex k's (uv, normal).
        let mut first = vec![MISSING; raw.positions.len()];
        // At most one vertex per corner: reserved, not written, so the lists never grow by
        // copying (memory reserved but not written is address space, not RAM).
        let most = raw.corners.len();
        let mut next: Vec<u32> = Vec::with_capacity(most);
        let mut key: Vec<(u32, u32)> = Vec::with_capacity(most);
        positions.reserve(most);
        vertex_normals.reserve(most);
        if has_uvs {
            uvs.reserve(most);
        }
        for (c, id) in vertex_of_corner.iter_mut().enumerate() {
            let v = raw.corners.v[c] as usize;
            let t = if has_uvs { vt[c] } else { MISSING };
            let n = *id;
            let mut k = first[v];
            while k != MISSING && key[k as usize] != (t, n) {
                k = next[k as usize];
            }
            if k == MISSING {
                k = positions.len() as u32;
                positions.push(Vec3::from_array(raw.positions[v]));
                vertex_normals.push(normal_table[n as usize]);
                if has_uvs {
                    uvs.push(if t == MISSING { Vec2::ZERO } else { Vec2::from_array(raw.texcoords[t as usize]) });
                }
                next.push(first[v]);
                key.push((t, n));
                first[v] = k;
            }
            *id = k;
        }
    }
    drop(normal_table);
    if implicit {
        indices = vertex_of_corner;
    } else {
        for i in indices.iter_mut() {
            *i = vertex_of_corner[*i as usize];
        }
        drop(vertex_of_corner);
    }
    steps.vertices = started.elapsed();

    // Step 5: warnings for unknown materials, statistics.
    let started = Instant::now();
    for (i, n) in raw.material_names.iter().enumerate() {
        if resolved[i].is_none() {
            let line = runs.iter().find(|r| r.1.material == i as u32).map(|r| raw.faces.line[r.0 as usize] as usize);
            warnings.push(
                name,
                line,
                format!("material `{n}` is used but not defined in any `mtllib`; it draws in a default colour"),
            );
        }
    }
    let mut surface_area = 0.0f64;
    for t in indices.chunks_exact(3) {
        let [pa, pb, pc] = [t[0], t[1], t[2]].map(|i| positions[i as usize].as_dvec3());
        surface_area += 0.5 * (pb - pa).cross(pc - pa).length();
    }
    let (bounds_min, bounds_max) =
        positions.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let stats = ObjStats {
        positions: raw.positions.len(),
        texcoords: raw.texcoords.len(),
        normals: raw.normals.len(),
        faces: nf,
        vertices: positions.len(),
        triangles: indices.len() / 3,
        objects: objects.iter().filter(|&&o| o).count(),
        groups: groups.iter().filter(|&&g| g).count(),
        bounds_min,
        bounds_max,
        surface_area,
        concave_faces: concave,
        load_time: Default::default(),
        steps: LoadSteps::default(),
    };
    steps.parts = started.elapsed();
    Ok(MeshObjFile {
        name: name.to_string(),
        positions,
        normals: vertex_normals,
        uvs: has_uvs.then_some(uvs),
        indices,
        parts,
        materials,
        warnings: Vec::new(),
        stats,
    })
}
