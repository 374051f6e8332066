//! # Benchmark: loading OBJ files that look like real ones, MeshObjFile against bare tobj
//!
//! **Slides:** Part 3, "Mesh import" [Импорт mesh-ей]. Not a lesson: the measurement behind
//! the table in `docs/mesh_obj.md` and the README (`make bench`; not part of `make test`).
//!
//! It writes three classes of generated files, each at about 100 k, 1 M and 2 M triangles,
//! into `out/bench/` (deterministic: the same bytes on every machine):
//!
//! - **scan**: what a 3D scanner or photogrammetry writes: `v x y z` with six decimals and
//!   `f a b c` triangles only, no UVs, no normals (so the loader computes them, the
//!   expensive step for such files), vertices in a shuffled order (faces jump around the
//!   vertex list as in a reconstructed mesh). A bumpy torus, so every vertex has six faces.
//! - **modelled**: what Blender's exporter writes for a game asset: eight objects (`o`),
//!   two materials each (`usemtl`, one `mtllib`), `s 1`/`s 0`, `v/vt/vn` quads; half the
//!   objects smooth (one `vn` per position), half flat (one `vn` per face), UV seams.
//! - **awkward**: what hand-written or old exporters write: n-gons of 4 to 10 corners, one
//!   in ten concave (a notch), `v/vt` corners with negative (relative) indices written
//!   right after their vertices, comments, blank lines, tabs, numbers in exponent form,
//!   `g` and `s` statements, and CRLF line ends.
//!
//! Each file is read into memory once and loaded from memory `--runs` times (the disk is not
//! measured) by three loaders, taking turns: `MeshObjFile::from_bytes` serial, the same with
//! `ObjOptions::threads` (parallel parsing), and bare `tobj::load_obj_buf` with
//! `GPU_LOAD_OPTIONS` (`single_index` + `triangulate`), which neither validates nor computes
//! normals. It prints the best time of the runs (the one least disturbed by other work on the
//! machine; the CSV has the median too) as MB/s and triangles/s, the ratio to tobj, parvo's
//! time split by step (of its best run), and the peak resident memory of each loader,
//! measured in a child process that loads the file from disk and reads its own peak
//! (`VmHWM` in `/proc/self/status`): this program runs itself with a hidden flag for that.
//!
//! `--file PATH` adds files written by other people. Two are used whenever they are
//! installed: the Stanford bunny from Debian's `glmark2-data`
//! (`/usr/share/glmark2/models/bunny.obj`, a scan: 34 835 positions, 69 666 triangles, no
//! normals) and `WusonOBJ.obj` from `assimp-testmodels` (a MilkShape 3D export with
//! `v/vt/vn` corners, 3 732 triangles).
//!
//! Tables go to stdout, progress to stderr; `obj_load.csv` and `obj_load.md` go to `--out`
//! (default `out/report/`). Run it in release: `make bench`, or
//! `cargo run --release --example bench_obj_load -- --help`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use parvo::measure::rng::Rng;
use parvo::measure::stats::median;
use parvo::mesh_obj::{MeshObjFile, ObjOptions};

/// Real files, used where installed: the Stanford bunny (a scan, positions and triangles;
/// Debian 12 `apt-get install glmark2-data`) and a MilkShape 3D export with `v/vt/vn`
/// (`apt-get install assimp-testmodels`).
const SYSTEM_FILES: &[&str] = &["/usr/share/glmark2/models/bunny.obj", "/usr/share/assimp/models/OBJ/WusonOBJ.obj"];

/// The three kinds of generated file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Class {
    /// Positions and triangles only, shuffled vertex order (a scanned mesh).
    Scan,
    /// `v/vt/vn` quads, several objects and materials (a modelled asset).
    Modelled,
    /// N-gons, some concave, negative indices, comments, blank lines, CRLF.
    Awkward,
}

