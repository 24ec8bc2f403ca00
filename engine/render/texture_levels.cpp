#include "render/texture_levels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "image/mip.hpp"

namespace texel::render {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

struct ClipVertex {
    glm::vec4 clip;
    glm::vec2 uv;
};

// Why a texture keeps every level, or empty when the bound applies to how it is sampled.
std::string unbounded_reason(const scene::Sampler& s) {
    if (s.mip == scene::MipFilter::None) {
        return "its sampler reads level 0 only";
    }
    if (s.ripmap != scene::RipMap::None || s.shader_filter != scene::ShaderFilter::None) {
        return "filtered in the shader from level 0's size";
    }
    if (s.lod_bias != 0.0f || s.min_lod != 0.0f || s.max_lod < 1000.0f) {
        return "its sampler has a LOD bias or clamp";
    }
    return {};
}

// The polygon left of a triangle by the near plane (Vulkan clip space: z >= 0).
std::vector<ClipVertex> clip_near(const ClipVertex (&tri)[3]) {
    std::vector<ClipVertex> out;
    for (int i = 0; i < 3; ++i) {
        const ClipVertex& a = tri[i];
        const ClipVertex& b = tri[(i + 1) % 3];
        const bool a_in = a.clip.z >= 0.0f;
        const bool b_in = b.clip.z >= 0.0f;
        if (a_in) {
            out.push_back(a);
        }
        if (a_in != b_in) {
            const float t = a.clip.z / (a.clip.z - b.clip.z);
            out.push_back({a.clip + t * (b.clip - a.clip), a.uv + t * (b.uv - a.uv)});
        }
    }
    return out;
}

bool outside_view(const ClipVertex (&tri)[3]) {
    for (int axis = 0; axis < 2; ++axis) {
        bool all_low = true, all_high = true;
        for (const ClipVertex& v : tri) {
            all_low = all_low && v.clip[axis] < -v.clip.w;
            all_high = all_high && v.clip[axis] > v.clip.w;
        }
        if (all_low || all_high) {
            return true;
        }
    }
    bool all_near = true, all_far = true;
    for (const ClipVertex& v : tri) {
        all_near = all_near && v.clip.z < 0.0f;
        all_far = all_far && v.clip.z > v.clip.w;
    }
    return all_near || all_far;
}

// Whether the rasterizer culls the triangle as a back face (Vulkan: the signed area in
// framebuffer coordinates, y down, decides; counter-clockwise is in front). A triangle
// reaching behind the eye is never culled here.
bool back_facing(const ClipVertex (&tri)[3], bool mirrored) {
    glm::vec2 p[3];
    for (int i = 0; i < 3; ++i) {
        if (!(tri[i].clip.w > 0.0f)) {
            return false;
        }
        p[i] = glm::vec2(tri[i].clip) / tri[i].clip.w;
    }
    const float twice_area =
        (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
    // Vulkan's a = -1/2 sum(x_i y_i+1 - x_i+1 y_i) > 0 is counter-clockwise (front).
    const bool front = mirrored ? twice_area > 0.0f : twice_area < 0.0f;
    return !front && twice_area != 0.0f;
}

// d(uv)/d(pixel) at clip-space point `c` of the plane through `base`, or nullopt where the
// plane is seen edge-on there (it covers no pixels) or behind the eye.
std::optional<glm::mat2> uv_jacobian(const ClipVertex (&base)[3], const glm::vec4& c,
                                     glm::vec2 viewport) {
    if (!(c.w > 0.0f)) {
        return std::nullopt;
    }
    glm::mat2 screen;  // d(pixel)/d(barycentric) for the two edges from base[0]
    glm::mat2 uv;
    for (int k = 0; k < 2; ++k) {
        const glm::vec4 e = base[k + 1].clip - base[0].clip;
        const glm::vec2 d_ndc = (glm::vec2(e) * c.w - glm::vec2(c) * e.w) / (c.w * c.w);
        screen[k] = 0.5f * viewport * d_ndc;
        uv[k] = base[k + 1].uv - base[0].uv;
    }
    const float det = glm::determinant(screen);
    if (!(std::fabs(det) > 1e-20f) || !std::isfinite(det)) {
        return std::nullopt;
    }
    const glm::mat2 j = uv * glm::inverse(screen);
    if (!std::isfinite(j[0][0] + j[0][1] + j[1][0] + j[1][1])) {
        return std::nullopt;
    }
    return j;
}

// log2 of the footprint the sampler takes its level from: the longer axis (the larger of
// the two derivative lengths, in texels), or with anisotropy the smallest singular value.
float footprint_lod(const glm::mat2& uv_per_pixel, glm::vec2 texels, bool minor_axis) {
    glm::mat2 j = uv_per_pixel;
    j[0] *= texels;
    j[1] *= texels;
    float rho = std::max(glm::length(j[0]), glm::length(j[1]));
    if (minor_axis) {
        const float a = glm::dot(j[0], j[0]) + glm::dot(j[1], j[1]);
        const float d = std::fabs(glm::determinant(j));
        const float disc = std::sqrt(std::max(a * a - 4.0f * d * d, 0.0f));
        rho = std::sqrt(std::max(0.5f * (a - disc), 0.0f));
    }
    return rho > 0.0f ? std::log2(rho) : -kInf;
}

// The footprints of a visible triangle: the part in front of the near plane, at its
// corners, edge midpoints and centre.
void sample_triangle(const ClipVertex (&tri)[3], glm::vec2 viewport,
                     std::vector<glm::mat2>& samples) {
    const std::vector<ClipVertex> poly = clip_near(tri);
    if (poly.size() < 3) {
        return;
    }
    const ClipVertex base[3] = {poly[0], poly[1], poly[2]};
    auto add = [&](const glm::vec4& c) {
        if (auto j = uv_jacobian(base, c, viewport)) {
            samples.push_back(*j);
        }
    };
    glm::vec4 centre(0.0f);
    for (std::size_t p = 0; p < poly.size(); ++p) {
        const glm::vec4& a = poly[p].clip;
        const glm::vec4& b = poly[(p + 1) % poly.size()].clip;
        centre += a;
        add(a);
        add(0.5f * (a + b));
    }
    add(centre / static_cast<float>(poly.size()));
}

}  // namespace

SampledFootprints SampledFootprints::measure(const scene::Scene& scene, const scene::Camera& camera,
                                             std::uint32_t width, std::uint32_t height,
                                             float default_anisotropy) {
    const std::size_t n = scene.textures.size();
    SampledFootprints out;
    out.m_textures.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const scene::Texture& t = scene.textures[i];
        out.m_textures[i].reason = unbounded_reason(t.sampler);
        const float aniso =
            t.sampler.default_filter ? default_anisotropy : t.sampler.max_anisotropy;
        out.m_textures[i].anisotropic = aniso > 1.0f;
    }
    for (const scene::Material& m : scene.materials) {
        if (m.height_texture >= 0 && static_cast<std::size_t>(m.height_texture) < n) {
            out.m_textures[m.height_texture].reason =
                "a height map (stepped through with its own derivatives)";
        }
    }
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    const glm::mat4 view_proj = camera.view_projection(aspect);
    const glm::vec2 viewport(static_cast<float>(width), static_cast<float>(height));
    for (const scene::Instance& inst : scene.instances) {
        if (inst.mesh < 0 || static_cast<std::size_t>(inst.mesh) >= scene.meshes.size() ||
            inst.material < 0 ||
            static_cast<std::size_t>(inst.material) >= scene.materials.size()) {
            continue;
        }
        const scene::Mesh& mesh = scene.meshes[inst.mesh];
        const scene::Material& m = scene.materials[inst.material];
        const glm::mat4 mvp = view_proj * inst.transform;
        std::vector<glm::vec4> clip(mesh.vertices.size());
        for (std::size_t v = 0; v < clip.size(); ++v) {
            clip[v] = mvp * glm::vec4(mesh.vertices[v].position, 1.0f);
        }
        for (int slot = 0; slot < scene::kSlotCount; ++slot) {
            const int t = m.texture(static_cast<scene::TextureSlot>(slot));
            if (t < 0 || static_cast<std::size_t>(t) >= n || !out.m_textures[t].reason.empty()) {
                continue;
            }
            PerTexture& per = out.m_textures[t];
            if (m.surface != scene::Surface::Flat) {
                per.reason = std::string("its material has ") + scene::surface_name(m.surface) +
                             " surface detail";
                continue;
            }
            // Culled triangles make no pixels (the renderer culls back faces of single-sided
            // materials, counter-clockwise in front, reversed by a mirroring transform).
            const bool cull_back = !m.double_sided;
            const bool mirrored = glm::determinant(glm::mat3(inst.transform)) < 0.0f;
            const scene::TexCoordMap& map = m.texcoords[slot];
            const bool second = map.set == 1 && mesh.uv1.size() == mesh.vertices.size();
            const auto rows = map.rows();
            const glm::mat2 transform(rows[0].x, rows[1].x, rows[0].y, rows[1].y);
            for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
                ClipVertex tri[3];
                bool valid = true;
                for (int c = 0; c < 3; ++c) {
                    const std::uint32_t v = mesh.indices[k + c];
                    if (v >= clip.size()) {
                        valid = false;
                        break;
                    }
                    tri[c] = {clip[v], transform * (second ? mesh.uv1[v] : mesh.vertices[v].uv)};
                }
                if (valid && !outside_view(tri) && !(cull_back && back_facing(tri, mirrored))) {
                    sample_triangle(tri, viewport, per.samples);
                }
            }
        }
    }
    return out;
}

