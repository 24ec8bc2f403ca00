// glTF loading: geometry, hierarchy, accessors (normalised, sparse), samplers, and bad
// input naming the element. Files are written by the tests (buffers as data URIs).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "image/image_io.hpp"
#include "image/oiio_api.hpp"
#include "scene/gltf_loader.hpp"
#include "scenes/test_scenes.hpp"

namespace texel::scene {
namespace {
namespace fs = std::filesystem;
using test_scenes::base64;

using test_scenes::append;

fs::path dir() {
    fs::path d = fs::path(TEXEL_TEST_OUTPUT_DIR) / "gltf";
    fs::create_directories(d);
    return d;
}

fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

// A quad: 4 float positions (48 bytes) then 6 u16 indices (12 bytes), in one buffer.
std::vector<unsigned char> quad_buffer(float nan_at = 0.0f) {
    std::vector<unsigned char> b;
    append<float>(b, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, nan_at});
    append<std::uint16_t>(b, {0, 1, 2, 0, 2, 3});
    return b;
}

// The JSON of a one-quad file; pieces can be replaced to break it.
struct Quad {
    std::string buffer_uri = "data:application/octet-stream;base64," + base64(quad_buffer());
    int buffer_length = 60;
    std::string indices = R"("indices": 1,)";
    std::string position = "0";
    std::string extra_top;      // e.g. extensionsRequired
    std::string material = "";  // e.g. R"(, "material": 0)"
    std::string materials = "";
    std::string node = R"({"mesh": 0, "translation": [10, 0, 0]})";
    std::string primitives;  // replaces the primitives array when set
    std::string json() const {
        const std::string prims = primitives.empty()
                                      ? R"([{"attributes": {"POSITION": )" + position + "}, " +
                                            indices + R"( "mode": 4)" + material + "}]"
                                      : primitives;
        return R"({"asset": {"version": "2.0"},)" + extra_top + R"(
 "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [)" +
               node + R"(],
 "meshes": [{"primitives": )" +
               prims + R"(}],)" + materials + R"(
 "buffers": [{"byteLength": )" +
               std::to_string(buffer_length) + R"(, "uri": ")" + buffer_uri + R"("}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
 "accessors": [
  {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
  {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
    }
};

void expect_error(const Quad& q, const std::string& name, const std::string& message) {
    auto s = load_gltf(write(name, q.json()));
    ASSERT_FALSE(s.ok()) << name;
    EXPECT_NE(s.error().message.find(message), std::string::npos)
        << "message was: " << s.error().message;
    EXPECT_NE(s.error().message.find(name), std::string::npos)
        << "names the file: " << s.error().message;
}

TEST(Gltf, QuadWithFlatNormalsAndNodeTranslation) {
    auto s = load_gltf(write("quad.gltf", Quad().json()));
    ASSERT_TRUE(s.ok()) << s.error().message;
    ASSERT_EQ(s->meshes.size(), 1u);
    ASSERT_EQ(s->instances.size(), 1u);
    // No NORMAL: flat normals, one vertex per corner; the quad faces +z.
    EXPECT_EQ(s->meshes[0].vertices.size(), 6u);
    for (const Vertex& v : s->meshes[0].vertices) {
        EXPECT_NEAR(v.normal.z, 1.0f, 1e-6f);
    }
    EXPECT_FLOAT_EQ(s->instances[0].transform[3][0], 10.0f);
    EXPECT_NEAR(s->bounds().center().x, 10.5f, 1e-5f);
    ASSERT_EQ(s->materials.size(), 1u);  // the glTF default material
    EXPECT_EQ(s->materials[0].base_color, glm::vec4(1.0f));
}

TEST(Gltf, NonIndexedStripsAndMatrices) {
    // Strip order for a quad: (0,0), (1,0), (0,1), (1,1).
    std::vector<unsigned char> b;
    append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
    append<std::uint16_t>(b, {0, 1, 2, 0, 2, 3});
    Quad q;
    q.buffer_uri = "data:application/octet-stream;base64," + base64(b);
    q.indices = "";
    q.primitives = R"([{"attributes": {"POSITION": 0}, "mode": 5}])";  // strip of 4 -> 2 triangles
    q.node = R"({"mesh": 0, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,5,0,1]})";
    auto s = load_gltf(write("strip.gltf", q.json()));
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s->meshes[0].indices.size(), 6u);
    EXPECT_FLOAT_EQ(s->instances[0].transform[3][1], 5.0f);  // column-major translation
    // Both strip triangles wind the same way.
    const auto& m = s->meshes[0];
    for (std::size_t i = 0; i < 6; i += 3) {
        const glm::vec3 n =
            glm::cross(m.vertices[m.indices[i + 1]].position - m.vertices[m.indices[i]].position,
                       m.vertices[m.indices[i + 2]].position - m.vertices[m.indices[i]].position);
        EXPECT_GT(n.z, 0.0f);
    }
}

TEST(Gltf, SparseAndNormalisedAccessors) {
    std::vector<unsigned char> b = quad_buffer();
    append<std::uint8_t>(b,
                         {0, 255, 255, 0, 128, 128, 0, 0});  // 4 normalised u8 UV pairs (offset 60)
    append<std::uint16_t>(b, {2});                           // sparse index (offset 68)
    append<float>(b, {7.0f, 7.0f, 7.0f});                    // sparse value (offset 70)
    Quad q;
    q.buffer_uri = "data:application/octet-stream;base64," + base64(b);
    q.buffer_length = static_cast<int>(b.size());
    q.primitives =
        R"([{"attributes": {"POSITION": 2, "TEXCOORD_0": 3, "NORMAL": 4}, "indices": 1}])";
    std::string json = q.json();
    const std::string extra = R"(,
  {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
   "sparse": {"count": 1, "indices": {"bufferView": 3, "componentType": 5123}, "values": {"bufferView": 4}}},
  {"bufferView": 2, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC2"},
  {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"}]})";
    json.replace(json.rfind("]}"), 2, extra);
    json.replace(
        json.find(R"({"buffer": 0, "byteOffset": 48, "byteLength": 12}])"),
        std::string(R"({"buffer": 0, "byteOffset": 48, "byteLength": 12}])").size(),
        R"({"buffer": 0, "byteOffset": 48, "byteLength": 12}, {"buffer": 0, "byteOffset": 60, "byteLength": 8},
                    {"buffer": 0, "byteOffset": 68, "byteLength": 2}, {"buffer": 0, "byteOffset": 70, "byteLength": 12}])");
    auto s = load_gltf(write("sparse.gltf", json));
    ASSERT_TRUE(s.ok()) << s.error().message;
    const auto& v = s->meshes[0].vertices;
    ASSERT_EQ(v.size(), 4u);
    EXPECT_EQ(v[2].position, glm::vec3(7.0f));              // replaced by the sparse value
    EXPECT_EQ(v[1].position, glm::vec3(1.0f, 0.0f, 0.0f));  // untouched
    EXPECT_NEAR(v[1].uv.x, 1.0f, 1e-6f);                    // 255 -> 1.0
    EXPECT_NEAR(v[2].uv.x, 128.0f / 255.0f, 1e-6f);
}

TEST(Gltf, SamplersMapExactlyAndUndefinedGetsTheDefault) {
    // A 2x2 PNG as a data URI, used through two samplers.
    image::Image px(2, 2, 4, image::PixelType::U8);
    ASSERT_TRUE(image::save_image(dir() / "px.png", px).ok());
    std::ifstream in(dir() / "px.png", std::ios::binary);
    std::vector<unsigned char> png((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
    Quad q;
    q.material = R"(, "material": 0)";
    q.materials =
        R"( "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "baseColorFactor": [0.5, 1, 1, 1]}, "doubleSided": true},
                                   {"pbrMetallicRoughness": {"baseColorTexture": {"index": 1}}}],
  "textures": [{"source": 0, "sampler": 0}, {"source": 0, "sampler": 1}],
  "samplers": [{"magFilter": 9728, "minFilter": 9986, "wrapS": 33648, "wrapT": 33071}, {}],
  "images": [{"uri": "data:image/png;base64,)" +
        base64(png) + R"("}],)";
    q.primitives = R"([{"attributes": {"POSITION": 0}, "indices": 1, "material": 0},
                       {"attributes": {"POSITION": 0}, "indices": 1, "material": 1}])";
    auto s = load_gltf(write("samplers.gltf", q.json()));
    ASSERT_TRUE(s.ok()) << s.error().message;
    ASSERT_EQ(s->textures.size(), 2u);
    const Sampler& a = s->textures[0].sampler;
    EXPECT_EQ(a.mag, Filter::Nearest);
    EXPECT_EQ(a.min, Filter::Nearest);
    EXPECT_EQ(a.mip, MipFilter::Linear);  // NEAREST_MIPMAP_LINEAR
    EXPECT_EQ(a.wrap_s, Wrap::MirroredRepeat);
    EXPECT_EQ(a.wrap_t, Wrap::ClampToEdge);
    EXPECT_EQ(a.max_anisotropy, 1.0f);
    EXPECT_FALSE(a.default_filter);
    const Sampler& b = s->textures[1].sampler;  // undefined: trilinear + the default anisotropy
    EXPECT_EQ(b.min, Filter::Linear);
    EXPECT_EQ(b.mip, MipFilter::Linear);
    EXPECT_TRUE(b.default_filter);
    EXPECT_EQ(s->textures[0].format, image::TexelFormat::Rgba8Srgb);
    EXPECT_TRUE(s->materials[0].double_sided);
    EXPECT_FLOAT_EQ(s->materials[0].base_color.r, 0.5f);
}

// glTF colour is straight alpha: a PNG texel (200, 40, 40, 64), as a file and as a data
// URI, keeps its colour (OpenImageIO premultiplied it to (50, 10, 10) before). The scene
// lists the files it read.
TEST(Gltf, ImagesKeepStraightAlphaAndTheSceneListsItsFiles) {
    image::Image px(2, 2, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 2; ++y) {
        for (std::uint32_t x = 0; x < 2; ++x) {
            px.set(x, y, 0, 200.0f / 255.0f);
            px.set(x, y, 1, 40.0f / 255.0f);
            px.set(x, y, 2, 40.0f / 255.0f);
            px.set(x, y, 3, 64.0f / 255.0f);
        }
    }
    ASSERT_TRUE(image::save_image(dir() / "alpha64.png", px).ok());
    std::ifstream in(dir() / "alpha64.png", std::ios::binary);
    std::vector<unsigned char> png((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
    Quad q;
    q.materials =
        R"( "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}, "alphaMode": "BLEND"},
                                   {"pbrMetallicRoughness": {"baseColorTexture": {"index": 1}}, "alphaMode": "MASK"}],
  "textures": [{"source": 0}, {"source": 1}],
  "images": [{"uri": "alpha64.png"}, {"uri": "data:image/png;base64,)" +
        base64(png) + R"("}],)";
    q.primitives = R"([{"attributes": {"POSITION": 0}, "indices": 1, "material": 0},
                       {"attributes": {"POSITION": 0}, "indices": 1, "material": 1}])";
    const fs::path file = write("alpha.gltf", q.json());
    auto s = load_gltf(file);
    ASSERT_TRUE(s.ok()) << s.error().message;
    ASSERT_EQ(s->textures.size(), 2u);
    for (const Texture& t : s->textures) {
        EXPECT_NEAR(t.pixels.get(1, 1, 0) * 255.0f, 200.0f, 0.01f) << t.name;
        EXPECT_NEAR(t.pixels.get(1, 1, 1) * 255.0f, 40.0f, 0.01f) << t.name;
        EXPECT_NEAR(t.pixels.get(1, 1, 3) * 255.0f, 64.0f, 0.01f) << t.name;
    }
    auto lists = [&](const std::string& name) {
        return std::any_of(s->source_files.begin(), s->source_files.end(),
                           [&](const fs::path& p) { return p.filename() == name; });
    };
    EXPECT_TRUE(lists("alpha.gltf"));
    EXPECT_TRUE(lists("alpha64.png"));
}

