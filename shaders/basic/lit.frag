#version 460
// Scene shading, output linear HDR. Blinn-Phong (ambient + Lambert diffuse + specular) by
// default; metallic-roughness PBR-lite with HAVE_PBR (shaders/include/pbr.glsl), for
// every punctual light of the frame, plus the environment's light with HAVE_IBL
// (shaders/include/ibl.glsl) or else a constant ambient term. Each optional input has its HAVE_* define (see
// engine/render/material_features.hpp): textures, vertex colour, a second coordinate
// set, texture transforms, alpha mask or blend, emission, unlit.
#include <frame.glsl>
#include <material.glsl>
#include <math.glsl>
#include <lights.glsl>
#include <texture_filter.glsl>
#ifdef HAVE_PBR
#include <pbr.glsl>
#endif
#ifdef HAVE_IBL
#include <ibl.glsl>
#endif
#if defined(HAVE_HIGHLIGHT_CUBE) || defined(HAVE_SPOT_PROJECTOR) || defined(HAVE_OMNI_PROJECTOR)
#include <projectors.glsl>
#endif
#ifdef HAVE_ENVIRONMENT
#include <environment.glsl>
// The map the mirror direction is looked up in (set 2): a cube (ENV_CUBE, ENV_PROXY: with
// box-proxy parallax correction), the view's sphere map (ENV_SPHERE) or the two
// paraboloid layers (ENV_PARABOLOID).
#if defined(ENV_SPHERE)
layout(set = 2, binding = 0) uniform sampler2D env_map;
#elif defined(ENV_PARABOLOID)
layout(set = 2, binding = 0) uniform sampler2DArray env_map;
#else
layout(set = 2, binding = 0) uniform samplerCube env_map;
#endif
#endif

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec2 v_uv;
#if defined(HAVE_NORMAL_MAP) || defined(HAVE_CLEARCOAT_NORMAL_TEXTURE) || defined(HAVE_TANGENT_FRAME)
layout(location = 3) in vec4 v_tangent;
#endif
#ifdef HAVE_VERTEX_COLOR
layout(location = 4) in vec4 v_color;
#endif
#ifdef HAVE_UV1
layout(location = 5) in vec2 v_uv1;
#endif

#ifdef HAVE_TRIPLANAR
layout(location = 6) in vec3 v_box;         // the point in its mesh's box, -1..1
layout(location = 7) in vec3 v_box_normal;  // object space
#endif

layout(location = 0) out vec4 out_color;

#ifdef HAVE_HEIGHT
#include <surface.glsl>
#endif

// Texture coordinate set 0 as every slot reads it: the vertex's, or where the parallax
// modes moved it.
vec2 g_uv;

// The largest finite half: the HDR target never receives Inf.
const float kMaxHalf = 65504.0;

// The coordinates a texture slot reads: its set, then its transform.
vec2 slot_uv(int slot) {
    vec2 uv = g_uv;
#ifdef HAVE_UV1
    if (material.uv_transform[2 * slot].w > 0.5) {
        uv = v_uv1;
    }
#endif
#ifdef HAVE_TEXTURE_TRANSFORM
    vec3 h = vec3(uv, 1.0);
    uv = vec2(dot(material.uv_transform[2 * slot].xyz, h), dot(material.uv_transform[2 * slot + 1].xyz, h));
#endif
    return uv;
}

#ifdef HAVE_TRIPLANAR
// Blended box mapping (scene::Scene::triplanar): for each axis, the box face its normal
// component points to (math/two_part_mapping.cpp's kFaces: s to the right, t down, seen
// from outside), the coordinates there, the face's right and up directions (a normal map's
// +X and +Y), and the weight |n_axis|^sharpness, normalised.
const vec3 kFaceRight[6] = vec3[6](vec3(0, 0, -1), vec3(0, 0, 1), vec3(1, 0, 0), vec3(1, 0, 0),
                                   vec3(1, 0, 0), vec3(-1, 0, 0));
const vec3 kFaceDown[6] = vec3[6](vec3(0, -1, 0), vec3(0, -1, 0), vec3(0, 0, 1), vec3(0, 0, -1),
                                  vec3(0, -1, 0), vec3(0, -1, 0));
vec2 g_tri_uv[3];
float g_tri_w[3];
vec3 g_tri_right[3], g_tri_up[3];  // object space

