//! Tangent space made visible (slides Part 2, topic 3: the normal map's vectors are given in
//! a frame T, B, N per point of the surface): Task #6's frames drawn as short coloured lines
//! over the sphere, and the slide's frame defect shown on the relief.
//!
//! - [`frames_picture`]: the lit sphere with T (red), B (green) and N (blue) drawn at every
//!   15° of latitude and longitude on the side facing the camera, for a [`TangentFrame`]. The
//!   default (analytic) frame follows the texture: T points east, along u, everywhere. The
//!   slide's `t = normalize(cross(n, (1, 1, 1)))` turns from place to place and collapses at
//!   n = ±(1, 1, 1)/√3, marked by a yellow ring (the view is centred on it).
//! - [`relief_picture`]: stage b (the normal map alone, grey) in a frame, with the same ring:
//!   with the slide's frame the relief is lit from a direction that turns around the ring.
//!
//! The lines are a line-list pipeline (`shaders-glsl/frame_lines.*`), drawn in the same pass
//! after the sphere; only frames on the half facing the camera are drawn, so no depth buffer
//! is needed (the sphere is convex).

use std::sync::Arc;

use ash::vk;
use glam::{DVec3, Mat4, Vec3};

use crate::error::Result;
use crate::geometry::sphere;
use crate::geometry::vertex::VertexLayout;
use crate::scenes::earth::{EarthPass, EarthTextures, EarthView, Output, STAGE_A_LOOK};
use crate::shading::tangent_frames::TangentFrame;
use crate::vulkan::buffer::Buffer;
use crate::vulkan::commands::draw_indexed_from;
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::OffscreenTarget;
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::shaders;

/// One end of a line: a point in the sphere's local space and its colour (linear light).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LineVertex {
    /// Local-space position.
    pub position: [f32; 3],
    /// Linear RGB.
    pub colour: [f32; 3],
}

/// T, B and N's colours: red, green, blue, the usual convention (x, y, z of tangent space).
const T_COLOUR: [f32; 3] = [1.0, 0.08, 0.05];
const B_COLOUR: [f32; 3] = [0.1, 0.9, 0.1];
const N_COLOUR: [f32; 3] = [0.15, 0.35, 1.0];
/// The ring around the slide's singular point.
const RING_COLOUR: [f32; 3] = [1.0, 0.85, 0.0];
/// Length of each drawn axis, in sphere radii: a tenth of the 15° spacing's arc (0.26).
const AXIS_LENGTH: f64 = 0.09;
/// The lines start this far above the surface, so the sphere's own pixels never hide them.
const LIFT: f64 = 1.004;

/// The frame `frame` at the unit-sphere point `n` (local space) as (T, B): the analytic frame
/// east and north, the slide's `t = normalize(cross(n, (1,1,1)))`, `b = cross(n, t)` (NaN at
/// its singular points, where the caller draws no frame); the others as the analytic one
/// (they follow the same parameterisation to within 0.2°, measured in `docs/normal_mapping.md`).
pub fn frame_at(frame: TangentFrame, n: DVec3) -> (DVec3, DVec3) {
    match frame {
        TangentFrame::Slide => {
            let t = n.cross(DVec3::ONE).normalize();
            (t, n.cross(t))
        }
        TangentFrame::StableOnb => {
            // Duff et al. 2017, as `include/tangent_frames.glsl` computes it.
            let sign = 1f64.copysign(n.z);
            let a = -1.0 / (sign + n.z);
            let b = n.x * n.y * a;
            (DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), DVec3::new(b, sign + n.y * n.y * a, -n.y))
        }
        _ => sphere::east_north(n),
    }
}

