//! The three Task #7 assets (made by `samples/make_obj_assets.rs`, which tests that the
//! committed files equal its output): each loads with exact counts, bounds, unit normals and UVs in range. No GPU needed.

use std::path::{Path, PathBuf};

use glam::Vec3;
use parvo::MeshObjFile;

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets")
}

fn load(name: &str) -> MeshObjFile {
    MeshObjFile::new(assets().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Checks what holds for every asset: no warnings, unit normals, UVs in 0..1, every
/// triangle with area, every material's texture present.
fn common_checks(m: &MeshObjFile) {
    assert!(m.warnings().is_empty(), "{}: {:?}", m.name(), m.warnings());
    for n in m.normals() {
        assert!((n.length() - 1.0).abs() < 1e-5, "{}: normal {n}", m.name());
    }
    let uvs = m.uvs().expect("every asset has UVs");
    assert_eq!(uvs.len(), m.positions().len());
    assert!(uvs.iter().all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y)), "{}", m.name());
    for t in m.indices().chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.positions()[i as usize]);
        assert!((b - a).cross(c - a).length() > 1e-6, "{}: empty triangle {t:?}", m.name());
    }
    for mat in m.materials() {
        let tex = mat.diffuse_texture.as_ref().expect("every asset material is textured");
        assert!(tex.path.is_file(), "{}: missing texture {}", m.name(), tex.path.display());
    }
}

/// Every triangle faces outward: its normal points away from the centre (convex meshes).
fn faces_outward(m: &MeshObjFile) -> bool {
    m.indices().chunks_exact(3).all(|t| {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.positions()[i as usize]);
        (b - a).cross(c - a).dot((a + b + c) / 3.0) > 0.0
    })
}

#[test]
fn cube() {
    let m = load("cube.obj");
    let s = m.stats();
    assert_eq!((s.positions, s.texcoords, s.normals, s.faces), (8, 4, 6, 6));
    // 6 faces × 4 corners: each position appears with three different normals.
    assert_eq!((s.vertices, s.triangles, s.objects, m.materials().len()), (24, 12, 1, 1));
    assert_eq!((s.bounds_min, s.bounds_max), (Vec3::splat(-1.0), Vec3::splat(1.0)));
    assert_eq!(s.surface_area, 24.0);
    common_checks(&m);
    assert!(faces_outward(&m));
    // Every vertex normal is one of the six axes, and points the way its face does.
    for t in m.indices().chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.positions()[i as usize]);
        let face = (b - a).cross(c - a).normalize();
        assert!(t.iter().all(|&i| (m.normals()[i as usize] - face).length() < 1e-6));
    }
}

#[test]
fn sphere() {
    let m = load("sphere.obj");
    let s = m.stats();
    // 16 bands, 32 segments: 2 poles + 15 rings of 32 positions; 15 rings of 33 UVs (the
    // seam twice) + 32 per pole; 32 + 32 pole triangles and 14 × 32 quads.
    assert_eq!((s.positions, s.texcoords, s.normals, s.faces), (482, 559, 482, 512));
    assert_eq!((s.vertices, s.triangles, s.objects), (559, 960, 1));
    assert!((s.bounds_min - Vec3::splat(-1.0)).length() < 1e-6 && (s.bounds_max - Vec3::splat(1.0)).length() < 1e-6);
    common_checks(&m);
    assert!(faces_outward(&m));
    // Normals of a unit sphere are its positions.
    for (p, n) in m.positions().iter().zip(m.normals()) {
        assert!((*p - *n).length() < 1e-5);
    }
    // The seam: 15 positions appear twice, once with u = 0 and once with u = 1.
    let uvs = m.uvs().unwrap();
    let seam: Vec<usize> = (0..m.positions().len()).filter(|&i| uvs[i].x == 1.0).collect();
    assert_eq!(seam.len(), 15);
    for &i in &seam {
        assert!((0..m.positions().len()).any(|j| uvs[j].x == 0.0 && m.positions()[j] == m.positions()[i]));
    }
    // Area of the 960 flat triangles, a little less than 4π.
    assert!(s.surface_area < 4.0 * std::f64::consts::PI && s.surface_area > 0.99 * 4.0 * std::f64::consts::PI);
}

#[test]
fn house() {
    let m = load("house.obj");
    let s = m.stats();
    assert_eq!((s.positions, s.texcoords, s.normals, s.faces), (74, 74, 16, 18));
    assert_eq!((s.vertices, s.triangles, s.objects, s.concave_faces), (74, 38, 5, 1));
    assert_eq!((s.bounds_min, s.bounds_max), (Vec3::new(-2.3, 0.0, -1.8), Vec3::new(2.3, 4.6, 1.8)));
    common_checks(&m);
    let objects: Vec<&str> = m.parts().iter().map(|p| p.object.as_str()).collect();
    assert_eq!(objects, ["walls", "roof", "door", "windows", "chimney"]);
    let materials: Vec<&str> = m.parts().iter().map(|p| m.materials()[p.material.unwrap()].name.as_str()).collect();
    assert_eq!(materials, ["brick", "roof", "wood", "window", "chimney"]);
    // The walls: the concave front 8-gon (6 triangles), the back, two sides and two gables.
    assert_eq!(m.parts()[0].index_count, 3 * (6 + 2 + 2 + 2 + 1 + 1));
    // Its area is the wall minus the door: 4 × 2.5 − 0.9 × 1.7 (a fan would add area).
    let front: f64 = m.indices()[..18]
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.positions()[i as usize].as_dvec3());
            0.5 * (b - a).cross(c - a).length()
        })
        .sum();
    assert!((front - (10.0 - 0.9 * 1.7)).abs() < 1e-5, "front wall area {front}");
    // The roof has no `vn`: its normals are computed, flat (`s off`), and point up and out.
    let roof = &m.parts()[1];
    let range = roof.first_index as usize..(roof.first_index + roof.index_count) as usize;
    for t in m.indices()[range].chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.positions()[i as usize]);
        let face = (b - a).cross(c - a).normalize();
        let expected = Vec3::new(0.0, 1.0, ((a + b + c).z).signum()).normalize();
        assert!((face - expected).length() < 1e-5, "roof face normal {face}");
        assert!(t.iter().all(|&i| (m.normals()[i as usize] - face).length() < 1e-5), "roof normals are not flat");
    }
    // Texture options are parsed: the bricks tile 8 × 8, the door's wood does not.
    let brick = &m.materials()[0].diffuse_texture.as_ref().unwrap().options;
    assert_eq!(brick.scale, [8.0, 8.0, 1.0]);
    assert_eq!(m.materials()[2].diffuse_texture.as_ref().unwrap().options.scale, [1.0; 3]);
}