void triplanar_setup() {
    vec3 n = safe_normalize(v_box_normal, vec3(0.0, 1.0, 0.0));
    float k = max(frame.triplanar.x, 1.0);
    float sum = 0.0;
    for (int a = 0; a < 3; ++a) {
        int face = 2 * a + (n[a] < 0.0 ? 1 : 0);
        g_tri_uv[a] = vec2(dot(v_box, kFaceRight[face]), dot(v_box, kFaceDown[face])) * 0.5 + 0.5;
        g_tri_right[a] = kFaceRight[face];
        g_tri_up[a] = -kFaceDown[face];
        g_tri_w[a] = pow(abs(n[a]), k);
        sum += g_tri_w[a];
    }
    for (int a = 0; a < 3; ++a) {
        g_tri_w[a] = sum > 1e-20 ? g_tri_w[a] / sum : 1.0 / 3.0;
    }
}

// Projection `a`'s coordinates as slot `slot` reads them (its transform).
vec2 triplanar_uv(int slot, int a) {
    vec2 uv = g_tri_uv[a];
#ifdef HAVE_TEXTURE_TRANSFORM
    vec3 h = vec3(uv, 1.0);
    uv = vec2(dot(material.uv_transform[2 * slot].xyz, h), dot(material.uv_transform[2 * slot + 1].xyz, h));
#endif
    return uv;
}

vec4 sample_projection(sampler2D tex, int slot, int kind, int a) {
    return sample_filtered(tex, triplanar_uv(slot, a), kind, int(material.uv_transform[2 * slot + 1].w),
                           material.footprint_taps[slot / 4][slot % 4]);
}

// The three projections blended (each read in uniform control flow: filters differentiate).
vec4 sample_slot(sampler2D tex, int slot, int kind) {
    vec4 p0 = sample_projection(tex, slot, kind, 0);
    vec4 p1 = sample_projection(tex, slot, kind, 1);
    vec4 p2 = sample_projection(tex, slot, kind, 2);
    return p0 * g_tri_w[0] + p1 * g_tri_w[1] + p2 * g_tri_w[2];
}
#else
// A slot's texture through the slot's filter (shaders/include/texture_filter.glsl); row 1's
// w of the slot's transform holds its rip-map table index.
vec4 sample_slot(sampler2D tex, int slot, int kind) {
    return sample_filtered(tex, slot_uv(slot), kind, int(material.uv_transform[2 * slot + 1].w),
                           material.footprint_taps[slot / 4][slot % 4]);
}
#endif

// Material modules (scene::kMaterialModules: shaders/include/materials), after sample_slot,
// which they read their slots with.
#ifdef HAVE_IOR
#include <materials/ior.glsl>
#endif
#ifdef HAVE_SPECULAR
#include <materials/specular.glsl>
#endif
#ifdef HAVE_CLEARCOAT
#include <materials/clearcoat.glsl>
#endif
#ifdef HAVE_ANISOTROPY
#include <materials/anisotropy.glsl>
#endif
#ifdef HAVE_IRIDESCENCE
#include <materials/iridescence.glsl>
#endif

// Debug slot views: one slot's filtered value, unshaded (black without its texture).
#if defined(HAVE_VIEW_BASE_COLOR) && defined(HAVE_BASE_COLOR_TEXTURE)
#define SLOT_VIEW sample_slot(base_color_texture, kSlotBaseColor, BASE_COLOR_FILTER)
#elif defined(HAVE_VIEW_METALLIC_ROUGHNESS) && defined(HAVE_METALLIC_ROUGHNESS_TEXTURE)
#define SLOT_VIEW sample_slot(metallic_roughness_texture, kSlotMetallicRoughness, METALLIC_ROUGHNESS_FILTER)
#elif defined(HAVE_VIEW_NORMAL) && defined(HAVE_NORMAL_MAP)
#define SLOT_VIEW sample_slot(normal_texture, kSlotNormal, NORMAL_FILTER)
#elif defined(HAVE_VIEW_OCCLUSION) && defined(HAVE_OCCLUSION_TEXTURE)
#define SLOT_VIEW sample_slot(occlusion_texture, kSlotOcclusion, OCCLUSION_FILTER)
#elif defined(HAVE_VIEW_EMISSIVE) && defined(HAVE_EMISSIVE_TEXTURE)
#define SLOT_VIEW sample_slot(emissive_texture, kSlotEmissive, EMISSIVE_FILTER)
#elif defined(HAVE_VIEW_BASE_COLOR) || defined(HAVE_VIEW_METALLIC_ROUGHNESS) || defined(HAVE_VIEW_NORMAL) || \
    defined(HAVE_VIEW_OCCLUSION) || defined(HAVE_VIEW_EMISSIVE)
