#version 460
// One level of the prefiltered specular cube of image-based lighting (the split sum's
// first factor, engine/math/ibl_math.hpp): each texel, direction r, averages
// params.size.w GGX samples of the environment cube about n = v = r, weighted by n.l:
//   l = 2 (v.h) h - v for Hammersley half vectors h (the same set for every texel, so the
//   result is deterministic); each sample is read at the level of its own solid angle
//   (filtered importance sampling, Krivanek and Colbert 2008): lod = 1/2 log2(Os / Op) + 1
//   with Os = 1 / (N p(l)), p(l) = D(h) / 4 here, Op the solid angle of one source texel
//   at level 0, and their recommended bias of one level (texel report ibl: at 64 samples
//   it cuts the map's error against the exact lobe from 9.2 % to 6.7 %); never finer than the target texel's own footprint (roughness 0 is then
//   an average over the texel, not one tap).
// Fireflies: a sample whose luminance exceeds params.info.w is scaled down to it, and the
// luminance removed (times its weight) is stored in alpha, so what the clamp lost is
// measured (RenderStats, texel report ibl) instead of hidden.
#include <environment.glsl>

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0) uniform samplerCube source;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2DArray destination;

layout(push_constant, std430) uniform Params {
    mat4 unused;
    ivec4 size;  // x = y = target side, z = 6, w = samples
    vec4 info;   // x = source texel solid angle at level 0, y = source levels, z = roughness, w = clamp
} params;

float radical_inverse(uint bits) {
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return float(bits) * 2.3283064365386963e-10;
}

float luminance(vec3 c) {
    return dot(c, vec3(0.2126, 0.7152, 0.0722));
}

void main() {
    ivec3 xyz = ivec3(gl_GlobalInvocationID.xyz);
    int side = params.size.x;
    if (any(greaterThanEqual(xyz, params.size.xyz))) {
        return;
    }
    vec2 st = (vec2(xyz.xy) + 0.5) / float(side);
    vec3 n = normalize(cube_direction(xyz.z, st));
    vec3 up = abs(n.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
    vec3 tx = normalize(cross(up, n));
    vec3 ty = cross(n, tx);

    float roughness = clamp(params.info.z, 0.045, 1.0);
    float alpha = roughness * roughness;
    float a2 = alpha * alpha;
    int samples = params.size.w;
    float max_lod = params.info.y - 1.0;
    // The target texel's own solid angle (at its centre), in source texels.
    vec2 sc = st * 2.0 - 1.0;
    float target_omega = 4.0 / (float(side * side) * pow(1.0 + dot(sc, sc), 1.5));
    float footprint_lod = max(0.5 * log2(target_omega / params.info.x), 0.0);
    vec3 sum = vec3(0.0);
    float lost = 0.0;
    float weight = 0.0;
    for (int i = 0; i < samples; ++i) {
        vec2 xi = vec2((float(i) + 0.5) / float(samples), radical_inverse(uint(i)));
        float phi = 2.0 * kEnvPi * xi.y;
        float cos2 = clamp((1.0 - xi.x) / (1.0 + (a2 - 1.0) * xi.x), 0.0, 1.0);
        float cos_theta = sqrt(cos2);
        float sin_theta = sqrt(max(1.0 - cos2, 0.0));
        vec3 h = tx * (sin_theta * cos(phi)) + ty * (sin_theta * sin(phi)) + n * cos_theta;
        vec3 l = 2.0 * dot(n, h) * h - n;
        float n_dot_l = dot(n, l);
        if (n_dot_l <= 0.0) {
            continue;
        }
        float d = cos2 * (a2 - 1.0) + 1.0;
        float pdf = a2 / (kEnvPi * d * d) * 0.25;
        float omega_s = 1.0 / (float(samples) * pdf);
        float lod = clamp(max(0.5 * log2(omega_s / params.info.x) + 1.0, footprint_lod), 0.0, max_lod);
        vec3 radiance = textureLod(source, l, lod).rgb;
        float y = luminance(radiance);
        if (y > params.info.w) {
            lost += (y - params.info.w) * n_dot_l;
            radiance *= params.info.w / y;
        }
        sum += radiance * n_dot_l;
        weight += n_dot_l;
    }
    vec3 result = weight > 0.0 ? sum / weight : vec3(0.0);
    float lost_mean = weight > 0.0 ? lost / weight : 0.0;
    imageStore(destination, xyz, vec4(min(result, vec3(65504.0)), min(lost_mean, 65504.0)));
}