TEST(Gltf, NormalMapsGetGeneratedTangents) {
    image::Image px(2, 2, 4, image::PixelType::U8);
    ASSERT_TRUE(image::save_image(dir() / "nm.png", px).ok());
    std::vector<unsigned char> b = quad_buffer();
    append<float>(b, {0, 1, 1, 1, 1, 0, 0, 0});  // TEXCOORD_0 at offset 60
    Quad q;
    q.buffer_uri = "data:application/octet-stream;base64," + base64(b);
    q.buffer_length = static_cast<int>(b.size());
    q.primitives =
        R"([{"attributes": {"POSITION": 0, "TEXCOORD_0": 2}, "indices": 1, "material": 0},
                       {"attributes": {"POSITION": 0}, "indices": 1, "material": 0}])";
    q.materials = R"( "materials": [{"normalTexture": {"index": 0, "scale": 0.5}}],
  "textures": [{"source": 0}], "images": [{"uri": "nm.png"}],)";
    std::string json = q.json();
    json.replace(json.rfind("]}"), 2,
                 R"(, {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"}]})");
    json.replace(
        json.find(R"({"buffer": 0, "byteOffset": 48, "byteLength": 12}])"),
        std::string(R"({"buffer": 0, "byteOffset": 48, "byteLength": 12}])").size(),
        R"({"buffer": 0, "byteOffset": 48, "byteLength": 12}, {"buffer": 0, "byteOffset": 60, "byteLength": 32}])");
    auto s = load_gltf(write("normal_map.gltf", json));
    ASSERT_TRUE(s.ok()) << s.error().message;
    ASSERT_EQ(s->meshes.size(), 2u);
    // With texture coordinates: tangents generated, one per vertex, unit length.
    const Mesh& mapped = s->meshes[0];
    ASSERT_EQ(mapped.tangents.size(), mapped.vertices.size());
    for (const glm::vec4& t : mapped.tangents) {
        EXPECT_NEAR(glm::length(glm::vec3(t)), 1.0f, 1e-5f);
    }
    EXPECT_EQ(s->materials[s->instances[0].material].normal_texture, 0);
    EXPECT_FLOAT_EQ(s->materials[s->instances[0].material].normal_scale, 0.5f);
    EXPECT_EQ(s->textures[0].format, image::TexelFormat::Rgba8Unorm)
        << "normal maps are data, not sRGB";
    // Without texture coordinates the map cannot be used: the primitive gets a plain material.
    EXPECT_EQ(s->materials[s->instances[1].material].normal_texture, -1);
    EXPECT_TRUE(s->meshes[1].tangents.empty());
}

