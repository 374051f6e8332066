//! Vertex layouts: which attributes a vertex buffer holds, in what order, and the Vulkan
//! descriptions a pipeline needs to read them.
//!
//! parvo's meshes are interleaved (one buffer, each vertex's attributes side by side) and
//! hold only what their vertex shader reads: a lit sphere needs position and normal, a
//! textured one adds the UV, the MikkTSpace variant of Task #6 adds a tangent. A
//! [`VertexLayout`] is that list. Attribute `i` of the list is shader `location = i`, at the
//! byte offset of the attributes before it, so the GLSL and the Rust side agree by
//! construction:
//!
//! ```
//! use parvo::geometry::vertex::{Attribute, VertexLayout};
//! // layout(location = 0) in vec3 position; layout(location = 1) in vec3 normal;
//! // layout(location = 2) in vec2 uv;
//! const LIT_TEXTURED: VertexLayout = VertexLayout::new(&[Attribute::Position, Attribute::Normal, Attribute::Uv]);
//! assert_eq!(LIT_TEXTURED.stride(), 32);
//! assert_eq!(LIT_TEXTURED.offset_of(Attribute::Uv), Some(24));
//! ```
//!
//! The sphere ([`crate::geometry::sphere::SphereMesh`]), OBJ meshes on the GPU
//! ([`crate::mesh_obj::gpu_mesh::GpuMesh`]) and the textured quad
//! ([`crate::scenes::textured_quad::QuadVertex`]) all describe their vertices this way.
//! So do lesson 02's projections, Task #6's tangent-frame lines and the window's text overlay.
//! Lesson 01 writes its own vertex struct and descriptions by hand on purpose: there the
//! layout is the topic.

use ash::vk;

/// One vertex attribute, 32-bit floats throughout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Attribute {
    /// Object-space position, `vec3`.
    Position,
    /// Clip-space position of a 2D quad, `vec2`.
    Position2d,
    /// Surface normal, `vec3`.
    Normal,
    /// Texture coordinate (u, v), `vec2`.
    Uv,
    /// Tangent and handedness sign (x, y, z, w = ±1), `vec4`, as MikkTSpace gives it.
    Tangent,
    /// Linear RGB colour, `vec3` (Task #6's tangent-frame lines).
    Colour,
    /// Linear RGBA colour, `vec4` (the window's text overlay).
    Rgba,
}

impl Attribute {
    /// Number of floats.
    pub const fn floats(self) -> u32 {
        match self {
            Attribute::Position | Attribute::Normal | Attribute::Colour => 3,
            Attribute::Position2d | Attribute::Uv => 2,
            Attribute::Tangent | Attribute::Rgba => 4,
        }
    }

    /// The Vulkan format the vertex shader reads it as.
    pub const fn format(self) -> vk::Format {
        match self.floats() {
            2 => vk::Format::R32G32_SFLOAT,
            3 => vk::Format::R32G32B32_SFLOAT,
            _ => vk::Format::R32G32B32A32_SFLOAT,
        }
    }
}

/// An interleaved vertex layout: attribute `i` is shader location `i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VertexLayout {
    attributes: &'static [Attribute],
}

impl VertexLayout {
    /// Position and normal: lighting without textures.
    pub const POSITION_NORMAL: VertexLayout = VertexLayout::new(&[Attribute::Position, Attribute::Normal]);
    /// Position, normal and texture coordinate.
    pub const POSITION_NORMAL_UV: VertexLayout =
        VertexLayout::new(&[Attribute::Position, Attribute::Normal, Attribute::Uv]);
    /// Position, normal, texture coordinate and a MikkTSpace tangent.
    pub const POSITION_NORMAL_UV_TANGENT: VertexLayout =
        VertexLayout::new(&[Attribute::Position, Attribute::Normal, Attribute::Uv, Attribute::Tangent]);
    /// A 2D quad: clip-space position and texture coordinate.
    pub const QUAD: VertexLayout = VertexLayout::new(&[Attribute::Position2d, Attribute::Uv]);
    /// Position alone: a shader that makes everything else from it (lesson 02's per-pixel
    /// spherical UVs).
    pub const POSITION: VertexLayout = VertexLayout::new(&[Attribute::Position]);
    /// Position and texture coordinate, unlit (lesson 02's CPU projections).
    pub const POSITION_UV: VertexLayout = VertexLayout::new(&[Attribute::Position, Attribute::Uv]);
    /// Position and colour: coloured lines (Task #6's T, B, N).
    pub const POSITION_COLOUR: VertexLayout = VertexLayout::new(&[Attribute::Position, Attribute::Colour]);
    /// A 2D quad with a colour per vertex: the window's text overlay.
    pub const QUAD_RGBA: VertexLayout = VertexLayout::new(&[Attribute::Position2d, Attribute::Uv, Attribute::Rgba]);

    /// A layout of `attributes`, in shader-location order.
    pub const fn new(attributes: &'static [Attribute]) -> Self {
        VertexLayout { attributes }
    }

    /// The attributes, in location order.
    pub fn attributes(&self) -> &'static [Attribute] {
        self.attributes
    }

    /// Whether the layout holds `attribute`.
    pub fn has(&self, attribute: Attribute) -> bool {
        self.attributes.contains(&attribute)
    }

    /// Floats per vertex.
    pub const fn floats(&self) -> u32 {
        let mut n = 0;
        let mut i = 0;
        while i < self.attributes.len() {
            n += self.attributes[i].floats();
            i += 1;
        }
        n
    }

    /// Bytes per vertex.
    pub const fn stride(&self) -> u32 {
        self.floats() * 4
    }

    /// Byte offset of `attribute` inside a vertex, if the layout has it.
    pub fn offset_of(&self, attribute: Attribute) -> Option<u32> {
        let i = self.attributes.iter().position(|&a| a == attribute)?;
        Some(self.attributes[..i].iter().map(|a| a.floats() * 4).sum())
    }

    /// The one vertex buffer binding (binding 0, advanced per vertex).
    pub fn bindings(&self) -> [vk::VertexInputBindingDescription; 1] {
        [vk::VertexInputBindingDescription {
            binding: 0,
            stride: self.stride(),
            input_rate: vk::VertexInputRate::VERTEX,
        }]
    }

    /// One attribute description per attribute: location `i`, binding 0, its offset.
    pub fn descriptions(&self) -> Vec<vk::VertexInputAttributeDescription> {
        let mut offset = 0;
        self.attributes
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let d =
                    vk::VertexInputAttributeDescription { location: i as u32, binding: 0, format: a.format(), offset };
                offset += a.floats() * 4;
                d
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_strides_and_locations() {
        let l = VertexLayout::POSITION_NORMAL_UV_TANGENT;
        assert_eq!(l.stride(), 48);
        assert_eq!(l.offset_of(Attribute::Tangent), Some(32));
        assert_eq!(VertexLayout::POSITION_NORMAL.offset_of(Attribute::Uv), None);
        let d = l.descriptions();
        assert_eq!(d.iter().map(|a| (a.location, a.offset)).collect::<Vec<_>>(), [(0, 0), (1, 12), (2, 24), (3, 32)]);
        assert_eq!(VertexLayout::QUAD.stride(), 16);
        assert_eq!(VertexLayout::QUAD.descriptions()[1].format, vk::Format::R32G32_SFLOAT);
    }
}
