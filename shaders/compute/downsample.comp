#version 460
// One mip level from the level above: the linear filter a blit applies, sampled at each
// destination texel's centre (for even sizes, the average of the 2x2 texels beneath it).
// The source is a one-level view, so LOD 0 is the level above.

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0) uniform sampler2D source;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D destination;
layout(push_constant, std430) uniform Level {
    ivec2 size;  // destination extent
} level;

void main() {
    const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(xy, level.size))) {
        return;
    }
    const vec2 st = (vec2(xy) + 0.5) / vec2(level.size);
    imageStore(destination, xy, textureLod(source, st, 0.0));
}
