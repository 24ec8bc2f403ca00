// Compressed glTF geometry from procedural meshes the tests encode themselves:
// KHR_draco_mesh_compression (libdraco's encoder), EXT_meshopt_compression
// (libmeshoptimizer's encoders) and their bad inputs.
#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <gtest/gtest.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scene/gltf_loader.hpp"
#include "scenes/test_scenes.hpp"

namespace texel::scene {
namespace {
namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
    const fs::path d = fs::path(TEXEL_TEST_OUTPUT_DIR) / "gltf_compression";
    fs::create_directories(d);
    std::ofstream(d / name, std::ios::binary) << text;
    return d / name;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

// An n x n grid of quads over [0,1]^2 with z = sin, its texture coordinates equal to x and y
// and normals +z, as a Draco triangle mesh. `position_bits` 0 keeps float positions.
struct DracoGrid {
    std::vector<unsigned char> bytes;
    int position_id = -1, normal_id = -1, uv_id = -1;
    int faces = 0;
};

glm::vec3 grid_point(float u, float v) {
    return {u, v, 0.25f * std::sin(3.0f * u) * std::cos(2.0f * v)};
}

// The grid's area from its float corners.
double grid_area(int n) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const auto at = [n](int x, int y) {
                return grid_point(static_cast<float>(x) / static_cast<float>(n),
                                  static_cast<float>(y) / static_cast<float>(n));
            };
            const glm::vec3 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            sum += 0.5 * static_cast<double>(glm::length(glm::cross(b - a, c - a)) +
                                             glm::length(glm::cross(c - a, d - a)));
        }
    }
    return sum;
}

DracoGrid draco_grid(int n, int position_bits) {
    draco::TriangleSoupMeshBuilder builder;
    DracoGrid g;
    g.faces = 2 * n * n;
    builder.Start(g.faces);
    const int pos = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
    const int nor = builder.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
    const int tex = builder.AddAttribute(draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32);
    auto corner = [&](int i, int j, float* p, float* uv) {
        uv[0] = static_cast<float>(i) / static_cast<float>(n);
        uv[1] = static_cast<float>(j) / static_cast<float>(n);
        const glm::vec3 q = grid_point(uv[0], uv[1]);
        p[0] = q.x;
        p[1] = q.y;
        p[2] = q.z;
    };
    const float up[3] = {0.0f, 0.0f, 1.0f};
    int face = 0;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            float p[4][3], uv[4][2];
            corner(i, j, p[0], uv[0]);
            corner(i + 1, j, p[1], uv[1]);
            corner(i + 1, j + 1, p[2], uv[2]);
            corner(i, j + 1, p[3], uv[3]);
            const int tris[2][3] = {{0, 1, 2}, {0, 2, 3}};
            for (const auto& t : tris) {
                const draco::FaceIndex f(static_cast<std::uint32_t>(face++));
                builder.SetAttributeValuesForFace(pos, f, p[t[0]], p[t[1]], p[t[2]]);
                builder.SetAttributeValuesForFace(nor, f, up, up, up);
                builder.SetAttributeValuesForFace(tex, f, uv[t[0]], uv[t[1]], uv[t[2]]);
            }
        }
    }
    std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
    EXPECT_NE(mesh, nullptr);
    g.position_id = static_cast<int>(mesh->attribute(pos)->unique_id());
    g.normal_id = static_cast<int>(mesh->attribute(nor)->unique_id());
    g.uv_id = static_cast<int>(mesh->attribute(tex)->unique_id());
    draco::Encoder encoder;
    if (position_bits > 0) {
        encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, position_bits);
    }
    encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 10);
    encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, 12);
    draco::EncoderBuffer out;
    const draco::Status status = encoder.EncodeMeshToBuffer(*mesh, &out);
    EXPECT_TRUE(status.ok()) << status.error_msg_string();
    g.bytes.assign(out.data(), out.data() + out.size());
    return g;
}

