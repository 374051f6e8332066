//! [`MeshObjFile`]: loading a Wavefront `.obj` mesh for the GPU (slides Part 3, "Импорт
//! mesh-ей", and Task #7, "Задача #7": a class whose constructor takes the path of an
//! `.obj` file and loads it).
//!
//! An OBJ file keeps three separate lists, positions (`v`), texture coordinates (`vt`) and
//! normals (`vn`), and each face corner picks one entry of each (`f 1/4/2 ...`). A GPU
//! vertex buffer has one index per vertex, so every distinct *triple* becomes one GPU
//! vertex: a cube has 8 positions but 24 vertices, because each corner touches three faces
//! with three different normals. Using the position index for the UV and normal as well is
//! a classic bug; here each corner's triple is compared with the vertices already made at
//! its position.
//!
//! Loading happens in these steps, each in its own file:
//! 1. `mesh_obj/parse.rs` (with `text.rs` for lines and numbers, `raw.rs` for what it
//!    keeps): a line scanner checks every statement and every index (with the file and
//!    line in every message, overflow-free relative indices, non-finite numbers);
//!    `parallel.rs` runs it on pieces of the file at once when [`ObjOptions::threads`] asks;
//! 2. [`triangulate`](mod@crate::mesh_obj::triangulate): faces with more than three corners
//!    are cut by ear clipping, which is correct for concave polygons (a fan is not);
//! 3. `mesh_obj/normals.rs`: normals computed where missing, smooth or flat by smoothing
//!    group or crease angle;
//! 4. `mesh_obj/vertices.rs`: triples to GPU vertices, index ranges per
//!    object/group/material, statistics.
//!
//! [`ObjStats::steps`] says how long each step took. Materials (`mtllib`/`usemtl`) are read
//! with tobj's `.mtl` parser after parvo has checked each line (see `mesh_obj/mtl.rs`). Bad
//! input never panics: it is an [`Error::Obj`] naming the file and line, or, where skipping
//! is safe, an [`ObjWarning`] returned to the caller.

pub mod gpu_mesh;
mod mtl;
mod normals;
#[cfg(feature = "obj-parallel")]
mod parallel;
pub(crate) mod parse;
mod raw;
pub(crate) mod text;
pub mod triangulate;
mod vertices;

use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::{Duration, Instant};

use glam::{Vec2, Vec3};

use crate::error::{Error, Result};
pub use mtl::{Material, TextureMap, TextureOptions};
use raw::RawObj;
use text::Warnings;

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
    /// How many pieces of the file are scanned at the same time, on rayon's thread pool
    /// (cargo feature `obj-parallel`, on by default). 1 (the default) scans on the calling
    /// thread; 0 means one piece per core. The mesh, its warnings and any error are the
    /// same for every value: pieces are cut at line ends and joined in file order. Only
    /// the scan runs in parallel; triangulation, normals and indexing stay serial. Without
    /// the feature every value scans serially.
    pub threads: usize,
}

impl Default for ObjOptions {
    fn default() -> Self {
        ObjOptions { material_dir: None, crease_angle_degrees: 60.0, threads: 1 }
    }
}

/// Where the load time went, step by step (what `bench_obj_load` reports).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadSteps {
    /// Reading the file from disk (zero when loading from memory).
    pub read: Duration,
    /// Scanning and checking every line and index (`parse.rs`, `parallel.rs`).
    pub scan: Duration,
    /// Reading the `mtllib` files.
    pub materials: Duration,
    /// Cutting faces into triangles, with each face's Newell vector if normals are needed.
    pub triangulate: Duration,
    /// Computing the normals the file does not give.
    pub normals: Duration,
    /// Making one GPU vertex per distinct (position, UV, normal) triple.
    pub vertices: Duration,
    /// Warnings for unknown materials, surface area, bounds.
    pub parts: Duration,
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
    /// Steps.
    pub steps: LoadSteps,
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
        let read = started.elapsed();
        let name = path.display().to_string();
        let scanned = ScannedFile::scan(&bytes, &name, options, true)?;
        // The text is not needed any more: freeing it now keeps the memory peak down to
        // the file or the mesh being built, not both.
        drop(bytes);
        let mut mesh = scanned.build(&name, options)?;
        mesh.stats.steps.read = read;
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
        Self::from_bytes_with(bytes, name, options, true)
    }

    /// [`MeshObjFile::from_bytes`] with the scanner's fast path on or off (off: every line
    /// through the general path), for the tests that compare the two.
    pub(crate) fn from_bytes_with(bytes: &[u8], name: &str, options: &ObjOptions, fast: bool) -> Result<Self> {
        let started = Instant::now();
        let mut mesh = ScannedFile::scan(bytes, name, options, fast)?.build(name, options)?;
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

    /// Everything the load produced except its timings, as text that differs wherever a bit
    /// differs (`{:?}` of an `f32` prints the shortest digits that read back to the same
    /// bits): two loads of the same bytes with other options that must not change the result
    /// (threads on or off, from a file or from memory) give the same string.
    pub fn content_fingerprint(&self) -> String {
        let s = &self.stats;
        let counts = (s.positions, s.texcoords, s.normals, s.faces, s.vertices, s.triangles, s.objects, s.groups);
        let measures = (s.bounds_min, s.bounds_max, s.surface_area, s.concave_faces);
        format!(
            "{:?}\n{:?}\n{:?}\n{:?}\n{:?}\n{:?}\n{:?}\n{counts:?}\n{measures:?}",
            self.positions, self.normals, self.uvs, self.indices, self.parts, self.materials, self.warnings
        )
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

/// A file scanned and checked, before triangulation and indexing.
struct ScannedFile {
    raw: RawObj,
    warnings: Warnings,
    scan_time: Duration,
}

impl ScannedFile {
    /// Step 1: scan and check the whole file, serially or in pieces.
    fn scan(bytes: &[u8], name: &str, options: &ObjOptions, fast: bool) -> Result<Self> {
        let started = Instant::now();
        let threads = match options.threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        };
        #[cfg(feature = "obj-parallel")]
        let (raw, warnings) =
            if threads > 1 { parallel::scan(bytes, name, threads, fast)? } else { parse::scan(bytes, name, fast)? };
        #[cfg(not(feature = "obj-parallel"))]
        let (raw, warnings) = {
            let _ = threads;
            parse::scan(bytes, name, fast)?
        };
        Ok(ScannedFile { raw, warnings, scan_time: started.elapsed() })
    }

    /// The other steps: materials, triangles, normals, vertices, parts.
    fn build(self, name: &str, options: &ObjOptions) -> Result<MeshObjFile> {
        let ScannedFile { raw, mut warnings, scan_time } = self;
        let mut steps = LoadSteps { scan: scan_time, ..Default::default() };
        let started = Instant::now();
        let materials = load_materials(&raw, name, options, &mut warnings)?;
        steps.materials = started.elapsed();
        let mut mesh = vertices::build(raw, name, materials, options, &mut warnings, &mut steps)?;
        mesh.warnings = warnings.finish(name);
        mesh.stats.steps = steps;
        Ok(mesh)
    }
}