/// Sizes of the generated files, in triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Size {
    /// About 100 000 triangles.
    #[value(name = "100k")]
    K100,
    /// About 1 000 000 triangles.
    #[value(name = "1m")]
    M1,
    /// About 2 000 000 triangles.
    #[value(name = "2m")]
    M2,
}

impl Size {
    fn triangles(self) -> usize {
        match self {
            Size::K100 => 100_000,
            Size::M1 => 1_000_000,
            Size::M2 => 2_000_000,
        }
    }
    fn label(self) -> &'static str {
        match self {
            Size::K100 => "100k",
            Size::M1 => "1m",
            Size::M2 => "2m",
        }
    }
}

/// The loaders compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Loader {
    /// `MeshObjFile`, one thread.
    Serial,
    /// `MeshObjFile` with `ObjOptions::threads`.
    Parallel,
    /// `tobj::load_obj` with `GPU_LOAD_OPTIONS`.
    Tobj,
}

impl Loader {
    const ALL: [Loader; 3] = [Loader::Serial, Loader::Parallel, Loader::Tobj];
    fn name(self) -> &'static str {
        match self {
            Loader::Serial => "MeshObjFile",
            Loader::Parallel => "MeshObjFile parallel",
            Loader::Tobj => "tobj",
        }
    }
}

/// Benchmark: MeshObjFile (serial and parallel) against bare tobj on OBJ files that look like
/// real ones.
#[derive(clap::Parser, Debug)]
#[command(about = "Benchmark: MeshObjFile (serial and parallel) against bare tobj on generated and real OBJ files")]
struct Args {
    /// Classes of generated file (comma-separated).
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Class::Scan, Class::Modelled, Class::Awkward])]
    class: Vec<Class>,
    /// Sizes of generated file (comma-separated).
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Size::K100, Size::M1, Size::M2])]
    size: Vec<Size>,
    /// More OBJ files to measure, as they are (real files written by other people).
    #[arg(long, value_name = "PATH")]
    file: Vec<PathBuf>,
    /// Timed loads per loader and file; the best is reported (and the median in the CSV).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=100))]
    runs: u32,
    /// Threads for the parallel loader (default: the cores of this machine, at least 2).
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=256))]
    threads: Option<u32>,
    /// Skip the peak-memory measurement (one child process per file and loader).
    #[arg(long)]
    no_memory: bool,
    /// Folder for the generated OBJ files.
    #[arg(long, default_value = "out/bench", value_name = "DIR")]
    dir: PathBuf,
    /// Folder the CSV and Markdown tables are written to.
    #[arg(long, default_value = "out/report", value_name = "DIR")]
    out: PathBuf,
    /// Internal: load `--memory-file` once with this loader and print the peak memory.
    #[arg(long, value_enum, hide = true)]
    memory_child: Option<Loader>,
    /// Internal: the file for `--memory-child`.
    #[arg(long, hide = true)]
    memory_file: Option<PathBuf>,
}

// ===== Generated files =====

/// A point on a torus (radii `big`, `small`) at angles `u`, `v` (in turns), pushed along
/// its normal by `bump`; and that normal.
fn torus(u: f64, v: f64, big: f64, small: f64, bump: f64) -> ([f64; 3], [f64; 3]) {
    let (a, b) = (u * std::f64::consts::TAU, v * std::f64::consts::TAU);
    let n = [a.cos() * b.cos(), a.sin() * b.cos(), b.sin()];
    let r = small + bump;
    let c = [a.cos() * big, a.sin() * big, 0.0];
    ([c[0] + r * n[0], c[1] + r * n[1], c[2] + r * n[2]], n)
}

/// A bumpy surface, like scanned stone: a sum of a few sines.
fn bumps(u: f64, v: f64) -> f64 {
    let t = std::f64::consts::TAU;
    0.03 * (u * t * 7.0).sin() * (v * t * 5.0).cos() + 0.012 * (u * t * 31.0 + v * t * 17.0).sin()
}