#define SLOT_VIEW vec4(0.0, 0.0, 0.0, 1.0)
#endif

#if defined(HAVE_HEIGHT) && defined(HAVE_PARALLAX_SHADOWS) && SURFACE != SURFACE_BUMP && \
    SURFACE != SURFACE_DISPLACEMENT
float parallax_light(vec2 uv, vec3 l, SurfaceFrame f) {
    return parallax_shadow(uv, l, f);
}
#elif defined(HAVE_HEIGHT)
float parallax_light(vec2 uv, vec3 l, SurfaceFrame f) {
    return 1.0;
}
#endif

#ifdef HAVE_ENVIRONMENT
// Gradients longer than an eighth of the map are cut to that: next to the sphere map's
// rim the map's derivative is unbounded (the whole rim is one direction), and a level of
// detail from it would blur the reflection to the map's average colour.
const float kMaxMapGradient = 0.125;
vec2 clamp_gradient(vec2 g) {
    float len = length(g);
    return len > kMaxMapGradient ? g * (kMaxMapGradient / len) : g;
}

// Radiance seen in the mirror direction about `n`, for any projection (the view ray is
// the one through this fragment, parallel for orthographic cameras).
vec3 environment_reflection(vec3 n) {
    vec3 r = reflect(view_ray(gl_FragCoord.xy), n);
#if defined(ENV_SPHERE)
    // The lecture's formula in eye space, with its analytic gradients: d(st) = J dr, J the
    // derivative of r.xy / m, m = 2 |r + (0, 0, 1)|.
    vec3 re = normalize(mat3(frame.world_to_eye) * r);
    vec2 st = sphere_map_st(re);
    vec3 q = re + vec3(0.0, 0.0, 1.0);
    float m = max(2.0 * length(q), 1e-6);
    vec3 dx = dFdx(re);
    vec3 dy = dFdy(re);
    vec2 gx = dx.xy / m - re.xy * (4.0 * dot(q, dx) / (m * m * m));
    vec2 gy = dy.xy / m - re.xy * (4.0 * dot(q, dy) / (m * m * m));
    // The image's rows run down, sphere-map t up.
    gx = clamp_gradient(vec2(gx.x, -gx.y));
    gy = clamp_gradient(vec2(gy.x, -gy.y));
    return textureGrad(env_map, vec2(st.x, 1.0 - st.y), gx, gy).rgb;
#elif defined(ENV_PARABOLOID)
    // (s, t) is continuous across the rim where the layer changes, so its screen-space
    // differences are the footprint on either layer.
    vec3 p = paraboloid_st(r);
    return textureGrad(env_map, p, clamp_gradient(dFdx(p.xy)), clamp_gradient(dFdy(p.xy))).rgb;
#elif defined(ENV_PROXY)
    if (frame.proxy_min.w > 0.5) {
        r = box_parallax(v_world, r, frame.proxy_min.xyz, frame.proxy_max.xyz, frame.capture.xyz);
    }
    return texture(env_map, r).rgb;
#else
    return texture(env_map, r).rgb;
#endif
}
#endif

#ifndef HAVE_PBR
// Lambert diffuse and normalised Blinn-Phong specular for one light (the normalisation
// keeps the highlight's energy roughly constant across exponents).
vec3 shade_blinn_phong(vec3 base, vec3 n, vec3 v, vec3 l, vec3 radiance, float shininess) {
    vec3 h = safe_normalize(l + v, n);
    float n_dot_l = max(dot(n, l), 0.0);
    float spec = n_dot_l > 0.0 ? (shininess + 8.0) / 8.0 * pow(max(dot(n, h), 0.0), shininess) : 0.0;
    return base * radiance * n_dot_l + radiance * material.specular * spec * n_dot_l;
}
#endif

// The lights that are not in the frame's list, each added by the statement
// `LIGHT(l, radiance)`.
#ifdef HAVE_SPOT_PROJECTOR
#define SPOT_PROJECTOR_LIGHT(LIGHT)                     \
    {                                                   \
        vec3 pl;                                        \
        vec3 pr = spot_projector_radiance(v_world, pl); \
        LIGHT(pl, pr)                                   \
    }
