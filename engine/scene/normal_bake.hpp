#pragma once
// Normal maps baked from geometry (texel bake-normals): the lecture's 4M-triangle model drawn
// as a few hundred triangles with a map that holds the fine model's normals.
//
// For each texel of LOW's texture layout whose centre ((x + 0.5) / size, (y + 0.5) / size;
// row 0 is t = 0) lies in one of LOW's triangles in texture space, the point and the
// interpolated normal of LOW there give a ray; it looks both ways along the normal, up to
// the cage distance, for HIGH's surface, and the nearer hit wins (outwards on a tie). HIGH's
// interpolated normal at the hit is expressed in LOW's tangent frame exactly as the
// renderer rebuilds it (shaders/basic/lit.frag): n the normalised interpolated normal, t the
// interpolated tangent made orthogonal to n, b = cross(n, t) times the sign of the
// interpolated handedness; the texel holds (dot(h, t), dot(h, b), dot(h, n)) * 0.5 + 0.5.
// LOW's tangents are its own where it has them, else generate_tangents' (what the glTF
// loader gives a normal-mapped mesh without tangents), so bake and render agree.
//
// Past the islands' borders the map is padded: `padding` rounds of dilation, each giving an
// empty texel beside a filled one the mean of its filled neighbours (renormalised), so the
// coarser mip levels do not average in the background; texels beyond are flat (0, 0, 1).
// Texels whose rays find nothing within the cage hold LOW's own normal, flat; more than
// kMaxMissedFraction of them is an error that says how far the nearest HIGH surface was.
// Deterministic: every texel is computed on its own, whatever the threads.

#include <cstdint>
#include <string>

#include "core/result.hpp"
#include "image/image.hpp"
#include "scene/scene.hpp"

namespace texel::scene {

// The share of LOW's texels allowed to find no HIGH surface within the cage.
inline constexpr double kMaxMissedFraction = 0.01;

struct BakeOptions {
    std::uint32_t size = 1024;  // the map's side, 16..8192
    // How far from LOW's surface to look for HIGH's, both ways along LOW's normal, in scene
    // units; 0: 5 % of the diagonal of LOW's bounding box.
    double cage = 0.0;
    int uv_set = 0;              // LOW's texture coordinates: 0 TEXCOORD_0, 1 TEXCOORD_1
    std::uint32_t padding = 16;  // rounds of dilation past the islands
    std::uint32_t threads = 0;   // 0: the hardware's
    // The names errors give the two meshes (the CLI passes the files).
    std::string high_name = "HIGH";
    std::string low_name = "LOW";
};

struct BakeStats {
    std::size_t high_triangles = 0;
    std::size_t low_triangles = 0;
    std::uint64_t covered = 0;  // texels inside LOW's islands
    std::uint64_t missed = 0;   // of those, no HIGH surface within the cage (flat)
    std::uint64_t padded = 0;   // texels filled by dilation
    double cage = 0.0;          // the distance used
    double build_ms = 0.0;      // HIGH's bounding-volume hierarchy
    double rays_ms = 0.0;       // coverage and rays
    double pad_ms = 0.0;
};

// The map as 3-channel F32 (encoded, 0..1), `options.size` square. Errors: an empty mesh,
// a size out of range, LOW without the texture coordinate set or without a texel inside
// any triangle, and too many misses.
Result<image::Image> bake_normals(const Mesh& high, const Mesh& low, const BakeOptions& options,
                                  BakeStats* stats = nullptr);

// Every instance of `scene` as one mesh in world space: positions by the instance's
// transform, normals by its inverse transpose, tangents as lit.vert turns them (by the
// transform, handedness flipped by a mirroring one). uv1 and tangents are kept only where
// every instance's mesh has them.
Mesh world_mesh(const Scene& scene);

}  // namespace texel::scene
