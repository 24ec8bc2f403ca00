#include "scene/builtin_scenes.hpp"

#include <glm/gtc/matrix_transform.hpp>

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

// Every built-in object carries a height texture for the surface modes (--surface); it is
// uploaded only when a mode reads it.
void add_height(Scene& s, std::string name, image::Image pixels, float scale) {
    Texture t{std::move(name), std::move(pixels), image::TexelFormat::Rgba8Unorm};
    s.textures.push_back(std::move(t));
    for (Material& m : s.materials) {
        if (!m.unlit) {
            m.height_texture = static_cast<int>(s.textures.size()) - 1;
            m.height_scale = scale;
        }
    }
}

Scene sphere_scene() {
    Scene s =
        single_object("sphere", make_uv_sphere(1.0f, 64, 32), {"lat_long", lat_long_texture(512)});
    add_height(s, "dimples", dimple_height_texture(512, 256, 96, 48), 0.01f);
    s.camera.pose = math::orbit(glm::vec3(0.0f), 25.0f, 20.0f, 3.2f);
    return s;
}

Scene plane_scene() {
    Texture tex{"checker",
                checker_texture(256, 256, 8, 8, {0.9f, 0.9f, 0.88f}, {0.1f, 0.1f, 0.12f})};
    Scene s = single_object("plane", make_plane(40.0f, 20.0f), std::move(tex));
    add_height(s, "tiles", tile_height_texture(256, 8), 0.08f);
    s.materials[0].specular = 0.1f;
    s.camera.pose = {{0.0f, 1.0f, 4.0f}, {0.0f, 0.0f, -6.0f}, {0.0f, 1.0f, 0.0f}};
    s.camera.fov_y_deg = 60.0f;
    s.lights[0].direction = {0.2f, 1.0f, 0.3f};
    return s;
}

Scene cube_scene() {
    Scene s =
        single_object("cube", make_cube(1.2f), {"marked_checker", marked_checker_texture(256, 4)});
    add_height(s, "tiles", tile_height_texture(256, 4), 0.06f);
    s.camera.pose = math::orbit(glm::vec3(0.0f), 35.0f, 28.0f, 3.4f);
    return s;
}

// Torus and blob: objects whose shapes tell the two-part mapping methods apart.
Scene checker_object(std::string name, Mesh mesh, float distance) {
    Texture tex{"checker",
                checker_texture(256, 256, 8, 8, {0.92f, 0.9f, 0.85f}, {0.15f, 0.3f, 0.5f})};
    Scene s = single_object(std::move(name), std::move(mesh), std::move(tex));
    add_height(s, "tiles", tile_height_texture(256, 8), 0.03f);
    s.camera.pose = math::orbit(glm::vec3(0.0f), 20.0f, 30.0f, distance);
    return s;
}

// The six walls of the box kRoomMin..kRoomMax, facing inwards (mesh 0 of the scene must
// be make_plane(1, 1)): unlit, tinted and textured with texture 0 (`lit` false), or plain
// light grey Lambert surfaces (`lit` true).
void add_room_walls(Scene& s, bool lit) {
    const glm::vec3 lo = kRoomMin, hi = kRoomMax;
    const glm::vec3 size = hi - lo, mid = (lo + hi) * 0.5f;
    // Each wall: the rotation taking +y to its inward normal, its centre, its extent.
    struct Wall {
        const char* name;
        glm::vec3 tint;
        glm::mat4 rotate;
        glm::vec3 centre;
        glm::vec2 extent;  // along the plane's x and z after rotation
    };
    const glm::mat4 I(1.0f);
    const float q = glm::radians(90.0f);
    const Wall walls[6] = {
        {"floor", {0.9f, 0.85f, 0.75f}, I, {mid.x, lo.y, mid.z}, {size.x, size.z}},
        {"ceiling",
         {0.75f, 0.8f, 0.9f},
         glm::rotate(I, 2.0f * q, {1, 0, 0}),
         {mid.x, hi.y, mid.z},
         {size.x, size.z}},
        {"wall -x",
         {0.95f, 0.45f, 0.4f},
         glm::rotate(I, -q, {0, 0, 1}),
         {lo.x, mid.y, mid.z},
         {size.y, size.z}},
        {"wall +x",
         {0.4f, 0.75f, 0.45f},
         glm::rotate(I, q, {0, 0, 1}),
         {hi.x, mid.y, mid.z},
         {size.y, size.z}},
        {"wall -z",
         {0.45f, 0.55f, 0.95f},
         glm::rotate(I, q, {1, 0, 0}),
         {mid.x, mid.y, lo.z},
         {size.x, size.y}},
        {"wall +z",
         {0.9f, 0.8f, 0.35f},
         glm::rotate(I, -q, {1, 0, 0}),
         {mid.x, mid.y, hi.z},
         {size.x, size.y}},
    };
    for (const Wall& w : walls) {
        Material m;
        m.name = w.name;
        if (lit) {
            m.base_color = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
            m.specular = 0.0f;
        } else {
            m.unlit = true;
            m.base_color = glm::vec4(w.tint, 1.0f);
            m.base_color_texture = 0;
        }
        s.materials.push_back(m);
        const glm::mat4 t =
            glm::translate(I, w.centre) * w.rotate * glm::scale(I, {w.extent.x, 1.0f, w.extent.y});
        s.instances.push_back({0, static_cast<int>(s.materials.size()) - 1, t});
    }
}

