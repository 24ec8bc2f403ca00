#include "scene/normal_bake.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "scene/bvh.hpp"
#include "scene/tangents.hpp"

namespace texel::scene {
namespace {

using glm::dvec2;
using glm::dvec3;

constexpr std::int32_t kEmpty = -1;

glm::vec2 texcoord(const Mesh& mesh, std::uint32_t vertex, int uv_set) {
    return uv_set == 1 ? mesh.uv1[vertex] : mesh.vertices[vertex].uv;
}

double cross2(const dvec2& a, const dvec2& b) {
    return a.x * b.y - a.y * b.x;
}

// Barycentric weights of q in the texture-space triangle `uv` (w0, w1, w2).
dvec3 weights(const dvec2 uv[3], const dvec2& q) {
    const double area = cross2(uv[1] - uv[0], uv[2] - uv[0]);
    const double w1 = cross2(q - uv[0], uv[2] - uv[0]) / area;
    const double w2 = cross2(uv[1] - uv[0], q - uv[0]) / area;
    return {1.0 - w1 - w2, w1, w2};
}

// Which of LOW's triangles covers each texel centre (the first in index order), kEmpty
// where none does.
std::vector<std::int32_t> cover(const Mesh& low, int uv_set, std::uint32_t size) {
    std::vector<std::int32_t> owner(static_cast<std::size_t>(size) * size, kEmpty);
    const double n = size;
    for (std::size_t t = 0; t + 2 < low.indices.size(); t += 3) {
        dvec2 uv[3];
        for (int k = 0; k < 3; ++k) {
            uv[k] = dvec2(texcoord(low, low.indices[t + k], uv_set));
        }
        const double area = cross2(uv[1] - uv[0], uv[2] - uv[0]);
        if (!(std::fabs(area) > 1e-14)) {
            continue;  // no texture-space area (or NaN coordinates): no texel is inside
        }
        const dvec2 lo = glm::min(uv[0], glm::min(uv[1], uv[2])) * n - 0.5;
        const dvec2 hi = glm::max(uv[0], glm::max(uv[1], uv[2])) * n - 0.5;
        const auto x0 = static_cast<std::int64_t>(std::max(0.0, std::ceil(lo.x)));
        const auto y0 = static_cast<std::int64_t>(std::max(0.0, std::ceil(lo.y)));
        const auto x1 = static_cast<std::int64_t>(std::min(n - 1.0, std::floor(hi.x)));
        const auto y1 = static_cast<std::int64_t>(std::min(n - 1.0, std::floor(hi.y)));
        for (std::int64_t y = y0; y <= y1; ++y) {
            for (std::int64_t x = x0; x <= x1; ++x) {
                const dvec3 w = weights(uv, dvec2((x + 0.5) / n, (y + 0.5) / n));
                std::int32_t& slot = owner[static_cast<std::size_t>(y) * size + x];
                if (slot == kEmpty && w.x >= -1e-9 && w.y >= -1e-9 && w.z >= -1e-9) {
                    slot = static_cast<std::int32_t>(t / 3);
                }
            }
        }
    }
    return owner;
}

// HIGH as the hierarchy and, per triangle, its corners' normals.
struct HighSurface {
    TriangleBvh bvh;
    std::vector<std::array<dvec3, 3>> normals;

    // HIGH's unit normal at a hit: the interpolated one, or the face's where that vanishes.
    dvec3 normal(const RayHit& hit) const {
        const auto& n = normals[hit.triangle];
        const dvec3 v = (1.0 - hit.b1 - hit.b2) * n[0] + hit.b1 * n[1] + hit.b2 * n[2];
        const double len = glm::length(v);
        if (len > 1e-12) {
            return v / len;
        }
        const auto& p = bvh.corners(hit.triangle);
        const dvec3 face = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double area = glm::length(face);
        return area > 0.0 ? face / area : dvec3(0.0, 0.0, 1.0);
    }