TEST(Gltf, BadInputNamesTheElement) {
    {
        auto s = load_gltf(dir() / "absent.gltf");
        ASSERT_FALSE(s.ok());
        EXPECT_NE(s.error().message.find("absent.gltf: file not found"), std::string::npos);
    }
    {
        auto s = load_gltf(write("invalid.gltf", R"({"asset": {"version": "2.0"}, "scenes": [ )"));
        ASSERT_FALSE(s.ok());
        EXPECT_NE(s.error().message.find("invalid.gltf"), std::string::npos) << s.error().message;
    }
    {
        auto s = load_gltf(write("truncated.glb",
                                 std::string("glTF\x02\x00\x00\x00\xff\x00\x00\x00", 12) + "JSON"));
        ASSERT_FALSE(s.ok());
        EXPECT_NE(s.error().message.find("truncated.glb"), std::string::npos) << s.error().message;
    }
    Quad short_buffer;
    const std::vector<unsigned char> full = quad_buffer();
    short_buffer.buffer_uri = "data:application/octet-stream;base64," +
                              base64(std::vector<unsigned char>(full.begin(), full.begin() + 40));
    short_buffer.buffer_length = 40;
    expect_error(short_buffer, "short_buffer.gltf", "bufferViews[0]");

    Quad bad_accessor;
    bad_accessor.position = "7";
    expect_error(bad_accessor, "bad_accessor.gltf",
                 "meshes[0].primitives[0].attributes.POSITION: accessors[7] does not exist");

    // tinygltf refuses this one itself without naming it; the loader names it.
    Quad bad_indices_accessor;
    bad_indices_accessor.indices = R"("indices": 9,)";
    expect_error(bad_indices_accessor, "bad_indices_accessor.gltf",
                 "meshes[0].primitives[0].indices: accessors[9] does not exist (the file has 2)");

    std::vector<unsigned char> big_index = quad_buffer();
    big_index[48 + 4] = 9;  // indices[2] = 9 with 4 vertices
    Quad bad_index;
    bad_index.buffer_uri = "data:application/octet-stream;base64," + base64(big_index);
    expect_error(bad_index, "bad_index.gltf",
                 "meshes[0].primitives[0].indices: index 9 >= vertex count 4");

    Quad nan;
    nan.buffer_uri = "data:application/octet-stream;base64," +
                     base64(quad_buffer(std::numeric_limits<float>::quiet_NaN()));
    expect_error(nan, "nan.gltf",
                 "meshes[0].primitives[0].attributes.POSITION: element 3 is not finite");

    Quad empty;
    empty.primitives = "[]";
    expect_error(empty, "no_primitives.gltf", "meshes[0]: 'primitives' is missing or empty");

    Quad required;
    required.extra_top =
        R"( "extensionsUsed": ["EXT_mesh_gpu_instancing"], "extensionsRequired": ["EXT_mesh_gpu_instancing"],)";
    expect_error(required, "required_ext.gltf", "extensionsRequired lists EXT_mesh_gpu_instancing");

    Quad missing_image;
    missing_image.material = R"(, "material": 0)";
    missing_image.materials =
        R"( "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}], "images": [{"uri": "no_such_image.png"}],)";
    {
        auto s = load_gltf(write("missing_image.gltf", missing_image.json()));
        ASSERT_FALSE(s.ok());
        EXPECT_NE(s.error().message.find("no_such_image.png"), std::string::npos)
            << s.error().message;
    }
    std::ofstream(dir() / "corrupt.png") << "\x89PNG\r\n\x1a\nnot really";
    Quad corrupt_image = missing_image;
    corrupt_image.materials =
        R"( "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}], "images": [{"uri": "corrupt.png"}],)";
    {
        auto s = load_gltf(write("corrupt_image.gltf", corrupt_image.json()));
        ASSERT_FALSE(s.ok());
        EXPECT_NE(s.error().message.find("images[0]"), std::string::npos) << s.error().message;
    }
    {
        auto s = load_gltf(write("scene_index.gltf", Quad().json()), GltfOptions{3});
        ASSERT_FALSE(s.ok());
        EXPECT_NE(s.error().message.find("scenes[3] does not exist"), std::string::npos)
            << s.error().message;
    }
}

