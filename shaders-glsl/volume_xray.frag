#version 450
// Lesson 04: an X-ray through a 3D texture, the measurement a CT scanner starts from:
// integrate density along parallel rays and show the integral as a radiograph does.
layout(set = 0, binding = 0) uniform sampler3D volume;
layout(set = 0, binding = 2) uniform sampler1D film;    // the film's grey, a second lookup table

layout(push_constant) uniform Push {
    vec4 right;    // the image's axes in volume space ([-1, 1]^3 cube), w unused: unit length
    vec4 down;     // shows 1.2 units each side of the axis, shorter vectors zoom in
    vec4 forward;  // the rays' direction, unit length
    int steps;     // samples along each ray
    float lo;      // the integral shown black (and below it)...
    float hi;      // ...and white (and above it): the film's latitude
} push;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
    // Orthographic ray through the pixel. At zoom 1 the image spans 1.2 units each side of
    // the axis, a little more than the head (semi-axes up to 0.92), so the whole skull fits
    // with a margin. Rays start sqrt(3) behind the centre and run 2 sqrt(3): the cube's
    // diagonal, so they cross it whole in any direction.
    const float SQRT3 = 1.7320508;
    vec2 s = in_uv * 2.0 - 1.0;
    vec3 origin = 1.2 * (s.x * push.right.xyz + s.y * push.down.xyz) - SQRT3 * push.forward.xyz;
    float dt = 2.0 * SQRT3 / float(push.steps);
    float integral = 0.0;
    for (int i = 0; i < push.steps; ++i) {
        vec3 p = origin + (float(i) + 0.5) * dt * push.forward.xyz;
        // Outside the cube the sampler's CLAMP_TO_BORDER returns 0 (transparent black).
        integral += texture(volume, p * 0.5 + 0.5).r * dt;
    }
    // What reaches the film is exp(-k * integral); film blackens with the logarithm of its
    // exposure, so over its latitude a radiograph's brightness is linear in the integral
    // itself: bone, which absorbs most, shows white. [lo, hi] is that latitude.
    float t = clamp((integral - push.lo) / (push.hi - push.lo), 0.0, 1.0);
    // Entry i's centre is at (i + 0.5) / 256 (as the slices' colormap lookup).
    out_color = vec4(texture(film, (t * 255.0 + 0.5) / 256.0).rgb, 1.0);
}