    // The nearer hit along +d and -d within `reach` (outwards on a tie).
    bool nearest(const dvec3& o, const dvec3& d, double reach, RayHit& hit) const {
        RayHit out, in;
        out.t = in.t = reach;
        const bool ahead = bvh.intersect(o, d, out);
        const bool behind = bvh.intersect(o, -d, in);
        if (!ahead && !behind) {
            return false;
        }
        hit = ahead && (!behind || out.t <= in.t) ? out : in;
        return true;
    }
};

HighSurface high_surface(const Mesh& high) {
    std::vector<TriangleBvh::Corners> corners;
    std::vector<std::array<dvec3, 3>> normals;
    corners.reserve(high.indices.size() / 3);
    normals.reserve(high.indices.size() / 3);
    for (std::size_t t = 0; t + 2 < high.indices.size(); t += 3) {
        TriangleBvh::Corners p;
        std::array<dvec3, 3> n;
        for (int k = 0; k < 3; ++k) {
            const Vertex& v = high.vertices[high.indices[t + k]];
            p[k] = dvec3(v.position);
            n[k] = dvec3(v.normal);
        }
        corners.push_back(p);
        normals.push_back(n);
    }
    return {TriangleBvh(std::move(corners)), std::move(normals)};
}

// What one texel of LOW sees: its point, normal and tangent frame.
struct LowPoint {
    dvec3 p, n, t, b;
    bool framed = false;  // a tangent frame exists (else the texel stays flat)
};

LowPoint low_point(const Mesh& low, std::size_t tri, const dvec3& w) {
    LowPoint lp;
    dvec3 n(0.0), t(0.0);
    double handedness = 0.0;
    lp.p = dvec3(0.0);
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = low.indices[tri * 3 + k];
        lp.p += w[k] * dvec3(low.vertices[v].position);
        n += w[k] * dvec3(low.vertices[v].normal);
        t += w[k] * dvec3(glm::vec3(low.tangents[v]));
        handedness += w[k] * static_cast<double>(low.tangents[v].w);
    }
    const double len = glm::length(n);
    lp.n = len > 0.0 ? n / len : dvec3(0.0, 0.0, 1.0);
    const dvec3 t_raw = t - lp.n * glm::dot(lp.n, t);
    if (glm::dot(t_raw, t_raw) > 1e-12) {
        lp.t = glm::normalize(t_raw);
        lp.b = glm::cross(lp.n, lp.t) * (handedness < 0.0 ? -1.0 : 1.0);
        lp.framed = true;
    }
    return lp;
}

void store(image::Image& map, std::uint32_t x, std::uint32_t y, const dvec3& v) {
    for (std::uint32_t c = 0; c < 3; ++c) {
        map.set(x, y, c, static_cast<float>(v[c] * 0.5 + 0.5));
    }
}

dvec3 load(const image::Image& map, std::uint32_t x, std::uint32_t y) {
    return dvec3(map.get(x, y, 0), map.get(x, y, 1), map.get(x, y, 2)) * 2.0 - 1.0;
}

// `padding` rounds of dilation, then flat texels where nothing reached.
std::uint64_t pad(image::Image& map, std::vector<std::uint8_t>& filled, std::uint32_t padding,
                  std::uint32_t threads) {
    const std::uint32_t size = map.width();
    std::uint64_t padded = 0;
    for (std::uint32_t round = 0; round < padding; ++round) {
        std::vector<std::uint8_t> next = filled;
        parallel_for(
            size,
            [&](std::size_t row) {
                const auto y = static_cast<std::uint32_t>(row);
                for (std::uint32_t x = 0; x < size; ++x) {
                    if (filled[static_cast<std::size_t>(y) * size + x]) {
                        continue;
                    }
                    dvec3 sum(0.0);
                    for (std::uint32_t ny = y ? y - 1 : 0; ny <= std::min(y + 1, size - 1); ++ny) {
                        for (std::uint32_t nx = x ? x - 1 : 0; nx <= std::min(x + 1, size - 1);
                             ++nx) {
                            if (filled[static_cast<std::size_t>(ny) * size + nx]) {
                                sum += load(map, nx, ny);
                            }
                        }
                    }
                    const double len = glm::length(sum);
                    if (len > 0.0) {
                        store(map, x, y, sum / len);
                        next[static_cast<std::size_t>(y) * size + x] = 1;
                    }
                }
            },
            threads);
        for (std::size_t i = 0; i < next.size(); ++i) {
            padded += next[i] != filled[i];
        }
        filled = std::move(next);
    }
    for (std::uint32_t y = 0; y < size; ++y) {
        for (std::uint32_t x = 0; x < size; ++x) {
            if (!filled[static_cast<std::size_t>(y) * size + x]) {
                store(map, x, y, dvec3(0.0, 0.0, 1.0));
            }
        }
    }
    return padded;
}

Status check_inputs(const Mesh& high, const Mesh& low, const BakeOptions& o) {
    auto fail = [](const std::string& what) {
        return make_error(ErrorCode::InvalidArgument, "bake-normals: " + what);
    };
    if (o.size < 16 || o.size > 8192) {
        return fail("size " + std::to_string(o.size) + " is outside 16..8192");
    }
    if (high.indices.size() < 3) {
        return fail(o.high_name + " has no triangles");
    }
    if (low.indices.size() < 3) {
        return fail(o.low_name + " has no triangles");
    }
    if (o.uv_set != 0 && o.uv_set != 1) {
        return fail("--uv-set " + std::to_string(o.uv_set) + ": texel reads TEXCOORD_0 and _1");
    }
    if (o.uv_set == 1 && low.uv1.size() != low.vertices.size()) {
        return fail(o.low_name + " has no TEXCOORD_1 (on every primitive) to bake into");
    }
    if (!std::isfinite(o.cage) || o.cage < 0.0) {
        return fail("the cage distance must be a finite distance >= 0");
    }
    return ok_status();
}

double default_cage(const Mesh& low) {
    dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const Vertex& v : low.vertices) {
        lo = glm::min(lo, dvec3(v.position));
        hi = glm::max(hi, dvec3(v.position));
    }
    return 0.05 * glm::length(hi - lo);
}

