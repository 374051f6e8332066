//! [`MeshObjFile`]: loading a Wavefront `.obj` mesh for the GPU (slides Part 3, "Импорт
//! mesh-ей", and Task #7, "Задача #7": a class whose constructor takes the path of an
//! `.obj` file and loads it).
//!
//! An OBJ file keeps three separate lists, positions (`v`), texture coordinates (`vt`) and
//! normals (`vn`), and each face corner picks one entry of each (`f 1/4/2 ...`). A GPU
//! vertex buffer has one index per vertex, so every distinct *triple* becomes one GPU
//! vertex: a cube has 8 positions but 24 vertices, because each corner touches three faces
//! with three different normals. Using the position index for the UV and normal as well is
//! a classic bug; here the triples are looked up in a hash map.
//!
//! Loading happens in four steps, each in its own file:
//! 1. `mesh_obj/parse.rs`: a line scanner checks every statement and every index (with
//!    the file and line in every message, overflow-free relative indices, non-finite numbers);
//! 2. [`triangulate`](mod@crate::mesh_obj::triangulate): faces with more than three corners are cut by ear clipping,
//!    which is correct for concave polygons (a fan is not);
//! 3. `mesh_obj/normals.rs`: normals computed where missing, smooth or flat by smoothing
//!    group or crease angle;
//! 4. here: triples to GPU vertices, index ranges per object/group/material, statistics.
//!
//! Materials (`mtllib`/`usemtl`) are read with tobj's `.mtl` parser after parvo has checked
//! each line (see `mesh_obj/mtl.rs`). Bad input never panics: it is an [`Error::Obj`] naming
//! the file and line, or, where skipping is safe, an [`ObjWarning`] returned to the caller.

pub mod gpu_mesh;
mod mtl;
mod normals;
pub(crate) mod parse;
pub mod triangulate;

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::{Duration, Instant};

use glam::{DVec3, Vec2, Vec3};

use crate::error::{Error, Result};
use crate::mesh_obj::triangulate::{triangulate, Method, MAX_CONCAVE_CORNERS};
pub use mtl::{Material, TextureMap, TextureOptions};
use parse::{RawObj, Warnings, MISSING};

/// Something in the file that parvo skipped or repaired; the mesh is still complete.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObjWarning {
    /// The `.obj` or `.mtl` file.
    pub file: String,
    /// The 1-based line, if the warning is about one line.
    pub line: Option<usize>,
    /// What was skipped or repaired.
    pub message: String,
}

impl std::fmt::Display for ObjWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{l}: warning: {}", self.file, self.message),
            None => write!(f, "{}: warning: {}", self.file, self.message),
        }
    }
}

/// How to load a file.
#[derive(Clone, Debug)]
pub struct ObjOptions {
    /// The folder `mtllib` names are relative to. [`MeshObjFile::new`] uses the `.obj`
    /// file's folder; `None` skips material libraries with a warning.
    pub material_dir: Option<PathBuf>,
    /// Where the file gives no smoothing groups, faces whose normals differ by more than
    /// this angle (degrees) keep a sharp edge when normals are computed.
    pub crease_angle_degrees: f32,
}

impl Default for ObjOptions {
    fn default() -> Self {
        ObjOptions { material_dir: None, crease_angle_degrees: 60.0 }
    }
}

/// A run of triangles with one object, group and material: one draw call.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshPart {
    /// The `o` name (empty before any `o`).
    pub object: String,
    /// The `g` name (`default` before any `g`).
    pub group: String,
    /// Index into [`MeshObjFile::materials`], or `None` (no `usemtl`, or an unknown name).
    pub material: Option<usize>,
    /// First index in [`MeshObjFile::indices`].
    pub first_index: u32,
    /// Number of indices (three per triangle).
    pub index_count: u32,
}