/// Scan-like: a bumpy torus of `w`×`h` cells, two triangles each, the diagonal chosen at
/// random; vertices written in a random order, each triangle's corners rotated at random.
fn scan_obj(triangles: usize) -> Vec<u8> {
    let h = ((triangles / 4) as f64).sqrt().round().max(2.0) as usize;
    let w = (triangles / 2).div_ceil(h);
    let mut rng = Rng(0x5ca1_ab1e);
    // order[k] = the 1-based line number in the file of grid vertex k.
    let mut order: Vec<usize> = (0..w * h).collect();
    for i in (1..order.len()).rev() {
        order.swap(i, rng.below(i + 1));
    }
    let mut slot = vec![0usize; w * h];
    for (line, &k) in order.iter().enumerate() {
        slot[k] = line + 1;
    }
    let mut s = String::with_capacity(w * h * 34 + triangles * 24);
    s.push_str("# generated by parvo's bench_obj_load: a scan-like mesh (positions and triangles)\n");
    for &k in &order {
        let (u, v) = ((k % w) as f64 / w as f64, (k / w) as f64 / h as f64);
        let (p, _) = torus(u, v, 1.0, 0.35, bumps(u, v));
        let _ = writeln!(s, "v {:.6} {:.6} {:.6}", p[0], p[1], p[2]);
    }
    let id = |x: usize, y: usize| slot[(y % h) * w + (x % w)];
    for y in 0..h {
        for x in 0..w {
            let (a, b, c, d) = (id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1));
            let tris = if rng.below(2) == 0 { [[a, b, c], [a, c, d]] } else { [[a, b, d], [b, c, d]] };
            for t in tris {
                let r = rng.below(3);
                let _ = writeln!(s, "f {} {} {}", t[r], t[(r + 1) % 3], t[(r + 2) % 3]);
            }
        }
    }
    s.into_bytes()
}

/// Modelled: eight tori of quads, like a Blender export. Objects 0, 2, 4, 6 are smooth
/// (`s 1`, one normal per position), 1, 3, 5, 7 flat (`s 0`, one normal per face). The UV
/// grid has one more column and row than the positions (the seam), so seam positions
/// become two or four GPU vertices.
fn modelled_obj(triangles: usize, mtl_name: &str) -> Vec<u8> {
    const OBJECTS: usize = 8;
    let quads = triangles / 2 / OBJECTS;
    let h = ((quads / 2) as f64).sqrt().round().max(2.0) as usize;
    let w = quads.div_ceil(h);
    let mut s = String::with_capacity(OBJECTS * (w + 1) * (h + 1) * 90 + triangles * 40);
    s.push_str("# Blender-like export, generated by parvo's bench_obj_load\n");
    let _ = writeln!(s, "mtllib {mtl_name}");
    let (mut nv, mut nt, mut nn) = (0usize, 0usize, 0usize);
    for o in 0..OBJECTS {
        let smooth = o % 2 == 0;
        let (ox, oy) = ((o % 4) as f64 * 3.0, (o / 4) as f64 * 3.0);
        let _ = writeln!(s, "o Torus.{o:03}");
        for y in 0..h {
            for x in 0..w {
                let (p, _) = torus(x as f64 / w as f64, y as f64 / h as f64, 1.0, 0.3 + 0.02 * o as f64, 0.0);
                let _ = writeln!(s, "v {:.6} {:.6} {:.6}", p[0] + ox, p[1] + oy, p[2]);
            }
        }
        for y in 0..=h {
            for x in 0..=w {
                let _ = writeln!(s, "vt {:.6} {:.6}", x as f64 / w as f64, y as f64 / h as f64);
            }
        }
        if smooth {
            for y in 0..h {
                for x in 0..w {
                    let (_, n) = torus(x as f64 / w as f64, y as f64 / h as f64, 1.0, 0.3, 0.0);
                    let _ = writeln!(s, "vn {:.4} {:.4} {:.4}", n[0], n[1], n[2]);
                }
            }
        } else {
            for y in 0..h {
                for x in 0..w {
                    let (_, n) = torus((x as f64 + 0.5) / w as f64, (y as f64 + 0.5) / h as f64, 1.0, 0.3, 0.0);
                    let _ = writeln!(s, "vn {:.4} {:.4} {:.4}", n[0], n[1], n[2]);
                }
            }
        }
        let _ = writeln!(s, "s {}", if smooth { 1 } else { 0 });
        let pos = |x: usize, y: usize| nv + (y % h) * w + (x % w) + 1;
        let uv = |x: usize, y: usize| nt + y * (w + 1) + x + 1;
        for y in 0..h {
            if y == 0 || y == h / 2 {
                let _ = writeln!(s, "usemtl Material.{:03}", o * 2 + usize::from(y > 0));
            }
            for x in 0..w {
                let c = [(x, y), (x + 1, y), (x + 1, y + 1), (x, y + 1)];
                s.push('f');
                for (cx, cy) in c {
                    let n = if smooth { nn + (cy % h) * w + (cx % w) + 1 } else { nn + y * w + x + 1 };
                    let _ = write!(s, " {}/{}/{}", pos(cx, cy), uv(cx, cy), n);
                }
                s.push('\n');
            }
        }
        nv += w * h;
        nt += (w + 1) * (h + 1);
        nn += w * h;
    }
    s.into_bytes()
}

