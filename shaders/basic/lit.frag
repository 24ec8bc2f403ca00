#version 460
// Scene shading, output linear HDR. Blinn-Phong (ambient + Lambert diffuse + specular) by
// default; metallic-roughness PBR-lite with HAVE_PBR (shaders/include/pbr.glsl). The base
// colour is multiplied by the base-colour texture when the material has one
// (HAVE_BASE_COLOR_TEXTURE; bicubic or rip-map sampling with their defines).
#include <frame.glsl>
#include <material.glsl>
#include <math.glsl>
#if defined(HAVE_BICUBIC_BSPLINE) || defined(HAVE_BICUBIC_CATMULL_ROM)
#include <bicubic.glsl>
#endif
#ifdef HAVE_RIPMAP
#include <ripmap.glsl>
#endif
#ifdef HAVE_PBR
#include <pbr.glsl>
#endif

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec2 v_uv;
#ifdef HAVE_NORMAL_MAP
layout(location = 3) in vec4 v_tangent;
#endif

layout(location = 0) out vec4 out_color;

void main() {
    vec3 n = safe_normalize(v_normal, vec3(0.0, 0.0, 1.0));
    if (!gl_FrontFacing) {
        n = -n;
    }
#ifdef HAVE_NORMAL_MAP
    // Tangent frame re-orthogonalised against the interpolated normal; a degenerate
    // tangent falls back to the geometric normal (the map is then ignored).
    vec3 t_raw = v_tangent.xyz - n * dot(n, v_tangent.xyz);
    if (dot(t_raw, t_raw) > 1e-12) {
        vec3 t = normalize(t_raw);
        vec3 b = cross(n, t) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
        vec3 m = texture(normal_texture, v_uv).xyz * 2.0 - 1.0;
        m.xy *= material.normal_scale;
        n = safe_normalize(t * m.x + b * m.y + n * m.z, n);
    }
#endif
    vec3 v = safe_normalize(frame.camera_position.xyz - v_world, n);
    vec3 l = frame.light_direction.xyz;
    vec3 h = safe_normalize(l + v, n);

    vec4 base = material.base_color;
#ifdef HAVE_BASE_COLOR_TEXTURE
#if defined(HAVE_BICUBIC_BSPLINE) || defined(HAVE_BICUBIC_CATMULL_ROM)
    // Bicubic on the nearest level to the computed level of detail, within the texture's
    // levels (the sampler's LOD bias and clamps do not apply to this choice).
    int level = clamp(int(floor(textureQueryLod(base_color_texture, v_uv).x + 0.5)), 0,
                      textureQueryLevels(base_color_texture) - 1);
#if defined(HAVE_BICUBIC_BSPLINE)
    base *= sample_bicubic_bspline(base_color_texture, v_uv, level);
#else
    base *= sample_bicubic_catmull_rom(base_color_texture, v_uv, level);
#endif
#elif defined(HAVE_RIPMAP)
    base *= sample_ripmap(base_color_texture, v_uv);
#else
    base *= texture(base_color_texture, v_uv);
#endif
#ifdef HAVE_MIP_LEVEL_VIEW
    // Debug view: the level of detail the sampler used, 0 = red, then orange, yellow,
    // green, cyan, blue, violet for levels 1..6 and beyond; fractions blend neighbours.
    const vec3 ramp[7] = vec3[7](vec3(1, 0, 0), vec3(1, 0.5, 0), vec3(1, 1, 0), vec3(0, 1, 0),
                                 vec3(0, 1, 1), vec3(0, 0, 1), vec3(0.6, 0, 1));
    float lod = clamp(textureQueryLod(base_color_texture, v_uv).y, 0.0, 6.0);
    int lo = int(floor(lod));
    out_color = vec4(mix(ramp[lo], ramp[min(lo + 1, 6)], lod - float(lo)), 1.0);
    return;
#endif
#endif
#ifdef HAVE_PBR
    float metallic = material.metallic;
    float roughness = material.roughness;
#ifdef HAVE_METALLIC_ROUGHNESS_TEXTURE
    vec4 mr = texture(metallic_roughness_texture, v_uv);
    roughness *= mr.g;
    metallic *= mr.b;
#endif
    // Ambient stands in for image-based lighting (a later issue): the diffuse colour plus
    // the specular colour f0, so metals are not black where the key light does not reach.
    float m = clamp(metallic, 0.0, 1.0);
    vec3 ambient = frame.ambient.rgb * (base.rgb * (1.0 - m) + mix(vec3(0.04), base.rgb, m));
    vec3 color = ambient + shade_metallic_roughness(base.rgb, metallic, roughness, n, v, l, frame.light_color.rgb);
    out_color = vec4(color, base.a);
#else
    float n_dot_l = max(dot(n, l), 0.0);
    // Normalised Blinn-Phong keeps highlight energy roughly constant across exponents.
    float normalisation = (material.shininess + 8.0) / 8.0;
    float spec = n_dot_l > 0.0 ? normalisation * pow(max(dot(n, h), 0.0), material.shininess) : 0.0;
    vec3 color = base.rgb * (frame.ambient.rgb + frame.light_color.rgb * n_dot_l)
               + frame.light_color.rgb * material.specular * spec * n_dot_l;
    out_color = vec4(color, base.a);
#endif
}