/// Counts and measures of a loaded mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjStats {
    /// `v` lines in the file.
    pub positions: usize,
    /// `vt` lines.
    pub texcoords: usize,
    /// `vn` lines.
    pub normals: usize,
    /// `f` lines.
    pub faces: usize,
    /// GPU vertices: distinct position/UV/normal triples.
    pub vertices: usize,
    /// Triangles after triangulation.
    pub triangles: usize,
    /// Objects (`o`) that have faces; faces before any `o` count as one object.
    pub objects: usize,
    /// Groups (`g`) that have faces.
    pub groups: usize,
    /// Smallest corner of the axis-aligned box around the drawn positions.
    pub bounds_min: Vec3,
    /// Largest corner of that box.
    pub bounds_max: Vec3,
    /// Sum of the triangles' areas. A concave polygon cut into a fan shows here: the fan's
    /// overlapping triangles add up to more than the polygon.
    pub surface_area: f64,
    /// Faces that were cut by ear clipping (concave polygons).
    pub concave_faces: usize,
    /// Time to read, check, triangulate and index the file (and its materials).
    pub load_time: Duration,
}

/// A loaded `.obj` mesh, ready for the GPU: one index per vertex.
///
/// ```no_run
/// # fn main() -> parvo::Result<()> {
/// let mesh = parvo::MeshObjFile::new("assets/cube.obj")?;
/// println!("{} vertices, {} triangles", mesh.stats().vertices, mesh.stats().triangles);
/// for w in mesh.warnings() {
///     eprintln!("{w}");
/// }
/// # Ok(())
/// # }
/// ```
#[derive(Clone, Debug)]
pub struct MeshObjFile {
    name: String,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Option<Vec<Vec2>>,
    indices: Vec<u32>,
    parts: Vec<MeshPart>,
    materials: Vec<Material>,
    warnings: Vec<ObjWarning>,
    stats: ObjStats,
}

/// Interleaved vertex data for one vertex buffer: per vertex `position` (3 floats),
/// `normal` (3 floats) and, only if the mesh has UVs, `uv` (2 floats).
#[derive(Clone, Debug, PartialEq)]
pub struct Interleaved {
    /// `stride / 4` floats per vertex.
    pub data: Vec<f32>,
    /// Bytes per vertex: 24, or 32 with UVs.
    pub stride: u32,
    /// Byte offset of the UV in a vertex (24), or `None` without UVs.
    pub uv_offset: Option<u32>,
}

impl Interleaved {
    /// Byte offset of the position in a vertex.
    pub const POSITION_OFFSET: u32 = 0;
    /// Byte offset of the normal in a vertex.
    pub const NORMAL_OFFSET: u32 = 12;
}

impl MeshObjFile {
    /// Loads the `.obj` file at `path` and the material libraries it names (relative to
    /// its folder). This is the slide's constructor: `MeshObjFile::new("house.obj")?`.
    pub fn new(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let options = ObjOptions {
            material_dir: Some(path.parent().unwrap_or(Path::new("")).to_path_buf()),
            ..Default::default()
        };
        Self::with_options(path, &options)
    }

    /// Like [`MeshObjFile::new`], with options.
    pub fn with_options(path: impl AsRef<Path>, options: &ObjOptions) -> Result<Self> {
        let path = path.as_ref();
        let started = Instant::now();
        let bytes = std::fs::read(path).map_err(|source| Error::Io {
            action: "cannot read OBJ file",
            path: path.into(),
            source,
        })?;
        let mut mesh = Self::from_bytes(&bytes, &path.display().to_string(), options)?;
        mesh.stats.load_time = started.elapsed();
        Ok(mesh)
    }

    /// Reads an OBJ from any reader; `name` names it in messages.
    pub fn from_reader(mut reader: impl std::io::Read, name: &str, options: &ObjOptions) -> Result<Self> {
        let mut bytes = Vec::new();
        reader.read_to_end(&mut bytes).map_err(|source| Error::Io {
            action: "cannot read OBJ data",
            path: name.into(),
            source,
        })?;
        Self::from_bytes(&bytes, name, options)
    }

