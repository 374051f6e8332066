//! # Benchmark: loading a one-million-triangle OBJ with MeshObjFile and with bare tobj
//!
//! **Slides:** Part 3, "Mesh import" [Импорт mesh-ей]. Not a lesson: a measurement for
//! `docs/mesh_obj.md`. It generates two OBJ files of a 708×708 grid (1 002 528 triangles)
//! with `v/vt/vn` corners, one written as triangles and one as quads, into `target/bench/`,
//! and loads each from memory (so the disk is not measured) five times with
//!
//! - `MeshObjFile::from_bytes`: parvo's validating scanner, ear-clipping check, vertex
//!   deduplication and statistics;
//! - `tobj::load_obj_buf` with `GPU_LOAD_OPTIONS` (single index, triangulate), which does
//!   the same deduplication but no validation beyond its own bounds checks.
//!
//! It prints the median time, MB/s and the ratio, and writes `out/report/obj_load.csv`.
//! Run it in release: `cargo run --release --example bench_obj_load`.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use parvo::mesh_obj::{MeshObjFile, ObjOptions};

/// The grid: `n`×`n` cells, so 2n² triangles; n = 708 gives just over a million.
const N: usize = 708;
const RUNS: usize = 5;

fn grid_obj(n: usize, quads: bool) -> String {
    let mut s = String::with_capacity(80 * n * n * 2);
    s.push_str("# parvo benchmark grid (samples/bench_obj_load.rs)\no grid\n");
    for y in 0..=n {
        for x in 0..=n {
            let (u, v) = (x as f32 / n as f32, y as f32 / n as f32);
            // A gentle wave, so positions and normals are not all round numbers.
            let h = 0.05 * (u * 12.0).sin() * (v * 9.0).cos();
            let _ = writeln!(s, "v {} {} {}", u * 2.0 - 1.0, h, v * 2.0 - 1.0);
        }
    }
    for y in 0..=n {
        for x in 0..=n {
            let _ = writeln!(s, "vt {} {}", x as f32 / n as f32, y as f32 / n as f32);
        }
    }
    for y in 0..=n {
        for x in 0..=n {
            let (u, v) = (x as f32 / n as f32, y as f32 / n as f32);
            let (dx, dz) = (0.6 * (u * 12.0).cos() * (v * 9.0).cos(), -0.45 * (u * 12.0).sin() * (v * 9.0).sin());
            let _ = writeln!(s, "vn {} 1 {}", -dx, -dz);
        }
    }
    let id = |x: usize, y: usize| y * (n + 1) + x + 1;
    let c = |i: usize| format!("{i}/{i}/{i}");
    for y in 0..n {
        for x in 0..n {
            let (a, b, cc, d) = (id(x, y), id(x, y + 1), id(x + 1, y + 1), id(x + 1, y));
            if quads {
                let _ = writeln!(s, "f {} {} {} {}", c(a), c(b), c(cc), c(d));
            } else {
                let _ = writeln!(s, "f {} {} {}", c(a), c(b), c(cc));
                let _ = writeln!(s, "f {} {} {}", c(a), c(cc), c(d));
            }
        }
    }
    s
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> std::process::ExitCode {
    if cfg!(debug_assertions) {
        eprintln!("note: a debug build; run with `--release` for numbers worth reporting");
    }
    let mut csv = String::from("file,bytes,triangles,loader,median_ms,mb_per_s\n");
    let dir = Path::new("target/bench");
    if let Err(e) = std::fs::create_dir_all(dir) {
        eprintln!("error: cannot create {}: {e}", dir.display());
        return std::process::ExitCode::FAILURE;
    }
    for quads in [false, true] {
        let name = if quads { "grid_1m_quads.obj" } else { "grid_1m_triangles.obj" };
        let text = grid_obj(N, quads);
        let path = dir.join(name);
        if let Err(e) = std::fs::write(&path, &text) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return std::process::ExitCode::FAILURE;
        }
        let bytes = text.into_bytes();
        let mb = bytes.len() as f64 / 1e6;

        let (mut parvo_ms, mut tobj_ms) = (Vec::new(), Vec::new());
        let (mut parvo_tris, mut tobj_tris) = (0, 0);
        for _ in 0..RUNS {
            let t = Instant::now();
            match MeshObjFile::from_bytes(&bytes, name, &ObjOptions::default()) {
                Ok(m) => parvo_tris = m.stats().triangles,
                Err(e) => {
                    eprintln!("error: {e}");
                    return std::process::ExitCode::FAILURE;
                }
            }
            parvo_ms.push(t.elapsed().as_secs_f64() * 1e3);

            let t = Instant::now();
            let loaded = tobj::load_obj_buf(&mut bytes.as_slice(), &tobj::GPU_LOAD_OPTIONS, |_| {
                Err(tobj::LoadError::OpenFileFailed)
            });
            match loaded {
                Ok((models, _)) => tobj_tris = models.iter().map(|m| m.mesh.indices.len() / 3).sum(),
                Err(e) => {
                    eprintln!("error: tobj: {e}");
                    return std::process::ExitCode::FAILURE;
                }
            }
            tobj_ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let (p, t) = (median(parvo_ms), median(tobj_ms));
        println!("{name}: {mb:.1} MB, {parvo_tris} triangles (tobj: {tobj_tris}), median of {RUNS} runs");
        println!("  MeshObjFile  {p:8.1} ms  {:7.1} MB/s", mb / (p / 1e3));
        println!("  tobj         {t:8.1} ms  {:7.1} MB/s", mb / (t / 1e3));
        println!("  MeshObjFile takes {:.2}x the time of bare tobj", p / t);
        let _ = writeln!(csv, "{name},{},{parvo_tris},MeshObjFile,{p:.1},{:.1}", bytes.len(), mb / (p / 1e3));
        let _ = writeln!(csv, "{name},{},{tobj_tris},tobj,{t:.1},{:.1}", bytes.len(), mb / (t / 1e3));
    }
    let out = Path::new("out/report/obj_load.csv");
    let written = out.parent().map_or(Ok(()), std::fs::create_dir_all).and_then(|_| std::fs::write(out, csv));
    if let Err(e) = written {
        eprintln!("error: cannot write {}: {e}", out.display());
        return std::process::ExitCode::FAILURE;
    }
    println!("wrote {}", out.display());
    std::process::ExitCode::SUCCESS
}
