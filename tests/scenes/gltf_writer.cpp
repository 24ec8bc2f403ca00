#include "scenes/gltf_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <span>

#include "core/file_io.hpp"
#include "image/image_io.hpp"

namespace texel::test_scenes {
namespace {

std::string join(const std::vector<std::string>& items) {
    std::string s;
    for (std::size_t i = 0; i < items.size(); ++i) {
        s += i ? ",\n  " : "\n  ";
        s += items[i];
    }
    return "[" + s + "]";
}

std::string num(float v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
    return b;
}

std::vector<float> flatten(const auto& vectors, int components) {
    std::vector<float> out;
    out.reserve(vectors.size() * components);
    for (const auto& v : vectors) {
        for (int c = 0; c < components; ++c) {
            out.push_back(v[c]);
        }
    }
    return out;
}

}  // namespace

// Files are written beside their name and renamed into place: test processes that run at
// once write the same scenes, and a reader must never see one half written.
void write_file(const std::filesystem::path& path, const std::vector<unsigned char>& bytes) {
    (void)write_file_atomic(path, std::as_bytes(std::span(bytes)));
}

void write_file(const std::filesystem::path& path, const std::string& text) {
    (void)write_file_atomic(path, text);
}

std::string base64(const std::vector<unsigned char>& in) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < in.size(); i += 3) {
        const std::size_t left = std::min<std::size_t>(3, in.size() - i);
        unsigned v = in[i] << 16;
        if (left > 1) {
            v |= in[i + 1] << 8;
        }
        if (left > 2) {
            v |= in[i + 2];
        }
        out += table[v >> 18];
        out += table[(v >> 12) & 63];
        out += left > 1 ? table[(v >> 6) & 63] : '=';
        out += left > 2 ? table[v & 63] : '=';
    }
    return out;
}

MeshData make_quad(glm::vec2 half, glm::vec2 uv_min, glm::vec2 uv_max, int cells) {
    MeshData m;
    for (int j = 0; j <= cells; ++j) {
        for (int i = 0; i <= cells; ++i) {
            const glm::vec2 f(static_cast<float>(i) / cells, static_cast<float>(j) / cells);
            m.positions.emplace_back(-half.x + 2.0f * half.x * f.x, half.y - 2.0f * half.y * f.y,
                                     0.0f);
            m.normals.emplace_back(0.0f, 0.0f, 1.0f);
            m.uv0.push_back(uv_min + (uv_max - uv_min) * f);
        }
    }
    const auto at = [cells](int i, int j) {
        return static_cast<std::uint32_t>(j * (cells + 1) + i);
    };
    for (int j = 0; j < cells; ++j) {
        for (int i = 0; i < cells; ++i) {
            // Counter-clockwise seen from +z (image y grows downwards with j).
            m.indices.insert(m.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j),
                                               at(i + 1, j + 1), at(i + 1, j)});
        }
    }
    return m;
}

MeshData make_sphere(float radius, int segments, int rings) {
    MeshData m;
    const float pi = 3.14159265358979f;
    for (int r = 0; r <= rings; ++r) {
        const float theta = pi * static_cast<float>(r) / rings;
        for (int s = 0; s <= segments; ++s) {
            const float phi = 2.0f * pi * static_cast<float>(s) / segments;
            const glm::vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta),
                              std::sin(theta) * std::cos(phi));
            m.positions.push_back(n * radius);
            m.normals.push_back(n);
            m.uv0.emplace_back(static_cast<float>(s) / segments, static_cast<float>(r) / rings);
        }
    }
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const auto a = static_cast<std::uint32_t>(r * (segments + 1) + s);
            const auto b = a + static_cast<std::uint32_t>(segments + 1);
            m.indices.insert(m.indices.end(), {a, b, b + 1, a, b + 1, a + 1});
        }
    }
    return m;
}

int GltfWriter::add_view(const void* data, std::size_t bytes, int target) {
    while (m_buffer.size() % 4) {
        m_buffer.push_back(0);
    }
    const std::size_t offset = m_buffer.size();
    const auto* p = static_cast<const unsigned char*>(data);
    m_buffer.insert(m_buffer.end(), p, p + bytes);
    std::string json = R"({"buffer": 0, "byteOffset": )" + std::to_string(offset) +
                       R"(, "byteLength": )" + std::to_string(bytes);
    if (target) {
        json += R"(, "target": )" + std::to_string(target);
    }
    return push(m_views, json + "}");
}

int GltfWriter::add_floats(const std::vector<float>& values, int components, bool min_max) {
    static const char* types[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    const int view = add_view(values.data(), values.size() * sizeof(float), 34962);
    std::string json =
        R"({"bufferView": )" + std::to_string(view) + R"(, "componentType": 5126, "count": )" +
        std::to_string(values.size() / components) + R"(, "type": ")" + types[components] + "\"";
    if (min_max) {
        std::vector<float> lo(components, INFINITY), hi(components, -INFINITY);
        for (std::size_t i = 0; i < values.size(); ++i) {
            lo[i % components] = std::min(lo[i % components], values[i]);
            hi[i % components] = std::max(hi[i % components], values[i]);
        }
        auto list = [components](const std::vector<float>& v) {
            std::string out = "[";
            for (int c = 0; c < components; ++c) {
                out.append(c ? ", " : "").append(num(v[c]));
            }
            return out.append("]");
        };
        json.append(R"(, "min": )").append(list(lo)).append(R"(, "max": )").append(list(hi));
    }
    return push(m_accessors, json + "}");
}

