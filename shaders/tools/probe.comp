#version 460
// Texture probe: samples a texture at given (s, t, lod) and writes what the sampler (or
// the shader-side bicubic filter, with PROBE_BICUBIC_BSPLINE / PROBE_BICUBIC_CATMULL_ROM)
// returns. Used by tests and reports to check filtering against CPU references.
#include <bicubic.glsl>

layout(local_size_x = 64) in;

#ifdef PROBE_CUBE
layout(set = 0, binding = 0) uniform samplerCube probe_texture;  // coordinates: xyz direction, w lod
#else
layout(set = 0, binding = 0) uniform sampler2D probe_texture;
#endif
layout(set = 0, binding = 1, std430) readonly buffer Coordinates {
    vec4 coordinates[];  // xy = (s, t), z = lod
};
layout(set = 0, binding = 2, std430) writeonly buffer Results {
    vec4 results[];
};
layout(push_constant, std430) uniform Probe {
    uint count;
} probe;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= probe.count) {
        return;
    }
    vec4 c = coordinates[i];
#if defined(PROBE_CUBE)
    results[i] = textureLod(probe_texture, c.xyz, c.w);
#elif defined(PROBE_BICUBIC_BSPLINE)
    results[i] = sample_bicubic_bspline(probe_texture, c.xy, int(c.z));
#elif defined(PROBE_BICUBIC_CATMULL_ROM)
    results[i] = sample_bicubic_catmull_rom(probe_texture, c.xy, int(c.z));
#else
    results[i] = textureLod(probe_texture, c.xy, c.z);
#endif
}