    /// Reads an OBJ held in memory. The bytes need not be UTF-8 (bad bytes are reported
    /// with their line); `name` names the data in messages.
    pub fn from_bytes(bytes: &[u8], name: &str, options: &ObjOptions) -> Result<Self> {
        let started = Instant::now();
        let mut warnings = Warnings::new();
        let raw = parse::scan(bytes, name, &mut warnings)?;
        let materials = load_materials(&raw, name, options, &mut warnings)?;
        let mut mesh = build(raw, name, materials, options, &mut warnings)?;
        mesh.warnings = warnings.finish(name);
        mesh.stats.load_time = started.elapsed();
        Ok(mesh)
    }

    /// The file name given when loading.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Position of each GPU vertex.
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }
    /// Unit normal of each GPU vertex (from the file, normalised, or computed).
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }
    /// Texture coordinate of each GPU vertex as written in the file (v points up, so a
    /// shader sampling an image whose row 0 is its top uses `1 - v`), or `None` if no face
    /// has UVs: a lesson may then project its own.
    pub fn uvs(&self) -> Option<&[Vec2]> {
        self.uvs.as_deref()
    }
    /// Three indices per triangle into the vertex arrays, counter-clockwise as in the file.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }
    /// The draw calls: runs of triangles with one object, group and material.
    pub fn parts(&self) -> &[MeshPart] {
        &self.parts
    }
    /// Materials of all `mtllib` files, in file order.
    pub fn materials(&self) -> &[Material] {
        &self.materials
    }
    /// What was skipped or repaired while loading.
    pub fn warnings(&self) -> &[ObjWarning] {
        &self.warnings
    }
    /// Counts, bounds, surface area, load time.
    pub fn stats(&self) -> &ObjStats {
        &self.stats
    }

    /// The vertices interleaved for one vertex buffer, with only the attributes present.
    /// The attribute arrays are checked for equal lengths first, so a bug can never upload
    /// a buffer whose last vertices read past the end of an array.
    pub fn interleaved(&self) -> Result<Interleaved> {
        let n = self.positions.len();
        let uv_len = self.uvs.as_ref().map(Vec::len);
        if self.normals.len() != n || uv_len.is_some_and(|l| l != n) {
            return Err(Error::Obj {
                path: self.name.clone(),
                line: None,
                message: format!(
                    "attribute arrays differ in length: {n} positions, {} normals, {} UVs",
                    self.normals.len(),
                    uv_len.unwrap_or(0)
                ),
            });
        }
        let floats = if self.uvs.is_some() { 8 } else { 6 };
        let mut data = Vec::with_capacity(n * floats);
        for i in 0..n {
            data.extend_from_slice(&self.positions[i].to_array());
            data.extend_from_slice(&self.normals[i].to_array());
            if let Some(uvs) = &self.uvs {
                data.extend_from_slice(&uvs[i].to_array());
            }
        }
        Ok(Interleaved { data, stride: floats as u32 * 4, uv_offset: self.uvs.as_ref().map(|_| 24) })
    }
}

/// Reads `.mtl` text held in memory (`path` names it in messages and gives the folder that
/// texture names are relative to): the materials, and the warnings for what was skipped.
/// [`MeshObjFile`] calls the same code for every `mtllib`.
pub fn load_mtl_bytes(bytes: &[u8], path: &Path) -> Result<(Vec<Material>, Vec<ObjWarning>)> {
    let mut warnings = Warnings::new();
    let materials = mtl::load_library_bytes(bytes, path, &mut warnings)?;
    Ok((materials, warnings.finish(&path.display().to_string())))
}

impl FromStr for MeshObjFile {
    type Err = Error;

    /// Reads OBJ text (named `<string>` in messages); `mtllib` is skipped with a warning.
    fn from_str(text: &str) -> Result<Self> {
        Self::from_bytes(text.as_bytes(), "<string>", &ObjOptions::default())
    }
}