// A glTF file holding `draco` in its one buffer view, with accessors (no buffer views)
// for its attributes and indices.
std::string draco_gltf(const DracoGrid& g, const std::vector<unsigned char>& bytes) {
    const std::string uri = "data:application/octet-stream;base64," + test_scenes::base64(bytes);
    return R"({"asset": {"version": "2.0"},
 "extensionsUsed": ["KHR_draco_mesh_compression"], "extensionsRequired": ["KHR_draco_mesh_compression"],
 "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3,
   "extensions": {"KHR_draco_mesh_compression": {"bufferView": 0,
     "attributes": {"POSITION": )" +
           std::to_string(g.position_id) + R"(, "NORMAL": )" + std::to_string(g.normal_id) +
           R"(, "TEXCOORD_0": )" + std::to_string(g.uv_id) + R"(}}}}]}],
 "buffers": [{"byteLength": )" +
           std::to_string(bytes.size()) + R"(, "uri": ")" + uri + R"("}],
 "bufferViews": [{"buffer": 0, "byteLength": )" +
           std::to_string(bytes.size()) + R"(}],
 "accessors": [
  {"componentType": 5126, "count": 1, "type": "VEC3", "min": [0, 0, -1], "max": [1, 1, 1]},
  {"componentType": 5126, "count": 1, "type": "VEC3"},
  {"componentType": 5126, "count": 1, "type": "VEC2"},
  {"componentType": 5125, "count": )" +
           std::to_string(3 * g.faces) + R"(, "type": "SCALAR"}]})";
}

// `json` written as `name` fails to load with a message holding `needle` and the name.
void expect_error(const std::string& name, const std::string& json, const std::string& needle) {
    auto s = load_gltf(write(name, json));
    ASSERT_FALSE(s.ok()) << name;
    EXPECT_NE(s.error().message.find(needle), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find(name), std::string::npos) << s.error().message;
}

double area(const Mesh& m) {
    double sum = 0.0;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const glm::vec3 a = m.vertices[m.indices[t]].position;
        const glm::vec3 b = m.vertices[m.indices[t + 1]].position;
        const glm::vec3 c = m.vertices[m.indices[t + 2]].position;
        sum += 0.5 * static_cast<double>(glm::length(glm::cross(b - a, c - a)));
    }
    return sum;
}

// Every decoded vertex lies on the grid's surface with its texture coordinates, within
// the quantization step; the triangles cover the same area as the float grid's.
TEST(GltfCompression, DracoMeshesDecodeToTheirGrid) {
    constexpr int kN = 12;
    for (const int bits : {0, 14, 10}) {
        SCOPED_TRACE("position bits " + std::to_string(bits));
        const DracoGrid g = draco_grid(kN, bits);
        auto s = load_gltf(write("draco_grid.gltf", draco_gltf(g, g.bytes)));
        ASSERT_TRUE(s.ok()) << s.error().message;
        ASSERT_EQ(s->meshes.size(), 1u);
        const Mesh& m = s->meshes[0];
        EXPECT_EQ(m.indices.size(), 3u * static_cast<unsigned>(g.faces));
        EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>((kN + 1) * (kN + 1)));
        // Positions quantized to `bits` over the extent (1.x), coordinates to 12 bits.
        const float pos_step = bits ? 1.5f / static_cast<float>((1 << bits) - 1) : 1e-7f;
        const float uv_step = 1.0f / 4095.0f;
        float worst = 0.0f;
        for (const Vertex& v : m.vertices) {
            worst = std::max(worst, std::abs(v.uv.x - v.position.x));
            worst = std::max(worst, std::abs(v.uv.y - v.position.y));
            const float z = grid_point(v.position.x, v.position.y).z;
            EXPECT_NEAR(v.position.z, z, 4.0f * pos_step + 1e-6f);
            EXPECT_NEAR(glm::length(v.normal - glm::vec3(0, 0, 1)), 0.0f, 2e-3f);
        }
        EXPECT_LE(worst, pos_step + uv_step + 1e-6f);
        // The same triangles: the area of the float grid's.
        EXPECT_NEAR(area(m), grid_area(kN), bits == 10 ? 1e-2 : 1e-4);
    }
}

// The same grid in a .glb: the Draco bytes in the BIN chunk (the loader rebuilds the
// container around the JSON it hands tinygltf).
TEST(GltfCompression, DracoInAGlbBinChunk) {
    const DracoGrid g = draco_grid(6, 14);
    std::string json = draco_gltf(g, g.bytes);
    const std::size_t uri = json.find(R"(, "uri": ")");
    ASSERT_NE(uri, std::string::npos);
    json.erase(uri, json.find('}', uri) - uri);
    while (json.size() % 4) {
        json += ' ';
    }
    std::vector<unsigned char> bin = g.bytes;
    bin.resize((bin.size() + 3) & ~std::size_t{3}, 0);
    std::string file;
    auto u32 = [&file](std::uint32_t v) {
        for (int i = 0; i < 4; ++i) {
            file += static_cast<char>(v >> (8 * i));
        }
    };
    u32(0x46546C67u);
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    u32(static_cast<std::uint32_t>(json.size()));
    u32(0x4E4F534Au);
    file += json;
    u32(static_cast<std::uint32_t>(bin.size()));
    u32(0x004E4942u);
    file.append(bin.begin(), bin.end());
    auto s = load_gltf(write("draco_grid.glb", file));
    ASSERT_TRUE(s.ok()) << s.error().message;
    ASSERT_EQ(s->meshes.size(), 1u);
    EXPECT_EQ(s->meshes[0].indices.size(), 3u * static_cast<unsigned>(g.faces));
    EXPECT_NEAR(area(s->meshes[0]), grid_area(6), 1e-4);
}

TEST(GltfCompression, BadDracoDataIsNamed) {
    const DracoGrid g = draco_grid(4, 14);
    const std::string good = draco_gltf(g, g.bytes);
    // Truncated at half, and bytes that are not Draco at all.
    std::vector<unsigned char> half(g.bytes.begin(), g.bytes.begin() + g.bytes.size() / 2);
    expect_error("draco_truncated.gltf", draco_gltf(g, half),
                 "meshes[0].primitives[0].extensions.KHR_draco_mesh_compression");
    std::vector<unsigned char> junk(64, 0x5a);
    expect_error("draco_junk.gltf", draco_gltf(g, junk), "is not a Draco triangle mesh");
    // Every byte after the header flipped: decodes to an error or to a mesh that is
    // checked like any other, never a crash.
    for (std::size_t at = 8; at < g.bytes.size(); at += 7) {
        std::vector<unsigned char> flipped = g.bytes;
        flipped[at] ^= 0xff;
        auto s = load_gltf(write("draco_flipped.gltf", draco_gltf(g, flipped)));
        if (!s.ok()) {
            EXPECT_NE(s.error().message.find("draco_flipped.gltf"), std::string::npos);
        }
    }
    // An attribute id the Draco data does not hold.
    DracoGrid bad_id = g;
    bad_id.normal_id = 7;
    expect_error("draco_bad_id.gltf", draco_gltf(bad_id, g.bytes), "no attribute with id 7");
    // A Draco attribute the primitive lacks, and no buffer view.
    expect_error("draco_extra_attribute.gltf",
                 replaced(good, R"("bufferView": 0,
     "attributes": {)",
                          R"("bufferView": 0,
     "attributes": {"COLOR_0": 0, )"),
                 "has no attribute COLOR_0");
    expect_error("draco_no_view.gltf", replaced(good, R"({"bufferView": 0,)", "{"),
                 "'bufferView' is missing");
    // Without the extension in extensionsRequired it is still read (it is used).
    auto used = load_gltf(
        write("draco_used_only.gltf",
              replaced(good, R"("extensionsRequired": ["KHR_draco_mesh_compression"],)", "")));
    EXPECT_TRUE(used.ok()) << used.error().message;
}

// EXT_meshopt_compression: a grid's positions (EXPONENTIAL filter), texture coordinates
// (plain ATTRIBUTES) and triangles (TRIANGLES, 32-bit) encoded with libmeshoptimizer into
// buffer 0, decoding into views of buffer 1, a fallback buffer with no data.
struct MeshoptGrid {
    std::vector<float> positions, uvs;
    std::vector<std::uint32_t> indices;
    std::vector<unsigned char> pos, uv, idx;  // compressed
};

MeshoptGrid meshopt_grid(int n) {
    MeshoptGrid g;
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            const glm::vec3 p = grid_point(static_cast<float>(i) / n, static_cast<float>(j) / n);
            g.positions.insert(g.positions.end(), {p.x, p.y, p.z});
            g.uvs.insert(g.uvs.end(), {p.x, p.y});
        }
    }
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const auto a = static_cast<std::uint32_t>(j * (n + 1) + i);
            const auto b = a + 1, c = a + static_cast<std::uint32_t>(n) + 2,
                       d = a + static_cast<std::uint32_t>(n) + 1;
            g.indices.insert(g.indices.end(), {a, b, c, a, c, d});
        }
    }
    const std::size_t verts = g.positions.size() / 3;
    std::vector<std::uint32_t> exp(verts * 3);
    meshopt_encodeFilterExp(exp.data(), verts, 12, 15, g.positions.data());
    auto vertex = [verts](const void* data, std::size_t size) {
        std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(verts, size));
        out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), data, verts, size));
        return out;
    };
    g.pos = vertex(exp.data(), 12);
    g.uv = vertex(g.uvs.data(), 8);
    g.idx.resize(meshopt_encodeIndexBufferBound(g.indices.size(), verts));
    g.idx.resize(
        meshopt_encodeIndexBuffer(g.idx.data(), g.idx.size(), g.indices.data(), g.indices.size()));
    return g;
}

