#include "math/two_part_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/constants.hpp>

#include "math/quadratic.hpp"

namespace texel::math {
namespace {

constexpr double kTiny = 1e-12;

double wrap01(double v) {
    v -= std::floor(v);
    return v >= 1.0 ? 0.0 : v;  // floor can round v - floor(v) up to exactly 1
}

bool finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Unit vector along v, or none when v is (numerically) zero or not finite.
std::optional<glm::dvec3> unit(const glm::dvec3& v) {
    const double len = glm::length(v);
    if (!(len > kTiny) || !std::isfinite(len)) {
        return std::nullopt;
    }
    return v / len;
}

struct FaceAxes {
    glm::dvec3 right;
    glm::dvec3 down;
};
// Same orientation as scene::make_cube: s to the right, t downwards seen from outside.
constexpr FaceAxes kFaces[6] = {
    {{0, 0, -1}, {0, -1, 0}}, {{0, 0, 1}, {0, -1, 0}}, {{1, 0, 0}, {0, 0, 1}},
    {{1, 0, 0}, {0, 0, -1}},  {{1, 0, 0}, {0, -1, 0}}, {{-1, 0, 0}, {0, -1, 0}},
};

int dominant_axis(const glm::dvec3& v) {
    const glm::dvec3 a = glm::abs(v);
    return a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
}

// Chooses the ray parameter among the roots: the first hit ahead, else the nearest behind.
double pick_root(const QuadraticRoots<double>& r, MapStatus& status) {
    if (r.x1 >= 0.0) {
        return r.x0 >= 0.0 ? r.x0 : r.x1;
    }
    status = MapStatus::Behind;
    return r.x1;
}

}  // namespace

struct Hit {
    glm::dvec3 q{0.0};
    int face = -1;
    bool arbitrary = false;  // the periodic coordinate is undefined here
};

const char* intermediate_name(Intermediate i) {
    switch (i) {
        case Intermediate::Cylinder:
            return "cylinder";
        case Intermediate::Sphere:
            return "sphere";
        case Intermediate::Box:
            return "box";
    }
    return "?";
}

const char* projection_method_name(ProjectionMethod m) {
    switch (m) {
        case ProjectionMethod::IntermediateNormal:
            return "intermediate-normal";
        case ProjectionMethod::ObjectNormal:
            return "object-normal";
        case ProjectionMethod::Centroid:
            return "centroid";
    }
    return "?";
}

const char* map_status_name(MapStatus s) {
    switch (s) {
        case MapStatus::Ok:
            return "ok";
        case MapStatus::Behind:
            return "behind";
        case MapStatus::Missed:
            return "missed";
        case MapStatus::FallbackMethod:
            return "fallback";
    }
    return "?";
}

Result<Intermediate> parse_intermediate(const std::string& name) {
    for (Intermediate i : {Intermediate::Cylinder, Intermediate::Sphere, Intermediate::Box}) {
        if (name == intermediate_name(i)) {
            return i;
        }
    }
    return make_error(ErrorCode::InvalidArgument, "unknown intermediate surface '" + name +
                                                      "' (expected sphere, cylinder or box)");
}

Result<ProjectionMethod> parse_projection_method(const std::string& name) {
    for (ProjectionMethod m : {ProjectionMethod::IntermediateNormal, ProjectionMethod::ObjectNormal,
                               ProjectionMethod::Centroid}) {
        if (name == projection_method_name(m)) {
            return m;
        }
    }
    return make_error(ErrorCode::InvalidArgument,
                      "unknown projection method '" + name +
                          "' (expected intermediate-normal, object-normal or centroid)");
}

glm::dvec3 cylinder_point(double radius, double height, glm::dvec2 st) {
    const double a = glm::two_pi<double>() * st.x;
    return {radius * std::cos(a), radius * std::sin(a), st.y * height};
}

glm::dvec2 cylinder_uv(double height, const glm::dvec3& q, bool* on_axis) {
    const bool axis = std::hypot(q.x, q.y) <= kTiny;
    if (on_axis) {
        *on_axis = axis;
    }
    const double s = axis ? 0.0 : wrap01(std::atan2(q.y, q.x) / glm::two_pi<double>());
    return {s, q.z / height};
}

glm::dvec3 sphere_point(double radius, glm::dvec2 st) {
    const double polar = glm::pi<double>() * st.x;
    const double azimuth = glm::two_pi<double>() * st.y;
    return {radius * std::cos(polar), radius * std::sin(polar) * std::cos(azimuth),
            radius * std::sin(polar) * std::sin(azimuth)};
}

glm::dvec2 sphere_uv(double radius, const glm::dvec3& q, bool* at_pole) {
    const bool pole = std::hypot(q.y, q.z) <= kTiny * std::max(radius, 1.0);
    if (at_pole) {
        *at_pole = pole;
    }
    // acos is evaluated on a clamped argument: rounding can put |x| a little above r.
    const double s = std::acos(std::clamp(q.x / radius, -1.0, 1.0)) / glm::pi<double>();
    const double t = pole ? 0.0 : wrap01(std::atan2(q.z, q.y) / glm::two_pi<double>());
    return {s, t};
}

double notes_sphere_t(double y, double z) {
    return (std::atan(z / y) / glm::pi<double>() + 1.0) / 2.0;
}

BoxFace box_face_axes(int face) {
    return {kFaces[face].right, kFaces[face].down};
}

int box_face(const glm::dvec3& half, const glm::dvec3& p) {
    const int i = dominant_axis(p / half);
    return 2 * i + (p[i] < 0.0 ? 1 : 0);
}

glm::dvec2 box_face_uv(const glm::dvec3& half, int face, const glm::dvec3& q) {
    const FaceAxes& f = kFaces[face];
    const double hr = half[dominant_axis(f.right)];
    const double hd = half[dominant_axis(f.down)];
    return {(glm::dot(q, f.right) / hr + 1.0) * 0.5, (glm::dot(q, f.down) / hd + 1.0) * 0.5};
}

TwoPartMapping::TwoPartMapping(Intermediate intermediate, ProjectionMethod method,
                               const Frame& frame, const glm::dvec3& size)
    : m_intermediate(intermediate),
      m_method(method),
      m_frame(frame),
      m_size(glm::max(size, glm::dvec3(kTiny))) {}

TwoPartMapping TwoPartMapping::fitted(Intermediate intermediate, ProjectionMethod method,
                                      const glm::dvec3& lo, const glm::dvec3& hi, double max_radius,
                                      double max_axis_distance) {
    const glm::dvec3 centre = (lo + hi) * 0.5;
    Frame frame;
    switch (intermediate) {
        case Intermediate::Sphere:
            // Pole axis (local x) along world +y; the t seam (local +y) faces world -z.
            frame.origin = centre;
            frame.axes =
                glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(0, 0, -1), glm::dvec3(-1, 0, 0));
            return {intermediate, method, frame, {max_radius, 0.0, 0.0}};
        case Intermediate::Cylinder:
            // Axis (local z) along world +y from lo.y; the s seam (local +x) faces world -z.
            frame.origin = {centre.x, lo.y, centre.z};
            frame.axes =
                glm::dmat3(glm::dvec3(0, 0, -1), glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0));
            return {intermediate, method, frame, {max_axis_distance, hi.y - lo.y, 0.0}};
        case Intermediate::Box:
            frame.origin = centre;
            return {intermediate, method, frame, (hi - lo) * 0.5};
    }
    return {intermediate, method, frame, glm::dvec3(1.0)};
}

