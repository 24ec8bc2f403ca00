#include "scene/builtin_scenes.hpp"

#include "scene/primitives.hpp"
#include "scene/procedural.hpp"

namespace texel::scene {
namespace {

Scene single_object(std::string name, Mesh mesh, Texture texture) {
    Scene s;
    s.name = std::move(name);
    s.meshes.push_back(std::move(mesh));
    s.textures.push_back(std::move(texture));
    Material m;
    m.name = "textured";
    m.base_color_texture = 0;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    return s;
}

Scene sphere_scene() {
    Scene s =
        single_object("sphere", make_uv_sphere(1.0f, 64, 32), {"lat_long", lat_long_texture(512)});
    s.camera.pose = math::orbit(glm::vec3(0.0f), 25.0f, 20.0f, 3.2f);
    return s;
}

Scene plane_scene() {
    Texture tex{"checker",
                checker_texture(256, 256, 8, 8, {0.9f, 0.9f, 0.88f}, {0.1f, 0.1f, 0.12f})};
    Scene s = single_object("plane", make_plane(40.0f, 20.0f), std::move(tex));
    s.materials[0].specular = 0.1f;
    s.camera.pose = {{0.0f, 1.0f, 4.0f}, {0.0f, 0.0f, -6.0f}, {0.0f, 1.0f, 0.0f}};
    s.camera.fov_y_deg = 60.0f;
    s.lights[0].direction = {0.2f, 1.0f, 0.3f};
    return s;
}

Scene cube_scene() {
    Scene s =
        single_object("cube", make_cube(1.2f), {"marked_checker", marked_checker_texture(256, 4)});
    s.camera.pose = math::orbit(glm::vec3(0.0f), 35.0f, 28.0f, 3.4f);
    return s;
}

// Torus and blob: objects whose shapes tell the two-part mapping methods apart.
Scene checker_object(std::string name, Mesh mesh, float distance) {
    Texture tex{"checker",
                checker_texture(256, 256, 8, 8, {0.92f, 0.9f, 0.85f}, {0.15f, 0.3f, 0.5f})};
    Scene s = single_object(std::move(name), std::move(mesh), std::move(tex));
    s.camera.pose = math::orbit(glm::vec3(0.0f), 20.0f, 30.0f, distance);
    return s;
}

}  // namespace

std::vector<std::string> builtin_scene_names() {
    return {"sphere", "plane", "cube", "torus", "blob"};
}

Result<Scene> make_builtin_scene(std::string_view name) {
    if (name == "sphere") {
        return sphere_scene();
    }
    if (name == "plane") {
        return plane_scene();
    }
    if (name == "cube") {
        return cube_scene();
    }
    if (name == "torus") {
        return checker_object("torus", make_torus(1.0f, 0.4f, 64, 32), 4.0f);
    }
    if (name == "blob") {
        return checker_object("blob", make_blob(96, 48), 4.2f);
    }
    std::string known;
    for (const auto& n : builtin_scene_names()) {
        known += (known.empty() ? "builtin:" : ", builtin:") + n;
    }
    return make_error(ErrorCode::NotFound, "unknown scene 'builtin:" + std::string(name) +
                                               "' (built-in scenes: " + known + ")");
}

}  // namespace texel::scene