// The project's own test scenes (tests/scenes) through the loader: every material feature,
// light and camera parsed as written.
Scene load_test_scene(const std::string& name) {
    const test_scenes::TestScene* ts = test_scenes::find_test_scene(name);
    EXPECT_NE(ts, nullptr);
    // One folder per test: ctest runs tests in parallel processes.
    const fs::path folder =
        dir() / "scenes" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    auto path = test_scenes::write_test_scene(*ts, folder);
    EXPECT_TRUE(path.ok()) << path.error().message;
    auto s = load_gltf(*path);
    EXPECT_TRUE(s.ok()) << s.error().message;
    return s ? std::move(*s) : Scene{};
}

// Accessor and buffer-view arithmetic at its limits: counts near 2^62, count x stride
// wrapping size_t, byteOffset + byteLength wrapping, strides below the element size. Each
// is refused, naming the element, before anything is allocated or read (they crashed with
// SIGSEGV, std::length_error or std::bad_alloc, or read outside the buffer).
TEST(Gltf, AccessorArithmeticIsCheckedBeforeAllocation) {
    const auto with_accessor = [](const std::string& fields) {
        Quad q;
        q.indices = "";
        q.position = "2";
        std::string json = q.json();
        json.replace(
            json.rfind("]}"), 2,
            R"(, {"bufferView": 0, "componentType": 5126, "type": "VEC3", )" + fields + "}]}");
        return json;
    };
    const std::tuple<const char*, std::string, const char*> cases[] = {
        {"count_2e62.gltf", R"("count": 4611686018427387904)", "do not fit bufferViews[0]"},
        {"count_200m.gltf", R"("count": 200000000)", "do not fit bufferViews[0]"},
        {"offset_wrap.gltf", R"("count": 3, "byteOffset": 18446744073709551612)",
         ".byteOffset: 18446744073709551612 is out of range"},
    };
    for (const auto& [name, fields, message] : cases) {
        auto r = load_gltf(write(name, with_accessor(fields)));
        ASSERT_FALSE(r.ok()) << name;
        EXPECT_NE(r.error().message.find(message), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find("accessors[2]"), std::string::npos) << r.error().message;
    }
    // Without a buffer view nothing backs the count: it is bounded.
    Quad unbacked;
    unbacked.indices = "";
    unbacked.position = "2";
    std::string json = unbacked.json();
    json.replace(json.rfind("]}"), 2,
                 R"(, {"componentType": 5126, "type": "VEC3", "count": 4611686018427387904}]})");
    auto r = load_gltf(write("unbacked.gltf", json));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("without a bufferView"), std::string::npos)
        << r.error().message;
    // A buffer view whose offset + length wraps, and a stride below the element size.
    Quad wrap;
    std::string w = wrap.json();
    const std::string view0 = R"({"buffer": 0, "byteOffset": 0, "byteLength": 48})";
    w.replace(
        w.find(view0), view0.size(),
        R"({"buffer": 0, "byteOffset": 9223372036854775808, "byteLength": 9223372036854775808})");
    r = load_gltf(write("view_wrap.gltf", w));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(
        r.error().message.find("bufferViews[0].byteOffset: 9223372036854775808 is out of range"),
        std::string::npos)
        << r.error().message;
    Quad narrow;
    std::string n = narrow.json();
    n.replace(n.find(view0), view0.size(),
              R"({"buffer": 0, "byteOffset": 0, "byteLength": 48, "byteStride": 4})");
    r = load_gltf(write("narrow_stride.gltf", n));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(
        r.error().message.find("bufferViews[0].byteStride 4 is smaller than its 12-byte elements"),
        std::string::npos)
        << r.error().message;
}

