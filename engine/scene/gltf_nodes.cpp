// The glTF node hierarchy, KHR_lights_punctual lights and cameras.
#include "scene/gltf_loader_internal.hpp"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/log.hpp"
#include "math/camera.hpp"

namespace texel::scene::gltf {

namespace {

glm::mat4 local_matrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        glm::mat4 m;
        for (int i = 0; i < 16; ++i) {
            glm::value_ptr(m)[i] = static_cast<float>(n.matrix[i]);  // column-major, as glm
        }
        return m;
    }
    glm::mat4 m(1.0f);
    if (n.translation.size() == 3) {
        m = glm::translate(m, glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
    }
    if (n.rotation.size() == 4) {
        // glTF stores (x, y, z, w); glm's constructor takes (w, x, y, z).
        const glm::quat q(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                          static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2]));
        m = m * glm::mat4_cast(glm::normalize(q));
    }
    if (n.scale.size() == 3) {
        m = glm::scale(m, glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
    }
    return m;
}

}  // namespace

Status Loader::node(int index, const glm::mat4& parent, int depth) {
    const std::string name = "nodes[" + std::to_string(index) + "]";
    if (index < 0 || index >= static_cast<int>(m_model.nodes.size())) {
        return error(name, "does not exist");
    }
    if (depth > 256) {
        // Cycles and shared children were refused before (gltf_validate.cpp); this bounds
        // the recursion.
        return error(name, "the node hierarchy is deeper than 256 levels; texel reads at most 256");
    }
    const tinygltf::Node& n = m_model.nodes[index];
    const glm::mat4 world = parent * local_matrix(n);
    for (int c = 0; c < 16; ++c) {
        if (!std::isfinite(glm::value_ptr(world)[c])) {
            return error(name, "its transform is not finite");
        }
    }
    if (n.mesh >= 0) {
        if (n.mesh >= static_cast<int>(m_model.meshes.size())) {
            return error(name + ".mesh", "mesh " + std::to_string(n.mesh) + " does not exist");
        }
        auto ids = mesh(n.mesh);
        TEXEL_TRY(ids);
        for (int id : *ids) {
            m_scene.instances.push_back({id, m_scene_mesh_material.at(id), world});
        }
    }
    if (n.camera >= 0) {
        TEXEL_TRY(camera(n.camera, world, name + ".camera"));
    }
    if (auto it = n.extensions.find("KHR_lights_punctual"); it != n.extensions.end()) {
        const std::string where = name + ".extensions.KHR_lights_punctual.light";
        if (!it->second.Get("light").IsNumber()) {
            return error(where, "missing or not a number");
        }
        TEXEL_TRY(
            light(static_cast<int>(it->second.Get("light").GetNumberAsDouble()), world, where));
    }
    for (int child : n.children) {
        TEXEL_TRY(node(child, world, depth + 1));
    }
    return ok_status();
}

namespace {

// A node's frame: position, the -z axis (where cameras look and lights shine) and +y.
struct NodeFrame {
    glm::vec3 position;
    glm::vec3 forward;
    glm::vec3 up;
};

bool node_frame(const glm::mat4& world, NodeFrame* f) {
    f->position = glm::vec3(world[3]);
    const glm::vec3 fwd = -glm::vec3(world[2]);
    const glm::vec3 up = glm::vec3(world[1]);
    if (!(glm::length(fwd) > 1e-12f) || !(glm::length(up) > 1e-12f)) {
        return false;  // a zero scale leaves no direction
    }
    f->forward = glm::normalize(fwd);
    f->up = glm::normalize(up);
    return true;
}

}  // namespace

