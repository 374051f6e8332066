//! # Generator of Task #7's three meshes: `assets/cube.obj`, `sphere.obj`, `house.obj`
//!
//! **Slides:** Part 3, Task #7 [Задача #7]: "load three objects: a cube, a sphere and a
//! house". The course's original files are not available, so parvo writes its own, with
//! their `.mtl` libraries and small procedural textures, and commits the output. A test
//! (at the bottom of this file) regenerates them and checks that the committed files are
//! exactly what this program writes, so they never drift.
//!
//! What each file shows about OBJ:
//! - **cube**: 8 positions, 4 texture coordinates and 6 normals shared by six `v/vt/vn`
//!   quads; the GPU needs 24 vertices (each corner touches three faces with different
//!   normals).
//! - **sphere**: a UV sphere. The texture seam needs a duplicated column of vertices (same
//!   position, u = 0 and u = 1), and each pole is a fan of triangles whose pole corner has
//!   its own u in the middle of its segment, so the texture does not twist there.
//! - **house**: walls, a pitched roof, a door, windows and a chimney: triangles, quads and a
//!   concave 8-sided front wall (the door is cut out of it, so a fan would cover the door),
//!   `v/vt/vn` and `v/vt` faces (the roof's normals are computed, flat by `s off`), negative
//!   indices (the chimney), five objects and five textured materials with `map_Kd -s`
//!   tiling options.
//!
//! Run: `cargo run --example make_obj_assets` (writes `assets/`; `--out DIR` elsewhere).

use std::fmt::Write as _;
use std::path::PathBuf;

/// One generated file: its path under `assets/` and its content.
struct Asset {
    /// Path relative to the assets folder, e.g. `textures/brick.png`.
    name: &'static str,
    /// What the file holds.
    content: Content,
}

/// The content of a generated file.
enum Content {
    /// OBJ or MTL text.
    Text(String),
    /// A texture.
    Image(image::RgbaImage),
}

/// Every asset file, in a fixed order.
fn generate() -> Vec<Asset> {
    let text = |name, s| Asset { name, content: Content::Text(s) };
    let img = |name, i| Asset { name, content: Content::Image(i) };
    vec![
        text("cube.obj", cube_obj()),
        text("cube.mtl", "# parvo's cube material (written by samples/make_obj_assets.rs)\nnewmtl crate\nKd 1 1 1\nKs 0.3 0.3 0.3\nNs 32\nmap_Kd textures/crate.png\n".into()),
        text("sphere.obj", sphere_obj(16, 32)),
        text("sphere.mtl", "# parvo's sphere material (written by samples/make_obj_assets.rs)\nnewmtl globe\nKd 1 1 1\nKs 0.5 0.5 0.5\nNs 64\nmap_Kd textures/globe.png\n".into()),
        text("house.obj", house_obj()),
        text("house.mtl", house_mtl()),
        img("textures/crate.png", crate_texture()),
        img("textures/globe.png", globe_texture()),
        img("textures/brick.png", brick_texture()),
        img("textures/roof.png", roof_texture()),
        img("textures/wood.png", wood_texture()),
        img("textures/window.png", window_texture()),
        text("unwrapped_cube.obj", unwrapped_cube_obj()),
        text("unwrapped_cube.mtl", "# parvo's unwrapped cube (written by samples/make_obj_assets.rs)\nnewmtl cross\nKd 1 1 1\nKs 0.2 0.2 0.2\nNs 32\nmap_Kd textures/cube_cross.png\n".into()),
        img("textures/cube_cross.png", cube_cross_texture()),
        text("tiled_quad.obj", tiled_quad_obj()),
        text("tiled_quad.mtl", "# parvo's tiled quad (written by samples/make_obj_assets.rs)\nnewmtl brick\nKd 1 1 1\nKs 0.05 0.05 0.05\nNs 8\nmap_Kd textures/brick.png\n".into()),
    ]
}