int GltfWriter::add_unorm8(const std::vector<float>& values, int components) {
    static const char* types[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    // Vertex attributes need 4-byte aligned elements: pad each element to 4 bytes.
    const int stride = 4;
    const std::size_t count = values.size() / components;
    std::vector<unsigned char> bytes(count * stride, 0);
    for (std::size_t i = 0; i < count; ++i) {
        for (int c = 0; c < components; ++c) {
            bytes[i * stride + c] = static_cast<unsigned char>(
                std::lround(std::clamp(values[i * components + c], 0.0f, 1.0f) * 255.0f));
        }
    }
    const int view = add_view(bytes.data(), bytes.size(), 34962);
    m_views[view].pop_back();
    m_views[view] += R"(, "byteStride": 4})";
    return push(m_accessors, R"({"bufferView": )" + std::to_string(view) +
                                 R"(, "componentType": 5121, "normalized": true, "count": )" +
                                 std::to_string(count) + R"(, "type": ")" + types[components] +
                                 "\"}");
}

int GltfWriter::add_indices(const std::vector<std::uint32_t>& indices) {
    const std::uint32_t top =
        indices.empty() ? 0 : *std::max_element(indices.begin(), indices.end());
    int view = 0;
    int type = 5125;
    if (top < 65536) {
        std::vector<std::uint16_t> small(indices.begin(), indices.end());
        view = add_view(small.data(), small.size() * 2, 34963);
        type = 5123;
    } else {
        view = add_view(indices.data(), indices.size() * 4, 34963);
    }
    return push(m_accessors, R"({"bufferView": )" + std::to_string(view) +
                                 R"(, "componentType": )" + std::to_string(type) +
                                 R"(, "count": )" + std::to_string(indices.size()) +
                                 R"(, "type": "SCALAR"})");
}

int GltfWriter::add_mesh(const MeshData& mesh, int material, const std::string& name) {
    std::string attributes =
        R"("POSITION": )" + std::to_string(add_floats(flatten(mesh.positions, 3), 3, true));
    if (!mesh.normals.empty()) {
        attributes += R"(, "NORMAL": )" + std::to_string(add_floats(flatten(mesh.normals, 3), 3));
    }
    if (!mesh.uv0.empty()) {
        attributes += R"(, "TEXCOORD_0": )" + std::to_string(add_floats(flatten(mesh.uv0, 2), 2));
    }
    if (!mesh.uv1.empty()) {
        attributes += R"(, "TEXCOORD_1": )" + std::to_string(add_floats(flatten(mesh.uv1, 2), 2));
    }
    if (!mesh.colors.empty()) {
        const int accessor = mesh.colors_as_unorm8_vec3 ? add_unorm8(flatten(mesh.colors, 3), 3)
                                                        : add_floats(flatten(mesh.colors, 4), 4);
        attributes += R"(, "COLOR_0": )" + std::to_string(accessor);
    }
    std::string prim = R"({"attributes": {)" + attributes + R"(}, "indices": )" +
                       std::to_string(add_indices(mesh.indices));
    if (material >= 0) {
        prim += R"(, "material": )" + std::to_string(material);
    }
    return push(m_meshes, R"({"name": ")" + name + R"(", "primitives": [)" + prim + "}]}");
}

Result<int> GltfWriter::add_image(const std::string& file, const image::Image& pixels) {
    TEXEL_TRY(image::save_image(m_folder / file, pixels));
    return push(m_images, R"({"uri": ")" + file + "\"}");
}

int GltfWriter::add_texture(int image, int sampler) {
    std::string json = R"({"source": )" + std::to_string(image);
    if (sampler >= 0) {
        json += R"(, "sampler": )" + std::to_string(sampler);
    }
    return push(m_textures, json + "}");
}

void GltfWriter::use_extension(const std::string& name, bool required) {
    if (std::find(m_used.begin(), m_used.end(), "\"" + name + "\"") == m_used.end()) {
        m_used.push_back("\"" + name + "\"");
    }
    if (required &&
        std::find(m_required.begin(), m_required.end(), "\"" + name + "\"") == m_required.end()) {
        m_required.push_back("\"" + name + "\"");
    }
}

Result<std::filesystem::path> GltfWriter::write(const std::string& name) const {
    std::string roots;
    for (std::size_t i = 0; i < m_nodes.size(); ++i) {
        roots += (i ? ", " : "") + std::to_string(i);
    }
    std::string json = R"({"asset": {"version": "2.0", "generator": "texel test scenes"},)";
    json += "\n \"scene\": 0, \"scenes\": [{\"nodes\": [" + roots + "]}],";
    auto field = [&](const char* key, const std::vector<std::string>& items) {
        if (!items.empty()) {
            json += std::string("\n \"") + key + "\": " + join(items) + ",";
        }
    };
    field("nodes", m_nodes);
    field("meshes", m_meshes);
    field("materials", m_materials);
    field("textures", m_textures);
    field("images", m_images);
    field("samplers", m_samplers);
    field("cameras", m_cameras);
    field("accessors", m_accessors);
    field("bufferViews", m_views);
    field("extensionsUsed", m_used);
    field("extensionsRequired", m_required);
    if (!m_lights.empty()) {
        json +=
            "\n \"extensions\": {\"KHR_lights_punctual\": {\"lights\": " + join(m_lights) + "}},";
    }
    json += "\n \"buffers\": [{\"byteLength\": " + std::to_string(m_buffer.size()) +
            ", \"uri\": \"data:application/octet-stream;base64," + base64(m_buffer) + "\"}]\n}\n";
    const std::filesystem::path path = m_folder / (name + ".gltf");
    TEXEL_TRY(write_file_atomic(path, json));
    return path;
}

}  // namespace texel::test_scenes
