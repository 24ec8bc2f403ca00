#version 460
// Environment maps made from an environment: each target texel averages SAMPLES x SAMPLES
// stratified directions inside its footprint, each read from the source at the mip level
// of the sample's own footprint (so the result integrates the source over the texel, not
// one bilinear tap).
//   SOURCE_EQUIRECT: a lat-long image, u sampled with REPEAT (the seam) and v clamped;
//   SOURCE_CUBE: a cube, seamlessly filtered.
//   TARGET_CUBE: six faces (z = layer); TARGET_SPHERE: a sphere map for one view (its
//   texels hold eye-space reflection directions); TARGET_PARABOLOID: the two layers.
// Each target direction is turned by params.target_to_source before the source is read
// (the environment's rotation, the view's eye-to-world rotation), and the result is scaled
// by params.source_info.z (the environment's intensity) and kept within half range.
#include <environment.glsl>

layout(local_size_x = 8, local_size_y = 8) in;

#ifdef SOURCE_EQUIRECT
layout(set = 0, binding = 0) uniform sampler2D source;
#else
layout(set = 0, binding = 0) uniform samplerCube source;
#endif
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2DArray destination;

layout(push_constant, std430) uniform Params {
    mat4 target_to_source;  // rotation: target direction -> source direction
    ivec4 size;          // x = y = target side, z = layers, w = samples per axis
    vec4 source_info;  // x = source texel angle (radians) at level 0, y = its levels, z = scale
} params;

// The direction of target coordinates (s, t) on `layer`, and the angle one target texel
// spans there (for the sample's source level).
vec3 target_direction(int layer, vec2 st, out float texel_angle) {
    float texel = 2.0 / float(params.size.x);
#if defined(TARGET_CUBE)
    vec2 sc = st * 2.0 - 1.0;
    texel_angle = texel / pow(1.0 + dot(sc, sc), 0.75);
    return normalize(cube_direction(layer, st));
#elif defined(TARGET_SPHERE)
    // The image's top row is t = 1 (sphere-map t runs upwards).
    vec2 map_st = vec2(st.x, 1.0 - st.y);
    vec2 p = (map_st - 0.5) * 2.0;
    float nz = sqrt(max(1.0 - dot(p, p), 0.0));
    // The reflection turns twice as fast as the ball's normal, and faster still towards the
    // rim (the map's singularity), where the angle is capped at a quarter turn.
    texel_angle = min(2.0 * texel / max(nz, 1e-3), 0.5 * kEnvPi);
    return sphere_map_direction(map_st);
#else
    vec2 p = (st - 0.5) * 2.0;
    texel_angle = 2.0 * texel / (1.0 + dot(p, p));
    return paraboloid_direction(layer, st);
#endif
}

vec3 read_source(vec3 d, float angle) {
    float lod = max(log2(max(angle / params.source_info.x, 1e-8)), 0.0);
#ifdef SOURCE_EQUIRECT
    // The footprint in source texels shrinks towards the poles horizontally (one row spans
    // the whole circle): the level is that of the geometric mean of both axes, so a pole is
    // neither pinched to one texel nor smeared over the whole row.
    float c = max(length(d.xz), 1e-4);
    lod = max(lod - 0.5 * log2(c), 0.0);
    return textureLod(source, equirect_uv(d), min(lod, params.source_info.y - 1.0)).rgb;
#else
    return textureLod(source, d, min(lod, params.source_info.y - 1.0)).rgb;
#endif
}

void main() {
    ivec3 xyz = ivec3(gl_GlobalInvocationID.xyz);
    if (any(greaterThanEqual(xyz, params.size.xyz))) {
        return;
    }
    int n = params.size.w;
    vec3 sum = vec3(0.0);
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            vec2 st = (vec2(xyz.xy) + (vec2(i, j) + 0.5) / float(n)) / vec2(params.size.xy);
            float angle;
            vec3 d = normalize(mat3(params.target_to_source) * target_direction(xyz.z, st, angle));
            sum += read_source(d, angle / float(n));
        }
    }
    vec3 radiance = sum / float(n * n) * params.source_info.z;
    imageStore(destination, xyz, vec4(min(radiance, vec3(65504.0)), 1.0));
}