TEST(GltfFeatures, TextureTransformsAndSecondCoordinateSet) {
    const Scene s = load_test_scene("texture_transform");
    ASSERT_EQ(s.materials.size(), 3u);
    const auto& a = s.materials[0].texcoords[kSlotBaseColor];
    EXPECT_EQ(a.offset, glm::vec2(0.5f, 0.0f));
    EXPECT_EQ(a.set, 0);
    const auto& b = s.materials[1].texcoords[kSlotBaseColor];
    EXPECT_NEAR(b.rotation, 1.5707963f, 1e-6f);
    EXPECT_EQ(b.scale, glm::vec2(2.0f));
    // The transform's rows: s' = 2 * (cos r * s + sin r * t), t' = 2 * (-sin r * s + cos r * t).
    const auto rows = b.rows();
    EXPECT_NEAR(rows[0].y, 2.0f, 1e-6f);
    EXPECT_NEAR(rows[1].x, -2.0f, 1e-6f);
    const auto& c = s.materials[2].texcoords[kSlotBaseColor];
    EXPECT_EQ(c.set, 1) << "KHR_texture_transform's texCoord overrides the textureInfo's";
    EXPECT_EQ(c.offset, glm::vec2(0.0f, 0.25f));
    ASSERT_EQ(s.meshes[2].uv1.size(), s.meshes[2].vertices.size());
    EXPECT_EQ(s.meshes[2].uv1[0], glm::vec2(1.0f, 0.0f));
}

