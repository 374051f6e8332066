//! Task #7: the screenshot of the three assets, `--info`'s JSON, and validation.

mod common;

#[allow(dead_code)] // the lesson's `main` and CLI are not used here
#[path = "../samples/task7_mesh_obj.rs"]
mod task7;

use std::path::{Path, PathBuf};

use common::{assert_clean, check_screenshot, flip_mean, lavapipe, Thresholds};
use parvo::MeshObjFile;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn assets() -> Vec<MeshObjFile> {
    task7::ASSETS.iter().map(|a| task7::load(&root().join(a), 60.0).unwrap()).collect()
}

/// The lesson's picture at its default size.
///
/// Threshold: lit, textured, trilinear-filtered meshes on lavapipe, byte-identical run to
/// run on one machine; other CPUs may differ by a few levels in a few pixels (lavapipe
/// JIT-compiles shaders for the host CPU's vector width, `256 bits` in its device name, and
/// floating-point rounding can follow it), which a mean FLIP of 0.02 allows. A missing object, a flipped texture or broken normals
/// change whole regions and give a mean above 0.05 (checked below with the objects swapped).
#[test]
fn screenshot() {
    let device = lavapipe();
    let meshes = assets();
    let refs: Vec<&MeshObjFile> = meshes.iter().collect();
    let img = task7::render(&device, &refs, (1200, 450)).unwrap();
    let t = Thresholds { mean: 0.02, percentile: Some((0.99, 0.3)) };
    check_screenshot("task7_mesh_obj", &img, t);
    // The threshold is not blind: the house and the cube swapped is far above it.
    let swapped = [refs[2], refs[1], refs[0]];
    let other = task7::render(&device, &swapped, (1200, 450)).unwrap();
    let m = flip_mean(&img, &other);
    assert!(m > 3.0 * t.mean, "swapping two meshes scores only {m}");
    assert_clean(&device);
}

/// Something is drawn where each mesh is, and the background stays where none is.
#[test]
fn each_mesh_covers_its_slot() {
    let device = lavapipe();
    let meshes = assets();
    let refs: Vec<&MeshObjFile> = meshes.iter().collect();
    let img = task7::render(&device, &refs, (600, 225)).unwrap();
    let background = *img.get_pixel(2, 2);
    for x in [100, 300, 500] {
        assert_ne!(*img.get_pixel(x, 112), background, "nothing drawn at x = {x}");
    }
    assert_eq!(*img.get_pixel(300, 5), background);
    assert_clean(&device);
}

#[test]
fn info_json_has_the_counts() {
    let m = task7::load(&root().join("tests/obj/concave_l.obj"), 60.0).unwrap();
    let line = task7::info_json(&m);
    for field in [
        "\"positions\":6",
        "\"texcoords\":0",
        "\"normals\":0",
        "\"vertices\":6",
        "\"triangles\":4",
        "\"objects\":1",
        "\"warnings\":0",
        "\"surface_area\":3,",
    ] {
        assert!(line.contains(field), "{field} missing in {line}");
    }
    assert!(!line.contains('\n'));
    let cube = task7::load(&root().join("assets/cube.obj"), 60.0).unwrap();
    assert!(task7::info_json(&cube).contains("\"vertices\":24,\"triangles\":12,\"objects\":1"));
}

#[test]
fn info_reports_failure_for_a_bad_file() {
    let good = root().join("tests/obj/quad_lf.obj");
    assert!(task7::print_info(std::slice::from_ref(&good), 60.0));
    let bad: Vec<PathBuf> = vec![good, root().join("tests/obj/bad/nan.obj")];
    assert!(!task7::print_info(&bad, 60.0));
}