/// Loads every `mtllib` file. `mtllib a.mtl b.mtl` names two files (tobj reads one file
/// called `a.mtl b.mtl`); a name with spaces is taken whole if such a file exists.
fn load_materials(raw: &RawObj, name: &str, options: &ObjOptions, warnings: &mut Warnings) -> Result<Vec<Material>> {
    let mut materials = Vec::new();
    for (line, rest) in &raw.mtllibs {
        let Some(dir) = &options.material_dir else {
            warnings.push(
                name,
                Some(*line),
                format!("material library `{rest}` skipped: no folder to look in (data read from memory)"),
            );
            continue;
        };
        let whole = dir.join(rest);
        let files: Vec<PathBuf> =
            if whole.is_file() { vec![whole] } else { rest.split_ascii_whitespace().map(|f| dir.join(f)).collect() };
        for file in files {
            materials.extend(mtl::load_library(&file, name, *line, warnings)?);
        }
    }
    Ok(materials)
}

/// A fast hasher for the integer keys of the vertex map (the standard SipHash protects
/// against adversarial keys, which costs time; the worst case here is a slow load).
#[derive(Default)]
struct FxHasher(u64);

impl Hasher for FxHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(u64::from(i));
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// Triangulates, computes normals, builds GPU vertices and parts.
fn build(
    raw: RawObj,
    name: &str,
    materials: Vec<Material>,
    options: &ObjOptions,
    warnings: &mut Warnings,
) -> Result<MeshObjFile> {
    // Step 1: triangulate every face (corner numbers into raw.corners) and keep its Newell
    // vector for the normals.
    let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(raw.corners.len());
    let mut newell = Vec::with_capacity(raw.faces.len());
    let mut face_of_triangle_end = Vec::with_capacity(raw.faces.len());
    let mut points: Vec<DVec3> = Vec::new();
    let mut concave = 0;
    let pos = |c: u32| DVec3::from(Vec3::from_array(raw.positions[raw.corners[c as usize].v as usize]));
    for f in &raw.faces {
        let base = f.first;
        if f.count == 3 {
            let (a, b, c) = (pos(base), pos(base + 1), pos(base + 2));
            newell.push((b - a).cross(c - a));
            triangles.push([base, base + 1, base + 2]);
        } else {
            points.clear();
            points.extend((base..base + f.count).map(pos));
            let t = triangulate(&points);
            if f.count as usize > MAX_CONCAVE_CORNERS && !matches!(t.method, Method::ConvexFan | Method::Degenerate) {
                return Err(Error::Obj {
                    path: name.into(),
                    line: Some(f.line as usize),
                    message: format!(
                        "a concave face of {} corners: parvo cuts concave faces of at most {MAX_CONCAVE_CORNERS}",
                        f.count
                    ),
                });
            }
            match t.method {
                Method::EarClipping => concave += 1,
                Method::SelfIntersecting => {
                    concave += 1;
                    warnings.push(
                        name,
                        Some(f.line as usize),
                        "the face crosses itself; it was cut as well as possible",
                    );
                }
                _ => {}
            }
            newell.push(t.newell);
            triangles.extend(t.triangles.iter().map(|tri| tri.map(|i| base + i)));
        }
        face_of_triangle_end.push(triangles.len());
    }

    // Step 2: a normal for every corner.
    let (normal_table, corner_normal) = normals::corner_normals(&raw, &newell, options.crease_angle_degrees);

    // Step 3: UVs are kept only if some corner has one; corners without get (0, 0).
    let with_uv = raw.corners.iter().filter(|c| c.vt != MISSING).count();
    let has_uvs = with_uv > 0;
    if has_uvs && with_uv < raw.corners.len() {
        let line = raw
            .faces
            .iter()
            .find(|f| raw.corners[f.first as usize..(f.first + f.count) as usize].iter().any(|c| c.vt == MISSING))
            .map(|f| f.line as usize);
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

    // Step 4: one GPU vertex per distinct (position, uv, normal) triple.
    let mut map: FastMap<(u32, u32, u32), u32> = FastMap::default();
    map.reserve(raw.positions.len() * 2);
    let mut positions = Vec::with_capacity(raw.positions.len());
    let mut normals = Vec::with_capacity(raw.positions.len());
    let mut uvs = Vec::with_capacity(if has_uvs { raw.positions.len() } else { 0 });
    let mut gpu_of_corner = vec![0u32; raw.corners.len()];
    for (ci, c) in raw.corners.iter().enumerate() {
        let key = (c.v, if has_uvs { c.vt } else { MISSING }, corner_normal[ci]);
        let next = positions.len() as u32;
        let id = *map.entry(key).or_insert(next);
        if id == next {
            positions.push(Vec3::from_array(raw.positions[c.v as usize]));
            normals.push(normal_table[corner_normal[ci] as usize]);
            if has_uvs {
                uvs.push(if c.vt == MISSING { Vec2::ZERO } else { Vec2::from_array(raw.texcoords[c.vt as usize]) });
            }
        }
        gpu_of_corner[ci] = id;
    }

    // Step 5: indices, parts, statistics.
    let material_of_name: HashMap<&str, usize> =
        materials.iter().enumerate().rev().map(|(i, m)| (m.name.as_str(), i)).collect();
    let mut resolved = Vec::with_capacity(raw.material_names.len());
    for (i, n) in raw.material_names.iter().enumerate() {
        let m = material_of_name.get(n.as_str()).copied();
        if m.is_none() {
            let line = raw.faces.iter().find(|f| f.material == i as u32).map(|f| f.line as usize);
            warnings.push(
                name,
                line,
                format!("material `{n}` is used but not defined in any `mtllib`; it draws in a default colour"),
            );
        }
        resolved.push(m);
    }
    let mut indices = Vec::with_capacity(triangles.len() * 3);
    let mut parts: Vec<MeshPart> = Vec::new();
    let mut surface_area = 0.0f64;
    let mut start = 0;
    let (mut objects, mut groups) = (vec![false; raw.objects.len()], vec![false; raw.groups.len()]);
    for (fi, f) in raw.faces.iter().enumerate() {
        let end = face_of_triangle_end[fi];
        let material = if f.material == MISSING { None } else { resolved[f.material as usize] };
        let same = parts.last().is_some_and(|p| {
            p.object == raw.objects[f.object as usize]
                && p.group == raw.groups[f.group as usize]
                && p.material == material
        });
        if !same {
            parts.push(MeshPart {
                object: raw.objects[f.object as usize].clone(),
                group: raw.groups[f.group as usize].clone(),
                material,
                first_index: indices.len() as u32,
                index_count: 0,
            });
        }
        objects[f.object as usize] = true;
        groups[f.group as usize] = true;
        for tri in &triangles[start..end] {
            let [a, b, c] = tri.map(|ci| gpu_of_corner[ci as usize]);
            indices.extend_from_slice(&[a, b, c]);
            let (pa, pb, pc) =
                (positions[a as usize].as_dvec3(), positions[b as usize].as_dvec3(), positions[c as usize].as_dvec3());
            surface_area += 0.5 * (pb - pa).cross(pc - pa).length();
        }
        if let Some(p) = parts.last_mut() {
            p.index_count += ((end - start) * 3) as u32;
        }
        start = end;
    }
    let (bounds_min, bounds_max) =
        positions.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let stats = ObjStats {
        positions: raw.positions.len(),
        texcoords: raw.texcoords.len(),
        normals: raw.normals.len(),
        faces: raw.faces.len(),
        vertices: positions.len(),
        triangles: indices.len() / 3,
        objects: objects.iter().filter(|&&o| o).count(),
        groups: groups.iter().filter(|&&g| g).count(),
        bounds_min,
        bounds_max,
        surface_area,
        concave_faces: concave,
        load_time: Duration::ZERO,
    };
    Ok(MeshObjFile {
        name: name.to_string(),
        positions,
        normals,
        uvs: has_uvs.then_some(uvs),
        indices,
        parts,
        materials,
        warnings: Vec::new(),
        stats,
    })
}