std::optional<int> TwoPartMapping::periodic_coordinate() const {
    switch (m_intermediate) {
        case Intermediate::Cylinder:
            return 0;
        case Intermediate::Sphere:
            return 1;
        case Intermediate::Box:
            return std::nullopt;
    }
    return std::nullopt;
}

namespace {

Hit sphere_hit(double r, const glm::dvec3& p, const glm::dvec3& n, ProjectionMethod method,
               MapStatus& status) {
    if (method == ProjectionMethod::ObjectNormal) {
        if (auto dir = unit(n)) {
            const auto roots =
                solve_quadratic(1.0, 2.0 * glm::dot(p, *dir), glm::dot(p, p) - r * r);
            if (roots.count == 0) {
                // The line misses: use its point closest to the centre (never the centre itself).
                status = MapStatus::Missed;
                return {r * glm::normalize(p - glm::dot(p, *dir) * *dir)};
            }
            const glm::dvec3 q = p + pick_root(roots, status) * *dir;
            return {r * glm::normalize(q)};  // back onto the sphere exactly
        }
        status = MapStatus::FallbackMethod;
    }
    // IntermediateNormal and Centroid coincide: every sphere normal passes through its centre.
    if (auto dir = unit(p)) {
        return {r * *dir};
    }
    status = MapStatus::FallbackMethod;  // P at the centre: use the object normal's direction
    if (auto dir = unit(n)) {
        return {r * *dir};
    }
    return {{r, 0.0, 0.0}, -1, true};
}

// Cylinder radius r, height h, axis +z from z = 0.
Hit cylinder_hit(double r, double h, const glm::dvec3& p, const glm::dvec3& n,
                 ProjectionMethod method, MapStatus& status) {
    const auto radial = [&](const glm::dvec3& d, double z) -> std::optional<Hit> {
        const double len = std::hypot(d.x, d.y);
        if (!(len > kTiny)) {
            return std::nullopt;
        }
        return Hit{{d.x * r / len, d.y * r / len, z}};
    };
    switch (method) {
        case ProjectionMethod::ObjectNormal: {
            const auto dir = unit(n);
            if (!dir) {
                status = MapStatus::FallbackMethod;
                return cylinder_hit(r, h, p, n, ProjectionMethod::Centroid, status);
            }
            const double a = dir->x * dir->x + dir->y * dir->y;
            if (a < 1e-24) {
                // Normal parallel to the axis: it never meets the side.
                status = MapStatus::FallbackMethod;
                return cylinder_hit(r, h, p, n, ProjectionMethod::IntermediateNormal, status);
            }
            const auto roots = solve_quadratic(a, 2.0 * (p.x * dir->x + p.y * dir->y),
                                               p.x * p.x + p.y * p.y - r * r);
            if (roots.count == 0) {
                status = MapStatus::Missed;
                const glm::dvec3 closest = p - ((p.x * dir->x + p.y * dir->y) / a) * *dir;
                return *radial(closest, closest.z);  // off the axis: the line misses the cylinder
            }
            const glm::dvec3 q = p + pick_root(roots, status) * *dir;
            // As with Centroid: a hit beyond the height means the ray left through a cap;
            // it takes the rim point, so t stays in [0, 1] (a nearly vertical normal would
            // otherwise send t to millions, where float coordinates lose s entirely).
            const double z = std::clamp(q.z, 0.0, h);
            if (auto hit = radial(q, z)) {
                return *hit;
            }
            return {{r, 0.0, z}, -1, true};
        }
        case ProjectionMethod::Centroid: {
            const glm::dvec3 c{0.0, 0.0, 0.5 * h};
            const glm::dvec3 d = p - c;
            const double len = std::hypot(d.x, d.y);
            if (!(len > kTiny)) {
                if (std::fabs(d.z) <= kTiny) {
                    status = MapStatus::FallbackMethod;  // P at the centre
                    return cylinder_hit(r, h, p, n, ProjectionMethod::IntermediateNormal, status);
                }
                return {
                    {r, 0.0, d.z > 0.0 ? h : 0.0}, -1, true};  // on the axis: straight out of a cap
            }
            // The side is met at z = c + d.z r/len; beyond the height the ray leaves through a
            // cap first, and the cap's rim point in that direction is used.
            const double z = std::clamp(c.z + d.z * (r / len), 0.0, h);
            return {{d.x * r / len, d.y * r / len, z}};
        }
        case ProjectionMethod::IntermediateNormal: {
            if (auto hit = radial(p, p.z)) {
                return *hit;
            }
            // On the axis every radial line passes through P; take the normal's direction.
            status = MapStatus::FallbackMethod;
            if (auto hit = radial(n, p.z)) {
                return *hit;
            }
            return {{r, 0.0, p.z}, -1, true};
        }
    }
    return {};
}

Hit box_orthographic(const glm::dvec3& half, const glm::dvec3& p, const glm::dvec3& n,
                     MapStatus& status) {
    glm::dvec3 dir = p;
    if (!(glm::length(p) > kTiny)) {
        status = MapStatus::FallbackMethod;
        dir = glm::length(n) > kTiny ? n : glm::dvec3(1.0, 0.0, 0.0);
    }
    const int face = box_face(half, dir);
    const int i = face / 2;
    glm::dvec3 q = glm::clamp(p, -half, half);
    q[i] = face % 2 ? -half[i] : half[i];
    return {q, face};
}

Hit box_hit(const glm::dvec3& half, const glm::dvec3& p, const glm::dvec3& n,
            ProjectionMethod method, MapStatus& status) {
    switch (method) {
        case ProjectionMethod::IntermediateNormal:
            return box_orthographic(half, p, n, status);
        case ProjectionMethod::Centroid: {
            glm::dvec3 d = p;
            if (!(glm::length(d) > kTiny)) {
                status = MapStatus::FallbackMethod;
                if (!(glm::length(n) > kTiny)) {
                    return {{half.x, 0.0, 0.0}, 0};
                }
                d = n;
            }
            const int face = box_face(half, d);
            const int i = face / 2;
            glm::dvec3 q = d * (half[i] / std::fabs(d[i]));
            q[i] = face % 2 ? -half[i] : half[i];
            return {glm::clamp(q, -half, half), face};
        }
        case ProjectionMethod::ObjectNormal: {
            const auto dir = unit(n);
            if (!dir) {
                status = MapStatus::FallbackMethod;
                return box_hit(half, p, n, ProjectionMethod::Centroid, status);
            }
            double t_near = -std::numeric_limits<double>::infinity();
            double t_far = std::numeric_limits<double>::infinity();
            int near_face = -1;
            int far_face = -1;
            bool parallel_outside = false;
            for (int i = 0; i < 3; ++i) {
                if (std::fabs((*dir)[i]) < kTiny) {
                    parallel_outside |= std::fabs(p[i]) > half[i];
                    continue;
                }
                double t_lo = (-half[i] - p[i]) / (*dir)[i];  // reaches the -i face
                double t_hi = (half[i] - p[i]) / (*dir)[i];   // reaches the +i face
                int f_lo = 2 * i + 1;
                int f_hi = 2 * i;
                if (t_lo > t_hi) {
                    std::swap(t_lo, t_hi);
                    std::swap(f_lo, f_hi);
                }
                if (t_lo > t_near) {
                    t_near = t_lo;
                    near_face = f_lo;
                }
                if (t_hi < t_far) {
                    t_far = t_hi;
                    far_face = f_hi;
                }
            }
            if (parallel_outside || t_near > t_far || near_face < 0) {
                status = MapStatus::Missed;
                return box_orthographic(half, p, n, status);
            }
            double t = 0.0;
            int face = 0;
            if (t_near >= 0.0) {
                t = t_near;  // outside, entering
                face = near_face;
            } else if (t_far >= 0.0) {
                t = t_far;  // inside, leaving
                face = far_face;
            } else {
                status = MapStatus::Behind;  // the box lies behind P along N
                t = t_far;
                face = far_face;
            }
            glm::dvec3 q = glm::clamp(p + t * *dir, -half, half);
            q[face / 2] = face % 2 ? -half[face / 2] : half[face / 2];
            return {q, face};
        }
    }
    return {};
}

}  // namespace