std::string figure(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

}  // namespace

namespace {

// The texels of LOW's islands, each from its ray: the map, which texels it filled, and the
// misses with how far the farthest of them found HIGH after all (0: never).
struct RayPass {
    image::Image map;
    std::vector<std::uint8_t> filled;
    std::uint64_t covered = 0, missed = 0;
    double farthest = 0.0;
};

RayPass cast_rays(const Mesh& low, const HighSurface& surface,
                  const std::vector<std::int32_t>& owner, const BakeOptions& o, double cage) {
    const std::uint32_t size = o.size;
    RayPass pass{image::Image(size, size, 3, image::PixelType::F32),
                 std::vector<std::uint8_t>(owner.size(), 0)};
    std::vector<std::uint64_t> missed(size, 0);
    std::vector<double> needed(size, 0.0);  // per row
    parallel_for(
        size,
        [&](std::size_t row) {
            const auto y = static_cast<std::uint32_t>(row);
            for (std::uint32_t x = 0; x < size; ++x) {
                const std::int32_t tri = owner[row * size + x];
                if (tri == kEmpty) {
                    continue;
                }
                pass.filled[row * size + x] = 1;
                dvec2 uv[3];
                for (int k = 0; k < 3; ++k) {
                    uv[k] = dvec2(texcoord(low, low.indices[tri * 3 + k], o.uv_set));
                }
                const dvec3 w = weights(uv, dvec2((x + 0.5) / size, (y + 0.5) / size));
                const LowPoint lp = low_point(low, static_cast<std::size_t>(tri), w);
                RayHit hit;
                if (!surface.nearest(lp.p, lp.n, cage, hit)) {
                    ++missed[row];
                    RayHit far;
                    if (surface.nearest(lp.p, lp.n, std::numeric_limits<double>::infinity(), far)) {
                        needed[row] = std::max(needed[row], far.t);
                    }
                    store(pass.map, x, y, dvec3(0.0, 0.0, 1.0));
                    continue;
                }
                const dvec3 h = surface.normal(hit);
                store(pass.map, x, y,
                      lp.framed ? dvec3(glm::dot(h, lp.t), glm::dot(h, lp.b), glm::dot(h, lp.n))
                                : dvec3(0.0, 0.0, 1.0));
            }
        },
        o.threads);
    for (std::uint8_t f : pass.filled) {
        pass.covered += f;
    }
    for (std::size_t row = 0; row < size; ++row) {
        pass.missed += missed[row];
        pass.farthest = std::max(pass.farthest, needed[row]);
    }
    return pass;
}

Status check_coverage(const RayPass& pass, const BakeOptions& o, double cage) {
    if (pass.covered == 0) {
        return make_error(ErrorCode::InvalidArgument,
                          "bake-normals: no triangle of " + o.low_name + " covers a texel of the " +
                              std::to_string(o.size) + "x" + std::to_string(o.size) +
                              " map: its TEXCOORD_" + std::to_string(o.uv_set) +
                              " layout is missing, outside 0..1 or of zero area");
    }
    if (static_cast<double>(pass.missed) > kMaxMissedFraction * static_cast<double>(pass.covered)) {
        return make_error(
            ErrorCode::InvalidArgument,
            "bake-normals: " + std::to_string(pass.missed) + " of " + std::to_string(pass.covered) +
                " texels of " + o.low_name + " find no surface of " + o.high_name +
                " within the cage distance " + figure(cage) +
                " along their normal, either way (at most 1 % may)" +
                (pass.farthest > 0.0 ? "; the farthest is " + figure(pass.farthest) +
                                           " away: a --cage above that reaches it"
                                     : "; " + o.high_name + " is not along their normals at all"));
    }
    return ok_status();
}

}  // namespace

