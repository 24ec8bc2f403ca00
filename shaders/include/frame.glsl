// Per-view data shared by every scene shader (std140; mirrors FrameUniforms in
// engine/render/view.hpp). One block per view, bound at a dynamic offset.
#ifndef TEXEL_FRAME_GLSL
#define TEXEL_FRAME_GLSL

const int kMaxLights = 64;
const int kLightDirectional = 0;
const int kLightPoint = 1;
const int kLightSpot = 2;

struct PunctualLight {
    vec4 position;   // xyz world position (point, spot), w = type
    vec4 direction;  // xyz towards the light (directional, spot), w = range (0 = unlimited)
    vec4 color;      // linear rgb times intensity
    vec4 cone;       // spot: x = 1 / (cos inner - cos outer), y = -cos outer * x
};

layout(set = 0, binding = 0, std140) uniform Frame {
    mat4 view_proj;
    vec4 camera_position;  // world space, w = 1
    vec4 ambient;          // linear rgb
    ivec4 light_count;     // x = lights in use
    PunctualLight lights[kMaxLights];
    mat4 inv_view_proj;   // clip -> world (view rays for the skybox and reflections)
    mat4 world_to_eye;    // the view matrix (sphere maps are looked up in eye space)
    vec4 proxy_min;       // the static cube's box proxy, world space; w = 1 when there is one
    vec4 proxy_max;
    vec4 capture;         // xyz: where the static cube was captured
    vec4 extent;          // xy: the view's size in pixels
    mat4 projector_view_proj;  // the slide projector: world -> its clip space
    vec4 projector_position;   // xyz, w = intensity
    vec4 omni_position;        // the omni projector: xyz, w = intensity
    vec4 triplanar;            // x: blended box mapping's sharpness (HAVE_TRIPLANAR)
} frame;

// The unit direction of the view ray through a fragment (any projection: from the points
// where the ray crosses the near and far planes).
vec3 view_ray(vec2 frag_coord) {
    vec2 ndc = frag_coord / frame.extent.xy * 2.0 - 1.0;
    vec4 a = frame.inv_view_proj * vec4(ndc, 0.0, 1.0);
    vec4 b = frame.inv_view_proj * vec4(ndc, 1.0, 1.0);
    return normalize(b.xyz / b.w - a.xyz / a.w);
}

layout(push_constant, std430) uniform Draw {
    mat4 model;
    mat4 normal_matrix;  // inverse transpose of model's upper 3x3; [3][3] = mirroring sign
} draw;

#endif