MapResult TwoPartMapping::map(const glm::dvec3& p_world, const glm::dvec3& n_world) const {
    MapResult out;
    glm::dvec3 p = m_frame.to_local(p_world);
    glm::dvec3 n = m_frame.dir_to_local(n_world);
    if (!finite(p)) {
        p = glm::dvec3(0.0);
        out.status = MapStatus::FallbackMethod;
    }
    if (!finite(n)) {
        n = glm::dvec3(0.0);
    }
    Hit hit;
    switch (m_intermediate) {
        case Intermediate::Sphere: {
            hit = sphere_hit(m_size.x, p, n, m_method, out.status);
            bool pole = false;
            out.uv = sphere_uv(m_size.x, hit.q, &pole);
            out.periodic_undefined = hit.arbitrary || pole;
            break;
        }
        case Intermediate::Cylinder: {
            hit = cylinder_hit(m_size.x, m_size.y, p, n, m_method, out.status);
            out.uv = cylinder_uv(m_size.y, hit.q);
            out.periodic_undefined = hit.arbitrary;
            break;
        }
        case Intermediate::Box:
            hit = box_hit(m_size, p, n, m_method, out.status);
            out.face = hit.face;
            out.uv = box_face_uv(m_size, hit.face, hit.q);
            break;
    }
    return out;
}

