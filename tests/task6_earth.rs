//! Task #6: screenshots of the three stages, the accuracy of each tangent frame against the
//! truth, and per-vertex against per-pixel lighting.

mod common;

#[allow(dead_code)]
#[path = "../samples/task6_earth.rs"]
mod task6;

use common::{assert_clean, check_screenshot, lavapipe, Thresholds};
use glam::DVec3;
use parvo::normal_map::uv_to_lat_lon;
use parvo::sphere::{self, SphereMesh, VertexLayout};
use parvo::tangent_frames::TangentFrame;
use parvo::vk;

/// Smooth shading and photographs: identical run to run on one machine. A mean FLIP of 0.02
/// leaves room for other CPUs' rounding in a few pixels; a wrong frame (relief lit from
/// another side) or a missing texture moves whole regions (mean > 0.05).
const T: Thresholds = Thresholds { mean: 0.02, percentile: Some((0.999, 0.5)) };

fn small(width: u32, height: u32) -> task6::Options {
    let mut opts = task6::Options::defaults();
    opts.width = width;
    opts.height = height;
    opts
}

#[test]
fn screenshots_of_the_three_stages() {
    let device = lavapipe();
    let opts = small(256, 256);
    check_screenshot("task6_earth_a_lighting", &task6::render_stage_a(&device, &opts).unwrap(), T);
    let textures = task6::load_textures(&device, &opts).unwrap();
    let b = task6::render_stage(&device, &opts, &textures, task6::Output::Relief).unwrap();
    check_screenshot("task6_earth_b_normal_map", &b, T);
    let c = task6::render_stage(&device, &opts, &textures, task6::Output::Earth).unwrap();
    check_screenshot("task6_earth_c_earth", &c, T);
    drop(textures);
    assert_clean(&device);
}

/// The largest angle between the interpolated vertex normal normalize(P) at a point P of a
/// flat triangle and the sphere's normal at P's interpolated uv: how far even a perfect frame
/// built from the interpolated normal can be rotated on this mesh.
fn normal_uv_mismatch_deg(segments: u32) -> f64 {
    let mesh = SphereMesh::new(segments, VertexLayout::POSITION_NORMAL_UV).unwrap();
    let f = mesh.layout.floats();
    let v = |i: u32| {
        let s = &mesh.vertices[i as usize * f..];
        (DVec3::new(s[0].into(), s[1].into(), s[2].into()), glam::DVec2::new(s[6].into(), s[7].into()))
    };
    let mut worst = 0.0f64;
    for r in 0..mesh.rings {
        for t in sphere::quad_triangles(segments, r, 0) {
            let [(p0, t0), (p1, t1), (p2, t2)] = t.map(v);
            for i in 0..=16 {
                for j in 0..=16 - i {
                    let (a, b) = (f64::from(i) / 16.0, f64::from(j) / 16.0);
                    let p = (p0 * (1.0 - a - b) + p1 * a + p2 * b).normalize();
                    let uv = t0 * (1.0 - a - b) + t1 * a + t2 * b;
                    let (lat, lon) = uv_to_lat_lon(uv.x, uv.y);
                    worst = worst.max(p.angle_between(sphere::lat_lon_to_dir(lat, lon)));
                }
            }
        }
    }
    worst.to_degrees()
}