/// The line list: T, B, N at every `step_deg` of latitude and longitude (poles left out, where
/// east and north are undefined) on the half of the sphere whose normal faces the camera at
/// `eye` (local space), and a ring of radius 0.06 around each singular point of the slide's
/// frame on that half.
pub fn frame_lines(frame: TangentFrame, eye: DVec3, step_deg: f64) -> Vec<LineVertex> {
    let mut lines = Vec::new();
    let mut push = |a: DVec3, b: DVec3, colour: [f32; 3]| {
        lines.push(LineVertex { position: a.as_vec3().to_array(), colour });
        lines.push(LineVertex { position: b.as_vec3().to_array(), colour });
    };
    let facing = |n: DVec3| n.dot(eye - n) > 0.05;
    let steps = (180.0 / step_deg).round() as i32;
    for i in 1..steps {
        let lat = (-90.0 + f64::from(i) * step_deg).to_radians();
        for j in 0..2 * steps {
            let lon = (-180.0 + f64::from(j) * step_deg).to_radians();
            let n = sphere::lat_lon_to_dir(lat, lon);
            let (t, b) = frame_at(frame, n);
            if !(facing(n) && t.is_finite() && b.is_finite()) {
                continue;
            }
            let p = n * LIFT;
            push(p, p + t * AXIS_LENGTH, T_COLOUR);
            push(p, p + b * AXIS_LENGTH, B_COLOUR);
            push(p, p + n * AXIS_LENGTH, N_COLOUR);
        }
    }
    for s in [1.0, -1.0] {
        let c = DVec3::splat(s / 3f64.sqrt());
        if !facing(c) {
            continue;
        }
        let (e, f) = sphere::east_north(c);
        let ring = |k: u32| (c + (e * (f64::from(k) * 0.2).cos() + f * (f64::from(k) * 0.2).sin()) * 0.06) * LIFT;
        for k in 0..32 {
            push(ring(k), ring(k + 1), RING_COLOUR);
        }
    }
    lines
}

/// The view centred on the slide's singular point n = (1, 1, 1)/√3, which in the Earth's
/// local axes is latitude asin(1/√3) = 35.26° N, longitude 45° E, at `size` pixels.
pub fn singular_view(base: &EarthView, size: u32) -> EarthView {
    EarthView {
        width: size,
        height: size,
        view_lat: (1.0f64 / 3f64.sqrt()).asin().to_degrees(),
        view_lon: 45.0,
        segments: None,
        ..base.clone()
    }
}

/// Draws `lines` over a sphere pass into one target and reads it back.
fn draw_with_lines(
    device: &Arc<Device>,
    view: &EarthView,
    sphere: &EarthPass,
    lines: &[LineVertex],
) -> Result<image::RgbaImage> {
    let format = sphere.format;
    // The Rust struct and the layout must agree byte for byte.
    debug_assert_eq!(VertexLayout::POSITION_COLOUR.stride() as usize, std::mem::size_of::<LineVertex>());
    let pipeline = GraphicsPipeline::new(
        device,
        &GraphicsDesc {
            vertex_layout: Some(VertexLayout::POSITION_COLOUR),
            push_constant_bytes: std::mem::size_of::<Mat4>() as u32,
            topology: vk::PrimitiveTopology::LINE_LIST,
            ..GraphicsDesc::new("tangent frame lines", shaders::FRAME_LINES_VERT, shaders::FRAME_LINES_FRAG, format)
        },
    )?;
    let vertices = Buffer::with_data(device, "frame lines", vk::BufferUsageFlags::VERTEX_BUFFER, lines)?;
    let indices: Vec<u32> = (0..lines.len() as u32).collect();
    let index_buffer = Buffer::with_data(device, "frame line indices", vk::BufferUsageFlags::INDEX_BUFFER, &indices)?;
    let clip_from_local = view.camera().view_proj() * Mat4::from_mat3(view.model().as_mat3());
    let target = OffscreenTarget::new(device, "tangent view", view.width, view.height, format, false)?;
    target.render("tangent frames", crate::scenes::sphere_pass::SpherePass::clear_colour(format), |cmd| {
        sphere.draw(cmd);
        pipeline.bind(cmd, None);
        pipeline.push(cmd, &clip_from_local.to_cols_array());
        draw_indexed_from(device, cmd, &vertices, &index_buffer, indices.len() as u32, 0);
        Ok(())
    })?;
    target.read_rgba8()
}

/// The lit grey sphere (per pixel, finely tessellated) with `frame`'s T, B, N over it, seen
/// by `view`.
pub fn frames_picture(device: &Arc<Device>, view: &EarthView, frame: TangentFrame) -> Result<image::RgbaImage> {
    let segments = view.earth_segments()?;
    let sphere = EarthPass::diffuse(device, view, segments, false, STAGE_A_LOOK)?;
    draw_with_lines(device, view, &sphere, &frame_lines(frame, eye_local(view), 15.0))
}