/// The `.mtl` file the modelled class names.
fn modelled_mtl() -> String {
    let mut s = String::from("# materials for the modelled benchmark file\n");
    for m in 0..16 {
        let g = m as f32 / 16.0;
        let _ = writeln!(
            s,
            "newmtl Material.{m:03}\nNs 250.0\nKa 1.0 1.0 1.0\nKd {g:.6} 0.4 0.6\nKs 0.5 0.5 0.5\nillum 2\n"
        );
    }
    s
}

/// Awkward: a bumpy height field written row by row. Each row of vertices (and UVs) is
/// followed by the faces between it and the previous row, with negative indices. A face is
/// a run of 1 to 4 cells: a polygon of 4 to 10 corners (not planar, with nearly straight
/// corners along its edges); one run in ten of two or more cells has a notch in its top edge
/// (one extra vertex), which makes it concave. Comments, blank lines, tabs, exponents, `g`
/// and `s` statements, CRLF.
fn awkward_obj(triangles: usize) -> Vec<u8> {
    let h = ((triangles / 4) as f64).sqrt().round().max(2.0) as usize;
    let w = (triangles / 2).div_ceil(h);
    let mut rng = Rng(0xa3e7_0b1d);
    let mut s = String::with_capacity((w + 1) * (h + 1) * 60 + triangles * 40);
    s.push_str(
        "# awkward OBJ, generated by parvo's bench_obj_load\r\n# n-gons, concave faces, relative indices\r\n\r\n",
    );
    let height = |x: usize, y: usize| bumps(x as f64 / w as f64, y as f64 / h as f64) * 20.0;
    let number = |s: &mut String, value: f64, k: usize| {
        // One number in seven in exponent form, as some C programs print them.
        if k % 7 == 3 {
            let _ = write!(s, "{value:e}");
        } else {
            let _ = write!(s, "{value:.5}");
        }
    };
    let vertex = |s: &mut String, x: f64, y: f64, z: f64, k: usize| {
        s.push_str(if k.is_multiple_of(5) { "v\t" } else { "v " });
        number(s, x, k);
        s.push(' ');
        number(s, y, k + 1);
        s.push(' ');
        number(s, z, k + 2);
        s.push_str("\r\n");
        let _ = write!(s, "vt {:.5} {:.5}\r\n", x / w as f64, z / h as f64);
    };
    // `written` counts the vertices so far; relative index -k is written[-k].
    let mut written = 0usize;
    for x in 0..=w {
        vertex(&mut s, x as f64, height(x, 0), 0.0, written);
        written += 1;
    }
    for y in 1..=h {
        if y % 64 == 1 {
            let _ = write!(s, "\r\ng band_{}\r\ns {}\r\n", y / 64, if (y / 64) % 3 == 2 { "off" } else { "1" });
        }
        if y % 8 == 0 {
            let _ = write!(s, "# row {y} of {h}\r\n");
        }
        let row = written; // index (0-based) of vertex (0, y)
        for x in 0..=w {
            vertex(&mut s, x as f64, height(x, y), y as f64, written);
            written += 1;
        }
        // 0-based index of grid vertex (x, y') for y' in {y - 1, y}.
        let at = |x: usize, top: bool| if top { row + x } else { row - (w + 1) + x };
        let mut x = 0;
        while x < w {
            let k = (1 + rng.below(4)).min(w - x);
            let mut corners: Vec<usize> = (x..=x + k).map(|i| at(i, false)).collect();
            let notch = k >= 2 && rng.below(10) == 0;
            if notch {
                // The notch vertex: in the middle of the run, pushed 60 % into the cells.
                let mx = x as f64 + k as f64 / 2.0;
                let my = y as f64 - 0.6;
                vertex(&mut s, mx, height(x + k / 2, y) * 0.5, my, written);
                written += 1;
                corners.push(at(x + k, true));
                corners.push(written - 1);
                corners.push(at(x, true));
            } else {
                corners.extend((x..=x + k).rev().map(|i| at(i, true)));
            }
            s.push('f');
            for c in corners {
                let rel = written - c; // 1 = the last vertex written
                let _ = write!(s, " -{rel}/-{rel}");
            }
            s.push_str("\r\n");
            x += k;
        }
        if y % 8 == 0 {
            s.push_str("\r\n");
        }
        let _ = rng.unit();
    }
    s.into_bytes()
}

