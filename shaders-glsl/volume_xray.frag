#version 450
// Lesson 04: an X-ray through a 3D texture, the measurement a CT scanner starts from:
// integrate density along parallel rays, attenuate as exp(-k * integral), colour the result.
layout(set = 0, binding = 0) uniform sampler3D volume;
layout(set = 0, binding = 1) uniform sampler1D colormap;

layout(push_constant) uniform Push {
    vec4 right;    // camera axes in volume space ([-1, 1]^3 cube), w unused; unit length
    vec4 up;
    vec4 forward;
    int steps;     // samples along each ray
    float k;       // attenuation per unit density and unit length
} push;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
    // Orthographic ray through the pixel. The image spans 1.2 units each side of the axis,
    // a little more than the head (semi-axes up to 0.92), so the whole skull fits with a
    // margin. Rays start sqrt(3) behind the centre and run 2 sqrt(3): the cube's diagonal, so
    // they cross it whole in any direction.
    const float SQRT3 = 1.7320508;
    vec2 s = in_uv * 2.0 - 1.0;
    vec3 origin = 1.2 * (s.x * push.right.xyz + s.y * push.up.xyz) - SQRT3 * push.forward.xyz;
    float dt = 2.0 * SQRT3 / float(push.steps);
    float integral = 0.0;
    for (int i = 0; i < push.steps; ++i) {
        vec3 p = origin + (float(i) + 0.5) * dt * push.forward.xyz;
        // Outside the cube the sampler's CLAMP_TO_BORDER returns 0 (transparent black).
        integral += texture(volume, p * 0.5 + 0.5).r * dt;
    }
    float absorbed = 1.0 - exp(-push.k * integral);
    out_color = vec4(texture(colormap, (absorbed * 255.0 + 0.5) / 256.0).rgb, 1.0);
}
