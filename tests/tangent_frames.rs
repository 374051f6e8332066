//! The compiled GLSL of `shaders-glsl/include/tangent_frames.glsl` and of the slide's
//! `calcNormalFromNormalMap` (`include/normal_map_slide.glsl`), run on the GPU by
//! `shaders-glsl/tangent_frames_test.comp` over thousands of random inputs and the hard cases,
//! compared with the Rust reference in `engine/shading/tangent_frames.rs`.

use std::sync::Arc;

use glam::{Vec2, Vec3, Vec4};
use parvo::shading::tangent_frames::{self as tf, TangentFrame};
use parvo::{
    vk, Binding, Buffer, ComputePipeline, DescriptorSet, Device, DeviceConfig, Sampler, SamplerDesc, Validation,
};

fn lavapipe() -> Arc<Device> {
    Device::new(&DeviceConfig { device: Some("llvmpipe".into()), validation: Some(Validation::Required), quiet: true })
        .unwrap_or_else(|e| panic!("tests need lavapipe and the validation layer: {e}\n  fix: run `make deps`"))
}

/// One input of the compute shader (the `Case` struct, std430: seven vec4).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Case {
    normal: [f32; 4],
    n_tex: [f32; 4],
    uv: [f32; 4],
    tangent: [f32; 4],
    dpdx: [f32; 4],
    dpdy: [f32; 4],
    duv: [f32; 4],
}

/// A small deterministic generator (the test must be reproducible).
struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
    fn signed(&mut self) -> f32 {
        self.unit() * 2.0 - 1.0
    }
    fn dir(&mut self) -> Vec3 {
        loop {
            let v = Vec3::new(self.signed(), self.signed(), self.signed());
            if (0.01..=1.0).contains(&v.length_squared()) {
                return v.normalize();
            }
        }
    }
    /// A direction in the upper hemisphere z ≥ 0, what a normal map stores.
    fn hemisphere(&mut self) -> Vec3 {
        let d = self.dir();
        Vec3::new(d.x, d.y, d.z.abs())
    }
}

const TEX: u32 = 16;

fn v4(v: Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

/// A case for normal `n`, map normal `n_tex` and uv; the texel for the slide's fetch is case
/// number `i` modulo the texture's 256 texels.
fn case(rng: &mut Lcg, i: u32, n: Vec3, n_tex: Vec3, uv: Vec2) -> Case {
    // A valid tangent: anything not parallel to n; w = ±1 at random.
    let tangent = (n.cross(rng.dir()) + n * 0.3 * rng.signed()).normalize_or(Vec3::X);
    let w = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
    let (dpdx, dpdy) = (n.cross(rng.dir()) * 0.01, n.cross(rng.dir()) * 0.01);
    let texel = Vec2::new(((i % TEX) as f32 + 0.5) / TEX as f32, (((i / TEX) % TEX) as f32 + 0.5) / TEX as f32);
    let duv = [rng.signed() * 0.01, rng.signed() * 0.01, rng.signed() * 0.01, rng.signed() * 0.01];
    Case {
        normal: v4(n, 0.0),
        n_tex: v4(n_tex, 0.0),
        uv: [uv.x, uv.y, texel.x, texel.y],
        tangent: v4(tangent, w),
        dpdx: v4(dpdx, 0.0),
        dpdy: v4(dpdy, 0.0),
        duv,
    }
}

fn cases() -> (Vec<Case>, Vec<&'static str>) {
    let mut rng = Lcg(2024);
    let diag = Vec3::ONE.normalize();
    let mut out = Vec::new();
    let mut labels = Vec::new();
    // The hard cases first; each with map normals at the edge of the hemisphere (z = 0) too.
    let edge = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::new(0.6, 0.8, 0.0), Vec3::Z];
    let hard = [
        (diag, "n = +(1,1,1)/√3"),
        (-diag, "n = −(1,1,1)/√3"),
        ((diag + Vec3::new(1e-7, 0.0, 0.0)).normalize(), "n within 1e-7 of (1,1,1)/√3"),
        ((diag + Vec3::new(0.0, 1e-3, 0.0)).normalize(), "n within 1e-3 of (1,1,1)/√3"),
        (Vec3::Z, "n = +z"),
        (-Vec3::Z, "n = −z"),
        (Vec3::new(0.0, 1e-7, -1.0).normalize(), "n within 1e-7 of −z"),
        (Vec3::new(1e-4, -1e-4, -1.0).normalize(), "n within 1e-4 of −z"),
        (Vec3::new(-1e-6, 0.0, 1.0).normalize(), "n within 1e-6 of +z"),
        (Vec3::Y, "north pole"),
        (-Vec3::Y, "south pole"),
    ];
    for (n, label) in hard {
        for t in edge {
            let v = if n.y > 0.999 {
                0.0
            } else if n.y < -0.999 {
                1.0
            } else {
                0.5
            };
            let uv = Vec2::new(rng.unit(), v);
            out.push(case(&mut rng, out.len() as u32, n, t, uv));
            labels.push(label);
        }
    }
    // Degenerate derivatives (zero uv footprint): the derivative frame must fall back.
    let mut degenerate = case(&mut rng, out.len() as u32, Vec3::Z, Vec3::X, Vec2::new(0.5, 0.5));
    degenerate.dpdx = [0.0; 4];
    degenerate.dpdy = [0.0; 4];
    degenerate.duv = [0.0; 4];
    out.push(degenerate);
    labels.push("zero derivatives");
    // Thousands of random cases.
    for _ in 0..4096 {
        let (n, t, uv) = (rng.dir(), rng.hemisphere(), Vec2::new(rng.unit(), rng.unit()));
        out.push(case(&mut rng, out.len() as u32, n, t, uv));
        labels.push("random");
    }
    (out, labels)
}