// ===== Measuring =====

/// Writes `bytes` to `path` atomically (parvo's writer: temporary file, then a rename) and
/// says so on stderr.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    parvo::lesson::write_bytes(path, bytes).map_err(|e| e.to_string())
}

/// What one load produced, to check that the loaders agree on the triangle count.
struct Loaded {
    triangles: usize,
    steps: Vec<(&'static str, f64)>,
}

fn parvo_options(path: &Path, threads: usize) -> ObjOptions {
    ObjOptions { material_dir: path.parent().map(Path::to_path_buf), threads, ..Default::default() }
}

fn load_once(loader: Loader, bytes: &[u8], path: &Path, threads: usize) -> Result<Loaded, String> {
    match loader {
        Loader::Serial | Loader::Parallel => {
            let t = if loader == Loader::Serial { 1 } else { threads };
            let name = path.display().to_string();
            let mesh = MeshObjFile::from_bytes(bytes, &name, &parvo_options(path, t)).map_err(|e| e.to_string())?;
            let s = mesh.stats();
            let ms = |d: Duration| d.as_secs_f64() * 1e3;
            let steps = vec![
                ("scan", ms(s.steps.scan)),
                ("materials", ms(s.steps.materials)),
                ("triangulate", ms(s.steps.triangulate)),
                ("normals", ms(s.steps.normals)),
                ("vertices", ms(s.steps.vertices)),
                ("parts", ms(s.steps.parts)),
            ];
            Ok(Loaded { triangles: s.triangles, steps })
        }
        Loader::Tobj => {
            let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
            let (models, _) =
                tobj::load_obj_buf(&mut &bytes[..], &tobj::GPU_LOAD_OPTIONS, |p| tobj::load_mtl(dir.join(p)))
                    .map_err(|e| format!("tobj: {e}"))?;
            Ok(Loaded { triangles: models.iter().map(|m| m.mesh.indices.len() / 3).sum(), steps: Vec::new() })
        }
    }
}

/// The peak resident memory of this process so far, from Linux's `/proc/self/status`.
fn peak_rss_bytes() -> Result<u64, String> {
    let status = std::fs::read_to_string("/proc/self/status").map_err(|e| format!("/proc/self/status: {e}"))?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).ok_or("no VmHWM in /proc/self/status")?;
    let kib: u64 = line.split_whitespace().nth(1).and_then(|v| v.parse().ok()).ok_or("bad VmHWM line")?;
    Ok(kib * 1024)
}

