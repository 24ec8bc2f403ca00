#pragma once
// Surface-detail math (bump mapping and parallax), mirrored by shaders/include/surface.glsl.
//
// Bump mapping (Blinn): displacing P(u, v) by d(u, v) along the unit normal n gives, to
// first order in d,
//     N' = P'_u x P'_v = N + d_u (n x P_v) - d_v (n x P_u),      N = P_u x P_v,
// the lecture's perturbed normal with the sign of its last term corrected (the notes add
// d_v (n x P_u); expanding (P_u + d_u n) x (P_v + d_v n) gives P_u x (d_v n) = -d_v (n x P_u)).
// Divided by |N| this is the surface-gradient form n' = n - grad_s d with
//     grad_s d = (d_u (P_v x n) + d_v (n x P_u)) / |N|,
// which needs no stored tangent: P_u and P_v come from any parameterisation (screen-space
// derivatives on the GPU), mirrored UVs included.
//
// Parallax: the geometric surface is the height field's top (h = 1); the field lies
// height_scale * (1 - h) below it. A view ray entering at uv moves through the texture by
// -V_uv / V_n per unit of depth, V_uv = the view vector's coordinates along the dual basis
// of (P_u, P_v), V_n = V . n.

#include <glm/glm.hpp>

#include <functional>

namespace texel::math {

// N + d_u (n x P_v) - d_v (n x P_u), with N = P_u x P_v and n = N / |N| (not normalised;
// the zero vector when P_u and P_v are parallel).
glm::dvec3 bump_normal(glm::dvec3 p_u, glm::dvec3 p_v, double d_u, double d_v);
// The same through the surface gradient: n - grad_s d, n = N / |N| (equal to
// bump_normal / |N|).
glm::dvec3 bump_normal_surface_gradient(glm::dvec3 p_u, glm::dvec3 p_v, double d_u, double d_v);

// The view vector v (unit, surface to eye) in texture terms: (dual-basis u, v components,
// the normal component), for parallax offsets.
glm::dvec3 view_in_texture(glm::dvec3 p_u, glm::dvec3 p_v, glm::dvec3 v);

// The exact hit of the ray entering the height field's top at `uv` along -view (view as
// from view_in_texture): the smallest depth t in [0, scale] with t >= scale (1 - h(uv(t))),
// uv(t) = uv - view.xy / view.z * t, found by marching `steps` and bisecting to 1e-12.
// Returns the hit uv (the last uv if the ray leaves the field without a hit).
glm::dvec2 parallax_hit(const std::function<double(glm::dvec2)>& height, glm::dvec2 uv,
                        glm::dvec3 view, double scale, int steps = 4096);

// The tessellation factor of an edge (shaders/tess/displace.tesc): its projected length in
// pixels over `pixels_per_segment`, clamped to 1..max_level. A function of the two end
// points' pixel positions through their distance only, so both triangles sharing an edge,
// whichever way round they list it, get the same factor, bit for bit.
float tess_edge_factor(glm::vec2 a_px, glm::vec2 b_px, float pixels_per_segment, float max_level);

}  // namespace texel::math
