//! A seeded mutation test on stable Rust: thousands of inputs made by mutating the test
//! corpus (`tests/obj/`, `tests/obj/bad/`, `assets/`) go through `MeshObjFile::from_bytes`
//! and `load_mtl_bytes`; none may panic. It complements the `cargo fuzz` target in `fuzz/`
//! (which needs a nightly compiler) and runs in every `cargo test`, debug and release.
//!
//! Each input must either load or return an error; a panic is caught, its input written to
//! `target/tmp/robustness-failures/` (cargo's `CARGO_TARGET_TMPDIR`, inside `CARGO_TARGET_DIR`
//! when that is set), and the test fails listing them. Every OBJ input is also
//! parsed in parallel (2 to 6 pieces), which must give exactly the serial result: the same
//! mesh, warnings and first error. Bounded in count and time (100 000 inputs or 8 s), so it
//! never slows the suite by more than a few seconds.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use parvo::measure::rng::Rng;
use parvo::mesh_obj::{load_mtl_bytes, MeshObjFile, ObjOptions};

/// Tokens that have broken OBJ loaders: extreme and relative indices, non-finite numbers,
/// separators, bytes that are not UTF-8, line continuations.
const INTERESTING: &[&str] = &[
    "0",
    "-1",
    "-2",
    "1",
    "4294967295",
    "4294967296",
    "-4294967296",
    "9223372036854775807",
    "-9223372036854775808",
    "99999999999999999999999",
    "nan",
    "inf",
    "-inf",
    "1e39",
    "-0",
    ".",
    "1.#IND",
    "/",
    "//",
    "///",
    " ",
    "\t",
    "\n",
    "\r\n",
    "\\\n",
    "#",
    "f",
    "v",
    "vt",
    "vn",
    "o",
    "g",
    "s off",
    "s 1",
    "usemtl ",
    "mtllib ",
    "l",
    "p",
    "\u{fffd}",
    "1/1/1",
    "-1/-1/-1",
    "1//1",
    "newmtl ",
    "Kd ",
    "Kd 1 1",
    "map_Kd -s",
    "-o",
    "illum 99",
    "f 1 2 3 4 5 6 7 8 9 10",
    // White space that Unicode splitting (tobj) and ASCII splitting (parvo's OBJ scanner)
    // disagree on: vertical tab, next line, no-break space.
    "\u{b}",
    "\u{85}",
    "\u{a0}",
    "\u{b}Ks 1 2",
];

/// A load's result as text: the mesh's [`MeshObjFile::content_fingerprint`] or the error.
fn fingerprint(result: &parvo::Result<MeshObjFile>) -> String {
    match result {
        Err(e) => format!("error: {e}"),
        Ok(m) => m.content_fingerprint(),
    }
}

fn corpus() -> Vec<(PathBuf, Vec<u8>)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["tests/obj", "tests/obj/bad", "assets"] {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(root.join(dir)).unwrap().map(|e| e.unwrap().path()).collect();
        entries.sort();
        for p in entries {
            if p.extension().is_some_and(|e| e == "obj" || e == "mtl") {
                let mut bytes = std::fs::read(&p).unwrap();
                // Keep inputs small so thousands run in seconds (the sphere is 69 kB).
                bytes.truncate(6000);
                files.push((p, bytes));
            }
        }
    }
    files
}

fn mutate(rng: &mut Rng, input: &mut Vec<u8>, other: &[u8]) {
    for _ in 0..1 + rng.below(4) {
        let len = input.len();
        match rng.below(7) {
            0 if len > 0 => {
                let i = rng.below(len);
                input[i] ^= 1 << rng.below(8);
            }
            1 => {
                let t = INTERESTING[rng.below(INTERESTING.len())].as_bytes();
                let at = rng.below(len + 1);
                input.splice(at..at, t.iter().copied());
            }
            2 if len > 0 => {
                let a = rng.below(len);
                let b = (a + 1 + rng.below(16)).min(len);
                input.drain(a..b);
            }
            3 if len > 0 => {
                // Replace one token (between spaces or slashes) by an interesting one.
                let i = rng.below(len);
                let is_sep = |b: u8| b == b' ' || b == b'/' || b == b'\n';
                let start = (0..i).rev().find(|&k| is_sep(input[k])).map_or(0, |k| k + 1);
                let end = (i..len).find(|&k| is_sep(input[k])).unwrap_or(len);
                let t = INTERESTING[rng.below(INTERESTING.len())].as_bytes();
                input.splice(start..end, t.iter().copied());
            }
            4 if !other.is_empty() => {
                // Splice in a piece of another file.
                let a = rng.below(other.len());
                let b = (a + rng.below(200)).min(other.len());
                let at = rng.below(len + 1);
                input.splice(at..at, other[a..b].iter().copied());
            }
            5 if len > 0 => {
                // Duplicate a line (more faces referring to the same elements).
                let i = rng.below(len);
                let start = input[..i].iter().rposition(|&b| b == b'\n').map_or(0, |k| k + 1);
                let end = input[i..].iter().position(|&b| b == b'\n').map_or(len, |k| i + k + 1);
                let line = input[start..end].to_vec();
                input.splice(end..end, line);
            }
            _ => input.push(rng.below(256) as u8),
        }
    }
}

