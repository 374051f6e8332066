//! What tobj 4.0.5 (the version in Cargo.lock) gets wrong, each next to what MeshObjFile
//! does with the same input. These tests pin tobj's behaviour: if an upgrade fixes a gap,
//! the test fails and `docs/mesh_obj.md` ("What tobj gets wrong") should be updated.

use std::cell::RefCell;
use std::path::Path;

use parvo::MeshObjFile;

fn obj(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/obj").join(name)
}

fn tobj_load(bytes: &[u8]) -> tobj::LoadResult {
    tobj::load_obj_buf(&mut &bytes[..], &tobj::GPU_LOAD_OPTIONS, |_| Err(tobj::LoadError::OpenFileFailed))
}

fn unsigned_area(positions: &[f32], indices: &[u32]) -> f64 {
    let p = |i: u32| {
        glam::DVec3::new(
            positions[i as usize * 3].into(),
            positions[i as usize * 3 + 1].into(),
            positions[i as usize * 3 + 2].into(),
        )
    };
    indices.chunks_exact(3).map(|t| 0.5 * (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])).length()).sum()
}

#[test]
fn tobj_fans_concave_polygons() {
    let bytes = std::fs::read(obj("concave_l.obj")).unwrap();
    let (models, _) = tobj_load(&bytes).unwrap();
    let m = &models[0].mesh;
    assert!((unsigned_area(&m.positions, &m.indices) - 4.0).abs() < 1e-9, "tobj's fan covers area 4");
    let ours = MeshObjFile::new(obj("concave_l.obj")).unwrap();
    assert!((ours.stats().surface_area - 3.0).abs() < 1e-9);
}

#[test]
fn tobj_reads_two_mtllib_names_as_one() {
    let asked = RefCell::new(Vec::new());
    let bytes = std::fs::read(obj("objects_groups.obj")).unwrap();
    let _ = tobj::load_obj_buf(&mut &bytes[..], &tobj::GPU_LOAD_OPTIONS, |p| {
        asked.borrow_mut().push(p.to_path_buf());
        Err(tobj::LoadError::OpenFileFailed)
    });
    assert_eq!(asked.into_inner(), [Path::new("materials.mtl more.mtl")]);
    let ours = MeshObjFile::new(obj("objects_groups.obj")).unwrap();
    assert_eq!(ours.materials().len(), 4, "both libraries are read");
}

#[test]
fn tobj_keeps_texture_options_in_the_file_name() {
    let bytes = std::fs::read(obj("materials.mtl")).unwrap();
    // tobj's .mtl parser panics on `Kd 0.5` (the file's last material); cut it off here.
    let text = String::from_utf8(bytes).unwrap();
    let cut = &text[..text.find("newmtl grey").unwrap()];
    let (materials, _) = tobj::load_mtl_buf(&mut cut.as_bytes()).unwrap();
    assert_eq!(materials[1].diffuse_texture.as_deref(), Some("-s 2 2 1 -o 0.5 0 0 -clamp off textures/my bricks.png"));
    let ours = MeshObjFile::new(obj("objects_groups.obj")).unwrap();
    assert_eq!(ours.materials()[1].diffuse_texture.as_ref().unwrap().name, "textures/my bricks.png");
}

#[test]
fn tobj_panics_on_a_one_value_colour() {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = std::panic::catch_unwind(|| tobj::load_mtl_buf(&mut &b"newmtl grey\nKd 0.5\n"[..]));
    std::panic::set_hook(hook);
    assert!(result.is_err(), "tobj no longer panics on `Kd 0.5`");
    let (ours, _) = parvo::mesh_obj::load_mtl_bytes(b"newmtl grey\nKd 0.5\n", Path::new("grey.mtl")).unwrap();
    assert_eq!(ours[0].diffuse, Some([0.5; 3]));
}

#[test]
fn tobj_rejects_a_whole_file_for_one_non_utf8_byte_in_a_comment() {
    let bytes = std::fs::read(obj("non_utf8_comment.obj")).unwrap();
    assert!(tobj_load(&bytes).is_err());
    assert_eq!(MeshObjFile::new(obj("non_utf8_comment.obj")).unwrap().stats().triangles, 1);
}

#[test]
fn tobj_divides_positions_by_w() {
    let (models, _) = tobj_load(b"v 1 2 3 0.5\nv 4 5 6\nv 7 0 9\nf 1 2 3\n").unwrap();
    assert_eq!(&models[0].mesh.positions[..3], &[2.0, 4.0, 6.0]);
    let ours = MeshObjFile::new(obj("vertex_w.obj")).unwrap();
    assert_eq!(ours.positions()[0], glam::Vec3::new(1.0, 2.0, 3.0));
}

#[test]
fn tobj_rejects_vt_with_one_value() {
    // The format allows `vt u` (v defaults to 0); tobj fails the whole file.
    let bytes = std::fs::read(obj("vertex_w.obj")).unwrap();
    assert!(matches!(tobj_load(&bytes), Err(tobj::LoadError::TexcoordParseError)));
    let ours = MeshObjFile::new(obj("vertex_w.obj")).unwrap();
    assert_eq!(ours.uvs().unwrap()[0], glam::Vec2::new(0.25, 0.0));
}

#[test]
fn tobj_turns_polylines_into_faces() {
    // Unless `ignore_lines` is set (GPU_LOAD_OPTIONS sets it), `l` becomes a triangle.
    let options = tobj::LoadOptions { single_index: true, triangulate: true, ..Default::default() };
    let text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nf 1 2 3\n";
    let (models, _) = tobj::load_obj_buf(&mut &text[..], &options, |_| Err(tobj::LoadError::OpenFileFailed)).unwrap();
    assert_eq!(models[0].mesh.indices.len(), 6, "the line became a degenerate triangle");
    let ours = MeshObjFile::from_bytes(text, "lines", &Default::default()).unwrap();
    assert_eq!(ours.stats().triangles, 1);
}

#[test]
fn tobj_errors_carry_no_line_number() {
    let bytes = std::fs::read(obj("bad/nan.obj")).unwrap();
    // tobj accepts `nan` as a coordinate.
    assert!(tobj_load(&bytes).is_ok());
    let e = MeshObjFile::new(obj("bad/nan.obj")).unwrap_err();
    assert!(e.to_string().contains("nan.obj:3:"), "{e}");
}

#[test]
fn tobj_overflows_on_a_relative_index_before_the_first_element() {
    // One `vt`, but corners asking for the 5th from the end: tobj computes `1 - 5` as a
    // usize and multiplies it, which overflows (a panic with overflow checks, as in debug
    // builds; a wrapped number and an error without).
    let text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-5 2/-5 3/-5\n";
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = std::panic::catch_unwind(|| tobj_load(text).is_err());
    std::panic::set_hook(hook);
    if cfg!(debug_assertions) {
        assert!(result.is_err(), "tobj no longer overflows here");
    } else {
        assert_eq!(result.ok(), Some(true));
    }
    let e = MeshObjFile::from_bytes(text, "relative", &Default::default()).unwrap_err();
    assert!(e.to_string().starts_with("relative:5: relative texture coordinate index -5"), "{e}");
}