/// The child side of the memory measurement: load `path` from disk once, as an application
/// would, and print the peak memory and the size of what a GPU upload needs.
fn memory_child(loader: Loader, path: &Path, threads: usize) -> Result<(), String> {
    let before = peak_rss_bytes()?;
    let gpu_bytes = match loader {
        Loader::Serial | Loader::Parallel => {
            let t = if loader == Loader::Serial { 1 } else { threads };
            let m = MeshObjFile::with_options(path, &parvo_options(path, t)).map_err(|e| e.to_string())?;
            let per_vertex = if m.uvs().is_some() { 32 } else { 24 };
            m.positions().len() * per_vertex + m.indices().len() * 4
        }
        Loader::Tobj => {
            let (models, _) = tobj::load_obj(path, &tobj::GPU_LOAD_OPTIONS).map_err(|e| format!("tobj: {e}"))?;
            models
                .iter()
                .map(|m| {
                    (m.mesh.positions.len() + m.mesh.normals.len() + m.mesh.texcoords.len()) * 4
                        + m.mesh.indices.len() * 4
                })
                .sum()
        }
    };
    println!("memory {before} {} {gpu_bytes}", peak_rss_bytes()?);
    Ok(())
}

/// Peak memory of one loader on one file: (peak before loading, peak, GPU bytes).
fn measure_memory(loader: Loader, path: &Path, threads: usize) -> Result<(u64, u64, u64), String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this program: {e}"))?;
    let kind = match loader {
        Loader::Serial => "serial",
        Loader::Parallel => "parallel",
        Loader::Tobj => "tobj",
    };
    let out = std::process::Command::new(exe)
        .args(["--memory-child", kind, "--threads", &threads.max(2).to_string(), "--memory-file"])
        .arg(path)
        .output()
        .map_err(|e| format!("cannot run the memory child: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find_map(|l| l.strip_prefix("memory ")).ok_or_else(|| {
        format!("the memory child failed on {}: {}", path.display(), String::from_utf8_lossy(&out.stderr).trim())
    })?;
    let v: Vec<u64> = line.split(' ').filter_map(|x| x.parse().ok()).collect();
    match v[..] {
        [a, b, c] => Ok((a, b, c)),
        _ => Err(format!("cannot read the memory child's line `{line}`")),
    }
}

