#version 450
// One triangle that covers the whole target; no vertex buffer. uv runs from (0, 0) at the
// top-left corner of the target to (1, 1) at the bottom right.
layout(location = 0) out vec2 out_uv;

void main() {
    // Vertex 0: (0, 0), vertex 1: (2, 0), vertex 2: (0, 2) in uv; the triangle's parts
    // outside the target are clipped away.
    vec2 uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    out_uv = uv;
    gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
}
