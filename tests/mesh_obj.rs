//! `MeshObjFile` on one small file per feature and per hard case (`tests/obj/`), and on
//! every malformed file (`tests/obj/bad/`), each with exact expected counts and values; and
//! parallel parsing against serial parsing on all of them, cut at every line.
//!
//! These tests need no GPU. Run them in release too (`cargo test --release --test
//! mesh_obj`): overflow checks differ between the profiles, and bad input must give the
//! same errors in both.

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};
use parvo::mesh_obj::{MeshObjFile, ObjOptions};

fn obj(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/obj").join(name)
}

fn load(name: &str) -> MeshObjFile {
    match MeshObjFile::new(obj(name)) {
        Ok(m) => m,
        Err(e) => panic!("{name} should load: {e}"),
    }
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-6
}

/// The signed area vector of the mesh's triangles (sum of cross products / 2).
fn area_vector(m: &MeshObjFile) -> Vec3 {
    m.indices()
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.positions()[i as usize]);
            (b - a).cross(c - a) * 0.5
        })
        .sum()
}

fn assert_unit_normals(m: &MeshObjFile) {
    for (i, n) in m.normals().iter().enumerate() {
        assert!((n.length() - 1.0).abs() < 1e-5, "{}: normal {i} = {n} is not unit length", m.name());
    }
}

#[test]
fn bare_v_triangle_gets_a_computed_normal_and_no_uvs() {
    let m = load("triangle_v.obj");
    let s = m.stats();
    assert_eq!((s.positions, s.texcoords, s.normals, s.vertices, s.triangles), (3, 0, 0, 3, 1));
    assert_eq!(m.indices(), &[0, 1, 2]);
    assert!(m.uvs().is_none());
    assert!(m.normals().iter().all(|n| close(*n, Vec3::Z)));
    assert_eq!(s.surface_area, 2.0);
    assert!(m.warnings().is_empty());
}

#[test]
fn the_four_face_forms_pick_the_right_attributes() {
    let m = load("forms.obj");
    assert_eq!(m.stats().objects, 4);
    assert_eq!(m.parts().iter().map(|p| p.object.as_str()).collect::<Vec<_>>(), ["bare", "v_vt", "v_vn", "v_vt_vn"]);
    let uvs = m.uvs().expect("some faces have UVs");
    let corner = |part: usize, k: usize| m.indices()[m.parts()[part].first_index as usize + k] as usize;
    // `v/vt`: position 2 with UV 2 = (1, 0); normal computed (+z, counter-clockwise face).
    let i = corner(1, 1);
    assert_eq!((m.positions()[i], uvs[i]), (Vec3::new(1.0, 0.0, 0.0), Vec2::new(1.0, 0.0)));
    assert!(close(m.normals()[i], Vec3::Z));
    // `v//vn`: the index after `//` is the normal (the slide's `v//vt` is an erratum):
    // normal 2 = (0, 0, -1), matching this face's clockwise winding.
    let i = corner(2, 0);
    assert_eq!(m.positions()[i], Vec3::ZERO);
    assert!(close(m.normals()[i], -Vec3::Z));
    // `v/vt/vn`: position 1, UV 4 = (0, 1), normal 1 = +z.
    let i = corner(3, 0);
    assert_eq!((m.positions()[i], uvs[i]), (Vec3::ZERO, Vec2::new(0.0, 1.0)));
    assert!(close(m.normals()[i], Vec3::Z));
    // Bare `v` and `v//vn` corners have no UV: (0, 0), and one warning says so.
    assert_eq!(uvs[corner(0, 2)], Vec2::ZERO);
    assert_eq!(m.warnings().len(), 1);
    assert_eq!(m.warnings()[0].line, Some(13));
    assert_eq!(m.stats().vertices, 12);
}

