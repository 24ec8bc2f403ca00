#pragma once
// How much a mesh's texture mapping stretches the texture, per triangle.
//
// For each triangle, J is the 2x2 Jacobian from the triangle's own plane (an orthonormal
// 2D frame) to (s, t); its singular values s1 >= s2 say how much a unit step on the
// surface stretches in texture space along the most- and least-stretched directions.
//  - area distortion: s1 s2 relative to the whole mesh's UV-area / surface-area ratio,
//    folded so that shrinking and growing count alike: max(a, 1/a) >= 1 (1 = even texel density);
//  - angle distortion: s1 / s2 >= 1 (1 = conformal: checker squares stay square).
// Means and percentiles are weighted by surface area (the median is the value below which
// half the surface lies), so a few near-collapsed triangles with huge figures move the
// maximum and the mean but not the median or the 95th percentile. Triangles of zero
// surface area are skipped; triangles
// whose UVs collapse (s2 < 1e-6 s1, or a density below 1e-6 of the mesh's) are counted as
// degenerate and left out of means and maxima (their distortion is unbounded, and float
// texture coordinates cannot resolve it), so the figures stay finite.

#include <cstddef>
#include <utility>
#include <vector>

#include "scene/scene.hpp"

namespace texel::scene {

struct UvDistortion {
    std::size_t triangles = 0;   // with non-zero surface area
    std::size_t degenerate = 0;  // UV area (numerically) zero
    std::size_t flipped = 0;     // UV winding opposite to the majority
    double area_mean = 1.0;
    double area_max = 1.0;
    double angle_mean = 1.0;
    double angle_max = 1.0;
    double area_median = 1.0;
    double area_p95 = 1.0;
    double angle_median = 1.0;
    double angle_p95 = 1.0;
};

// The value below which the fraction `q` (0..1) of the total weight lies, over
// (value, weight) pairs (sorted in place); 1 when empty.
double weighted_percentile(std::vector<std::pair<double, double>>& values, double q);

UvDistortion measure_uv_distortion(const Mesh& mesh);

// Blended box mapping (scene::Scene::triplanar) at `sharpness`, which maps no vertex: per
// triangle, each axis projection's figures onto the box fitted around the mesh (the face
// its normal component points to), weighted as the shader weighs them, |n_axis|^sharpness
// normalised, by the triangle's normal; a projection seen edge-on drops out. Summed up
// over the mesh like measure_uv_distortion's.
UvDistortion measure_triplanar_distortion(const Mesh& mesh, float sharpness);

// Singular values (s1 >= s2 >= 0) of [[a, b], [c, d]], closed form.
void singular_values_2x2(double a, double b, double c, double d, double& s1, double& s2);

}  // namespace texel::scene