/// Writes Task #7's meshes, materials and textures.
#[derive(clap::Parser, Debug)]
#[command(about = "Writes Task #7's cube, sphere and house (OBJ, MTL, textures) into assets/")]
struct Args {
    /// Folder to write into (default: the repository's `assets/`, found from the crate root).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

fn main() -> std::process::ExitCode {
    let args = <Args as clap::Parser>::parse();
    parvo::lesson::main(|| {
        let out = args.out.clone().unwrap_or_else(|| parvo::lesson::asset(""));
        for asset in generate() {
            let path = out.join(asset.name);
            // Each file is written under a temporary name and renamed: never half a file.
            match &asset.content {
                Content::Text(s) => parvo::lesson::write_text(&path, s)?,
                Content::Image(i) => parvo::lesson::save_png(&path, i)?,
            }
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------
// Writing OBJ text
// ---------------------------------------------------------------------------------------

/// `f32` as the shortest text that reads back to the same value (`0.5`, `-1`, `0.70710677`).
fn num(x: f32) -> String {
    // -0 would print as "-0"; it is the same point.
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x}")
}

fn v3(out: &mut String, kw: &str, p: [f32; 3]) {
    let _ = writeln!(out, "{kw} {} {} {}", num(p[0]), num(p[1]), num(p[2]));
}

fn vt(out: &mut String, uv: [f32; 2]) {
    let _ = writeln!(out, "vt {} {}", num(uv[0]), num(uv[1]));
}

/// The unit Newell normal of a polygon: the direction it faces, from its winding.
fn newell(points: &[[f32; 3]]) -> [f32; 3] {
    let mut n = [0.0f64; 3];
    for i in 0..points.len() {
        let (a, b) = (points[i].map(f64::from), points[(i + 1) % points.len()].map(f64::from));
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    // Rounded to 6 decimals so the file stays readable; it is normalised again on load.
    n.map(|c| ((c / len) * 1e6).round() as f32 / 1e6)
}

// ---------------------------------------------------------------------------------------
// The cube
// ---------------------------------------------------------------------------------------

/// The cube's six faces: outward normal and the four corners (position numbers, 1-based, by
/// bits: x = bit 0, y = bit 1, z = bit 2), counter-clockwise seen from outside.
const CUBE_FACES: [([f32; 3], [usize; 4]); 6] = [
    ([1.0, 0.0, 0.0], [2, 4, 8, 6]),
    ([-1.0, 0.0, 0.0], [1, 5, 7, 3]),
    ([0.0, 1.0, 0.0], [3, 7, 8, 4]),
    ([0.0, -1.0, 0.0], [1, 2, 6, 5]),
    ([0.0, 0.0, 1.0], [5, 6, 8, 7]),
    ([0.0, 0.0, -1.0], [1, 3, 4, 2]),
];

/// Position number `i` (1-based) of the cube: each coordinate ±1 from a bit of `i − 1`.
fn cube_corner(i: usize) -> [f32; 3] {
    let c = |bit: u32| if (i - 1) & (1 << bit) != 0 { 1.0 } else { -1.0 };
    [c(0), c(1), c(2)]
}

/// Where corner `p` of the face with `normal` lies in the cross unwrap: the texture is a 4×3
/// grid of squares, the four side faces in the middle row (−x, +z, +x, −z from left to right)
/// and +y above, −y below the +z face. Each face is unfolded about the edge it shares with
/// its neighbour in the cross, so neighbouring squares agree along every shared edge (the
/// seams of this unwrap are the outline of the cross: there, one 3D edge has two places).
fn cross_uv(normal: [f32; 3], p: [f32; 3]) -> [f32; 2] {
    let [x, y, z] = p;
    // (column, row, across, down) with across and down in [0, 1] inside the square.
    let (col, row, a, d) = match normal {
        [n, _, _] if n > 0.5 => (2.0, 1.0, (1.0 - z) / 2.0, (1.0 - y) / 2.0),
        [n, _, _] if n < -0.5 => (0.0, 1.0, (z + 1.0) / 2.0, (1.0 - y) / 2.0),
        [_, n, _] if n > 0.5 => (1.0, 0.0, (x + 1.0) / 2.0, (z + 1.0) / 2.0),
        [_, n, _] if n < -0.5 => (1.0, 2.0, (x + 1.0) / 2.0, (1.0 - z) / 2.0),
        [_, _, n] if n > 0.5 => (1.0, 1.0, (x + 1.0) / 2.0, (1.0 - y) / 2.0),
        _ => (3.0, 1.0, (1.0 - x) / 2.0, (1.0 - y) / 2.0),
    };
    [(col + a) / 4.0, (row + d) / 3.0]
}

/// The cube with a real unwrap: 8 positions, 14 texture coordinates (the corners of the
/// cross: a 3D corner on a seam has two or three), 6 normals, one texture for all faces.
fn unwrapped_cube_obj() -> String {
    let mut s = String::from(
        "# parvo's unwrapped cube (written by samples/make_obj_assets.rs): one texture, the six\n\
         # faces laid out as a cross (textures/cube_cross.png shows the layout). 8 positions,\n\
         # 14 texture coordinates, 6 normals; v/vt/vn quads, counter-clockwise from outside.\n\
         mtllib unwrapped_cube.mtl\no unwrapped_cube\n",
    );
    for i in 1..=8 {
        v3(&mut s, "v", cube_corner(i));
    }
    // Every distinct (u, v) once, in the order the faces first use them.
    let mut uvs: Vec<[f32; 2]> = Vec::new();
    let mut corners_vt = Vec::new();
    for (n, corners) in &CUBE_FACES {
        let ids: Vec<usize> = corners
            .iter()
            .map(|&c| {
                let uv = cross_uv(*n, cube_corner(c));
                match uvs.iter().position(|q| *q == uv) {
                    Some(k) => k + 1,
                    None => {
                        uvs.push(uv);
                        uvs.len()
                    }
                }
            })
            .collect();
        corners_vt.push(ids);
    }
    // OBJ's v grows upwards from the bottom row of the image (OpenGL's convention); the loader
    // turns it into Vulkan's v, which grows downwards from the top row, so write 1 − v.
    for uv in &uvs {
        vt(&mut s, [uv[0], 1.0 - uv[1]]);
    }
    for (n, _) in &CUBE_FACES {
        v3(&mut s, "vn", *n);
    }
    s.push_str("usemtl cross\ns off\n");
    for (fi, (_, corners)) in CUBE_FACES.iter().enumerate() {
        let line: Vec<String> =
            corners.iter().zip(&corners_vt[fi]).map(|(v, t)| format!("{v}/{t}/{}", fi + 1)).collect();
        let _ = writeln!(s, "f {}", line.join(" "));
    }
    s
}

/// The slide's sample quad: the slide gives only the range of its texture coordinates, −5 to
/// 5, which with repeat addressing shows the texture 10 times across and 10 times up
/// (tiling). Written with the optional `w` components (`v x y z 1`, `vt u v 0`), which are
/// the defaults and which MeshObjFile ignores.
fn tiled_quad_obj() -> String {
    let mut s = String::from(
        "# parvo's tiled quad (written by samples/make_obj_assets.rs): the slide's sample, texture\n\
         # coordinates from -5 to 5, so the brick texture tiles 10 x 10 with repeat addressing.\n\
         # The optional w components are written out: v x y z 1, vt u v 0 (the defaults).\n\
         mtllib tiled_quad.mtl\no tiled_quad\n",
    );
    for (x, y) in [(-1.0f32, -1.0f32), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        let _ = writeln!(s, "v {} {} 0 1", num(x), num(y));
    }
    for (u, v) in [(-5.0f32, -5.0f32), (5.0, -5.0), (5.0, 5.0), (-5.0, 5.0)] {
        let _ = writeln!(s, "vt {} {} 0", num(u), num(v));
    }
    s.push_str("vn 0 0 1\nusemtl brick\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
    s
}

/// The cross texture (512×384): each face's square in its own colour with its dice number in
/// pips, the unused corners a faint checker, and the **UV layout** drawn over it: every
/// triangle edge of the mesh in texture space (the quads' outlines and the diagonals the
/// loader cuts them along), as a modelling tool shows it.
fn cube_cross_texture() -> image::RgbaImage {
    let (w, h) = (512u32, 384u32);
    // Dice: +z 1, +x 2, +y 3, −y 4, −x 5, −z 6 (opposite faces sum to 7).
    let face_of = |col: u32, row: u32| -> Option<(usize, [f32; 3])> {
        match (col, row) {
            (1, 1) => Some((1, [0.85, 0.3, 0.25])),
            (2, 1) => Some((2, [0.95, 0.7, 0.2])),
            (1, 0) => Some((3, [0.3, 0.7, 0.35])),
            (1, 2) => Some((4, [0.25, 0.55, 0.85])),
            (0, 1) => Some((5, [0.6, 0.35, 0.75])),
            (3, 1) => Some((6, [0.35, 0.75, 0.8])),
            _ => None,
        }
    };
    let pips = |n: usize| -> Vec<(f32, f32)> {
        let (a, m, b) = (0.27, 0.5, 0.73);
        match n {
            1 => vec![(m, m)],
            2 => vec![(a, a), (b, b)],
            3 => vec![(a, a), (m, m), (b, b)],
            4 => vec![(a, a), (b, a), (a, b), (b, b)],
            5 => vec![(a, a), (b, a), (m, m), (a, b), (b, b)],
            _ => vec![(a, a), (b, a), (a, m), (b, m), (a, b), (b, b)],
        }
    };
    let mut img = image::RgbaImage::from_fn(w, h, |x, y| {
        let (col, row) = (x / 128, y / 128);
        let (fx, fy) = ((x % 128) as f32 / 128.0, (y % 128) as f32 / 128.0);
        match face_of(col, row) {
            Some((n, c)) => {
                if pips(n).iter().any(|&(px, py)| (fx - px).powi(2) + (fy - py).powi(2) < 0.0081) {
                    rgb(0.97, 0.97, 0.95)
                } else {
                    rgb(c[0], c[1], c[2])
                }
            }
            None if ((x / 16) + (y / 16)) % 2 == 0 => rgb(0.86, 0.86, 0.86),
            None => rgb(0.93, 0.93, 0.93),
        }
    });
    // The UV layout, from the same coordinates the OBJ file gets.
    let mut line = |a: [f32; 2], b: [f32; 2]| {
        let steps = 600;
        for i in 0..=steps {
            let t = i as f32 / steps as f32;
            let (u, v) = (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t);
            let (cx, cy) = ((u * w as f32).clamp(0.0, w as f32 - 1.0), (v * h as f32).clamp(0.0, h as f32 - 1.0));
            for (dx, dy) in [(0.0, 0.0), (-1.0, 0.0), (0.0, -1.0), (-1.0, -1.0)] {
                let (px, py) =
                    ((cx + dx).clamp(0.0, w as f32 - 1.0) as u32, (cy + dy).clamp(0.0, h as f32 - 1.0) as u32);
                img.put_pixel(px, py, rgb(0.1, 0.1, 0.12));
            }
        }
    };
    for (n, corners) in &CUBE_FACES {
        let uv: Vec<[f32; 2]> = corners.iter().map(|&c| cross_uv(*n, cube_corner(c))).collect();
        for k in 0..4 {
            line(uv[k], uv[(k + 1) % 4]);
        }
        // A convex quad is cut along its first diagonal (corner 0 to corner 2).
        line(uv[0], uv[2]);
    }
    img
}

fn cube_obj() -> String {
    let mut s = String::from(
        "# parvo's cube (written by samples/make_obj_assets.rs): 8 positions, 4 texture\n\
         # coordinates and 6 normals, shared by six v/vt/vn quads, counter-clockwise from outside.\n\
         mtllib cube.mtl\no cube\n",
    );
    for i in 0..8 {
        let c = |bit: u32| if i & (1 << bit) != 0 { 1.0 } else { -1.0 };
        v3(&mut s, "v", [c(0), c(1), c(2)]);
    }
    for uv in [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] {
        vt(&mut s, uv);
    }
    // Positions are numbered by bits: x = bit 0, y = bit 1, z = bit 2 (1-based in the file).
    let faces = CUBE_FACES;
    for (n, _) in &faces {
        v3(&mut s, "vn", *n);
    }
    s.push_str("usemtl crate\ns off\n");
    for (fi, (_, corners)) in faces.iter().enumerate() {
        let line: Vec<String> = corners.iter().enumerate().map(|(k, v)| format!("{v}/{}/{}", k + 1, fi + 1)).collect();
        let _ = writeln!(s, "f {}", line.join(" "));
    }
    s
}

// ---------------------------------------------------------------------------------------
// The sphere
// ---------------------------------------------------------------------------------------

/// A unit UV sphere with `stacks` bands and `slices` segments. u runs east with the
/// longitude, v = 1 at the north pole (OBJ's v points up).
fn sphere_obj(stacks: usize, slices: usize) -> String {
    let mut s = format!(
        "# parvo's unit sphere (written by samples/make_obj_assets.rs): {stacks} bands, {slices} segments.\n\
         # The seam (u = 0 and u = 1) shares positions but has two texture coordinates; each\n\
         # pole is a triangle fan whose pole corner has its own u, the middle of its segment.\n\
         mtllib sphere.mtl\no sphere\n"
    );
    let point = |i: usize, j: usize| {
        let theta = std::f64::consts::PI * i as f64 / stacks as f64; // 0 at the north pole
        let phi = std::f64::consts::TAU * j as f64 / slices as f64;
        [(theta.sin() * phi.cos()) as f32, theta.cos() as f32, (-theta.sin() * phi.sin()) as f32]
    };
    // Positions: north pole (1), rings 1..stacks-1 (slices each), south pole; normal = position.
    let mut positions = vec![[0.0, 1.0, 0.0]];
    for i in 1..stacks {
        positions.extend((0..slices).map(|j| point(i, j)));
    }
    positions.push([0.0, -1.0, 0.0]);
    for p in &positions {
        v3(&mut s, "v", *p);
    }
    for p in &positions {
        v3(&mut s, "vn", *p);
    }
    // Texture coordinates: rings with slices + 1 entries (the seam twice), then one per pole
    // triangle for each pole.
    for i in 1..stacks {
        for j in 0..=slices {
            vt(&mut s, [j as f32 / slices as f32, 1.0 - i as f32 / stacks as f32]);
        }
    }
    for (v, _) in [(1.0, "north"), (0.0, "south")] {
        for j in 0..slices {
            vt(&mut s, [(j as f32 + 0.5) / slices as f32, v]);
        }
    }
    let pos = |i: usize, j: usize| 2 + (i - 1) * slices + j % slices; // 1-based, ring i
    let tex = |i: usize, j: usize| 1 + (i - 1) * (slices + 1) + j;
    let south = positions.len();
    let pole_tex = |pole: usize, j: usize| (stacks - 1) * (slices + 1) + pole * slices + j + 1;
    s.push_str("usemtl globe\ns 1\n");
    for j in 0..slices {
        let c = |i, jj| format!("{}/{}/{}", pos(i, jj), tex(i, jj), pos(i, jj));
        let _ = writeln!(s, "f 1/{}/1 {} {}", pole_tex(0, j), c(1, j), c(1, j + 1));
    }
    for i in 1..stacks - 1 {
        for j in 0..slices {
            let c = |i, jj| format!("{}/{}/{}", pos(i, jj), tex(i, jj), pos(i, jj));
            let _ = writeln!(s, "f {} {} {} {}", c(i, j), c(i + 1, j), c(i + 1, j + 1), c(i, j + 1));
        }
    }
    for j in 0..slices {
        let c = |i, jj| format!("{}/{}/{}", pos(i, jj), tex(i, jj), pos(i, jj));
        let i = stacks - 1;
        let _ = writeln!(s, "f {} {south}/{}/{south} {}", c(i, j), pole_tex(1, j), c(i, j + 1));
    }
    s
}

// ---------------------------------------------------------------------------------------
// The house
// ---------------------------------------------------------------------------------------

/// Builds OBJ text one face at a time, writing each face's positions, texture coordinates
/// and (optionally) its normal just before it.
struct ObjWriter {
    s: String,
    nv: usize,
    nt: usize,
    nn: usize,
}

impl ObjWriter {
    /// A polygon (corners counter-clockwise from outside) with one UV per corner. With
    /// `normal`, the corners are `v/vt/vn` with the Newell normal; without, `v/vt` (the
    /// loader computes it). With `relative`, indices count back from the last element.
    fn face(&mut self, corners: &[([f32; 3], [f32; 2])], normal: bool, relative: bool) {
        let points: Vec<[f32; 3]> = corners.iter().map(|c| c.0).collect();
        for (p, _) in corners {
            v3(&mut self.s, "v", *p);
        }
        for (_, uv) in corners {
            vt(&mut self.s, *uv);
        }
        if normal {
            v3(&mut self.s, "vn", newell(&points));
            self.nn += 1;
        }
        let n = corners.len();
        let refs: Vec<String> = (0..n)
            .map(|k| {
                let (v, t) = if relative {
                    (format!("-{}", n - k), format!("-{}", n - k))
                } else {
                    ((self.nv + k + 1).to_string(), (self.nt + k + 1).to_string())
                };
                match (normal, relative) {
                    (true, true) => format!("{v}/{t}/-1"),
                    (true, false) => format!("{v}/{t}/{}", self.nn),
                    (false, _) => format!("{v}/{t}"),
                }
            })
            .collect();
        let _ = writeln!(self.s, "f {}", refs.join(" "));
        self.nv += n;
        self.nt += n;
    }
}

/// House dimensions (metres): half width, half depth, wall height, ridge height, overhang.
const W: f32 = 2.0;
const D: f32 = 1.5;
const H: f32 = 2.5;
const R: f32 = 4.0;
const OVER: f32 = 0.3;

fn house_obj() -> String {
    let mut w = ObjWriter {
        s: String::from(
            "# parvo's house (written by samples/make_obj_assets.rs): walls, a pitched roof, a door,\n\
             # windows and a chimney. Triangles, quads, a concave 8-gon (the front wall with the door\n\
             # cut out), v/vt/vn and v/vt faces, negative indices; five objects, five materials.\n\
             mtllib house.mtl\n",
        ),
        nv: 0,
        nt: 0,
        nn: 0,
    };
    // Walls: UVs in metres / size, so the brick texture (tiled by `-s` in the .mtl) keeps
    // one brick size on every wall.
    w.s.push_str("o walls\nusemtl brick\ns off\n");
    let front_uv = |x: f32, y: f32| [(x + W) / (2.0 * W), y / R];
    let front: Vec<([f32; 3], [f32; 2])> =
        [(-W, 0.0), (-0.45, 0.0), (-0.45, 1.7), (0.45, 1.7), (0.45, 0.0), (W, 0.0), (W, H), (-W, H)]
            .iter()
            .map(|&(x, y)| ([x, y, D], front_uv(x, y)))
            .collect();
    w.face(&front, true, false);
    let back: Vec<([f32; 3], [f32; 2])> =
        [(W, 0.0), (-W, 0.0), (-W, H), (W, H)].iter().map(|&(x, y)| ([x, y, -D], front_uv(-x, y))).collect();
    w.face(&back, true, false);
    for side in [1.0f32, -1.0] {
        let x = side * W;
        // Seen from outside (+x for the right wall), "right" is -z; the left wall mirrors it.
        let uv = |z: f32, y: f32| [(D - side * z) / (2.0 * W), y / R];
        let wall = [(D * side, 0.0), (-D * side, 0.0), (-D * side, H), (D * side, H)];
        let quad: Vec<([f32; 3], [f32; 2])> = wall.iter().map(|&(z, y)| ([x, y, z], uv(z, y))).collect();
        w.face(&quad, true, false);
        // The gable: a triangle up to the ridge.
        let gable: Vec<([f32; 3], [f32; 2])> =
            [(D * side, H), (-D * side, H), (0.0, R)].iter().map(|&(z, y)| ([x, y, z], uv(z, y))).collect();
        w.face(&gable, true, false);
    }

    // The roof: two slopes with an overhang; `v/vt` with `s off`, so the loader computes
    // flat normals from the winding.
    w.s.push_str("o roof\nusemtl roof\ns off\n");
    let eave_y = H - OVER * (R - H) / D;
    let (ex, ez) = (W + OVER, D + OVER);
    for side in [1.0f32, -1.0] {
        let quad = [
            ([-ex * side, eave_y, ez * side], [0.0, 0.0]),
            ([ex * side, eave_y, ez * side], [1.0, 0.0]),
            ([ex * side, R, 0.0], [1.0, 1.0]),
            ([-ex * side, R, 0.0], [0.0, 1.0]),
        ];
        w.face(&quad, false, false);
    }
    // The door fills the notch of the front wall.
    w.s.push_str("o door\nusemtl wood\ns off\n");
    let door = [
        ([-0.45, 0.0, D], [0.0, 0.0]),
        ([0.45, 0.0, D], [1.0, 0.0]),
        ([0.45, 1.7, D], [1.0, 1.0]),
        ([-0.45, 1.7, D], [0.0, 1.0]),
    ];
    w.face(&door, true, false);

    // Windows: quads 2 cm in front of the walls (no z-fighting with the bricks behind).
    w.s.push_str("o windows\nusemtl window\ns off\n");
    let z = D + 0.02;
    for (x0, x1) in [(-1.6, -0.9), (0.9, 1.6)] {
        let quad = [
            ([x0, 1.0, z], [0.0, 0.0]),
            ([x1, 1.0, z], [1.0, 0.0]),
            ([x1, 1.9, z], [1.0, 1.0]),
            ([x0, 1.9, z], [0.0, 1.0]),
        ];
        w.face(&quad, true, false);
    }
    for side in [1.0f32, -1.0] {
        let x = side * (W + 0.02);
        let quad = [
            ([x, 1.0, 0.45 * side], [0.0, 0.0]),
            ([x, 1.0, -0.45 * side], [1.0, 0.0]),
            ([x, 1.9, -0.45 * side], [1.0, 1.0]),
            ([x, 1.9, 0.45 * side], [0.0, 1.0]),
        ];
        w.face(&quad, true, false);
    }

    // The chimney on the front slope: four sides and a top, with relative indices (each
    // face refers to the elements written just before it).
    w.s.push_str("o chimney\nusemtl chimney\ns off\n");
    let (x0, x1, z0, z1, y0, y1) = (1.0, 1.5, 0.4, 0.9, 3.0, 4.6);
    let sides: [[[f32; 3]; 4]; 4] = [
        [[x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]],
        [[x1, y0, z1], [x1, y0, z0], [x1, y1, z0], [x1, y1, z1]],
        [[x1, y0, z0], [x0, y0, z0], [x0, y1, z0], [x1, y1, z0]],
        [[x0, y0, z0], [x0, y0, z1], [x0, y1, z1], [x0, y1, z0]],
    ];
    for side in sides {
        let uvs = [[0.0, 0.0], [0.5, 0.0], [0.5, 1.0], [0.0, 1.0]];
        let quad: Vec<([f32; 3], [f32; 2])> = side.iter().zip(uvs).map(|(p, t)| (*p, t)).collect();
        w.face(&quad, true, true);
    }
    let top = [
        ([x0, y1, z1], [0.0, 0.0]),
        ([x1, y1, z1], [0.5, 0.0]),
        ([x1, y1, z0], [0.5, 0.5]),
        ([x0, y1, z0], [0.0, 0.5]),
    ];
    w.face(&top, true, true);
    w.s
}

fn house_mtl() -> String {
    "# parvo's house materials (written by samples/make_obj_assets.rs). `-s` tiles a texture:\n\
     # the walls' UVs run 0..1 over 4 m, and the brick texture repeats 8 times across and 8 up.\n\
     newmtl brick\nKd 1 1 1\nKs 0.05 0.05 0.05\nNs 8\nmap_Kd -s 8 8 1 textures/brick.png\n\n\
     newmtl roof\nKd 1 1 1\nKs 0.2 0.2 0.2\nNs 16\nmap_Kd -s 3 2 1 textures/roof.png\n\n\
     newmtl wood\nKd 1 1 1\nKs 0.1 0.1 0.1\nNs 16\nmap_Kd textures/wood.png\n\n\
     newmtl window\nKd 1 1 1\nKs 0.9 0.9 0.9\nNs 128\nmap_Kd textures/window.png\n\n\
     newmtl chimney\nKd 0.8 0.7 0.7\nKs 0.05 0.05 0.05\nNs 8\nmap_Kd -s 2 4 1 textures/brick.png\n"
        .to_string()
}

// ---------------------------------------------------------------------------------------
// Textures (procedural, deterministic)
// ---------------------------------------------------------------------------------------

/// A deterministic hash of a cell to 0..1, for colour variation between bricks and planks.
fn hash(x: u32, y: u32, seed: u32) -> f32 {
    let mut h = x.wrapping_mul(0x8da6_b343) ^ y.wrapping_mul(0xd816_3841) ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    (h & 0xffff) as f32 / 65535.0
}

fn rgb(r: f32, g: f32, b: f32) -> image::Rgba<u8> {
    let c = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    image::Rgba([c(r), c(g), c(b), 255])
}

fn brick_texture() -> image::RgbaImage {
    // 4 rows of 2 bricks, every other row shifted by half a brick; mortar 3 texels.
    image::RgbaImage::from_fn(128, 128, |x, y| {
        let row = y / 32;
        let shifted = (x + if row % 2 == 1 { 32 } else { 0 }) % 128;
        let col = shifted / 64;
        if y % 32 < 3 || shifted % 64 < 3 {
            return rgb(0.78, 0.76, 0.72);
        }
        let k = hash(col, row, 1) * 0.25 + hash(x, y, 2) * 0.06;
        rgb(0.62 + k, 0.24 + k * 0.5, 0.17 + k * 0.3)
    })
}

fn roof_texture() -> image::RgbaImage {
    // Rows of rounded tiles: the bottom edge of each tile is an arc, darker at the overlap.
    image::RgbaImage::from_fn(128, 128, |x, y| {
        let row = y / 32;
        let shifted = (x + if row % 2 == 1 { 16 } else { 0 }) % 128;
        let (col, fx, fy) = (shifted / 32, (shifted % 32) as f32 / 32.0 - 0.5, (y % 32) as f32 / 32.0);
        let arc = 0.75 + 0.25 * (1.0 - 4.0 * fx * fx);
        let shade = if fy > arc { 0.45 } else { 1.0 - 0.35 * fy };
        let k = hash(col, row, 3) * 0.15;
        rgb((0.55 + k) * shade, (0.2 + k * 0.4) * shade, (0.12 + k * 0.2) * shade)
    })
}

fn wood_texture() -> image::RgbaImage {
    // Four vertical planks with wavy grain and dark gaps; a brass knob.
    image::RgbaImage::from_fn(64, 128, |x, y| {
        let plank = x / 16;
        if x % 16 == 0 {
            return rgb(0.2, 0.12, 0.06);
        }
        let (dx, dy) = (x as f32 - 52.0, y as f32 - 64.0);
        if dx * dx + dy * dy < 12.0 {
            return rgb(0.85, 0.7, 0.3);
        }
        let grain =
            ((x as f32 * 0.9 + (y as f32 * 0.15).sin() * 2.0 + hash(plank, 0, 4) * 6.0).sin() * 0.5 + 0.5) * 0.12;
        rgb(0.45 + grain, 0.27 + grain * 0.6, 0.13 + grain * 0.3)
    })
}

fn window_texture() -> image::RgbaImage {
    // A white frame with a cross, and panes shading from pale sky to deeper blue.
    image::RgbaImage::from_fn(64, 64, |x, y| {
        let frame = !(5..59).contains(&x) || !(5..59).contains(&y) || (30..34).contains(&x) || (30..34).contains(&y);
        if frame {
            rgb(0.93, 0.93, 0.9)
        } else {
            let t = y as f32 / 64.0;
            rgb(0.55 - 0.25 * t, 0.7 - 0.2 * t, 0.9 - 0.1 * t)
        }
    })
}

fn crate_texture() -> image::RgbaImage {
    // A wooden crate face: planks, a frame and a diagonal brace; an "F" in the top left
    // corner shows the orientation (it reads correctly only if v is not flipped).
    image::RgbaImage::from_fn(128, 128, |x, y| {
        let (fx, fy) = (x as f32, y as f32);
        let frame = !(12..116).contains(&x) || !(12..116).contains(&y);
        let brace = (fx - fy).abs() < 9.0;
        let letter = (16..20).contains(&x) && (16..40).contains(&y)
            || (16..32).contains(&x) && (16..20).contains(&y)
            || (16..28).contains(&x) && (26..30).contains(&y);
        if letter {
            return rgb(0.1, 0.08, 0.05);
        }
        let plank = y / 26;
        let grain = ((fy * 0.7 + (fx * 0.05).sin() * 3.0).sin() * 0.5 + 0.5) * 0.08 + hash(plank, 7, 5) * 0.1;
        let base = if frame || brace { 0.5 } else { 0.62 };
        let edge = if !frame && !brace && y % 26 == 0 { 0.6 } else { 1.0 };
        rgb((base + grain) * edge, (base * 0.66 + grain * 0.6) * edge, (base * 0.35 + grain * 0.3) * edge)
    })
}

fn globe_texture() -> image::RgbaImage {
    // A latitude/longitude chart, 256×128 (2:1 like the sphere's u/v ranges): blue bands,
    // grid lines every 30°, the equator and the prime meridian (u = 0, the seam) in red, and
    // a yellow line at u = 0.25 so the texture's direction is visible.
    image::RgbaImage::from_fn(256, 128, |x, y| {
        let (lon, lat) = (x as f32 / 256.0 * 360.0, 90.0 - y as f32 / 128.0 * 180.0);
        let near = |a: f32, step: f32, w: f32| {
            let m = a.rem_euclid(step);
            m < w || m > step - w
        };
        if lat.abs() < 1.2 || !(1.5..=358.5).contains(&lon) {
            return rgb(0.85, 0.1, 0.1);
        }
        if (lon - 90.0).abs() < 1.5 {
            return rgb(0.95, 0.85, 0.1);
        }
        if near(lon, 30.0, 0.8) || near(lat, 30.0, 0.8) {
            return rgb(0.9, 0.9, 0.9);
        }
        let band = ((lat + 90.0) / 30.0) as u32;
        let k = if band.is_multiple_of(2) { 0.0 } else { 0.08 };
        let shade = 1.0 - lat.abs() / 180.0;
        rgb((0.1 + k) * shade, (0.35 + k) * shade, (0.7 + k) * shade)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assets() -> PathBuf {
        parvo::lesson::asset("")
    }

    /// The committed assets are exactly what `samples/make_obj_assets.rs` writes: text byte for
    /// byte, textures texel for texel (PNG compression may differ between image versions).
    #[test]
    fn committed_assets_match_the_generator() {
        for asset in generate() {
            let path = assets().join(asset.name);
            match asset.content {
                Content::Text(text) => {
                    let committed =
                        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                    assert!(
                        committed == text,
                        "{} differs from the generator's output; run `cargo run --example make_obj_assets`",
                        path.display()
                    );
                }
                Content::Image(img) => {
                    let committed = image::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgba8();
                    assert!(committed == img, "{} differs from the generator's texture", path.display());
                }
            }
        }
    }

    /// The cross unwrap is a real one: 14 distinct texture coordinates (8 corners, 6 of them
    /// twice or three times on the cross's outline), and along each of the five edges inside
    /// the cross the two faces that meet there put both end corners at the same (u, v).
    #[test]
    fn cross_unwrap_agrees_along_its_inner_edges() {
        let mut all: Vec<[f32; 2]> = Vec::new();
        for (n, corners) in &CUBE_FACES {
            for &c in corners {
                let uv = cross_uv(*n, cube_corner(c));
                if !all.contains(&uv) {
                    all.push(uv);
                }
            }
        }
        assert_eq!(all.len(), 14);
        let face = |normal: [f32; 3]| CUBE_FACES.iter().find(|(n, _)| *n == normal).unwrap();
        let front = face([0.0, 0.0, 1.0]);
        for (a, b) in [
            (front, face([0.0, 1.0, 0.0])),
            (front, face([0.0, -1.0, 0.0])),
            (front, face([1.0, 0.0, 0.0])),
            (front, face([-1.0, 0.0, 0.0])),
            (face([1.0, 0.0, 0.0]), face([0.0, 0.0, -1.0])),
        ] {
            let shared: Vec<usize> = a.1.iter().copied().filter(|c| b.1.contains(c)).collect();
            assert_eq!(shared.len(), 2, "faces {:?} and {:?} share an edge", a.0, b.0);
            for c in shared {
                assert_eq!(cross_uv(a.0, cube_corner(c)), cross_uv(b.0, cube_corner(c)), "corner {c}");
            }
        }
    }
}