fn angle(a: Vec3, b: Vec3) -> f64 {
    let (a, b) = (a.as_dvec3(), b.as_dvec3());
    a.cross(b).length().atan2(a.dot(b))
}

#[test]
fn compiled_glsl_matches_the_rust_reference() {
    let device = lavapipe();
    let (cases, labels) = cases();
    let count = cases.len() as u32;

    // The slide's function samples a texture: a 16×16 map of random encoded normals, read
    // with a NEAREST sampler at texel centres, so the fetch returns exactly one texel.
    let mut rng = Lcg(7);
    let texels: Vec<[u8; 3]> = (0..TEX * TEX).map(|_| parvo::shading::normal_map::encode(rng.hemisphere())).collect();
    let img = image::RgbaImage::from_fn(TEX, TEX, |x, y| {
        let [r, g, b] = texels[(y * TEX + x) as usize];
        image::Rgba([r, g, b, 255])
    });
    let texture = parvo::texture::upload_rgba8(&device, "test normal map", &img, vk::Format::R8G8B8A8_UNORM).unwrap();
    let sampler = Sampler::new(&device, "nearest", SamplerDesc::NEAREST).unwrap();

    let inputs =
        Arc::new(Buffer::with_data(&device, "frame cases", vk::BufferUsageFlags::STORAGE_BUFFER, &cases).unwrap());
    let outputs = Arc::new(
        Buffer::new(
            &device,
            "frame results",
            u64::from(count) * 6 * 16,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            parvo::MemoryLocation::GpuToCpu,
        )
        .unwrap(),
    );
    let stages = vk::ShaderStageFlags::COMPUTE;
    let set = DescriptorSet::new(
        &device,
        "frame test",
        &[
            Binding::Storage { buffer: inputs.clone(), stages },
            Binding::Storage { buffer: outputs.clone(), stages },
            Binding::Texture { image: texture.clone(), sampler: sampler.clone(), stages },
        ],
    )
    .unwrap();
    let pipeline =
        ComputePipeline::new(&device, "frame test", parvo::vulkan::shaders::TANGENT_FRAMES_TEST_COMP, &[set.layout], 4)
            .unwrap();
    device
        .submit_once("frame test", |cmd| {
            pipeline.dispatch(cmd, set.set, &count, [count.div_ceil(64), 1, 1]);
            // The shader's storage writes must be visible to the host reading `outputs`.
            parvo::vulkan::commands::memory_barrier(
                &device,
                cmd,
                (vk::PipelineStageFlags2::COMPUTE_SHADER, vk::AccessFlags2::SHADER_STORAGE_WRITE),
                (vk::PipelineStageFlags2::HOST, vk::AccessFlags2::HOST_READ),
            );
            Ok(())
        })
        .unwrap();
    let results: Vec<Vec4> =
        bytemuck::cast_slice::<u8, [f32; 4]>(outputs.read().unwrap()).iter().map(|v| Vec4::from_array(*v)).collect();

    let diag = Vec3::ONE.normalize();
    let mut worst = [0.0f64; 6];
    for (i, c) in cases.iter().enumerate() {
        let n = Vec4::from_array(c.normal).truncate();
        let n_tex = Vec4::from_array(c.n_tex).truncate();
        let uv = Vec2::new(c.uv[0], c.uv[1]);
        let duv = Vec4::from_array(c.duv);
        let reference = [
            tf::slide(n).apply(n_tex),
            tf::stable_onb(n).apply(n_tex),
            tf::analytic(n, uv).apply(n_tex),
            tf::mikktspace(n, Vec4::from_array(c.tangent)).apply(n_tex),
            tf::derivatives(
                n,
                Vec4::from_array(c.dpdx).truncate(),
                Vec4::from_array(c.dpdy).truncate(),
                Vec2::new(duv.x, duv.y),
                Vec2::new(duv.z, duv.w),
            )
            .apply(n_tex),
            {
                let (tx, ty) = ((c.uv[2] * TEX as f32) as u32, (c.uv[3] * TEX as f32) as u32);
                let [r, g, b] = texels[(ty * TEX + tx) as usize];
                tf::calc_normal_from_normal_map(n, Vec3::new(f32::from(r), f32::from(g), f32::from(b)) / 255.0)
            },
        ];
        // The slide's frame is ill-conditioned near the diagonal: the GPU and the CPU round
        // cross(n, (1,1,1)) differently, and the relative error of that short vector is about
        // 1e-7 / |cross|. Allow exactly that much, plus 1e-5 rad for ordinary rounding.
        let conditioning = n.cross(Vec3::ONE).length() as f64;
        for (k, want) in reference.iter().enumerate() {
            let got = results[6 * i + k].truncate();
            let what = format!(
                "case {i} ({}), {}",
                labels[i],
                ["slide", "stable_onb", "analytic", "mikktspace", "derivatives", "calcNormalFromNormalMap"][k]
            );
            let slide = k == 0 || k == 5;
            if slide && want.is_nan() {
                assert!(got.is_nan(), "{what}: the reference is NaN, the GPU gave {got}");
                continue;
            }
            assert!(got.is_finite() && (got.length() - 1.0).abs() < 1e-5, "{what}: {got} is not a finite unit vector");
            let tol = if slide { 1e-5 + 1e-6 / conditioning } else { 1e-5 };
            let err = angle(got, *want);
            assert!(err < tol, "{what}: GPU {got} vs reference {want}: {err:e} rad > {tol:e}");
            if !slide || conditioning > 1e-3 {
                worst[k] = worst[k].max(err);
            }
        }
        // The defect itself: exactly on ±(1,1,1)/√3 the slide's code is NaN on the GPU.
        if n == diag || n == -diag {
            assert!(results[6 * i].is_nan() && results[6 * i + 5].is_nan(), "case {i}: the slide's NaN did not appear");
        }
    }
    eprintln!("largest GPU-vs-Rust angle (rad), well-conditioned inputs: {worst:?}");
    assert_eq!(device.instance.validation_counts(), (0, 0), "validation reported problems; see stderr");
}

#[test]
fn every_variant_but_the_slide_is_finite_on_the_hard_cases() {
    // The same property as above, stated for the reference itself on a dense sweep around
    // the two singular directions and the poles of the Duff basis.
    let diag = Vec3::ONE.normalize();
    for s in [1.0f32, -1.0] {
        for k in 0..2000 {
            let eps = 1e-9 * 1.01f32.powi(k);
            for dir in [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X] {
                let n = (diag * s + dir * eps).normalize();
                for f in [tf::stable_onb(n), tf::analytic(n, Vec2::new(0.3, 0.4))] {
                    let r = f.apply(Vec3::new(0.6, 0.0, 0.8));
                    assert!(r.is_finite() && (r.length() - 1.0).abs() < 1e-5, "{n}: {r}");
                }
            }
        }
    }
    let slide_nan = [diag, -diag].iter().all(|&n| tf::slide(n).apply(Vec3::Z).is_nan());
    assert!(slide_nan, "the slide's frame should be NaN exactly on ±(1,1,1)/√3");
    assert_eq!(TangentFrame::ALL.len(), 5);
}