Result<image::Image> bake_normals(const Mesh& high, const Mesh& low_mesh, const BakeOptions& o,
                                  BakeStats* stats) {
    TEXEL_TRY(check_inputs(high, low_mesh, o));
    const Mesh low = low_mesh.tangents.size() == low_mesh.vertices.size()
                         ? low_mesh
                         : generate_tangents(low_mesh, nullptr, o.uv_set);
    const double cage = o.cage > 0.0 ? o.cage : default_cage(low);
    Timer build_timer;
    const HighSurface surface = high_surface(high);
    const double build_ms = build_timer.elapsed_ms();
    Timer rays_timer;
    RayPass pass = cast_rays(low, surface, cover(low, o.uv_set, o.size), o, cage);
    const double rays_ms = rays_timer.elapsed_ms();
    TEXEL_TRY(check_coverage(pass, o, cage));
    Timer pad_timer;
    const std::uint64_t padded = pad(pass.map, pass.filled, o.padding, o.threads);
    if (stats) {
        *stats = {surface.bvh.size(),
                  low.indices.size() / 3,
                  pass.covered,
                  pass.missed,
                  padded,
                  cage,
                  build_ms,
                  rays_ms,
                  pad_timer.elapsed_ms()};
    }
    return std::move(pass.map);
}

Mesh world_mesh(const Scene& scene) {
    Mesh out;
    out.name = scene.name;
    bool uv1 = !scene.instances.empty(), tangents = uv1;
    for (const Instance& inst : scene.instances) {
        uv1 = uv1 && scene.meshes[inst.mesh].uv1.size() == scene.meshes[inst.mesh].vertices.size();
        tangents = tangents && scene.meshes[inst.mesh].tangents.size() ==
                                   scene.meshes[inst.mesh].vertices.size();
    }
    for (const Instance& inst : scene.instances) {
        const Mesh& mesh = scene.meshes[inst.mesh];
        const glm::mat3 linear(inst.transform);
        const glm::mat3 normal = glm::transpose(glm::inverse(linear));
        const float mirror = glm::determinant(linear) < 0.0f ? -1.0f : 1.0f;
        const auto base = static_cast<std::uint32_t>(out.vertices.size());
        for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
            Vertex v = mesh.vertices[i];
            v.position = glm::vec3(inst.transform * glm::vec4(v.position, 1.0f));
            const glm::vec3 n = normal * v.normal;
            v.normal = glm::length(n) > 0.0f ? glm::normalize(n) : v.normal;
            out.vertices.push_back(v);
            if (uv1) {
                out.uv1.push_back(mesh.uv1[i]);
            }
            if (tangents) {
                const glm::vec4 t = mesh.tangents[i];
                out.tangents.emplace_back(linear * glm::vec3(t), t.w * mirror);
            }
        }
        for (std::uint32_t index : mesh.indices) {
            out.indices.push_back(base + index);
        }
    }
    return out;
}

}  // namespace texel::scene
