// The CPU cases of `texel report stability` (report_stability.hpp): the stable quadratic,
// two-part mapping at edges, poles and seams, and tangent generation on degenerate input.
#include "report/stability.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "core/log.hpp"
#include "image/image_io.hpp"
#include "image/mip.hpp"
#include "image/texture_load.hpp"
#include "math/camera.hpp"
#include "math/quadratic.hpp"
#include "math/two_part_mapping.hpp"
#include "render/renderer.hpp"
#include "report/output.hpp"
#include "scene/filter_presets.hpp"
#include "scene/primitives.hpp"
#include "scene/tangents.hpp"
#include "session/device.hpp"
namespace texel::report {
namespace {
namespace fs = std::filesystem;

using Measure = Result<StabilityMeasure>;

// |x - ref| in units of float's spacing at ref.
double ulps(float x, long double ref) {
    const auto r = static_cast<float>(ref);
    const float ulp =
        std::nextafter(std::fabs(r), std::numeric_limits<float>::infinity()) - std::fabs(r);
    return static_cast<double>(std::fabs(static_cast<long double>(x) - ref) /
                               static_cast<long double>(ulp));
}

// The exact roots of a x^2 + b x + c with the float coefficients, in long double.
std::pair<long double, long double> exact_roots(float a, float b, float c) {
    const long double la = a, lb = b, lc = c;
    if (la == 0.0L) {
        return {-lc / lb, -lc / lb};
    }
    const long double d = std::sqrt(lb * lb - 4.0L * la * lc);
    const long double q = -0.5L * (lb + (lb >= 0.0L ? d : -d));
    long double r0 = q / la, r1 = lc / q;
    if (r0 > r1) {
        std::swap(r0, r1);
    }
    return {r0, r1};
}

std::uint64_t count_nonfinite(std::initializer_list<double> values) {
    std::uint64_t n = 0;
    for (double v : values) {
        n += !std::isfinite(v);
    }
    return n;
}

// Worst ulp error of the stable float solver's roots; the naive formula's beside it.
Measure quadratic_case(float a, float b, float c) {
    const auto roots = math::solve_quadratic(a, b, c);
    const auto naive = math::solve_quadratic_naive(a, b, c);
    const auto [e0, e1] = exact_roots(a, b, c);
    StabilityMeasure m;
    if (roots.count == 0) {
        return make_error(ErrorCode::InvalidArgument, "no roots where two exist");
    }
    m.value = std::max(ulps(roots.x0, e0), roots.count == 2 ? ulps(roots.x1, e1) : 0.0);
    m.nonfinite = count_nonfinite({roots.x0, roots.x1});
    const double naive_err =
        naive.count ? std::max(ulps(naive.x0, e0), naive.count == 2 ? ulps(naive.x1, e1) : 0.0)
                    : std::numeric_limits<double>::infinity();
    char d[128];
    std::snprintf(d, sizeof d, "naive formula: %.3g ulps", naive_err);
    m.detail = d;
    return m;
}

// Distance of a texture coordinate outside [0, 1] (0 inside), NaN counted apart.
double outside_unit(glm::dvec2 uv) {
    double d = 0.0;
    for (int i = 0; i < 2; ++i) {
        d = std::max(d, std::max(-uv[i], uv[i] - 1.0));
    }
    return d;
}

StabilityMeasure uv_measure(const math::MapResult& r) {
    StabilityMeasure m;
    m.nonfinite = count_nonfinite({r.uv.x, r.uv.y});
    m.value = m.nonfinite ? 0.0 : outside_unit(r.uv);
    m.detail = std::string("status ") + math::map_status_name(r.status);
    return m;
}

Measure sphere_mapping(const glm::dvec3& p, const glm::dvec3& n, math::ProjectionMethod method) {
    const math::TwoPartMapping map(math::Intermediate::Sphere, method, math::Frame{},
                                   glm::dvec3(1.0));
    return uv_measure(map.map(p, n));
}

Measure box_mapping(const glm::dvec3& p, const glm::dvec3& n) {
    const math::TwoPartMapping map(math::Intermediate::Box, math::ProjectionMethod::ObjectNormal,
                                   math::Frame{}, glm::dvec3(1.0));
    return uv_measure(map.map(p, n));
}

// Tangents of a one-triangle mesh: worst |length - 1| and |dot(T, N)|, and 1 where a
// handedness differs from `handedness` (0: not checked).
Measure tangent_case(const std::array<glm::vec3, 3>& p, const std::array<glm::vec2, 3>& uv,
                     glm::vec3 normal, float handedness = 0.0f) {
    scene::Mesh mesh;
    for (int i = 0; i < 3; ++i) {
        mesh.vertices.push_back({p[i], normal, uv[i]});
        mesh.indices.push_back(static_cast<std::uint32_t>(i));
    }
    scene::TangentStats stats;
    const scene::Mesh out = scene::generate_tangents(mesh, &stats);
    StabilityMeasure m;
    for (std::size_t i = 0; i < out.tangents.size(); ++i) {
        const glm::vec4 t = out.tangents[i];
        m.nonfinite += count_nonfinite({t.x, t.y, t.z, t.w});
        const glm::vec3 n = out.vertices[i].normal;
        const float nl = glm::length(n);
        const double orth = nl > 0.0f ? std::fabs(glm::dot(glm::vec3(t), n / nl)) : 0.0;
        m.value = std::max({m.value, std::fabs(glm::length(glm::vec3(t)) - 1.0), orth});
        if (handedness != 0.0f && t.w != handedness) {
            m.value = std::max(m.value, 1.0);
        }
    }
    m.detail = std::to_string(stats.degenerate_triangles) + " degenerate, " +
               std::to_string(stats.fallback_vertices) + " fallback";
    return m;
}

using math::ProjectionMethod;
constexpr const char* kUlp = "float ulps";
const std::string kUlpWhy = "the stable form is correctly rounded (<= 0.5 ulp measured); 1 ulp";

std::vector<StabilityCase> math_stability_cases_1() {
    return {
        {"quadratic/large-b", "b = 1e8 >> a = c = 1: the small root by cancellation", kUlp, 1.0,
         kUlpWhy, [](StabilityEnv&) { return quadratic_case(1.0f, 1e8f, 1.0f); }},
        {"quadratic/near-tangent", "discriminant ~ 0 (b^2 and 4ac cancel): a near-tangent ray",
         kUlp, 1.0, kUlpWhy,
         [](StabilityEnv&) { return quadratic_case(1.0f, 2.0f, 1.0f - 0x1p-20f); }},
        {"quadratic/tiny-a", "a = 1e-30: almost linear", kUlp, 1.0, kUlpWhy,
         [](StabilityEnv&) { return quadratic_case(1e-30f, 1.0f, -1.0f); }},
        {"quadratic/b-zero", "b = 0: symmetric roots", kUlp, 1.0, kUlpWhy,
         [](StabilityEnv&) { return quadratic_case(1.0f, 0.0f, -2.0f); }},
        {"quadratic/a-zero", "a = 0: the linear root", kUlp, 1.0, kUlpWhy,
         [](StabilityEnv&) { return quadratic_case(0.0f, 3.0f, -1.0f); }},
        {"quadratic/huge-coefficients", "a = 1e30, b = 1e38, c = 1e30: products overflow float",
         kUlp, 1.0, kUlpWhy, [](StabilityEnv&) { return quadratic_case(1e30f, 1e38f, 1e30f); }},
        {"quadratic/c-zero", "c = 0: a root exactly at 0 (a ray starting on the surface)", kUlp,
         1.0, kUlpWhy, [](StabilityEnv&) { return quadratic_case(1.0f, -3.0f, 0.0f); }},
        {"quadratic/tiny-c", "c = 1e-30: a root of 1e-30 beside one of 1 (no cancellation to 0)",
         kUlp, 1.0, kUlpWhy, [](StabilityEnv&) { return quadratic_case(1.0f, 1.0f, 1e-30f); }},
        {"mapping/box-edge", "a point exactly on the box intermediate's edge (two faces tie)",
         "outside [0,1]", 0.0, "either face's coordinates are inside the texture",
         [](StabilityEnv&) {
             return box_mapping({1.0, 1.0, 0.3}, {1.0, 1.0, 0.0});
         }},
        {"mapping/box-corner", "a point exactly on the box's corner (three faces tie)",
         "outside [0,1]", 0.0, "any of the three faces' coordinates are inside the texture",
         [](StabilityEnv&) {
             return box_mapping({1.0, 1.0, 1.0}, {1.0, 1.0, 1.0});
         }},
        {"mapping/sphere-pole", "a vertex on the sphere's pole (the periodic coordinate undefined)",
         "outside [0,1]", 0.0, "coordinates stay in the texture",
         [](StabilityEnv&) {
             return sphere_mapping({0.0, 1.0, 0.0}, {0.0, 1.0, 0.0},
                                   ProjectionMethod::IntermediateNormal);
         }},
        {"mapping/sphere-seam", "1e-12 either side of the seam (local +y, where t wraps)",
         "distance to an edge", 1e-9,
         "the seam maps to t = 0 or 1 within the angle (1e-12 rad) times 1/(2 pi), plus rounding",
         [](StabilityEnv&) -> Measure {
             StabilityMeasure m;
             for (double e : {1e-12, -1e-12}) {
                 bool pole = false;
                 const glm::dvec2 uv = math::sphere_uv(1.0, {0.0, std::cos(e), std::sin(e)}, &pole);
                 m.nonfinite += count_nonfinite({uv.x, uv.y});
                 m.value = std::max(m.value, std::min(uv.y, 1.0 - uv.y));
             }
             return m;
         }},
        {"mapping/notes-atan-at-y0", "the notes' t = (atan(z/y)/pi + 1)/2 at y = 0 (z/y infinite)",
         "|t - 0.75|", 1e-12, "atan(+inf) = pi/2 exactly: t = 0.75",
         [](StabilityEnv&) -> Measure {
             StabilityMeasure m;
             const double t = math::notes_sphere_t(0.0, 1.0);
             m.nonfinite = count_nonfinite({t});
             m.value = std::fabs(t - 0.75);
             return m;
         }},
        {"mapping/cylinder-axis", "a point on the cylinder's axis (s undefined)", "|t - 0.5|",
         1e-12, "the axis point at mid-height has t = 0.5 exactly",
         [](StabilityEnv&) -> Measure {
             StabilityMeasure m;
             bool axis = false;
             const glm::dvec2 uv = math::cylinder_uv(2.0, {0.0, 0.0, 1.0}, &axis);
             m.nonfinite = count_nonfinite({uv.x, uv.y});
             m.value = std::fabs(uv.y - 0.5);
             m.detail = axis ? "on axis: s set to 0" : "not reported on the axis";
             return m;
         }},
        {"mapping/centre-vertex", "a vertex at the intermediate's centre (centroid method)",
         "outside [0,1]", 0.0, "falls back to another method, stays in the texture",
         [](StabilityEnv&) {
             return sphere_mapping({0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, ProjectionMethod::Centroid);
         }},
    };
}

std::vector<StabilityCase> math_stability_cases_2() {
    return {
        {"mapping/inward-normal", "object normal pointing inward (object-normal method)",
         "outside [0,1]", 0.0, "the intersection behind is used, inside the texture",
         [](StabilityEnv&) {
             return sphere_mapping({0.5, 0.0, 0.0}, {-1.0, 0.0, 0.0},
                                   ProjectionMethod::ObjectNormal);
         }},
        {"mapping/outside-vertex", "a vertex ten radii outside the sphere", "outside [0,1]", 0.0,
         "projected back onto the sphere",
         [](StabilityEnv&) {
             return sphere_mapping({10.0, 3.0, 0.0}, {1.0, 0.0, 0.0},
                                   ProjectionMethod::ObjectNormal);
         }},
        {"mapping/zero-normal", "a zero-length normal (object-normal method)", "outside [0,1]", 0.0,
         "falls back to the centroid method",
         [](StabilityEnv&) {
             return sphere_mapping({0.3, 0.2, 0.1}, {0.0, 0.0, 0.0},
                                   ProjectionMethod::ObjectNormal);
         }},
        {"tangents/zero-area", "a triangle with three equal positions", "|len-1|, |T.N|", 1e-5,
         "unit and orthogonal to float precision (about 10 ulps)",
         [](StabilityEnv&) {
             return tangent_case({glm::vec3(1), glm::vec3(1), glm::vec3(1)},
                                 {glm::vec2(0), glm::vec2(1, 0), glm::vec2(0, 1)}, {0, 0, 1});
         }},
        {"tangents/degenerate-uv", "three equal texture coordinates", "|len-1|, |T.N|", 1e-5,
         "unit and orthogonal to float precision",
         [](StabilityEnv&) {
             return tangent_case({glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
                                 {glm::vec2(0.5f), glm::vec2(0.5f), glm::vec2(0.5f)}, {0, 0, 1});
         }},
        {"tangents/mirrored-uv", "texture coordinates mirrored in s",
         "|len-1|, |T.N|; 1 if w is not the unmirrored one's negation", 1e-5,
         "unit and orthogonal to float precision; mirroring flips the handedness (the "
         "unmirrored layout has w = -1 here: glTF's t grows down the image)",
         [](StabilityEnv&) {
             return tangent_case({glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
                                 {glm::vec2(1, 0), glm::vec2(0, 0), glm::vec2(1, 1)}, {0, 0, 1},
                                 1.0f);
         }},
        {"tangents/unmirrored-uv", "the same triangle with s not mirrored",
         "|len-1|, |T.N|; 1 if w != -1", 1e-5, "the reference handedness for the mirrored case",
         [](StabilityEnv&) {
             return tangent_case({glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
                                 {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1)}, {0, 0, 1},
                                 -1.0f);
         }},
        {"tangents/zero-normal", "a zero-length vertex normal", "|len-1|", 1e-5,
         "unit tangent to float precision",
         [](StabilityEnv&) {
             return tangent_case({glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
                                 {glm::vec2(0), glm::vec2(1, 0), glm::vec2(0, 1)}, {0, 0, 0});
         }},
    };
}

}  // namespace

std::vector<StabilityCase> math_stability_cases() {
    return joined_cases({math_stability_cases_1, math_stability_cases_2});
}

}  // namespace texel::report