std::string meshopt_gltf(const MeshoptGrid& g, std::size_t pos_length_cut = 0) {
    std::vector<unsigned char> packed = g.pos;
    packed.insert(packed.end(), g.uv.begin(), g.uv.end());
    packed.insert(packed.end(), g.idx.begin(), g.idx.end());
    const std::size_t verts = g.positions.size() / 3;
    const std::string n = std::to_string(verts);
    const std::size_t pos_bytes = verts * 12, uv_bytes = verts * 8,
                      idx_bytes = g.indices.size() * 4;
    auto view = [](std::size_t fallback_offset, std::size_t fallback_length, std::size_t offset,
                   std::size_t length, int stride, std::size_t count, const char* mode,
                   const char* filter) {
        return "{\"buffer\": 1, \"byteOffset\": " + std::to_string(fallback_offset) +
               ", \"byteLength\": " + std::to_string(fallback_length) +
               (std::string(mode) == "ATTRIBUTES" ? ", \"byteStride\": " + std::to_string(stride)
                                                  : std::string()) +
               ", \"extensions\": {\"EXT_meshopt_compression\": {\"buffer\": 0, \"byteOffset\": " +
               std::to_string(offset) + ", \"byteLength\": " + std::to_string(length) +
               ", \"byteStride\": " + std::to_string(stride) +
               ", \"count\": " + std::to_string(count) + ", \"mode\": \"" + mode + "\"" +
               (filter ? std::string(", \"filter\": \"") + filter + "\"" : std::string()) + "}}}";
    };
    return R"({"asset": {"version": "2.0"},
 "extensionsUsed": ["EXT_meshopt_compression"], "extensionsRequired": ["EXT_meshopt_compression"],
 "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2}]}],
 "buffers": [{"byteLength": )" +
           std::to_string(packed.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
           test_scenes::base64(packed) + R"("},
   {"byteLength": )" +
           std::to_string(pos_bytes + uv_bytes + idx_bytes) +
           R"(, "extensions": {"EXT_meshopt_compression": {"fallback": true}}}],
 "bufferViews": [)" +
           view(0, pos_bytes, 0, g.pos.size() - pos_length_cut, 12, verts, "ATTRIBUTES",
                "EXPONENTIAL") +
           ",\n  " +
           view(pos_bytes, uv_bytes, g.pos.size(), g.uv.size(), 8, verts, "ATTRIBUTES", nullptr) +
           ",\n  " +
           view(pos_bytes + uv_bytes, idx_bytes, g.pos.size() + g.uv.size(), g.idx.size(), 4,
                g.indices.size(), "TRIANGLES", nullptr) +
           R"(],
 "accessors": [
  {"bufferView": 0, "componentType": 5126, "count": )" +
           n + R"(, "type": "VEC3", "min": [0, 0, -1], "max": [1, 1, 1]},
  {"bufferView": 1, "componentType": 5126, "count": )" +
           n + R"(, "type": "VEC2"},
  {"bufferView": 2, "componentType": 5125, "count": )" +
           std::to_string(g.indices.size()) + R"(, "type": "SCALAR"}]})";
}

TEST(GltfCompression, MeshoptViewsDecodeToTheirGrid) {
    const MeshoptGrid g = meshopt_grid(10);
    auto s = load_gltf(write("meshopt_grid.gltf", meshopt_gltf(g)));
    ASSERT_TRUE(s.ok()) << s.error().message;
    ASSERT_EQ(s->meshes.size(), 1u);
    // Without normals every triangle corner is a vertex of its own (flat normals). The
    // index codec keeps each triangle but may rotate its corners: triangle t must be a
    // rotation of the grid's, found by its lossless texture coordinates.
    const Mesh& m = s->meshes[0];
    ASSERT_EQ(m.indices.size(), g.indices.size());
    float worst = 0.0f;
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
        int rotation = -1;
        for (int r = 0; r < 3 && rotation < 0; ++r) {
            bool same = true;
            for (std::size_t c = 0; c < 3; ++c) {
                const std::size_t i = g.indices[t + c];
                same = same && m.vertices[m.indices[t + (c + r) % 3]].uv ==
                                   glm::vec2(g.uvs[2 * i], g.uvs[2 * i + 1]);
            }
            rotation = same ? r : -1;
        }
        ASSERT_GE(rotation, 0) << "triangle " << t / 3 << " is not the grid's";
        for (std::size_t c = 0; c < 3; ++c) {
            const std::size_t i = g.indices[t + c];
            const glm::vec3 p = m.vertices[m.indices[t + (c + rotation) % 3]].position;
            for (int k = 0; k < 3; ++k) {
                worst = std::max(worst, std::abs(p[k] - g.positions[3 * i + k]));
            }
        }
    }
    std::printf("meshopt grid: worst position error %.3g (15-bit exponential filter)\n",
                static_cast<double>(worst));
    EXPECT_LE(worst, 1.0f / 16384.0f);
}

TEST(GltfCompression, BadMeshoptDataIsNamed) {
    const MeshoptGrid g = meshopt_grid(4);
    const std::string good = meshopt_gltf(g);
    expect_error("meshopt_truncated.gltf", meshopt_gltf(g, g.pos.size() / 2),
                 "bufferViews[0].extensions.EXT_meshopt_compression: the ");
    expect_error("meshopt_mode.gltf",
                 replaced(good, R"("mode": "TRIANGLES")", R"("mode": "STRIPS")"),
                 "bufferViews[2].extensions.EXT_meshopt_compression.mode");
    expect_error("meshopt_count.gltf",
                 replaced(good, R"("count": 25, "mode": "ATTRIBUTES", "filter")",
                          R"("count": 24, "mode": "ATTRIBUTES", "filter")"),
                 "is not the view's byteLength");
    expect_error("meshopt_filter.gltf",
                 replaced(good, R"("filter": "EXPONENTIAL")", R"("filter": "QUATERNION")"),
                 "QUATERNION does not go with ATTRIBUTES of byteStride 12");
    // A fallback flag that is not true leaves a buffer without data or uri.
    expect_error("meshopt_fallback_string.gltf",
                 replaced(good, R"("fallback": true)", R"("fallback": "yes")"), "has no uri");
    // A plain view into the fallback buffer has no data to read.
    const std::size_t at =
        good.find(R"(, "extensions": {"EXT_meshopt_compression": {"buffer": 0, "byteOffset": 0,)");
    ASSERT_NE(at, std::string::npos);
    std::string plain = good;
    plain.erase(at, plain.find("}}}", at) + 2 - at);
    expect_error("meshopt_plain_view.gltf", plain, "fallback buffer with no data");
}

// Issue 35: a stream far too short for the elements it claims is refused before the
// decoded view is allocated (201,326,592 x 12 bytes were zero-filled, 2.3 GiB, before
// libmeshoptimizer refused the bytes): the peak resident size grows by under 64 MiB.
TEST(GltfCompression, MeshoptStreamsTooShortForTheirCountAreRefusedBeforeAllocation) {
    const MeshoptGrid g = meshopt_grid(4);
    std::string huge = meshopt_gltf(g);
    const std::uint64_t count = 201326592, bytes = count * 12;
    huge = replaced(
        huge, R"("byteOffset": 0, "byteLength": 300, "byteStride": 12)",
        R"("byteOffset": 0, "byteLength": )" + std::to_string(bytes) + R"(, "byteStride": 12)");
    huge = replaced(huge, R"("count": 25, "mode": "ATTRIBUTES", "filter")",
                    R"("count": )" + std::to_string(count) + R"(, "mode": "ATTRIBUTES", "filter")");
    const std::size_t fallback =
        huge.find(R"(, "extensions": {"EXT_meshopt_compression": {"fallback")");
    ASSERT_NE(fallback, std::string::npos);
    const std::size_t length_at = huge.rfind("\"byteLength\": ", fallback);
    huge = huge.substr(0, length_at) + "\"byteLength\": " + std::to_string(bytes + 4096) +
           huge.substr(fallback);
    const long before = test_scenes::peak_rss_kib();
    expect_error("meshopt_huge_count.gltf", huge, "encoded bytes; the stream has");
    EXPECT_LT(test_scenes::peak_rss_kib() - before, 64 * 1024) << "KiB of peak resident growth";
}

}  // namespace
}  // namespace texel::scene
