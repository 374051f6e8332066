//! The OBJ statements as the slides describe them (Part 3, "Импорт mesh-ей"): the optional
//! `w` components and the sample quad whose texture coordinates run from −5 to 5.

use parvo::mesh_obj::{MeshObjFile, ObjOptions};

fn load(text: &str) -> MeshObjFile {
    MeshObjFile::from_bytes(text.as_bytes(), "inline", &ObjOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// `v x y z [w]` with w = 1 (the default) and `vt u v [w]` with w = 0 (the default) load to
/// exactly the same mesh as the forms without w: parvo ignores w (it is for rational curves,
/// which parvo does not read).
#[test]
fn w_components_are_ignored() {
    let with_w = "v 0 0 0 1\nv 1 0 0 1\nv 1 1 0 1\nvt 0 0 0\nvt 1 0 0\nvt 1 1 0\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\n";
    let without = "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\n";
    let (a, b) = (load(with_w), load(without));
    assert_eq!(a.positions(), b.positions());
    assert_eq!(a.uvs(), b.uvs());
    assert_eq!(a.normals(), b.normals());
    assert_eq!(a.indices(), b.indices());
    assert!(a.warnings().is_empty(), "{:?}", a.warnings());
}

/// The slide's sample quad (`assets/tiled_quad.obj`): texture coordinates from −5 to 5 are
/// kept as they are (not clamped or wrapped by the loader: the sampler's address mode decides
/// what they show), so the texture tiles 10 times along each axis.
#[test]
fn the_slides_quad_keeps_its_texture_coordinates_beyond_one() {
    let quad = MeshObjFile::new(parvo::lesson::asset("tiled_quad.obj")).unwrap();
    let uvs = quad.uvs().expect("the quad has texture coordinates");
    let (lo, hi) = uvs.iter().fold((f32::MAX, f32::MIN), |(lo, hi), t| (lo.min(t.x), hi.max(t.x)));
    assert_eq!((lo, hi), (-5.0, 5.0));
    let (lo, hi) = uvs.iter().fold((f32::MAX, f32::MIN), |(lo, hi), t| (lo.min(t.y), hi.max(t.y)));
    assert_eq!(hi - lo, 10.0, "v spans {lo}..{hi}");
    assert_eq!(quad.indices().len(), 6, "one quad, two triangles");
}