#[test]
fn mutated_corpus_never_panics() {
    let corpus = corpus();
    assert!(corpus.len() > 40, "corpus too small: {}", corpus.len());
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let with_materials = ObjOptions { material_dir: Some(root.join("tests/obj")), ..Default::default() };
    let mut rng = Rng(0x5eed_0b1e_c7ed_2024);
    // 100 000 inputs or 8 seconds, whichever comes first; longer runs for a report with
    // PARVO_ROBUSTNESS_RUNS and PARVO_ROBUSTNESS_SECONDS.
    let env = |name: &str, default: u64| std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    let limit = env("PARVO_ROBUSTNESS_RUNS", 100_000) as usize;
    let budget = Duration::from_secs(env("PARVO_ROBUSTNESS_SECONDS", 8));
    let started = Instant::now();
    let (mut runs, mut loaded, mut failures, mut differ) = (0usize, 0usize, Vec::new(), Vec::new());
    // Quiet the default panic message for caught panics; they are reported below.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    while runs < limit && started.elapsed() < budget {
        let (path, base) = &corpus[rng.below(corpus.len())];
        let other = &corpus[rng.below(corpus.len())].1;
        let mut input = base.clone();
        mutate(&mut rng, &mut input, other);
        let is_mtl = path.extension().is_some_and(|e| e == "mtl");
        let options = if runs % 2 == 0 { ObjOptions::default() } else { with_materials.clone() };
        let threads = 2 + runs % 5;
        let result = catch_unwind(AssertUnwindSafe(|| {
            if is_mtl {
                (load_mtl_bytes(&input, Path::new("fuzz.mtl")).is_ok(), true)
            } else {
                let serial = MeshObjFile::from_bytes(&input, "fuzz.obj", &options);
                let parallel = MeshObjFile::from_bytes(&input, "fuzz.obj", &ObjOptions { threads, ..options.clone() });
                let same = fingerprint(&serial) == fingerprint(&parallel);
                let ok = serial.is_ok_and(|m| {
                    // What loads must be consistent enough to upload.
                    let n = m.positions().len() as u32;
                    m.interleaved().is_ok() && m.indices().iter().all(|&i| i < n) && m.indices().len() % 3 == 0
                });
                (ok, same)
            }
        }));
        match result {
            Ok((ok, same)) => {
                loaded += usize::from(ok);
                if !same {
                    differ.push(input);
                }
            }
            Err(_) => failures.push(input),
        }
        runs += 1;
    }
    std::panic::set_hook(hook);
    eprintln!(
        "robustness: {runs} mutated inputs in {:.2} s, {loaded} loaded, {} errors, {} panics, {} serial/parallel differences",
        started.elapsed().as_secs_f64(),
        runs - loaded - failures.len(),
        failures.len(),
        differ.len()
    );
    if !failures.is_empty() || !differ.is_empty() {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("robustness-failures");
        std::fs::create_dir_all(&dir).unwrap();
        for (i, f) in failures.iter().enumerate() {
            std::fs::write(dir.join(format!("panic-{i}.obj")), f).unwrap();
        }
        for (i, f) in differ.iter().enumerate() {
            std::fs::write(dir.join(format!("parallel-{i}.obj")), f).unwrap();
        }
        panic!(
            "{} inputs panicked and {} loaded differently in parallel; they are in {}",
            failures.len(),
            differ.len(),
            dir.display()
        );
    }
    // The test must exercise both outcomes, or the mutations are too weak or too strong.
    assert!(loaded > runs / 20 && loaded < runs, "{loaded} of {runs} loaded");
    assert!(runs >= 2_000, "only {runs} inputs in the time budget");
}