#[test]
fn a_quad_becomes_two_triangles_with_one_vertex_per_corner() {
    let m = load("quad_lf.obj");
    let s = m.stats();
    assert_eq!((s.positions, s.texcoords, s.normals, s.faces, s.vertices, s.triangles), (4, 4, 1, 1, 4, 2));
    assert_eq!(m.indices(), &[0, 1, 2, 0, 2, 3]);
    assert_eq!(m.uvs().map(|u| u.to_vec()), Some(vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y]));
    assert_eq!((s.bounds_min, s.bounds_max), (Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0)));
    assert_eq!(s.surface_area, 4.0);
    assert!(close(area_vector(&m), Vec3::new(0.0, 0.0, 4.0)));
}

#[test]
fn crlf_and_lf_files_load_identically() {
    let (lf, crlf) = (load("quad_lf.obj"), load("quad_crlf.obj"));
    assert!(
        std::fs::read(obj("quad_crlf.obj")).unwrap().windows(2).any(|w| w == b"\r\n"),
        "the CRLF file lost its CRs"
    );
    assert_eq!(lf.positions(), crlf.positions());
    assert_eq!(lf.normals(), crlf.normals());
    assert_eq!(lf.uvs(), crlf.uvs());
    assert_eq!(lf.indices(), crlf.indices());
    assert!(crlf.warnings().is_empty());
}

#[test]
fn negative_indices_resolve_to_the_same_vertices_as_positive_ones() {
    let (pos, neg) = (load("quad_lf.obj"), load("quad_negative.obj"));
    assert_eq!(pos.positions(), neg.positions());
    assert_eq!(pos.uvs(), neg.uvs());
    assert_eq!(pos.normals(), neg.normals());
    assert_eq!(pos.indices(), neg.indices());
}

#[test]
fn exponents_leading_dots_signs_and_tabs() {
    let m = load("numbers.obj");
    assert_eq!(m.positions(), &[Vec3::new(1.0, 0.5, -0.25), Vec3::new(-0.25, 2.0, 3.0), Vec3::new(0.0, 10.0, 0.0)]);
}

#[test]
fn comments_blank_lines_and_a_missing_final_newline() {
    let m = load("comments_blank.obj");
    assert_eq!((m.stats().positions, m.stats().triangles), (3, 1));
    assert!(m.warnings().is_empty());
}

#[test]
fn v_with_w_keeps_xyz_and_vt_takes_one_to_three_values() {
    let m = load("vertex_w.obj");
    assert_eq!(m.positions(), &[Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, 5.0, 6.0), Vec3::new(7.0, 0.0, 9.0)]);
    assert_eq!(m.uvs().unwrap(), &[Vec2::new(0.25, 0.0), Vec2::new(0.5, 0.75), Vec2::ONE]);
}

#[test]
fn file_normals_are_normalised() {
    let m = load("normals_unnormalised.obj");
    assert_eq!(m.normals(), &[Vec3::Z, Vec3::new(0.6, 0.0, 0.8), Vec3::Y]);
    assert_unit_normals(&m);
}

#[test]
fn a_zero_length_normal_is_replaced_by_a_computed_one() {
    let m = load("zero_normal.obj");
    assert!(m.normals().iter().all(|n| close(*n, Vec3::Z)));
    assert_eq!(m.warnings().len(), 1);
    assert_eq!(m.warnings()[0].line, Some(5));
}

#[test]
fn concave_hexagon_keeps_its_area_and_orientation() {
    let m = load("concave_l.obj");
    assert_eq!((m.stats().triangles, m.stats().concave_faces), (4, 1));
    // Unsigned area 3 (a fan would give 4) and every triangle faces +z like the polygon.
    assert!((m.stats().surface_area - 3.0).abs() < 1e-9);
    for t in m.indices().chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.positions()[i as usize]);
        assert!((b - a).cross(c - a).z > 0.0, "triangle {t:?} is flipped or empty");
    }
    assert!(close(area_vector(&m), Vec3::new(0.0, 0.0, 3.0)));
}