TEST(GltfFeatures, VertexColorsFloatAndNormalisedVec3) {
    const Scene s = load_test_scene("vertex_colors");
    ASSERT_EQ(s.meshes.size(), 2u);
    EXPECT_EQ(s.meshes[0].colors[0], glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(s.meshes[1].colors[3], glm::vec4(1, 1, 1, 1)) << "vec3 colours get alpha 1";
    EXPECT_EQ(s.meshes[1].colors[1], glm::vec4(0, 1, 0, 1));
    EXPECT_FALSE(s.materials[0].unlit);
    EXPECT_TRUE(s.materials[1].unlit);
}

TEST(GltfFeatures, EmissionOcclusionAndAlphaModes) {
    const Scene e = load_test_scene("emissive");
    EXPECT_EQ(e.materials[0].emissive, glm::vec3(4.0f, 2.0f, 1.0f))
        << "emissive_strength 4 folded in";
    EXPECT_GE(e.materials[0].emissive_texture, 0);
    EXPECT_EQ(e.textures[e.materials[0].emissive_texture].format, image::TexelFormat::Rgba8Srgb);
    const Scene o = load_test_scene("occlusion");
    EXPECT_FLOAT_EQ(o.materials[0].occlusion_strength, 1.0f);
    EXPECT_FLOAT_EQ(o.materials[1].occlusion_strength, 0.5f);
    EXPECT_EQ(o.textures[o.materials[0].occlusion_texture].format, image::TexelFormat::Rgba8Unorm)
        << "data";
    const Scene a = load_test_scene("alpha_modes");
    EXPECT_EQ(a.materials[0].alpha_mode, AlphaMode::Opaque);
    EXPECT_EQ(a.materials[1].alpha_mode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(a.materials[1].alpha_cutoff, 0.5f);
    EXPECT_EQ(a.materials[2].alpha_mode, AlphaMode::Blend);
}

TEST(GltfFeatures, PunctualLightsReplaceTheDefaultRig) {
    const Scene s = load_test_scene("lights");
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].type, LightType::Point);
    EXPECT_FLOAT_EQ(s.lights[0].range, 2.0f);
    EXPECT_NEAR(glm::length(s.lights[0].position - glm::vec3(-1.0f, 0.5f, 0.5f)), 0.0f, 1e-6f);
    EXPECT_EQ(s.lights[1].type, LightType::Spot);
    EXPECT_FLOAT_EQ(s.lights[1].inner_cone, 0.2f);
    EXPECT_FLOAT_EQ(s.lights[1].outer_cone, 0.45f);
    // Shining down its node's -z turned to -y: the direction towards the light is +y.
    EXPECT_NEAR(s.lights[1].direction.y, 1.0f, 1e-5f);
    EXPECT_NEAR(s.lights[1].intensity, 12.0f, 1e-6f);
    // Without lights in the file: the default key light.
    const Scene d = load_test_scene("base_color");
    ASSERT_EQ(d.lights.size(), 1u);
    EXPECT_EQ(d.lights[0].type, LightType::Directional);
}

TEST(GltfFeatures, PerspectiveAndOrthographicCameras) {
    const Scene s = load_test_scene("cameras");
    ASSERT_EQ(s.cameras.size(), 2u);
    EXPECT_TRUE(s.cameras[0].placed);
    EXPECT_EQ(s.cameras[0].projection, Projection::Perspective);
    EXPECT_NEAR(s.cameras[0].fov_y_deg, 45.8366f, 1e-3f);
    EXPECT_EQ(s.cameras[0].pose.eye, glm::vec3(0.0f, 0.0f, 3.0f));
    EXPECT_NEAR(s.cameras[0].pose.target.z, 2.0f, 1e-6f) << "looks down -z";
    EXPECT_EQ(s.cameras[1].projection, Projection::Orthographic);
    EXPECT_FLOAT_EQ(s.cameras[1].ortho_ymag, 1.3f);
    EXPECT_FLOAT_EQ(s.cameras[1].far_plane, 20.0f);
    // A perspective camera without zfar gets a far plane behind the scene.
    const Scene l = load_test_scene("lights");
    ASSERT_EQ(l.cameras.size(), 1u);
    EXPECT_GT(l.cameras[0].far_plane, glm::length(l.cameras[0].pose.eye - l.bounds().center()));
}

TEST(GltfFeatures, BadMaterialLightAndCameraValuesNameTheElement) {
    Quad q;
    q.material = R"(, "material": 0)";
    q.materials = R"( "materials": [{"alphaMode": "SOMETIMES"}],)";
    expect_error(q, "bad_alpha.gltf",
                 "materials[0].alphaMode: \"SOMETIMES\" is not OPAQUE, MASK or BLEND");
    q.materials =
        R"( "materials": [{"emissiveFactor": [1, 1, 1], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": -2}}}],)";
    expect_error(q, "bad_strength.gltf",
                 "materials[0].extensions.KHR_materials_emissive_strength.emissiveStrength");
    Quad light;
    light.extra_top =
        R"( "extensions": {"KHR_lights_punctual": {"lights": [{"type": "spot", "spot": {"innerConeAngle": 0.5, "outerConeAngle": 0.4}}]}},)";
    light.node = R"({"mesh": 0, "extensions": {"KHR_lights_punctual": {"light": 0}}})";
    expect_error(light, "bad_spot.gltf", "extensions.KHR_lights_punctual.lights[0].spot");
    light.node = R"({"mesh": 0, "extensions": {"KHR_lights_punctual": {"light": 3}}})";
    expect_error(light, "missing_light.gltf",
                 "nodes[0].extensions.KHR_lights_punctual.light: lights[3] does not exist");
    Quad camera;
    camera.extra_top =
        R"( "cameras": [{"type": "perspective", "perspective": {"yfov": 0, "znear": 0.1}}],)";
    camera.node = R"({"mesh": 0, "camera": 0})";
    expect_error(camera, "bad_camera.gltf", "cameras[0].perspective");
    camera.node = R"({"mesh": 0, "camera": 2})";
    expect_error(camera, "missing_camera.gltf", "nodes[0].camera: cameras[2] does not exist");
}