/// Everything measured for one file.
struct FileResult {
    label: String,
    bytes: usize,
    triangles: usize,
    /// Best milliseconds per loader, in `Loader::ALL` order.
    ms: [f64; 3],
    /// Median milliseconds per loader.
    median_ms: [f64; 3],
    /// Milliseconds per step of the serial loader's best run.
    steps: Vec<(&'static str, f64)>,
    /// (peak before loading, peak, GPU bytes) per loader, if measured.
    memory: Option<[(u64, u64, u64); 3]>,
}

fn measure(label: &str, path: &Path, args: &Args, threads: usize) -> Result<FileResult, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let runs = args.runs as usize;
    let mut times: [Vec<f64>; 3] = Default::default();
    let mut steps: Vec<Vec<(&'static str, f64)>> = Vec::new();
    let mut triangles = [0usize; 3];
    for run in 0..runs {
        eprintln!("  {label}: run {} of {runs}", run + 1);
        for (i, loader) in Loader::ALL.into_iter().enumerate() {
            let t = Instant::now();
            let loaded = load_once(loader, &bytes, path, threads)?;
            times[i].push(t.elapsed().as_secs_f64() * 1e3);
            triangles[i] = loaded.triangles;
            if loader == Loader::Serial {
                steps.push(loaded.steps);
            }
        }
    }
    if triangles[0] != triangles[1] {
        return Err(format!(
            "{label}: serial and parallel loads differ: {} and {} triangles",
            triangles[0], triangles[1]
        ));
    }
    let best_run = (0..runs).min_by(|&a, &b| times[0][a].total_cmp(&times[0][b])).unwrap_or(0);
    let best_steps = steps.swap_remove(best_run);
    let memory = if args.no_memory {
        None
    } else {
        eprintln!("  {label}: peak memory (one child process per loader)");
        let mut m = [(0, 0, 0); 3];
        for (i, loader) in Loader::ALL.into_iter().enumerate() {
            m[i] = measure_memory(loader, path, threads)?;
        }
        Some(m)
    };
    Ok(FileResult {
        label: label.to_string(),
        bytes: bytes.len(),
        triangles: triangles[0],
        ms: [0, 1, 2].map(|i| times[i].iter().copied().fold(f64::INFINITY, f64::min)),
        median_ms: [0, 1, 2].map(|i| median(&times[i])),
        steps: best_steps,
        memory,
    })
}

fn mb(bytes: u64) -> f64 {
    bytes as f64 / 1e6
}

/// The three Markdown tables: speed, memory, parvo's steps.
fn tables(results: &[FileResult], threads: usize, runs: u32) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Throughput, best of {runs} loads from memory (MB/s of file; M triangles/s):\n");
    let _ = writeln!(
        s,
        "| file | MB | triangles | MeshObjFile | MeshObjFile, {threads} threads | tobj | MeshObjFile / tobj | parallel speed-up |"
    );
    let _ = writeln!(s, "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for r in results {
        let size = r.bytes as f64 / 1e6;
        let cell =
            |ms: f64| format!("{:.0} ms: {:.0} MB/s, {:.2} M/s", ms, size / (ms / 1e3), r.triangles as f64 / 1e3 / ms);
        let _ = writeln!(
            s,
            "| {} | {size:.1} | {} | {} | {} | {} | {:.2}× | {:.2}× |",
            r.label,
            r.triangles,
            cell(r.ms[0]),
            cell(r.ms[1]),
            cell(r.ms[2]),
            r.ms[2] / r.ms[0],
            r.ms[0] / r.ms[1]
        );
    }
    if results.iter().any(|r| r.memory.is_some()) {
        let _ = writeln!(
            s,
            "\nPeak resident memory of a process that loads the file from disk, MB (in brackets: less the process before loading):\n"
        );
        let _ = writeln!(
            s,
            "| file | file MB | GPU vertex + index MB | goal: file + 3 × GPU | MeshObjFile | MeshObjFile, {threads} threads | tobj | process before loading |"
        );
        let _ = writeln!(s, "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
        for r in results {
            let Some(m) = r.memory else { continue };
            let gpu = m[0].2;
            // The peak, and in brackets what loading added to the process.
            let cell = |(before, peak, _): (u64, u64, u64)| {
                format!("{:.1} ({:.1})", mb(peak), mb(peak.saturating_sub(before)))
            };
            let _ = writeln!(
                s,
                "| {} | {:.1} | {:.1} | {:.1} | {} | {} | {} | {:.1} |",
                r.label,
                mb(r.bytes as u64),
                mb(gpu),
                mb(r.bytes as u64 + 3 * gpu),
                cell(m[0]),
                cell(m[1]),
                cell(m[2]),
                mb(m[0].0)
            );
        }
    }
    let _ = writeln!(s, "\nMeshObjFile (serial): where the time goes, ms per step of the best run:\n");
    let names: Vec<&str> = results.first().map(|r| r.steps.iter().map(|x| x.0).collect()).unwrap_or_default();
    let _ = writeln!(s, "| file | {} | total |", names.join(" | "));
    let _ = writeln!(s, "| --- |{}", " ---: |".repeat(names.len() + 1));
    for r in results {
        let cells: Vec<String> = r.steps.iter().map(|x| format!("{:.1}", x.1)).collect();
        let _ = writeln!(s, "| {} | {} | {:.1} |", r.label, cells.join(" | "), r.ms[0]);
    }
    s
}

fn csv(results: &[FileResult], threads: usize) -> String {
    let mut s = String::from(
        "file,bytes,triangles,loader,threads,best_ms,median_ms,mb_per_s,mtriangles_per_s,peak_rss_bytes,rss_before_bytes,gpu_bytes\n",
    );
    for r in results {
        for (i, loader) in Loader::ALL.into_iter().enumerate() {
            let t = if loader == Loader::Parallel { threads } else { 1 };
            let (before, peak, gpu) = r.memory.map_or((0, 0, 0), |m| m[i]);
            let _ = writeln!(
                s,
                "{},{},{},{},{t},{:.2},{:.2},{:.1},{:.3},{peak},{before},{gpu}",
                r.label,
                r.bytes,
                r.triangles,
                loader.name(),
                r.ms[i],
                r.median_ms[i],
                r.bytes as f64 / 1e6 / (r.ms[i] / 1e3),
                r.triangles as f64 / 1e3 / r.ms[i]
            );
        }
        for (name, ms) in &r.steps {
            let _ = writeln!(s, "{},{},{},step:{name},1,{ms:.2},,,,,,", r.label, r.bytes, r.triangles);
        }
    }
    s
}

fn run(args: &Args) -> Result<(), String> {
    let threads =
        args.threads.map_or_else(|| std::thread::available_parallelism().map_or(2, |n| n.get()).max(2), |t| t as usize);
    if let Some(loader) = args.memory_child {
        let path = args.memory_file.as_ref().ok_or("--memory-child needs --memory-file")?;
        return memory_child(loader, path, threads);
    }
    if cfg!(debug_assertions) {
        eprintln!("note: a debug build; run with `--release` for numbers worth reporting");
    }
    let mut files: Vec<(String, PathBuf)> = Vec::new();
    for &class in &args.class {
        for &size in &args.size {
            let (name, bytes) = match class {
                Class::Scan => ("scan", scan_obj(size.triangles())),
                Class::Modelled => {
                    let mtl = args.dir.join("bench_modelled.mtl");
                    write_atomic(&mtl, modelled_mtl().as_bytes())?;
                    ("modelled", modelled_obj(size.triangles(), "bench_modelled.mtl"))
                }
                Class::Awkward => ("awkward", awkward_obj(size.triangles())),
            };
            let path = args.dir.join(format!("bench_{name}_{}.obj", size.label()));
            eprintln!("generated {} ({:.1} MB)", path.display(), bytes.len() as f64 / 1e6);
            write_atomic(&path, &bytes)?;
            files.push((format!("{name} {}", size.label()), path));
        }
    }
    for p in SYSTEM_FILES.iter().map(PathBuf::from).filter(|p| p.is_file()).chain(args.file.iter().cloned()) {
        let label = p.file_name().map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into_owned());
        files.push((label, p));
    }
    let mut results = Vec::new();
    for (label, path) in &files {
        eprintln!("measuring {label} ({})", path.display());
        results.push(measure(label, path, args, threads)?);
    }
    let table = tables(&results, threads, args.runs);
    print!("{table}");
    let header = format!(
        "OBJ loading benchmark (samples/bench_obj_load.rs), {} cores reported by the OS, release: {}\n\n",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        !cfg!(debug_assertions)
    );
    for (name, text) in [("obj_load.csv", csv(&results, threads)), ("obj_load.md", header + &table)] {
        let path = args.out.join(name);
        write_atomic(&path, text.as_bytes())?;
    }
    Ok(())
}

fn main() -> ExitCode {
    let args = <Args as clap::Parser>::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