#[test]
fn concave_quad_is_cut_at_its_reflex_corner() {
    let m = load("concave_quad.obj");
    // The dart (0,0) (1,1) (2,0) (1,3) has area 2: 0.5 * |d1 x d2| with the shoelace formula.
    assert!((m.stats().surface_area - 2.0).abs() < 1e-9);
    assert!(close(area_vector(&m), Vec3::new(0.0, 0.0, 2.0)));
    assert!(m.indices().chunks_exact(3).all(|t| t.contains(&1)), "both triangles must use the reflex corner");
}

#[test]
fn tilted_concave_star_is_triangulated_in_its_own_plane() {
    let m = load("star.obj");
    assert_eq!(m.stats().triangles, 8);
    // Area of a star with radii 1 and 0.4: 10 triangles of 0.5 * 1 * 0.4 * sin 36°.
    let expected = 10.0 * 0.5 * 0.4 * 36f64.to_radians().sin();
    assert!((m.stats().surface_area - expected).abs() < 1e-6, "area {}", m.stats().surface_area);
    // Clockwise seen from +x+y+z: the area vector points along -(1, 1, 1).
    let n = area_vector(&m);
    assert!(close(n.normalize(), -Vec3::ONE.normalize()));
    assert!((f64::from(n.length()) - expected).abs() < 1e-5);
    // The computed normal of every vertex is the polygon's normal.
    assert!(m.normals().iter().all(|v| close(*v, -Vec3::ONE.normalize())));
}

#[test]
fn smoothing_groups_decide_flat_or_smooth() {
    let m = load("smoothing.obj");
    let normals_at = |object: &str, p: Vec3| -> Vec<Vec3> {
        let part = m.parts().iter().find(|x| x.object == object).unwrap();
        let range = part.first_index as usize..(part.first_index + part.index_count) as usize;
        let mut v: Vec<Vec3> = m.indices()[range]
            .iter()
            .filter(|&&i| m.positions()[i as usize] == p)
            .map(|&i| m.normals()[i as usize])
            .collect();
        v.dedup();
        v.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
        v.dedup();
        v
    };
    // `s off`: the shared edge keeps both face normals, +z (face 1 3 4 2) and +x (1 2 6 5).
    assert_eq!(normals_at("flat", Vec3::ZERO), [Vec3::Z, Vec3::X]);
    // `s 1`: one normal, the average of the two faces (equal areas).
    let smooth = normals_at("smooth", Vec3::ZERO);
    assert_eq!(smooth.len(), 1);
    let faces: Vec<Vec3> = normals_at("flat", Vec3::ZERO);
    assert!(close(smooth[0], (faces[0] + faces[1]).normalize()));
    assert!(close(smooth[0], Vec3::new(1.0, 0.0, 1.0).normalize()));
    assert_eq!(m.stats().vertices, 10);
    assert_unit_normals(&m);
}

#[test]
fn without_smoothing_groups_a_crease_angle_keeps_sharp_edges() {
    let m = load("crease.obj");
    let at_origin: Vec<Vec3> = m
        .indices()
        .iter()
        .filter(|&&i| m.positions()[i as usize] == Vec3::ZERO)
        .map(|&i| m.normals()[i as usize])
        .collect();
    // The 30° bend is smoothed: the two gentle faces share one normal at the origin; the
    // sharp face (90° and 120° from the others) keeps its own face normal, -x.
    let mut distinct = at_origin.clone();
    distinct.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
    distinct.dedup();
    assert_eq!(distinct.len(), 2, "{distinct:?}");
    assert!(distinct.iter().any(|n| close(*n, -Vec3::X)));
    // Equal areas: the smooth normal halves the 30° angle.
    let half = 15f32.to_radians();
    assert!(distinct.iter().any(|n| close(*n, Vec3::new(half.sin(), 0.0, half.cos()))));
    // With a crease angle of 130°, all three faces are smoothed together.
    let options = ObjOptions { crease_angle_degrees: 130.0, ..Default::default() };
    let m2 = MeshObjFile::with_options(obj("crease.obj"), &options).unwrap();
    let mut n2: Vec<Vec3> = m2
        .indices()
        .iter()
        .filter(|&&i| m2.positions()[i as usize] == Vec3::ZERO)
        .map(|&i| m2.normals()[i as usize])
        .collect();
    n2.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
    n2.dedup();
    assert_eq!(n2.len(), 1);
}