TEST(GltfFeatures, SupportedRequiredExtensionsLoadAndUnknownUsedOnesWarn) {
    Quad q;
    q.extra_top =
        R"( "extensionsUsed": ["KHR_texture_transform", "EXT_unknown_thing"], "extensionsRequired": ["KHR_texture_transform"],)";
    auto s = load_gltf(write("supported_required.gltf", q.json()));
    EXPECT_TRUE(s.ok()) << s.error().message;
}

}  // namespace
}  // namespace texel::scene

namespace texel::scene {
namespace {

// KHR_mesh_quantization: positions as normalized shorts (stride 8), normals as normalized
// bytes (stride 4), texture coordinates as normalized unsigned shorts, undone by the node's
// scale and translation as gltfpack writes them.
TEST(Gltf, QuantizedAttributesDequantizeUnderTheNodeTransform) {
    std::vector<unsigned char> b;
    const std::int16_t p[4][3] = {
        {-32767, -32767, 0}, {32767, -32767, 0}, {32767, 32767, 0}, {-32767, 32767, 0}};
    for (const auto& v : p) {
        append<std::int16_t>(b, {v[0], v[1], v[2], 0});
    }
    for (int i = 0; i < 4; ++i) {
        append<std::int8_t>(b, {0, 0, 127, 0});  // +z, normalized
    }
    append<std::uint16_t>(b, {0, 65535, 65535, 65535, 65535, 0, 0, 0});
    append<std::uint16_t>(b, {0, 1, 2, 0, 2, 3});
    const std::string uri = "data:application/octet-stream;base64," + test_scenes::base64(b);
    const std::string json = R"({"asset": {"version": "2.0"},
 "extensionsUsed": ["KHR_mesh_quantization"], "extensionsRequired": ["KHR_mesh_quantization"],
 "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [{"mesh": 0, "translation": [1, 2, 3], "scale": [0.5, 0.5, 0.5]}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3}]}],
 "buffers": [{"byteLength": )" +
                             std::to_string(b.size()) + R"(, "uri": ")" + uri + R"("}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 32, "byteStride": 8},
                 {"buffer": 0, "byteOffset": 32, "byteLength": 16, "byteStride": 4},
                 {"buffer": 0, "byteOffset": 48, "byteLength": 16},
                 {"buffer": 0, "byteOffset": 64, "byteLength": 12}],
 "accessors": [
  {"bufferView": 0, "componentType": 5122, "normalized": true, "count": 4, "type": "VEC3", "min": [-32767,-32767,0], "max": [32767,32767,0]},
  {"bufferView": 1, "componentType": 5120, "normalized": true, "count": 4, "type": "VEC3"},
  {"bufferView": 2, "componentType": 5123, "normalized": true, "count": 4, "type": "VEC2"},
  {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
    auto s = load_gltf(write("quantized.gltf", json));
    ASSERT_TRUE(s.ok()) << s.error().message;
    ASSERT_EQ(s->meshes.size(), 1u);
    const Mesh& m = s->meshes[0];
    ASSERT_EQ(m.vertices.size(), 4u);
    EXPECT_EQ(m.vertices[2].position, glm::vec3(1.0f, 1.0f, 0.0f));
    EXPECT_EQ(m.vertices[0].normal, glm::vec3(0.0f, 0.0f, 1.0f));
    EXPECT_EQ(m.vertices[1].uv, glm::vec2(1.0f, 1.0f));
    const Bounds w = s->bounds();
    EXPECT_EQ(w.min, glm::vec3(0.5f, 1.5f, 3.0f));
    EXPECT_EQ(w.max, glm::vec3(1.5f, 2.5f, 3.0f));
    // Normals must be normalized signed integers; without the extension none of it loads.
    std::string unnormalized = json;
    unnormalized.replace(unnormalized.find(R"("componentType": 5120, "normalized": true)"),
                         std::string(R"("componentType": 5120, "normalized": true)").size(),
                         R"("componentType": 5120)");
    auto bad = load_gltf(write("quantized_bad_normals.gltf", unnormalized));
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("NORMAL"), std::string::npos) << bad.error().message;
    std::string without = json;
    without.replace(
        without.find(
            R"("extensionsUsed": ["KHR_mesh_quantization"], "extensionsRequired": ["KHR_mesh_quantization"],)"),
        std::string(
            R"("extensionsUsed": ["KHR_mesh_quantization"], "extensionsRequired": ["KHR_mesh_quantization"],)")
            .size(),
        "");
    auto plain = load_gltf(write("quantized_without_extension.gltf", without));
    ASSERT_FALSE(plain.ok());
    EXPECT_NE(plain.error().message.find("without KHR_mesh_quantization"), std::string::npos)
        << plain.error().message;
}

}  // namespace
}  // namespace texel::scene

namespace texel::scene {
namespace {

// KHR_materials_variants: a quad whose default material is red, "blue" and "night" map to
// other materials, "plain" maps nothing (the default stays).
Quad variants_quad() {
    Quad q;
    q.extra_top = R"( "extensionsUsed": ["KHR_materials_variants"],
 "extensions": {"KHR_materials_variants": {"variants": [{"name": "blue"}, {"name": "night"}, {"name": "plain"}]}},)";
    q.materials = R"( "materials": [
  {"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}},
  {"name": "blue", "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 1, 1]}},
  {"name": "dark", "pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.1, 0.1, 1]}}],)";
    q.primitives = R"([{"attributes": {"POSITION": 0}, "indices": 1, "material": 0,
  "extensions": {"KHR_materials_variants": {"mappings": [
    {"material": 1, "variants": [0]}, {"material": 2, "variants": [1]}]}}}])";
    return q;
}

glm::vec4 base_color(const Scene& s) {
    return s.materials[s.instances.at(0).material].base_color;
}

TEST(Gltf, MaterialVariantsSelectByNameAndDefaultToThePrimitivesMaterial) {
    const fs::path file = write("variants.gltf", variants_quad().json());
    auto plain = load_gltf(file);
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    EXPECT_EQ(base_color(*plain), glm::vec4(1, 0, 0, 1));
    for (const auto& [name, colour] : {std::pair{"blue", glm::vec4(0, 0, 1, 1)},
                                       std::pair{"night", glm::vec4(0.1f, 0.1f, 0.1f, 1)},
                                       std::pair{"plain", glm::vec4(1, 0, 0, 1)}}) {
        GltfOptions o;
        o.variant = name;
        auto s = load_gltf(file, o);
        ASSERT_TRUE(s.ok()) << s.error().message;
        EXPECT_EQ(base_color(*s), colour) << name;
    }
    GltfOptions unknown;
    unknown.variant = "summer";
    auto bad = load_gltf(file, unknown);
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find(
                  R"(--variant summer: not one of the file's variants ("blue", "night", "plain"))"),
              std::string::npos)
        << bad.error().message;
    auto none = load_gltf(write("no_variants.gltf", Quad().json()), unknown);
    ASSERT_FALSE(none.ok());
    EXPECT_NE(none.error().message.find("the file has no KHR_materials_variants"),
              std::string::npos);
    // Mappings are checked like every reference.
    Quad broken = variants_quad();
    broken.primitives.replace(broken.primitives.find(R"("variants": [1])"), 15,
                              R"("variants": [7])");
    expect_error(
        broken, "variants_bad_index.gltf",
        "meshes[0].primitives[0].extensions.KHR_materials_variants.mappings[1].variants[0]: 7 "
        "is not one of the file's variants (it has 3)");
    Quad missing = variants_quad();
    missing.primitives.replace(missing.primitives.find(R"("material": 2)"), 13, R"("material": 9)");
    expect_error(missing, "variants_bad_material.gltf", "materials[9] does not exist");
}

}  // namespace
}  // namespace texel::scene