/// Each frame's world normals against the truth, in a view centred on the slide's singular
/// direction (1,1,1)/√3 (35.26° N, 45° E in the Earth's axes), facing the camera.
#[test]
fn tangent_frames_against_the_truth() {
    let device = lavapipe();
    let mut opts = small(192, 192);
    opts.view_lat = (1.0f64 / 3f64.sqrt()).asin().to_degrees();
    opts.view_lon = 45.0;
    let segments = opts.earth_segments().unwrap();
    let textures = task6::load_textures(&device, &opts).unwrap();
    let truth = task6::reference_normals(&opts, &textures.normal_map_rgba);
    let on_mesh = task6::reference_normals_on_mesh(&opts, &textures.normal_map_rgba).unwrap();
    let mesh_share = task6::compare_references(&on_mesh, &truth);

    // The bound for a frame that follows the UVs, against the truth as the mesh samples it:
    // (1) the frame is built around the interpolated normal, which differs from the exact
    // normal at the interpolated uv by at most `mismatch`; rotating a frame by an angle moves
    // the mapped normal by at most that angle. (2) The GPU may filter 8-bit texels in 8-bit
    // precision (lavapipe does, and the Vulkan spec allows it), so the filtered texel can be
    // one code off in each component: 2/255 in x and in y, an angle of atan(√2·2/255) ≈ 0.64°.
    let mismatch = normal_uv_mismatch_deg(segments);
    let quantum = (2f64.sqrt() * 2.0 / 255.0).atan().to_degrees();
    let frame_bound = mismatch + quantum;
    // Against the truth itself the angles add (triangle inequality, pixel by pixel, so also
    // for the means): the mesh's share, computed on the CPU, plus the frame's bound.
    let truth_bound = mesh_share.mean_deg + frame_bound;

    let mut stats = std::collections::HashMap::new();
    for frame in TangentFrame::ALL {
        let (normals, _) = task6::render_normals(&device, &opts, &textures, frame, 1).unwrap();
        let vs_truth = task6::compare_normals(&normals, &truth);
        let vs_mesh = task6::compare_normals(&normals, &on_mesh);
        eprintln!("{:<12} vs truth {vs_truth:?}\n{:<12} vs mesh  {vs_mesh:?}", frame.name(), "");
        assert!(vs_truth.pixels > 20_000, "{}: only {} pixels compared", frame.name(), vs_truth.pixels);
        if frame != TangentFrame::Slide {
            assert_eq!(vs_truth.nan_pixels, 0, "{}: NaN pixels", frame.name());
            assert!(vs_truth.max_deg.is_finite());
        }
        stats.insert(frame, (vs_truth, vs_mesh));
    }
    let (analytic, analytic_mesh) = stats[&TangentFrame::Analytic];
    eprintln!("mesh share {mesh_share:?}; mismatch {mismatch:.3}°, quantum {quantum:.3}°");
    // The lesson's default.
    assert!(analytic.mean_deg < truth_bound, "analytic mean {} >= {truth_bound}", analytic.mean_deg);
    for frame in [TangentFrame::Analytic, TangentFrame::MikkTSpace] {
        let (_, m) = stats[&frame];
        assert!(m.mean_deg < frame_bound, "{}: own error {} >= {frame_bound}", frame.name(), m.mean_deg);
    }
    // The derivative frame's T is the gradient of u over one flat triangle; it differs from
    // the exact east by at most the triangle's angular size, 360°/segments.
    let (_, d) = stats[&TangentFrame::Derivatives];
    let facet = 360.0 / f64::from(segments);
    assert!(d.max_deg < facet + frame_bound, "derivatives: own error up to {} >= {}", d.max_deg, facet + frame_bound);
    // Frames that ignore the UVs rotate the relief: many times the UV-following error.
    for frame in [TangentFrame::Slide, TangentFrame::StableOnb] {
        let (_, m) = stats[&frame];
        assert!(m.mean_deg > 5.0 * analytic_mesh.mean_deg, "{}: {} is not clearly worse", frame.name(), m.mean_deg);
    }
    // Around the singular point the slide's frame spins through every angle.
    assert!(stats[&TangentFrame::Slide].0.max_deg > 90.0);
    drop(textures);
    assert_clean(&device);
}

/// Per-vertex lighting is worse than per-pixel on a coarse sphere, and both converge to the
/// analytic answer as the sphere gets finer.
#[test]
fn per_pixel_lighting_beats_per_vertex_lighting() {
    let device = lavapipe();
    let opts = small(160, 160);
    let truth = task6::reference_diffuse(&opts);
    let measure = (1.0, 0.0, vk::Format::R32G32B32A32_SFLOAT);
    let err = |segments: u32, per_vertex: bool| {
        let (target, _) = task6::render_diffuse(&device, &opts, segments, per_vertex, measure, 1).unwrap();
        task6::compare_diffuse(&target.read_f32().unwrap(), &truth).0
    };
    let (v12, p12, v48) = (err(12, true), err(12, false), err(48, true));
    eprintln!("mean |error|: per vertex 12 seg {v12:.5}, per pixel 12 seg {p12:.5}, per vertex 48 seg {v48:.5}");
    assert!(v12 > 1.3 * p12, "per vertex {v12} vs per pixel {p12}");
    // Halving the triangle size quarters the interpolation error (second order): 4× finer
    // should give well over 4× less.
    assert!(v48 < v12 / 4.0, "{v48} vs {v12}");
    assert_clean(&device);
}

/// The Earth's normal map: mostly blue, tilted where the Himalaya are.
#[test]
fn earth_normal_map_is_blue_with_tilted_mountains() {
    let grey = parvo::texture::load_luma8(&std::path::Path::new(task6::ASSETS).join("earth-topology.png")).unwrap();
    let heights =
        parvo::normal_map::HeightMap::from_gray8(&grey, parvo::normal_map::EARTH_TOPOLOGY_METRES_PER_LEVEL).unwrap();
    let map = parvo::normal_map::NormalMap::from_height_map(&heights, &Default::default()).unwrap();
    assert!(map.normals.iter().all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-5 && n.z > 0.0));
    let blue = map.mean_blue();
    assert!(blue > 0.95 && blue < 1.0, "mean blue {blue}");
    // Texel of (28° N, 87° E), Everest's neighbourhood: steep at 30× exaggeration.
    let (col, row) = (((87.0 + 180.0) / 360.0 * 2048.0) as u32, ((90.0 - 28.0) / 180.0 * 1024.0) as u32);
    let tilt = (row - 8..row + 8)
        .flat_map(|r| (col - 8..col + 8).map(move |c| (c, r)))
        .map(|(c, r)| map.at(c, r).z.acos().to_degrees())
        .fold(0.0f32, f32::max);
    assert!(tilt > 20.0, "Himalaya tilt {tilt}°");
    // And the middle of the Pacific is flat.
    assert_eq!(map.at(((-150.0 + 180.0) / 360.0 * 2048.0) as u32, 512).z, 1.0);
}
