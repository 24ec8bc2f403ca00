// Set 4 of lit draws (engine/render/renderer_lights.cpp): the light cube maps that replace
// the loop over the frame's lights (HAVE_HIGHLIGHT_CUBE; scene/highlight_cube.hpp), and the
// projection-texture lights (HAVE_SPOT_PROJECTOR, HAVE_OMNI_PROJECTOR; scene::Projector).
#ifndef TEXEL_PROJECTORS_GLSL
#define TEXEL_PROJECTORS_GLSL

#ifdef HAVE_HIGHLIGHT_CUBE
// Specular lobes of every light by the reflected view vector; Lambert irradiance by the
// normal. Linear, clamped, no mips.
layout(set = 4, binding = 0) uniform samplerCube highlight_specular;
layout(set = 4, binding = 1) uniform samplerCube highlight_diffuse;
#endif

#ifdef HAVE_SPOT_PROJECTOR
layout(set = 4, binding = 2) uniform sampler2D projector_image;

// The slide projector's light at `world`: the image at the point's projective texture
// coordinates (clip x, y mapped to [0, 1] and divided by w per fragment, mip level from
// their screen derivatives), over the squared distance. A point behind the projector's
// plane (w <= 0) would read the image mirrored through the divide: it gets nothing.
vec3 spot_projector_radiance(vec3 world, out vec3 l) {
    vec4 q = frame.projector_view_proj * vec4(world, 1.0);
    vec3 to_light = frame.projector_position.xyz - world;
    float dist2 = max(dot(to_light, to_light), 1e-8);
    l = to_light * inversesqrt(dist2);
    // w kept positive so the divide stays finite where the result is cut anyway.
    float w = max(q.w, 1e-6);
    vec3 image = textureProj(projector_image, vec3(0.5 * (q.x + w), 0.5 * (q.y + w), w)).rgb;
    vec3 radiance = min(image * (frame.projector_position.w / dist2), vec3(65504.0));
    return q.w > 0.0 ? radiance : vec3(0.0);
}
#endif

#ifdef HAVE_OMNI_PROJECTOR
layout(set = 4, binding = 3) uniform samplerCube omni_cube;

// The omni projector's light at `world`: its cube in the direction from the light to the
// point, over the squared distance.
vec3 omni_projector_radiance(vec3 world, out vec3 l) {
    vec3 from_light = world - frame.omni_position.xyz;
    float dist2 = dot(from_light, from_light);
    vec3 d = dist2 > 1e-16 ? from_light : vec3(1.0, 0.0, 0.0);
    dist2 = max(dist2, 1e-8);
    l = -d * inversesqrt(max(dot(d, d), 1e-16));
    vec3 color = texture(omni_cube, d).rgb;
    return min(color * (frame.omni_position.w / dist2), vec3(65504.0));
}
#endif

#endif
