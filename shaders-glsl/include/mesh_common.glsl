// Resources shared by mesh.vert and mesh.frag (Task #7).

// Set 0, binding 0: the camera and the light, the same for every draw.
layout(set = 0, binding = 0) uniform Frame {
    mat4 view_proj;
    vec4 camera_position; // xyz, world space
    vec4 light_direction; // xyz: unit vector from the surface towards the light
    vec4 light_color;     // rgb: light colour; a: ambient term
} frame;

// Per draw: the object's placement and its material (128 bytes, the size every Vulkan
// device guarantees for push constants).
layout(push_constant) uniform Push {
    mat4 model;
    vec4 diffuse;      // Kd (rgb)
    vec4 specular;     // Ks (rgb), Ns (a): the Blinn-Phong exponent
    vec4 uv_transform; // map_Kd's -s (xy) and -o (zw)
    uvec4 flags;       // x: 1 if the diffuse texture is used
} pc;