#[test]
fn objects_groups_and_materials_from_two_libraries() {
    let m = load("objects_groups.obj");
    let s = m.stats();
    assert_eq!((s.objects, s.groups, s.triangles), (2, 2, 5));
    let names: Vec<&str> = m.materials().iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names, ["red", "bricks", "grey", "blue"]);
    let parts: Vec<(&str, &str, Option<&str>, u32)> = m
        .parts()
        .iter()
        .map(|p| {
            (p.object.as_str(), p.group.as_str(), p.material.map(|i| m.materials()[i].name.as_str()), p.index_count)
        })
        .collect();
    assert_eq!(
        parts,
        [
            ("first", "front", Some("red"), 3),
            ("first", "front", Some("bricks"), 3),
            ("first", "back", Some("blue"), 3),
            ("second", "back", Some("grey"), 3),
            ("second", "back", None, 3),
        ]
    );
    let red = &m.materials()[0];
    assert_eq!((red.diffuse, red.specular, red.shininess), (Some([1.0, 0.0, 0.0]), Some([0.5; 3]), Some(32.0)));
    // A single Kd value is grey (tobj 4.0.5 panics on it; parvo expands it first).
    assert_eq!(m.materials()[2].diffuse, Some([0.5; 3]));
    let tex = m.materials()[1].diffuse_texture.as_ref().expect("bricks has map_Kd");
    assert_eq!(tex.name, "textures/my bricks.png");
    assert_eq!(tex.path, obj("textures/my bricks.png"));
    assert_eq!((tex.options.scale, tex.options.offset, tex.options.clamp), ([2.0, 2.0, 1.0], [0.5, 0.0, 0.0], false));
    // The undefined material is a warning naming the first face that uses it.
    assert_eq!(m.warnings().len(), 1);
    assert_eq!(m.warnings()[0].line, Some(24));
    assert!(m.warnings()[0].message.contains("undefined_material"));
}

