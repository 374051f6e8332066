//! Fuzz target: any bytes through `MeshObjFile::from_bytes` (the `from_str` path, plus
//! non-UTF-8 input) and `load_mtl_bytes`. A panic, an overflow or a mesh whose indices
//! point past its vertices is a finding.
#![no_main]

use libfuzzer_sys::fuzz_target;
use parvo::mesh_obj::{load_mtl_bytes, MeshObjFile, ObjOptions};

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = text.parse::<MeshObjFile>();
    }
    if let Ok(mesh) = MeshObjFile::from_bytes(data, "fuzz.obj", &ObjOptions::default()) {
        let n = mesh.positions().len() as u32;
        assert!(mesh.indices().iter().all(|&i| i < n));
        assert!(mesh.interleaved().is_ok());
    }
    let _ = load_mtl_bytes(data, std::path::Path::new("fuzz.mtl"));
});
