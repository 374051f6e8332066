#version 450
// Lesson 09: combining a texture with the lit material colour.
layout(set = 0, binding = 0) uniform sampler2D tex; // its view's swizzle picks the components

layout(push_constant) uniform Push {
    vec4 material;  // the material's diffuse colour (alpha: its opacity)
    vec4 constant;  // the constant colour of the BLEND mode
    vec4 light;     // direction towards the light (xyz), in view space
    vec4 view;      // the window's pan and zoom: uv = in_uv * view.xy + view.zw
    int mode;       // 0 replace, 1 modulate, 2 blend
    int flat_lit;   // 1: no sphere, every pixel gets the material colour unlit (for tests)
} push;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
    // (1, 1, 0, 0) leaves every coordinate exactly as it is: the picture and the tests.
    vec2 uv = in_uv * push.view.xy + push.view.zw;
    vec4 lit;
    if (push.flat_lit == 1) {
        lit = push.material;
    } else {
        // A unit sphere seen from the front, drawn per pixel: inside the circle its normal is
        // (x, y, sqrt(1 - x^2 - y^2)) with y up.
        vec2 p = vec2(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
        float r2 = dot(p, p);
        if (r2 > 1.0) {
            out_color = vec4(0.0);
            return;
        }
        vec3 n = vec3(p, sqrt(1.0 - r2));
        // Ambient 0.15 so the unlit side is not black; the rest is Lambert's diffuse term.
        float diffuse = max(dot(n, normalize(push.light.xyz)), 0.0);
        lit = vec4(push.material.rgb * (0.15 + 0.85 * diffuse), push.material.a);
    }
    // Planar projection: the texture is laid onto the sphere straight from the front (u, v).
    vec4 t = texture(tex, uv);
    if (push.mode == 0) {
        out_color = t;                                   // replace: the texture only
    } else if (push.mode == 1) {
        out_color = lit * t;                             // modulate: multiply
    } else {
        // blend (OpenGL's GL_BLEND): the texture blends from the lit colour to a constant
        // colour, per channel; alpha is modulated.
        out_color = vec4(mix(lit.rgb, push.constant.rgb, t.rgb), lit.a * t.a);
    }
}