namespace texel::scene {
namespace {

// EXT_texture_webp: the extension's WebP image is the one read; the texture's plain source
// (a PNG here) is the fallback for viewers without WebP.
TEST(Gltf, WebpTexturesReadTheExtensionsImage) {
    image::Image png(2, 2, 4, image::PixelType::U8);
    ASSERT_TRUE(image::save_image(dir() / "fallback.png", png).ok());
    image::Image webp(24, 16, 3, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 16; ++y) {
        for (std::uint32_t x = 0; x < 24; ++x) {
            webp.set(x, y, 0, 0.8f);
            webp.set(x, y, 1, 0.4f);
            webp.set(x, y, 2, 0.2f);
        }
    }
    auto api = image::oiio::api();
    ASSERT_TRUE(api.ok()) << api.error().message;
    ASSERT_TRUE((*api)->write_file(dir() / "colour.webp", webp).ok());
    Quad q;
    q.extra_top =
        R"( "extensionsUsed": ["EXT_texture_webp"], "extensionsRequired": ["EXT_texture_webp"],)";
    q.materials = R"( "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0, "extensions": {"EXT_texture_webp": {"source": 1}}}],
  "images": [{"uri": "fallback.png"}, {"uri": "colour.webp", "mimeType": "image/webp"}],)";
    q.material = R"(, "material": 0)";
    auto s = load_gltf(write("webp.gltf", q.json()));
    ASSERT_TRUE(s.ok()) << s.error().message;
    ASSERT_EQ(s->textures.size(), 1u);
    EXPECT_EQ(s->textures[0].pixels.width(), 24u);
    EXPECT_NEAR(s->textures[0].pixels.get(5, 5, 0), 0.8f, 0.02f);
    EXPECT_NEAR(s->textures[0].pixels.get(5, 5, 2), 0.2f, 0.02f);
    // The extension's source is checked like every reference.
    Quad bad = q;
    bad.materials.replace(bad.materials.find(R"({"source": 1})"), 13, R"({"source": 5})");
    expect_error(bad, "webp_bad_source.gltf",
                 "textures[0].extensions.EXT_texture_webp.source: images[5] does not exist");
}

}  // namespace
}  // namespace texel::scene