MapResult TwoPartMapping::map_on_face(const glm::dvec3& p_world, const glm::dvec3& n_world,
                                      int face) const {
    MapResult out;
    out.face = face;
    const glm::dvec3 p = m_frame.to_local(p_world);
    const glm::dvec3 n = m_frame.dir_to_local(n_world);
    const int i = face / 2;
    const double plane = face % 2 ? -m_size[i] : m_size[i];
    glm::dvec3 q = p;
    switch (m_method) {
        case ProjectionMethod::IntermediateNormal:
            break;
        case ProjectionMethod::Centroid:
            if (p[i] * plane > kTiny) {
                q = p * (plane / p[i]);
            } else {
                out.status = MapStatus::FallbackMethod;  // P not on the face's side of the centre
            }
            break;
        case ProjectionMethod::ObjectNormal:
            if (auto dir = unit(n); dir && std::fabs((*dir)[i]) > 1e-6) {
                q = p + ((plane - p[i]) / (*dir)[i]) * *dir;
            } else {
                out.status = MapStatus::FallbackMethod;  // N parallel to the face
            }
            break;
    }
    q[i] = plane;
    if (!finite(q)) {
        q = glm::dvec3(0.0);
        q[i] = plane;
        out.status = MapStatus::FallbackMethod;
    }
    out.uv = box_face_uv(m_size, face, q);
    return out;
}

}  // namespace texel::math