Status Loader::light(int index, const glm::mat4& world, const std::string& element) {
    if (index < 0 || index >= static_cast<int>(m_model.lights.size())) {
        return error(element, "light " + std::to_string(index) + " does not exist (the file has " +
                                  std::to_string(m_model.lights.size()) + ")");
    }
    const tinygltf::Light& gl = m_model.lights[index];
    const std::string name = "extensions.KHR_lights_punctual.lights[" + std::to_string(index) + "]";
    Light l;
    if (gl.type == "directional") {
        l.type = LightType::Directional;
    } else if (gl.type == "point") {
        l.type = LightType::Point;
    } else if (gl.type == "spot") {
        l.type = LightType::Spot;
        l.inner_cone = static_cast<float>(gl.spot.innerConeAngle);
        l.outer_cone = static_cast<float>(gl.spot.outerConeAngle);
        if (!(l.outer_cone > 0.0f && l.outer_cone <= 1.5707964f) ||
            !(l.inner_cone >= 0.0f && l.inner_cone < l.outer_cone)) {
            return error(name + ".spot", "needs 0 <= innerConeAngle < outerConeAngle <= pi/2");
        }
    } else {
        return error(name + ".type", "\"" + gl.type + "\" is not directional, point or spot");
    }
    if (gl.color.size() == 3) {
        l.color = {gl.color[0], gl.color[1], gl.color[2]};
    }
    l.intensity = static_cast<float>(gl.intensity);
    l.range = static_cast<float>(gl.range);
    for (float v : {l.color.r, l.color.g, l.color.b, l.intensity, l.range}) {
        if (!std::isfinite(v) || v < 0.0f) {
            return error(name, "color, intensity and range must be finite and >= 0");
        }
    }
    NodeFrame f;
    if (!node_frame(world, &f)) {
        return error(element, "the node's transform has no direction (zero scale)");
    }
    l.position = f.position;
    l.direction = -f.forward;  // towards the light
    if (m_file_lights.size() >= kMaxLights) {
        log::warn(m_file + ": " + element + ": more than " + std::to_string(kMaxLights) +
                  " lights; this one is dropped");
        return ok_status();
    }
    m_file_lights.push_back(l);
    return ok_status();
}

Status Loader::camera(int index, const glm::mat4& world, const std::string& element) {
    if (index < 0 || index >= static_cast<int>(m_model.cameras.size())) {
        return error(element, "camera " + std::to_string(index) + " does not exist (the file has " +
                                  std::to_string(m_model.cameras.size()) + ")");
    }
    Camera& c = m_scene.cameras[index];
    if (c.placed) {
        return ok_status();  // the first node that uses a camera places it
    }
    const tinygltf::Camera& gc = m_model.cameras[index];
    const std::string name = "cameras[" + std::to_string(index) + "]";
    c.name = gc.name.empty() ? name : gc.name;
    if (gc.type == "perspective") {
        const auto& p = gc.perspective;
        if (!(p.yfov > 0.0 && p.yfov < 3.14159) || !(p.znear > 0.0) ||
            !(p.zfar == 0.0 || p.zfar > p.znear)) {
            return error(name + ".perspective",
                         "needs 0 < yfov < pi, znear > 0 and zfar > znear (or no zfar)");
        }
        c.projection = Projection::Perspective;
        c.fov_y_deg = static_cast<float>(glm::degrees(p.yfov));
        c.near_plane = static_cast<float>(p.znear);
        c.far_plane = static_cast<float>(p.zfar);  // 0: set from the scene's bounds in run()
    } else if (gc.type == "orthographic") {
        const auto& o = gc.orthographic;
        if (!(o.ymag != 0.0 && std::isfinite(o.ymag)) || !(o.znear >= 0.0) || !(o.zfar > o.znear)) {
            return error(name + ".orthographic", "needs ymag != 0, znear >= 0 and zfar > znear");
        }
        c.projection = Projection::Orthographic;
        c.ortho_ymag = static_cast<float>(std::fabs(o.ymag));
        c.near_plane = static_cast<float>(o.znear);
        c.far_plane = static_cast<float>(o.zfar);
    } else {
        return error(name + ".type", "\"" + gc.type + "\" is not perspective or orthographic");
    }
    NodeFrame f;
    if (!node_frame(world, &f)) {
        return error(element, "the node's transform has no direction (zero scale)");
    }
    c.pose = {f.position, f.position + f.forward, f.up};
    c.placed = true;
    return ok_status();
}

}  // namespace texel::scene::gltf