// Environment mapping: a mirror sphere and a mirror torus (non-convex: it reflects
// itself) in a closed room of unlit, textured walls, each wall tinted its own colour so
// that reflections show which wall they see. The room is the box kRoomMin..kRoomMax.
Scene room_scene() {
    Scene s;
    s.name = "room";
    s.meshes.push_back(make_plane(1.0f, 1.0f));  // a wall, facing +y
    s.meshes.push_back(make_uv_sphere(0.5f, 64, 32));
    s.meshes.push_back(make_torus(0.42f, 0.15f, 64, 32));
    s.textures.push_back(
        {"wall", checker_texture(256, 256, 6, 6, {0.95f, 0.95f, 0.95f}, {0.3f, 0.3f, 0.3f})});
    add_room_walls(s, false);
    const glm::mat4 I(1.0f);
    Material mirror;
    mirror.name = "mirror";
    mirror.chrome = 1.0f;
    s.materials.push_back(mirror);
    const int m = static_cast<int>(s.materials.size()) - 1;
    s.instances.push_back({1, m, glm::translate(I, {-0.7f, -0.45f, 0.0f})});
    s.instances.push_back({2, m,
                           glm::translate(I, {0.75f, -0.45f, 0.1f}) *
                               glm::rotate(I, glm::radians(65.0f), {1, 0, 0})});
    s.camera.pose = {{0.0f, 0.3f, 1.9f}, {0.0f, -0.45f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    s.camera.fov_y_deg = 68.0f;
    s.camera.near_plane = 0.02f;
    s.camera.far_plane = 20.0f;
    s.background = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    return s;
}

// Projection textures: the same box with plain lit walls, no lights and almost no ambient
// light, seen from the front (+z) wall: whatever --projector adds is all that shows.
Scene stage_scene() {
    Scene s;
    s.name = "stage";
    s.meshes.push_back(make_plane(1.0f, 1.0f));
    add_room_walls(s, true);
    s.lights.clear();
    s.ambient = glm::vec3(0.02f);
    s.camera.pose = {{0.0f, 0.25f, 1.9f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    s.camera.fov_y_deg = 75.0f;
    s.camera.near_plane = 0.02f;
    s.camera.far_plane = 20.0f;
    s.background = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    return s;
}

}  // namespace

std::vector<std::string> builtin_scene_names() {
    return {"sphere", "plane", "cube", "torus", "blob", "room", "stage"};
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
    if (name == "room") {
        return room_scene();
    }
    if (name == "stage") {
        return stage_scene();
    }
    std::string known;
    for (const auto& n : builtin_scene_names()) {
        known += (known.empty() ? "builtin:" : ", builtin:") + n;
    }
    return make_error(ErrorCode::NotFound, "unknown scene 'builtin:" + std::string(name) +
                                               "' (built-in scenes: " + known + ")");
}

}  // namespace texel::scene