/// Stage b (the normal map alone, grey) in `frame`, with the ring around the slide's singular
/// point (the frame's axes left out: the relief is the point here).
pub fn relief_picture(
    device: &Arc<Device>,
    view: &EarthView,
    textures: &EarthTextures,
    frame: TangentFrame,
) -> Result<image::RgbaImage> {
    let pass = EarthPass::stage(device, view, textures, frame, Output::Relief)?;
    let ring: Vec<LineVertex> = frame_lines(TangentFrame::Slide, eye_local(view), 1000.0);
    draw_with_lines(device, view, &pass, &ring)
}

/// The camera's position in the sphere's local space.
fn eye_local(view: &EarthView) -> DVec3 {
    view.model().transpose() * view.camera().eye.as_dvec3()
}

/// Where the slide's singular point n = (1, 1, 1)/√3 lands in `view`'s picture, in pixels
/// (x right, y down), if it faces the camera.
pub fn singular_pixel(view: &EarthView) -> Option<(f32, f32)> {
    let c = DVec3::splat(1.0 / 3f64.sqrt());
    if c.dot(eye_local(view) - c) <= 0.0 {
        return None;
    }
    let world = (view.model() * c).as_vec3();
    let clip = view.camera().view_proj() * world.extend(1.0);
    let ndc = Vec3::new(clip.x, clip.y, clip.z) / clip.w;
    Some(((ndc.x + 1.0) * 0.5 * view.width as f32, (ndc.y + 1.0) * 0.5 * view.height as f32))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default frame follows u (east) everywhere. The slide's frame is orthogonal but turns
    /// against east from place to place: once around its singular point it turns a full
    /// circle (so the relief's light direction turns a full circle there), and at the point
    /// itself it is undefined.
    #[test]
    fn the_slides_frame_turns_and_the_default_does_not() {
        for (lat, lon) in [(0.0f64, 0.0f64), (20.0, 60.0), (-30.0, 120.0), (50.0, -100.0)] {
            let n = sphere::lat_lon_to_dir(lat.to_radians(), lon.to_radians());
            let (east, _) = sphere::east_north(n);
            let (t, b) = frame_at(TangentFrame::Analytic, n);
            assert!((t - east).length() < 1e-12 && t.dot(n).abs() < 1e-12 && b.dot(t).abs() < 1e-12);
            let (ts, bs) = frame_at(TangentFrame::Slide, n);
            assert!(ts.dot(n).abs() < 1e-12 && bs.dot(ts).abs() < 1e-12, "the slide's frame is orthogonal");
        }
        // Signed angle of the slide's T from east, around a 10° circle about (1,1,1)/√3.
        let c = DVec3::splat(1.0 / 3f64.sqrt());
        let (e, f) = sphere::east_north(c);
        let mut total = 0.0f64;
        let mut last: Option<f64> = None;
        for k in 0..=72 {
            let a = f64::from(k) * 5f64.to_radians();
            let n = (c + (e * a.cos() + f * a.sin()) * 10f64.to_radians().tan()).normalize();
            let (east, north) = sphere::east_north(n);
            let (t, _) = frame_at(TangentFrame::Slide, n);
            let angle = t.dot(north).atan2(t.dot(east));
            if let Some(prev) = last {
                let mut d = angle - prev;
                d -= std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
                total += d;
            }
            last = Some(angle);
        }
        assert!(total.abs().to_degrees() > 300.0, "the slide's T turns by {:.0}° around the point", total.to_degrees());
        let (t, _) = frame_at(TangentFrame::Slide, c);
        assert!(!t.is_finite(), "cross(n, (1,1,1)) is zero there: {t}");
    }

    /// Frames are drawn only on the visible half, three lines each, and the ring only when
    /// its point faces the camera.
    #[test]
    fn lines_cover_the_visible_half() {
        let eye = DVec3::new(0.0, 0.0, 3.0);
        let lines = frame_lines(TangentFrame::Analytic, eye, 15.0);
        assert_eq!(lines.len() % 2, 0);
        assert!(lines.iter().all(|v| Vec3::from(v.position).z > -0.1), "nothing on the far side");
        let ring = lines.iter().filter(|v| v.colour == RING_COLOUR).count();
        assert_eq!(ring, 64, "one ring of 32 segments: (1,1,1)/√3 faces +z, its opposite does not");
    }
}
