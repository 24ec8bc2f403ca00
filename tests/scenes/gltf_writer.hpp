#pragma once
// A small glTF 2.0 writer for the project's own test scenes: geometry goes into one
// buffer embedded as a base64 data URI, images are written as PNG files beside the
// .gltf. JSON objects are passed as text; the writer keeps the arrays and the buffer.

#include <glm/glm.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"

namespace texel::test_scenes {

// Standard base64 (with padding), for data URIs.
std::string base64(const std::vector<unsigned char>& bytes);

// Values appended to a byte buffer in memory order (little-endian here, as glTF stores them).
template <typename T>
void append(std::vector<unsigned char>& buf, std::initializer_list<T> values) {
    // Grown, then copied into (GCC 12 reports a false -Wstringop-overflow for a range
    // insert into a vector that may be empty).
    for (T v : values) {
        const std::size_t at = buf.size();
        buf.resize(at + sizeof(T));
        std::memcpy(buf.data() + at, &v, sizeof(T));
    }
}

// A test input written whole (bytes or text).
void write_file(const std::filesystem::path& path, const std::vector<unsigned char>& bytes);
void write_file(const std::filesystem::path& path, const std::string& text);

// Triangle-list geometry with the optional streams the loader reads.
struct MeshData {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> uv0;
    std::vector<glm::vec2> uv1;
    std::vector<glm::vec4> colors;       // written as COLOR_0
    bool colors_as_unorm8_vec3 = false;  // else float vec4
    std::vector<std::uint32_t> indices;
};

// A quad in the xy-plane facing +z, corners at +-half, with texture coordinates from
// uv_min (top-left) to uv_max (bottom-right) and `cells` x `cells` squares.
MeshData make_quad(glm::vec2 half, glm::vec2 uv_min = {0, 0}, glm::vec2 uv_max = {1, 1},
                   int cells = 1);
// A UV sphere (s around +y, t from the north pole).
MeshData make_sphere(float radius, int segments, int rings);

class GltfWriter {
public:
    explicit GltfWriter(std::filesystem::path folder) : m_folder(std::move(folder)) {}

    // Accessors over the buffer; return the accessor index.
    int add_floats(const std::vector<float>& values, int components, bool min_max = false);
    int add_unorm8(const std::vector<float>& values, int components);
    int add_indices(const std::vector<std::uint32_t>& indices);

    // A primitive of `mesh` with `material` (-1: none); returns the mesh index.
    int add_mesh(const MeshData& mesh, int material, const std::string& name = "");
    // Writes `file` (PNG) beside the .gltf; returns the image index.
    Result<int> add_image(const std::string& file, const image::Image& pixels);

    int add_sampler(const std::string& json) { return push(m_samplers, json); }
    int add_texture(int image, int sampler);
    int add_material(const std::string& json) { return push(m_materials, json); }
    int add_node(const std::string& json) { return push(m_nodes, json); }
    int add_camera(const std::string& json) { return push(m_cameras, json); }
    int add_light(const std::string& json) { return push(m_lights, json); }
    void use_extension(const std::string& name, bool required = false);

    // Writes `name`.gltf into the folder; the scene holds every node added (as roots).
    Result<std::filesystem::path> write(const std::string& name) const;

private:
    static int push(std::vector<std::string>& v, const std::string& json) {
        v.push_back(json);
        return static_cast<int>(v.size()) - 1;
    }
    int add_view(const void* data, std::size_t bytes, int target);

    std::filesystem::path m_folder;
    std::vector<unsigned char> m_buffer;
    std::vector<std::string> m_views, m_accessors, m_meshes, m_images, m_samplers, m_textures,
        m_materials, m_nodes, m_cameras, m_lights, m_used, m_required;
};

}  // namespace texel::test_scenes