#[test]
fn a_mesh_without_uvs_has_none_and_interleaves_without_them() {
    let m = load("missing_uvs.obj");
    assert!(m.uvs().is_none());
    let v = m.interleaved().unwrap();
    assert_eq!((v.stride, v.uv_offset, v.data.len()), (24, None, 4 * 6));
    assert_eq!(&v.data[6..12], &[1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    let with = load("quad_lf.obj").interleaved().unwrap();
    assert_eq!((with.stride, with.uv_offset, with.data.len()), (32, Some(24), 4 * 8));
    assert_eq!(&with.data[8..16], &[1.0, -1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0]);
}

#[test]
fn mixed_uv_faces_give_consistent_arrays_and_a_warning() {
    let m = load("mixed_uvs.obj");
    let uvs = m.uvs().unwrap();
    assert_eq!(uvs.len(), m.positions().len());
    assert_eq!(m.normals().len(), m.positions().len());
    assert_eq!(uvs.iter().filter(|u| **u == Vec2::splat(0.5)).count(), 3);
    assert_eq!(m.warnings().len(), 1);
    assert_eq!(m.warnings()[0].line, Some(8));
}

#[test]
fn a_non_utf8_byte_is_a_warning_with_its_line() {
    let m = load("non_utf8_comment.obj");
    assert_eq!(m.stats().triangles, 1);
    let lines: Vec<Option<usize>> = m.warnings().iter().map(|w| w.line).collect();
    assert_eq!(lines, [Some(1), Some(5)]);
    assert_eq!(m.parts()[0].object, "caf\u{FFFD}");
}

#[test]
fn a_missing_material_library_is_a_warning_with_its_line() {
    let m = load("missing_mtllib.obj");
    assert_eq!(m.warnings().len(), 1);
    assert_eq!(m.warnings()[0].line, Some(2));
    assert!(m.warnings()[0].message.contains("nowhere.mtl"));
    assert!(m.materials().is_empty());
}

#[test]
fn polylines_points_and_curves_are_skipped_with_counted_warnings() {
    let m = load("lines_points.obj");
    assert_eq!(m.stats().triangles, 1);
    let w: Vec<(Option<usize>, bool)> =
        m.warnings().iter().map(|w| (w.line, w.message.contains("2 such lines"))).collect();
    assert_eq!(w, [(Some(5), true), (Some(7), false), (Some(9), false)]);
}

#[test]
fn backslash_continues_a_statement() {
    let m = load("continuation.obj");
    assert_eq!((m.stats().positions, m.stats().faces, m.stats().triangles), (5, 1, 2));
}

#[test]
fn positive_indices_may_point_forward() {
    assert_eq!(load("forward_reference.obj").stats().triangles, 1);
}

#[test]
fn from_str_and_from_reader_match_new() {
    let text = std::fs::read_to_string(obj("quad_lf.obj")).unwrap();
    let a: MeshObjFile = text.parse().unwrap();
    let b = MeshObjFile::from_reader(text.as_bytes(), "quad", &ObjOptions::default()).unwrap();
    let c = load("quad_lf.obj");
    assert_eq!(a.indices(), c.indices());
    assert_eq!(b.positions(), c.positions());
    assert_eq!(a.name(), "<string>");
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let e = MeshObjFile::new(obj("does_not_exist.obj")).unwrap_err();
    assert!(matches!(e, parvo::Error::Io { .. }));
    assert!(e.to_string().contains("does_not_exist.obj"), "{e}");
}

/// Every file in `tests/obj/bad/` fails, with the line its first line announces:
/// `# expect-error: LINE: TEXT` (`none` for a whole-file error, `mtl:` for an error in
/// the material library, whose message names the `.mtl` file and line itself).
#[test]
fn every_malformed_file_fails_with_the_right_line() {
    let dir = obj("bad");
    let mut checked = 0;
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    for path in files.iter().filter(|p| p.extension().is_some_and(|e| e == "obj")) {
        let bytes = std::fs::read(path).unwrap();
        let first = String::from_utf8_lossy(bytes.split(|&b| b == b'\n').next().unwrap()).to_string();
        let (line, text) = match first.strip_prefix("# expect-error: ") {
            Some(rest) => {
                let (l, t) = rest.split_once(": ").unwrap();
                (l.to_string(), t.trim_end().to_string())
            }
            // Only the empty file cannot carry its own expectation.
            None => {
                assert!(bytes.is_empty(), "{} lacks its `# expect-error:` line", path.display());
                ("none".to_string(), "no faces".to_string())
            }
        };
        let err = match MeshObjFile::new(path) {
            Ok(_) => panic!("{} loaded, but it is malformed", path.display()),
            Err(e) => e,
        };
        let message = err.to_string();
        match (&err, line.as_str()) {
            (parvo::Error::Obj { path: p, line: l, .. }, "none") => {
                assert_eq!(*l, None, "{message}");
                assert!(p.ends_with(path.file_name().unwrap().to_str().unwrap()));
            }
            (parvo::Error::Obj { .. }, "mtl") => {}
            (parvo::Error::Obj { path: p, line: l, .. }, n) => {
                assert_eq!(*l, Some(n.parse::<usize>().unwrap()), "{message}");
                assert!(p.ends_with(path.file_name().unwrap().to_str().unwrap()), "{message}");
                assert!(message.starts_with(&format!("{p}:{n}: ")), "{message}");
            }
            _ => panic!("{}: not an OBJ error: {message}", path.display()),
        }
        assert!(message.contains(&text), "{}: expected `{text}` in `{message}`", path.display());
        checked += 1;
    }
    assert_eq!(checked, 24, "number of malformed files checked");
}

#[test]
fn bad_input_in_memory_fails_the_same_way() {
    // The same checks without files: a few cases written inline.
    let cases: &[(&[u8], usize, &str)] = &[
        (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", 4, "before the first"),
        (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 18446744073709551616\n", 4, "absurdly large"),
        // A `vt` index beyond the file's `vt` lines (a file with none at all loads instead).
        (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3/2\n", 5, "out of range"),
        (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n", 4, "out of range"),
        (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf\n", 4, "at least three"),
        (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 2 3 4 5\nf 1 2 3\n", 4, "5 numbers"),
        (b"v 0 0 0 \xc3\x28\nf 1 1 1\n", 1, "cannot read"),
    ];
    for (bytes, line, text) in cases {
        let e = MeshObjFile::from_bytes(bytes, "mem", &ObjOptions::default()).unwrap_err();
        match &e {
            parvo::Error::Obj { line: l, .. } => assert_eq!(*l, Some(*line), "{e}"),
            _ => panic!("{e}"),
        }
        assert!(e.to_string().contains(text), "{e}");
    }
}

/// Found by `cargo fuzz` (obj_from_str): a `Ks` after a vertical tab passed parvo's check
/// (ASCII white-space splitting kept `\x0bKs` as one unknown word) and reached tobj, which
/// splits on Unicode white space and panicked on its two numbers. Now the check splits the
/// way tobj does and hands tobj the line it checked.
#[test]
fn fuzz_regression_vertical_tab_before_a_colour() {
    let path = Path::new("fuzz.mtl");
    let e = parvo::mesh_obj::load_mtl_bytes(b"newmtl a\n\t\x0b\tKs\t5 2\n", path).unwrap_err();
    assert!(e.to_string().starts_with("fuzz.mtl:2: `Ks` needs 1 or 3 numbers"), "{e}");
    let artifact: &[u8] = b"# Two\0\0\0\0\0es\nv 2 0 0\n\t\t\t\x0b\t\t\tKs\t\t\t5 2\n";
    assert!(parvo::mesh_obj::load_mtl_bytes(artifact, path).is_err());
    let (ok, _) = parvo::mesh_obj::load_mtl_bytes(b"newmtl a\n\x0bKd 0.5\n", path).unwrap();
    assert_eq!(ok[0].diffuse, Some([0.5; 3]));
}

/// A load's result as text: the mesh's [`MeshObjFile::content_fingerprint`] or the error.
fn fingerprint(result: &parvo::Result<MeshObjFile>) -> String {
    match result {
        Err(e) => format!("error: {e}"),
        Ok(m) => m.content_fingerprint(),
    }
}

/// Parallel parsing cuts the file into `threads` pieces at line ends and joins them: the
/// result must be the serial one, bit for bit, with the same warnings and the same first
/// error (its line counted from the top of the file). Every file here is small, so the
/// thread counts up to its number of lines put a cut after every line.
#[test]
fn serial_and_parallel_parsing_give_identical_meshes() {
    let mut files = Vec::new();
    for dir in ["tests/obj", "tests/obj/bad", "assets"] {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
        files.extend(
            std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|e| e == "obj")),
        );
    }
    files.sort();
    assert!(files.len() > 50, "{} files", files.len());
    let mut compared = 0;
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        let name = path.display().to_string();
        let options =
            |threads| ObjOptions { material_dir: path.parent().map(Path::to_path_buf), threads, ..Default::default() };
        let serial = fingerprint(&MeshObjFile::from_bytes(&bytes, &name, &options(1)));
        let lines = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
        for threads in (0..=lines.min(64) + 1).filter(|&t| t != 1) {
            let parallel = fingerprint(&MeshObjFile::from_bytes(&bytes, &name, &options(threads)));
            assert!(parallel == serial, "{name} with {threads} threads:\n{parallel}\nserial:\n{serial}");
            compared += 1;
        }
        // From a file, too (the text is freed before the mesh is built).
        let from_file = fingerprint(&MeshObjFile::with_options(path, &options(3)));
        assert!(from_file == serial, "{name} from the file");
    }
    assert!(compared > 500, "{compared} comparisons");
}

/// Issue 12: exporters that strip the `vn` lines often keep `v//vn` faces. Such a file loads
/// with one warning (the first face, the number of corners) and computed unit normals, the
/// same as for bare `v` faces.
#[test]
fn faces_that_refer_to_normals_a_file_does_not_have_get_computed_ones() {
    let m = load("no_vn_lines.obj");
    assert_eq!(m.warnings().len(), 1, "{:?}", m.warnings());
    let w = &m.warnings()[0];
    assert_eq!(w.line, Some(8));
    assert!(w.message.starts_with("6 corners refer to normals"), "{}", w.message);
    assert!(w.message.contains("no `vn` lines"), "{}", w.message);
    assert_eq!((m.stats().normals, m.stats().vertices, m.stats().triangles), (0, 4, 2));
    assert_unit_normals(&m);
    assert!(m.normals().iter().all(|n| close(*n, Vec3::Z)));
    // The same faces written as bare `v` corners give the same mesh.
    let text = std::fs::read_to_string(obj("no_vn_lines.obj")).unwrap().replace("//1", "");
    let bare = MeshObjFile::from_bytes(text.as_bytes(), "bare", &ObjOptions::default()).unwrap();
    assert_eq!((bare.positions(), bare.normals(), bare.indices()), (m.positions(), m.normals(), m.indices()));
    assert!(bare.warnings().is_empty());

    // `v/vt/vn` with `vt` lines but no `vn`: UVs kept, normals computed, one warning.
    let m = load("no_vn_lines_uv.obj");
    assert_eq!(m.warnings().len(), 1, "{:?}", m.warnings());
    assert_eq!(m.warnings()[0].line, Some(10));
    assert!(m.warnings()[0].message.starts_with("4 corners refer to normals"));
    assert_eq!(m.uvs().map(<[Vec2]>::len), Some(4));
    assert!(m.normals().iter().all(|n| close(*n, Vec3::Z)));

    // Relative indices into the missing list count the same way.
    let m = load("no_vn_lines_relative.obj");
    assert_eq!(m.warnings().len(), 1, "{:?}", m.warnings());
    assert_eq!(m.warnings()[0].line, Some(5));
    assert!(m.warnings()[0].message.starts_with("3 corners refer to normals"));
    assert_unit_normals(&m);
}

/// Likewise `v/vt` faces in a file without `vt` lines: no UVs, one warning. A file that has
/// such lines and an index beyond them stays an error (`tests/obj/bad/`).
#[test]
fn faces_that_refer_to_texture_coordinates_a_file_does_not_have_load_without_uvs() {
    let m = load("no_vt_lines.obj");
    assert!(m.uvs().is_none());
    assert_eq!(m.warnings().len(), 1, "{:?}", m.warnings());
    assert_eq!(m.warnings()[0].line, Some(7));
    assert!(
        m.warnings()[0].message.starts_with("6 corners refer to texture coordinates"),
        "{}",
        m.warnings()[0].message
    );
    assert_eq!(m.normals(), &[Vec3::Z; 4]);
    let e = MeshObjFile::new(obj("bad/texcoord_out_of_range.obj")).unwrap_err();
    assert!(e.to_string().contains("texture coordinate index 2 is out of range"), "{e}");
    let e = MeshObjFile::new(obj("bad/normal_out_of_range.obj")).unwrap_err();
    assert!(e.to_string().contains("normal index 7 is out of range"), "{e}");
}