#else
#define SPOT_PROJECTOR_LIGHT(LIGHT)
#endif
#ifdef HAVE_OMNI_PROJECTOR
#define OMNI_PROJECTOR_LIGHT(LIGHT)                     \
    {                                                   \
        vec3 pl;                                        \
        vec3 pr = omni_projector_radiance(v_world, pl); \
        LIGHT(pl, pr)                                   \
    }
#else
#define OMNI_PROJECTOR_LIGHT(LIGHT)
#endif
#define PROJECTOR_LIGHTS(LIGHT) SPOT_PROJECTOR_LIGHT(LIGHT) OMNI_PROJECTOR_LIGHT(LIGHT)

void main() {
#ifdef HAVE_VIEW_FLOOR
    out_color = vec4(0.5, 0.5, 0.5, 1.0);  // the floor of a frame's cost: nothing shaded
    return;
#endif
    g_uv = v_uv;
#ifdef HAVE_TRIPLANAR
    triplanar_setup();
#endif
#ifdef HAVE_HEIGHT
    // Derivatives first, in uniform control flow; the height slot reads the base colour's
    // coordinates.
    vec3 geometric_n = safe_normalize(v_normal, vec3(0.0, 0.0, 1.0));
    if (!gl_FrontFacing) {
        geometric_n = -geometric_n;
    }
    SurfaceFrame surface = surface_frame(v_world, slot_uv(kSlotBaseColor), geometric_n);
#if SURFACE != SURFACE_BUMP && SURFACE != SURFACE_DISPLACEMENT
    {
        vec2 uv0 = slot_uv(kSlotBaseColor);
        vec3 to_eye = -view_ray(gl_FragCoord.xy);
        vec2 moved = parallax_uv(uv0, to_eye, surface);
        g_uv = v_uv + (moved - uv0);  // the same shift for every slot's coordinates
#ifdef HAVE_PARALLAX_DEPTH
        // Per-pixel displacement: the view ray continues below the surface to the depth
        // the search found (along the geometric normal), and that point's depth is the
        // fragment's, so the field meets other geometry where true geometry would.
        float along = g_parallax_depth / max(dot(to_eye, surface.n), 1e-3);
        vec4 clip = frame.view_proj * vec4(v_world - to_eye * along, 1.0);
        gl_FragDepth = clamp(clip.z / clip.w, 0.0, 1.0);
#ifdef HAVE_PARALLAX_CLIP
        if (any(lessThan(moved, vec2(0.0))) || any(greaterThan(moved, vec2(1.0)))) {
            discard;  // the ray left the field's square through its side: the outline
        }
#endif
#endif
    }
#define LIGHT_SHADOW(l) parallax_light(slot_uv(kSlotBaseColor), l, surface)
#endif
    vec3 bumped_n = bump_normal(slot_uv(kSlotBaseColor), surface);
#endif
#ifdef HAVE_VIEW_SURFACE_UV
    out_color = vec4(g_uv, 0.0, 1.0);
    return;
#endif
#ifdef SLOT_VIEW
    out_color = vec4(SLOT_VIEW.rgb, 1.0);
    return;
#endif
    vec4 base = material.base_color;
#ifdef HAVE_VERTEX_COLOR
    base *= v_color;
#endif
#ifdef HAVE_BASE_COLOR_TEXTURE
    vec2 base_uv = slot_uv(kSlotBaseColor);
    base *= sample_slot(base_color_texture, kSlotBaseColor, BASE_COLOR_FILTER);
#ifdef HAVE_MIP_LEVEL_VIEW
    // Debug view: the level of detail the sampler used, 0 = red, then orange, yellow,
    // green, cyan, blue, violet for levels 1..6 and beyond; fractions blend neighbours.
    const vec3 ramp[7] = vec3[7](vec3(1, 0, 0), vec3(1, 0.5, 0), vec3(1, 1, 0), vec3(0, 1, 0),
                                 vec3(0, 1, 1), vec3(0, 0, 1), vec3(0.6, 0, 1));
    float lod = clamp(textureQueryLod(base_color_texture, base_uv).y, 0.0, 6.0);
    int lo = int(floor(lod));
    out_color = vec4(mix(ramp[lo], ramp[min(lo + 1, 6)], lod - float(lo)), 1.0);
    return;
#endif
#endif
#ifdef HAVE_ALPHA_MASK
    if (base.a < material.alpha_cutoff) {
        discard;
    }
#endif
#ifdef HAVE_ALPHA_BLEND
    float alpha = clamp(base.a, 0.0, 1.0);
#else
    float alpha = 1.0;  // opaque and masked surfaces cover the pixel
#endif
#ifdef HAVE_UNLIT
    out_color = vec4(clamp(base.rgb, vec3(0.0), vec3(kMaxHalf)), alpha);
    return;
#else
    vec3 n = safe_normalize(v_normal, vec3(0.0, 0.0, 1.0));
    float toksvig_length = 1.0;
#ifdef HAVE_HEIGHT
    // Already facing the viewer's side (the turn below must not apply twice).
    n = gl_FrontFacing ? bumped_n : -bumped_n;
#endif
#ifdef HAVE_CLEARCOAT
    vec3 surface_n = n;  // the clear coat's normal, unless it has a map of its own
#endif
#if defined(HAVE_NORMAL_MAP) && defined(HAVE_TRIPLANAR)
    // Each projection's normal in its own frame (the face's right and up, turned into the
    // world like tangents, and the surface normal), then blended: a flat map gives n.
    vec3 blended = vec3(0.0);
    for (int a = 0; a < 3; ++a) {
        vec3 m = sample_projection(normal_texture, kSlotNormal, NORMAL_FILTER, a).xyz * 2.0 - 1.0;
        m.xy *= material.normal_scale;
        vec3 t = safe_normalize(mat3(draw.model) * g_tri_right[a], n);
        vec3 b = safe_normalize(mat3(draw.model) * g_tri_up[a], n) * draw.normal_matrix[3][3];
        blended += g_tri_w[a] * (t * m.x + b * m.y + n * m.z);
    }
    n = safe_normalize(blended, n);
#elif defined(HAVE_NORMAL_MAP)
    // Read in uniform control flow: the filters take screen-space derivatives.
    vec3 mapped = sample_slot(normal_texture, kSlotNormal, NORMAL_FILTER).xyz * 2.0 - 1.0;
#ifdef HAVE_TOKSVIG
    // The mips averaged unit normals: the shorter the average, the wider they spread.
    toksvig_length = clamp(length(mapped), 1e-3, 1.0);
#endif
    // Tangent frame re-orthogonalised against the interpolated normal; a degenerate
    // tangent falls back to the geometric normal (the map is then ignored).
    vec3 t_raw = v_tangent.xyz - n * dot(n, v_tangent.xyz);
    if (dot(t_raw, t_raw) > 1e-12) {
        vec3 t = normalize(t_raw);
        vec3 b = cross(n, t) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
        mapped.xy *= material.normal_scale;
        n = safe_normalize(t * mapped.x + b * mapped.y + n * mapped.z, n);
    }
#endif
    // The back of a double-sided surface: the whole frame turns over (the perturbed
    // normal of the same surface, pointing the other way).
    if (!gl_FrontFacing) {
        n = -n;
    }
#ifdef HAVE_CLEARCOAT
    Clearcoat coat = clearcoat_setup(surface_n, gl_FrontFacing);
#endif
#ifdef HAVE_ANISOTROPY
    anisotropy_setup(n);
#endif
#ifdef HAVE_VIEW_SHADING_NORMAL
    out_color = vec4(n, 1.0);
    return;
#endif
    vec3 v = safe_normalize(frame.camera_position.xyz - v_world, n);
#if defined(HAVE_PBR) && defined(HAVE_METALLIC_ROUGHNESS_TEXTURE)
    vec4 mr = sample_slot(metallic_roughness_texture, kSlotMetallicRoughness, METALLIC_ROUGHNESS_FILTER);
#endif
    // Ambient occlusion darkens the ambient term only (glTF: indirect light). An ORM-packed
    // texture is read once: its red channel is the occlusion slot's read.
    float occlusion = 1.0;
#if defined(HAVE_OCCLUSION_FROM_METALLIC_ROUGHNESS) && defined(HAVE_PBR) && defined(HAVE_METALLIC_ROUGHNESS_TEXTURE)
    occlusion = 1.0 + material.occlusion_strength * (mr.r - 1.0);
#elif defined(HAVE_OCCLUSION_TEXTURE)
    occlusion = 1.0 + material.occlusion_strength * (sample_slot(occlusion_texture, kSlotOcclusion, OCCLUSION_FILTER).r - 1.0);
#endif
    int light_count = min(frame.light_count.x, kMaxLights);
#ifdef LIGHT_SHADOW
#define SHADOWED(l, radiance) ((radiance) * LIGHT_SHADOW(l))
#else
#define SHADOWED(l, radiance) (radiance)
#endif
#ifdef HAVE_PBR
    float metallic = material.metallic;
    float roughness = material.roughness;
#ifdef HAVE_METALLIC_ROUGHNESS_TEXTURE
    roughness *= mr.g;
    metallic *= mr.b;
#endif
#ifdef HAVE_TOKSVIG
    // alpha^2 grows by twice the normals' variance (1 - |n|) / |n|; perceptual roughness is
    // alpha's square root.
    float toksvig_alpha2 = roughness * roughness * roughness * roughness +
                           2.0 * (1.0 - toksvig_length) / toksvig_length;
    roughness = sqrt(sqrt(min(toksvig_alpha2, 1.0)));
#endif
    float m = clamp(metallic, 0.0, 1.0);
    // The specular reflectance from f0 (normal incidence) to f90 (grazing): the dielectric's
    // (glTF: 0.04 and 1; KHR_materials_ior and _specular change them) mixed with the metal's.
    // The modules' path also carries the anisotropic lobe and the thin film's Fresnel
    // (pbr.glsl, ibl.glsl).
#if defined(HAVE_IOR) || defined(HAVE_SPECULAR) || defined(HAVE_ANISOTROPY) || defined(HAVE_IRIDESCENCE)
    vec3 dielectric_f0 = vec3(0.04);
    float dielectric_weight = 1.0;
#ifdef HAVE_IOR
    dielectric_f0 = ior_dielectric_f0();
#endif
#ifdef HAVE_SPECULAR
    specular_dielectric(dielectric_f0, dielectric_weight);
#endif
    vec3 spec_f0 = mix(dielectric_f0 * dielectric_weight, base.rgb, m);
    vec3 spec_f90 = mix(vec3(dielectric_weight), vec3(1.0), m);
#ifdef HAVE_IRIDESCENCE
    iridescence_setup(clamp(dot(n, v), 0.0, 1.0), dielectric_f0, base.rgb, m);
#endif
#define IBL_LIGHT ibl_radiance_f0(base.rgb, m, roughness, spec_f0, spec_f90, n, -view_ray(gl_FragCoord.xy))
#define SHADE_LIGHT(l, radiance) shade_specular_f0(base.rgb, m, roughness, spec_f0, spec_f90, n, v, l, SHADOWED(l, radiance))
#else
    vec3 spec_f0 = mix(vec3(0.04), base.rgb, m);
    vec3 spec_f90 = vec3(1.0);
#define IBL_LIGHT ibl_radiance(base.rgb, m, roughness, n, -view_ray(gl_FragCoord.xy))
#define SHADE_LIGHT(l, radiance) shade_metallic_roughness(base.rgb, metallic, roughness, n, v, l, SHADOWED(l, radiance))
#endif
#ifdef HAVE_IBL
    // The environment's light (shaders/include/ibl.glsl), darkened by ambient occlusion as
    // glTF specifies for indirect light; the view direction is the true view ray (parallel
    // for orthographic cameras).
    vec3 color = occlusion * IBL_LIGHT;
#ifdef HAVE_CLEARCOAT
    coat.environment = occlusion * clearcoat_environment(coat, -view_ray(gl_FragCoord.xy));
#endif
#else
    // Without image-based lighting (--ibl off) a constant ambient term: the diffuse colour
    // plus the specular colour f0, so metals are not black where the key light does not
    // reach.
    vec3 color = frame.ambient.rgb * occlusion * (base.rgb * (1.0 - m) + spec_f0);
#ifdef HAVE_CLEARCOAT
    coat.light += frame.ambient.rgb * occlusion;  // a uniform environment's mirror image
#endif
#endif
#ifdef HAVE_CLEARCOAT
#define COAT_LIGHT(l, radiance) coat.light += clearcoat_lobe(coat, v, l, SHADOWED(l, radiance));
#else
#define COAT_LIGHT(l, radiance)
#endif
#define PBR_LIGHT(l, radiance)           \
    color += SHADE_LIGHT(l, radiance); \
    COAT_LIGHT(l, radiance)
#ifdef HAVE_HIGHLIGHT_CUBE
    // The light cube maps instead of the loop (scene/highlight_cube.hpp): the lobe's map by
    // the reflected view vector, N.L, Fresnel and visibility at the lobe's peak, where
    // N.L = N.R = N.V and H = N; Lambert irradiance by the normal. A one-level map holds
    // the material's roughness factor's lobe; a material with a roughness texture gets a
    // chain of lobes (spread over roughness as the IBL's prefiltered cube,
    // render::RoughnessLevels::Resolved), read at the pixel's roughness.
    {
        float n_dot_v = max(dot(n, v), 1e-4);
        float alpha = clamp(roughness, 0.045, 1.0);
        alpha *= alpha;
        vec3 f = schlick_fresnel_f90(spec_f0, spec_f90, n_dot_v);
#ifdef HAVE_IRIDESCENCE
        f = iridescent_fresnel(f);
#endif
        float r = clamp(roughness, 0.0, 1.0);
        float lobe_lod = prefilter_lod(r, float(textureQueryLevels(highlight_specular)));
        vec3 lobes = textureLod(highlight_specular, reflect(-v, n), lobe_lod).rgb;
        vec3 irradiance = texture(highlight_diffuse, n).rgb;
        color += lobes * f * smith_visibility(n_dot_v, n_dot_v, alpha) * n_dot_v +
                 irradiance * (1.0 - f) * (1.0 - m) * base.rgb / kPi;
#ifdef HAVE_CLEARCOAT
        // The coat's lobe from the same chain, at its roughness and mirror direction.
        float coat_n_dot_v = max(dot(coat.n, v), 1e-4);
        float coat_alpha = ggx_alpha(coat.roughness);
        float coat_lod = prefilter_lod(coat.roughness, float(textureQueryLevels(highlight_specular)));
        coat.light += textureLod(highlight_specular, reflect(-v, coat.n), coat_lod).rgb *
                      (smith_visibility(coat_n_dot_v, coat_n_dot_v, coat_alpha) * coat_n_dot_v);
#endif
    }
#else
    for (int i = 0; i < light_count; ++i) {
        vec3 l;
        vec3 radiance = light_radiance(i, v_world, l);
        PBR_LIGHT(l, radiance)
    }
#endif
    PROJECTOR_LIGHTS(PBR_LIGHT)
#else
    vec3 color = base.rgb * frame.ambient.rgb * occlusion;
    float shininess = material.shininess;
#ifdef HAVE_TOKSVIG
    shininess = toksvig_length * shininess / (toksvig_length + shininess * (1.0 - toksvig_length));
#endif
#define SHADE_LIGHT(l, radiance) shade_blinn_phong(base.rgb, n, v, l, SHADOWED(l, radiance), shininess)
#define BLINN_PHONG_LIGHT(l, radiance) color += SHADE_LIGHT(l, radiance);
#ifdef HAVE_HIGHLIGHT_CUBE
    // The light cube maps instead of the loop: N.L of the lobe's peak is N.R = N.V. The
    // map's lobe has the material's exponent (Toksvig's widening does not change it).
    color += base.rgb * texture(highlight_diffuse, n).rgb +
             material.specular * texture(highlight_specular, reflect(-v, n)).rgb * max(dot(n, v), 0.0);
#else
    for (int i = 0; i < light_count; ++i) {
        vec3 l;
        vec3 radiance = light_radiance(i, v_world, l);
        BLINN_PHONG_LIGHT(l, radiance)
    }
#endif
    PROJECTOR_LIGHTS(BLINN_PHONG_LIGHT)
#endif
#ifdef HAVE_ENVIRONMENT
    color = mix(color, environment_reflection(n), material.chrome);
#endif
#ifdef HAVE_CLEARCOAT
    // The coat over everything below it, emission included.
    float coat_weight = clearcoat_weight(coat, v);
    color = color * (1.0 - coat_weight) + coat.light * coat_weight + coat.factor * coat.environment;
#endif
#ifdef HAVE_EMISSIVE
    vec3 emissive = material.emissive.rgb;
#ifdef HAVE_EMISSIVE_TEXTURE
    emissive *= sample_slot(emissive_texture, kSlotEmissive, EMISSIVE_FILTER).rgb;
#endif
#ifdef HAVE_CLEARCOAT
    emissive *= 1.0 - coat_weight;
#endif
    color += emissive;
#endif
    out_color = vec4(clamp(color, vec3(0.0), vec3(kMaxHalf)), alpha);
#endif
}