SampledLevels SampledFootprints::levels(std::size_t index, std::uint32_t width,
                                        std::uint32_t height) const {
    SampledLevels s;
    if (index >= m_textures.size() || width == 0 || height == 0) {
        s.note = "all levels: not measured";
        return s;
    }
    const PerTexture& per = m_textures[index];
    if (!per.reason.empty()) {
        s.note = "all levels: " + per.reason;
        return s;
    }
    const glm::vec2 texels(static_cast<float>(width), static_cast<float>(height));
    float finest = kInf;
    for (const glm::mat2& j : per.samples) {
        finest = std::min(finest, footprint_lod(j, texels, per.anisotropic));
    }
    s.finest_lod = finest;
    const std::uint32_t levels = image::mip_level_count(width, height);
    if (finest == kInf) {
        s.first_level = levels - 1;
        s.note = "no triangle in view samples it";
        return s;
    }
    const float margin = kSampledLevelMargin + (per.anisotropic ? 1.0f : 0.0f);
    const float bound = std::floor(finest - margin);
    s.first_level = bound > 0.0f ? std::min(static_cast<std::uint32_t>(bound), levels - 1) : 0;
    // A base that is not the full size halved exactly (211 -> 105) would shift the sampler's
    // level of detail by log2(105 / 105.5) and move some pixels by a code or two: only
    // exact halvings are left out.
    const std::uint32_t wanted = s.first_level;
    while (s.first_level > 0 &&
           (width % (1u << s.first_level) != 0 || height % (1u << s.first_level) != 0)) {
        --s.first_level;
    }
    char buf[200];
    std::snprintf(buf, sizeof buf, "finest level of detail in view %.2f, margin %g%s%s",
                  static_cast<double>(finest), static_cast<double>(margin),
                  per.anisotropic ? " (anisotropic: the minor axis)" : "",
                  s.first_level < wanted ? "; only exact halvings of its size left out" : "");
    s.note = buf;
    return s;
}

std::vector<SampledLevels> SampledFootprints::levels(const scene::Scene& scene) const {
    std::vector<SampledLevels> out;
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        const scene::Texture& t = scene.textures[i];
        const std::uint32_t w = t.full_width ? t.full_width : t.pixels.width();
        const std::uint32_t h = t.full_height ? t.full_height : t.pixels.height();
        out.push_back(levels(i, w, h));
    }
    return out;
}

std::vector<SampledLevels> sampled_levels(const scene::Scene& scene, const scene::Camera& camera,
                                          std::uint32_t width, std::uint32_t height,
                                          float default_anisotropy) {
    return SampledFootprints::measure(scene, camera, width, height, default_anisotropy)
        .levels(scene);
}

}  // namespace texel::render
