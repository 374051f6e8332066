// The uniform block every Earth shader reads (set 0, binding 0). Rust mirror: `Globals` in
// engine/scenes/earth.rs (std140: four-float columns and vec4s, no padding surprises).

layout(set = 0, binding = 0, std140) uniform Globals {
    mat4 model;        // local (the Earth's own axes) -> world
    mat4 viewProj;     // world -> clip
    mat4 normalMatrix; // inverse transpose of model: local normals -> world normals
    vec4 lightDir;     // xyz: world direction *towards* the sun, unit length
    vec4 cameraPos;    // xyz: the eye in world space
    vec4 material;     // x: grey albedo (stages a, b), y: ambient, z: ocean specular, w: shininess
    vec4 surface;      // x: land specular (0 = matte land)
} g;
