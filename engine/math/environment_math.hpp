#pragma once
// The direction <-> texture mappings of environment mapping, in world space (+Y up), as
// the shaders use them (shaders/include/environment.glsl mirrors each function):
//
//  - Cube faces: Vulkan's table (spec, "Cube Map Face Selection"): the major axis picks
//    the face, layer order +X -X +Y -Y +Z -Z; (s, t) in [0, 1], s left to right, t top to
//    bottom of the face image.
//  - Equirectangular (latitude-longitude), oriented as the Khronos glTF Sample Renderer
//    orients a panorama (its default environment rotation): u = 1/2 + atan2(-x, z) / 2 pi,
//    so +Z is the centre column, +X at u = 1/4, -X at 3/4, the u = 0/1 seam along -Z;
//    v = acos(y) / pi (+Y the top row).
//  - Sphere map (the lecture's formula, OpenGL's GL_SPHERE_MAP): the eye-space reflection
//    vector r, m = 2 sqrt(rx^2 + ry^2 + (rz + 1)^2), s = rx / m + 1/2, t = ry / m + 1/2
//    (t upwards). r = (0, 0, 1) (back at the viewer) is the centre; r = (0, 0, -1) is the
//    whole rim circle: the singularity.
//  - Dual paraboloid: the front map holds z >= 0 at p = (x, y) / (1 + z), the back map
//    z <= 0 at p = (x, y) / (1 - z); both discs |p| <= 1, (s, t) = p / 2 + 1/2.
//  - Box parallax correction: the reflected ray from a point inside an axis-aligned box
//    proxy hits its wall at h; the cube captured at c is read in the direction h - c.
//
// Every function returns finite values for finite unit inputs, poles and face edges and
// corners included (tests/unit/environment_math_test.cpp).

#include <glm/glm.hpp>

#include <cstdint>

namespace texel::math {

struct CubeCoord {
    std::uint32_t face = 0;  // 0..5: +X -X +Y -Y +Z -Z
    glm::dvec2 st{0.5};      // [0, 1]^2 on the face
};

// The face a direction selects and its (s, t). Ties between axes (edges, corners) go to
// the earlier axis: X before Y before Z, as lavapipe and most GPUs choose. A zero
// direction gives face +X, st (0.5, 0.5).
CubeCoord cube_coord(glm::dvec3 d);
// The direction (not normalised, major component +-1) through (s, t) of a face.
glm::dvec3 cube_direction(std::uint32_t face, glm::dvec2 st);

// (u, v) in [0, 1]: u wraps (0 and 1 are the same meridian, the one through -Z: the
// seam), v = 0 at +Y. Unit `d`; at the poles u is 0.5.
glm::dvec2 equirect_uv(glm::dvec3 d);
glm::dvec3 equirect_direction(glm::dvec2 uv);

// Eye-space reflection vector -> sphere-map (s, t) and back (r unit; (s, t) inside the
// disc of radius 1/2 about the centre; outside it, the nearest point of the rim).
glm::dvec2 sphere_map_st(glm::dvec3 r);
glm::dvec3 sphere_map_direction(glm::dvec2 st);

// Unit direction -> (layer 0 front (z >= 0) or 1 back, (s, t)); and back. The inverse
// takes any (s, t), outside the disc too (a direction of the other hemisphere), so a map
// generated beyond its disc filters without a seam.
struct ParaboloidCoord {
    std::uint32_t layer = 0;
    glm::dvec2 st{0.5};
};
ParaboloidCoord paraboloid_coord(glm::dvec3 d);
glm::dvec3 paraboloid_direction(std::uint32_t layer, glm::dvec2 st);

// Box-proxy parallax correction: the direction from `capture` to where the ray (p, r)
// leaves the box [lo, hi]. `p` inside the box (a point outside or on it is clamped in);
// r unit. Returns r itself when the box is empty.
glm::dvec3 box_parallax(glm::dvec3 p, glm::dvec3 r, glm::dvec3 lo, glm::dvec3 hi,
                        glm::dvec3 capture);

// Reflection of the incident direction i (towards the surface) about the unit normal n.
inline glm::dvec3 reflect_about(glm::dvec3 i, glm::dvec3 n) {
    return i - 2.0 * glm::dot(n, i) * n;
}

}  // namespace texel::math
