#pragma once
// Two-part texture mapping (the lecture notes' "S-mapping then O-mapping"): the texture is
// first put on an intermediate surface that has a simple parameterisation (cylinder,
// sphere or box), then each object point is matched to a point of that surface in one of
// three ways. All in double precision; plain math, no GPU.
//
// Intermediate surfaces, in their local frame:
//  - cylinder of radius r and height h around +z, z in [0, h]:
//        x = r cos(2 pi s), y = r sin(2 pi s), z = t h
//    The notes write z = t / h; that maps t in [0, 1] onto [0, 1/h] instead of the
//    cylinder's height. z = t h (inverse t = z / h) is the one that covers [0, h].
//  - sphere of radius r about the origin, pole axis x:
//        x = r cos(pi s), y = r sin(pi s) cos(2 pi t), z = r sin(pi s) sin(2 pi t)
//        s = acos(x / r) / pi,  t = atan2(z, y) / (2 pi) wrapped into [0, 1)
//    The notes' forward map uses cos(2 pi s) / sin(2 pi s), which covers the sphere twice
//    and disagrees with their own inverse s = acos(x/r)/pi; pi s is consistent with it.
//    Their t = (atan(z/y)/pi + 1)/2 only reaches [1/4, 3/4], gives the same t to the
//    azimuths phi and phi + pi, and divides by zero at y = 0; atan2 is quadrant-correct
//    and defined everywhere but the poles.
//  - box with half extents H about the origin: six faces, a point belongs to the face of
//    its dominant axis |p_i| / H_i; each face maps to the whole [0, 1]^2, s to the right and
//    t downwards seen from outside (the same layout as scene::make_cube).
//
// Methods that pick the intermediate point Q for an object point P with normal N:
//  - IntermediateNormal: Q is the surface point whose normal line passes through P
//    (sphere: radial; cylinder: perpendicular to the axis; box: orthographic onto the
//    dominant face). For the sphere this coincides with Centroid.
//  - ObjectNormal: Q = P + d N for the ray along the object normal, solved with the stable
//    quadratic (sphere, cylinder) or slabs (box).
//  - Centroid: Q is where the ray from the intermediate's centre through P meets it.
// The cylinder is finite: a ray (ObjectNormal or Centroid) that would meet its side beyond
// [0, h] leaves through a cap first and takes the rim point there, so t stays in [0, 1];
// regions that see only a cap collapse onto the rim (the distortion report counts them).
//
// Degenerate cases all give finite results, and say which rule was applied (MapStatus):
// N of zero length, P at the centre or on the axis, P outside the intermediate, N pointing
// away from it, a line that misses it. See map() for the exact rules.

#include <cstdint>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "core/result.hpp"

namespace texel::math {

enum class Intermediate : std::uint8_t { Cylinder, Sphere, Box };
enum class ProjectionMethod : std::uint8_t { IntermediateNormal, ObjectNormal, Centroid };

// A box face's directions in the box's frame: s grows along `right`, t along `down`, seen
// from outside (scene::make_cube's layout); faces +X, -X, +Y, -Y, +Z, -Z are 0..5.
struct BoxFace {
    glm::dvec3 right, down;
};
BoxFace box_face_axes(int face);

const char* intermediate_name(Intermediate i);  // "cylinder", "sphere", "box"
const char* projection_method_name(
    ProjectionMethod m);  // "intermediate-normal", "object-normal", "centroid"
Result<Intermediate> parse_intermediate(const std::string& name);
Result<ProjectionMethod> parse_projection_method(const std::string& name);

enum class MapStatus : std::uint8_t {
    Ok,
    Behind,  // ObjectNormal: no intersection ahead along +N; the nearest one behind P was used
    Missed,  // ObjectNormal: the line misses the surface; the point of the line closest to it
             // was projected onto it (continuous with the tangent case)
    FallbackMethod,  // the method's direction was undefined (zero N, P at the centre): another
                     // method's point was used (ObjectNormal -> Centroid -> IntermediateNormal)
};
const char* map_status_name(MapStatus s);

struct MapResult {
    glm::dvec2 uv{0.0};
    int face = -1;  // box: 0..5 = +x, -x, +y, -y, +z, -z; -1 otherwise
    MapStatus status = MapStatus::Ok;
    bool periodic_undefined = false;  // at a pole or on the axis: the periodic coordinate is
                                      // meaningless there and was set to 0
};

// Orthonormal frame: local = transpose(axes) * (world - origin).
struct Frame {
    glm::dvec3 origin{0.0};
    glm::dmat3 axes{1.0};  // columns: local x, y, z in world coordinates
    glm::dvec3 to_local(const glm::dvec3& p) const { return glm::transpose(axes) * (p - origin); }
    glm::dvec3 dir_to_local(const glm::dvec3& v) const { return glm::transpose(axes) * v; }
};

// Forward parameterisations (local frame) and their inverses.
glm::dvec3 cylinder_point(double radius, double height, glm::dvec2 st);
glm::dvec2 cylinder_uv(double height, const glm::dvec3& q, bool* on_axis = nullptr);
glm::dvec3 sphere_point(double radius, glm::dvec2 st);
glm::dvec2 sphere_uv(double radius, const glm::dvec3& q, bool* at_pole = nullptr);
// The notes' t formula, (atan(z/y)/pi + 1)/2, for comparison only (infinite argument at y = 0
// is evaluated by atan as +-pi/2).
double notes_sphere_t(double y, double z);
int box_face(const glm::dvec3& half, const glm::dvec3& p);  // dominant axis face
glm::dvec2 box_face_uv(const glm::dvec3& half, int face, const glm::dvec3& q);

class TwoPartMapping {
public:
    // `size`: cylinder (radius, height, -), sphere (radius, -, -), box (half extents).
    TwoPartMapping(Intermediate intermediate, ProjectionMethod method, const Frame& frame,
                   const glm::dvec3& size);

    // An intermediate fitted around an axis-aligned box [lo, hi] with y up: sphere about
    // the centre enclosing `max_radius` (the largest vertex distance from the centre), a
    // cylinder along +y from lo.y to hi.y enclosing `max_axis_distance`, or the box itself.
    // The periodic seam faces -z.
    static TwoPartMapping fitted(Intermediate intermediate, ProjectionMethod method,
                                 const glm::dvec3& lo, const glm::dvec3& hi, double max_radius,
                                 double max_axis_distance);

    // World-space point and normal (the normal need not be unit length).
    MapResult map(const glm::dvec3& p, const glm::dvec3& n) const;
    // Box only: the point on the plane of `face` (extended beyond the face if need be), so
    // a triangle can be kept on one face.
    MapResult map_on_face(const glm::dvec3& p, const glm::dvec3& n, int face) const;

    Intermediate intermediate() const { return m_intermediate; }
    ProjectionMethod method() const { return m_method; }
    // 0 when s wraps (cylinder), 1 when t wraps (sphere), none for the box.
    std::optional<int> periodic_coordinate() const;

private:
    Intermediate m_intermediate;
    ProjectionMethod m_method;
    Frame m_frame;
    glm::dvec3 m_size;
};

}  // namespace texel::math
