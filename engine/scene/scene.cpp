#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace texel::scene {

namespace {

Bounds instance_bounds(const Scene& scene, bool skip_mirrors) {
    glm::vec3 lo(std::numeric_limits<float>::max());
    glm::vec3 hi(-std::numeric_limits<float>::max());
    for (const Instance& inst : scene.instances) {
        if (skip_mirrors && scene.materials[inst.material].chrome > 0.0f) {
            continue;
        }
        for (const Vertex& v : scene.meshes[inst.mesh].vertices) {
            const glm::vec3 p = glm::vec3(inst.transform * glm::vec4(v.position, 1.0f));
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
    }
    if (lo.x > hi.x) {
        return {};
    }
    return {lo, hi};
}

}  // namespace

void replace_texture_image(Texture& t, const std::string& name, image::Image pixels,
                           image::TexelFormat format, std::vector<image::Image> mips) {
    t.name = name;
    t.pixels = std::move(pixels);
    t.format = format;
    t.mips = std::move(mips);
    t.level = 0;
    t.full_width = 0;
    t.full_height = 0;
    t.first_level = 0;
    t.levels_note.clear();
    t.origin = "replaced by " + name;
    t.blocks.clear();
    t.block_format = image::BlockFormat::None;
    t.block_format_name.clear();
    t.transcode_bc7 = false;
    t.bc7_hints.clear();
    t.shared_key.clear();
}

Bounds Scene::bounds() const {
    return instance_bounds(*this, false);
}

Bounds Scene::surroundings_bounds() const {
    for (const Instance& inst : instances) {
        if (materials[inst.material].chrome <= 0.0f) {
            return instance_bounds(*this, true);
        }
    }
    return bounds();
}

glm::vec3 Scene::capture_point() const {
    return capture ? *capture : surroundings_bounds().center();
}

bool Scene::has_reflections() const {
    for (const Instance& inst : instances) {
        if (materials[inst.material].chrome > 0.0f) {
            return true;
        }
    }
    return false;
}

const Projector* Scene::projector(ProjectorKind kind) const {
    for (const Projector& p : projectors) {
        if (p.kind == kind) {
            return &p;
        }
    }
    return nullptr;
}

float Projector::resolved_intensity() const {
    if (intensity > 0.0f) {
        return intensity;
    }
    if (kind == ProjectorKind::Omni) {
        return 1.0f;
    }
    const glm::vec3 d = target - position;
    return std::max(glm::dot(d, d), 1e-8f);
}

Sampler Projector::slide_sampler() const {
    Sampler s;
    s.default_filter = true;  // max_anisotropy alone would stay 1
    s.wrap_s = s.wrap_t = wrap;
    s.border = Border::OpaqueBlack;
    return s;
}

float Projector::aspect() const {
    return image.height() > 0
               ? static_cast<float>(image.width()) / static_cast<float>(image.height())
               : 1.0f;
}

glm::mat4 Projector::view_projection() const {
    math::CameraPose pose;
    pose.eye = position;
    pose.target = target;
    // An up vector off the axis: +Y, or -Z for a projector aimed straight up or down.
    const glm::vec3 f = glm::normalize(target - position);
    pose.up = std::fabs(f.y) > 0.999f ? glm::vec3(0.0f, 0.0f, -1.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    return math::perspective_vk(fov_deg, aspect(), 0.01f, 1000.0f) * math::view_matrix(pose);
}

const char* tess_surface_name(TessSurface s) {
    return name_of(kTessSurfaceNames, s).data();
}

const char* surface_name(Surface s) {
    return name_of(kSurfaceNames, s).data();  // the names are literals: NUL-terminated
}

std::uint32_t Environment::resolved_face_size() const {
    if (face_size > 0) {
        return face_size;
    }
    return image ? std::min(image->natural_face_size(), kMaxDefaultFaceSize) : 0;
}

std::uint32_t ripmap_ratio_limit(RipMap mode) {
    return mode == RipMap::Ratio2 ? 1 : mode == RipMap::Ratio4 ? 2 : 0;
}

int Material::texture(TextureSlot slot) const {
    return slot >= 0 && slot < kSlotCount ? this->*kSlots[slot].texture : -1;
}

glm::mat4 Camera::projection_matrix(float aspect) const {
    return projection == Projection::Orthographic
               ? math::orthographic_vk(ortho_ymag * aspect, ortho_ymag, near_plane, far_plane)
               : math::perspective_vk(fov_y_deg, aspect, near_plane, far_plane);
}

std::array<glm::vec3, 2> TexCoordMap::rows() const {
    // T * R * S with s' = cos * s + sin * t, t' = -sin * s + cos * t. Reading the
    // specification's GLSL mat3 as column-major gives the opposite sign; the markers of
    // its TextureTransformTest model (green = correct, red = rotated the wrong way)
    // agree with this one, and a test renders that model.
    const float c = std::cos(rotation), s = std::sin(rotation);
    return {glm::vec3(c * scale.x, s * scale.y, offset.x),
            glm::vec3(-s * scale.x, c * scale.y, offset.y)};
}

Camera front_orthographic(const Scene& scene) {
    const Bounds b = scene.bounds();
    Camera c;
    c.projection = Projection::Orthographic;
    c.ortho_ymag = 0.52f * std::max(b.max.x - b.min.x, b.max.y - b.min.y);
    c.pose = {b.center() + glm::vec3(0.0f, 0.0f, 2.0f * b.radius() + 1.0f),
              b.center(),
              {0.0f, 1.0f, 0.0f}};
    c.near_plane = 0.5f;
    c.far_plane = 4.0f * b.radius() + 2.0f;
    return c;
}

Camera frame_scene(const Scene& scene, const AutoCamera& spec, float aspect) {
    const Bounds b = scene.bounds();
    // A point-like scene still gets a view: at least the float spacing of its position
    // (so a scene at 1e6 units is not framed tighter than its coordinates resolve), and
    // never 0. A fixed floor (it was 1e-4) framed a 1e-6-unit scene as a speck.
    const float radius = std::max(
        b.radius(), std::max(glm::length(b.center()) * 1e-6f, std::numeric_limits<float>::min()));
    Camera c;
    c.name = "automatic";
    c.fov_y_deg = spec.fov_y_deg;
    const float distance =
        spec.distance_scale * math::framing_distance(radius, spec.fov_y_deg, aspect);
    c.pose = math::orbit(b.center(), spec.azimuth_deg, spec.elevation_deg, distance);
    // Depth range around the sphere: near as far out as the sphere allows (never closer
    // than 1/1000 of the far plane, to keep depth precision), far just behind it.
    c.far_plane = distance + 2.0f * radius;
    c.near_plane = std::max(distance - 1.5f * radius, c.far_plane * 1e-3f);
    return c;
}

}  // namespace texel::scene
