// Baked normal maps on the GPU and through `texel bake-normals`: the coarse sphere with the
// map baked from the fine one renders within its bound of the fine one (and a map read with
// the other green convention does not), and the command's outputs and refusals.

#include <gtest/gtest.h>

#include <cstdio>

#include "gpu/cli_fixture.hpp"
#include "gpu/gpu_fixture.hpp"
#include "image/image_io.hpp"
#include "report/normal_bake.hpp"
#include "scene/primitives.hpp"
#include "scenes/gltf_writer.hpp"

namespace texel::test {
namespace {

// The demo of report/normal_bake.hpp at its defaults: HIGH 20480 triangles, LOW 320 flat
// ones, a 256^2 map, 128^2 renders. Measured on lavapipe: LOW alone 0.028 from HIGH, LOW
// with the map 0.011 (what is left is the silhouette band, where LOW's outline lies inside
// HIGH's and the pixels see other points; the map cannot move them). Bound: 0.016, and at
// most half of LOW's own error. The same map with green flipped (a DirectX-convention
// reader) lights every slope of y the wrong way and must come out worse than the bound.
TEST_F(GpuTest, ABakedMapBringsTheCoarseSphereWithinItsBoundOfTheFine) {
    const report::BakeDemo demo = report::bake_demo(5);
    auto c = report::compare_bake(*m_renderer, demo, 256, 128);
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c->stats.high_triangles, 20480u);
    EXPECT_EQ(c->stats.low_triangles, 320u);
    EXPECT_EQ(c->stats.missed, 0u);
    EXPECT_GT(c->pixels, 128u * 128u / 3);
    std::printf("RMSE against HIGH: LOW %.5f, LOW + map %.5f (%llu pixels)\n", c->rmse_low,
                c->rmse_baked, static_cast<unsigned long long>(c->pixels));
    EXPECT_LT(c->rmse_baked, 0.016);
    EXPECT_LT(c->rmse_baked, 0.5 * c->rmse_low);

    image::Image flipped = c->map;
    for (std::uint32_t y = 0; y < flipped.height(); ++y) {
        for (std::uint32_t x = 0; x < flipped.width(); ++x) {
            flipped.set(x, y, 1, 1.0f - flipped.get(x, y, 1));
        }
    }
    render::RenderSettings settings;
    settings.width = settings.height = 128;
    settings.msaa = 4;
    settings.background = glm::vec4(0.0f);
    auto wrong = m_renderer->render(report::bake_demo_scene(demo.low, &flipped), settings);
    ASSERT_TRUE(wrong.ok()) << wrong.error().message;
    double sum = 0.0;
    std::uint64_t n = 0;
    for (std::uint32_t y = 0; y < 128; ++y) {
        for (std::uint32_t x = 0; x < 128; ++x) {
            if (wrong->ldr.get(x, y, 3) >= 1.0f && c->high.get(x, y, 3) >= 1.0f) {
                for (std::uint32_t ch = 0; ch < 3; ++ch) {
                    const double d = wrong->ldr.get(x, y, ch) - c->high.get(x, y, ch);
                    sum += d * d;
                }
                ++n;
            }
        }
    }
    EXPECT_GT(std::sqrt(sum / (3.0 * n)), 1.5 * c->rmse_baked);
}

// A scene mesh as a glTF file of one primitive (no material), with or without its
// texture coordinates.
std::string write_mesh(const fs::path& dir, const std::string& name, const scene::Mesh& mesh,
                       bool uvs) {
    test_scenes::MeshData d;
    for (const scene::Vertex& v : mesh.vertices) {
        d.positions.push_back(v.position);
        d.normals.push_back(v.normal);
        if (uvs) {
            d.uv0.push_back(v.uv);
        }
    }
    d.indices = mesh.indices;
    test_scenes::GltfWriter writer(dir);
    writer.add_node(R"({"mesh": )" + std::to_string(writer.add_mesh(d, -1, name)) + "}");
    auto path = writer.write(name);
    EXPECT_TRUE(path.ok()) << path.error().message;
    return path->string();
}

class BakeCli : public Cli {
protected:
    void SetUp() override {
        Cli::SetUp();
        const fs::path inputs = m_dir.parent_path() / ("inputs_" + m_dir.filename().string());
        fs::create_directories(inputs);
        m_high = write_mesh(inputs, "high", scene::make_icosphere(1.0f, 4), false);
        scene::Mesh low = scene::make_triangle_atlas(scene::make_icosphere(1.0f, 1), 0.04f);
        scene::set_face_normals(low);
        m_low = write_mesh(inputs, "low", low, true);
        m_bare = write_mesh(inputs, "bare", low, false);
    }
    std::string m_high, m_low, m_bare;
};

TEST_F(BakeCli, WritesAnEightOrSixteenBitMapTheSameEveryRun) {
    auto r = texel(
        {"bake-normals", m_high, m_low, "-o", out("n8.png"), "--size", "64", "--cage", "0.1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + out("n8.png") + " (64x64 normal map, 8-bit)"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("HIGH 5120 triangles, LOW 80"), std::string::npos) << r.out;
    r = texel({"bake-normals", m_high, m_low, "-o", out("n16.png"), "--size", "64", "--cage", "0.1",
               "--bits", "16"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = texel(
        {"bake-normals", m_high, m_low, "-o", out("again.png"), "--size", "64", "--cage", "0.1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(slurp_binary(out("n8.png")), slurp_binary(out("again.png")));
    auto n8 = image::load_image(out("n8.png"));
    auto n16 = image::load_image(out("n16.png"));
    ASSERT_TRUE(n8.ok() && n16.ok());
    EXPECT_EQ(n8->type(), image::PixelType::U8);
    EXPECT_EQ(n16->type(), image::PixelType::U16);
    ASSERT_EQ(n8->channels(), 3u);
    float largest = 0.0f;
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            for (std::uint32_t ch = 0; ch < 3; ++ch) {
                largest = std::max(largest, std::fabs(n8->get(x, y, ch) - n16->get(x, y, ch)));
            }
        }
    }
    EXPECT_LE(largest, 0.5f / 255.0f + 1e-4f);
    EXPECT_GT(largest, 0.0f);  // the 16-bit map holds more than the 8-bit one
}

// The models' textures are never decoded: a HIGH whose texture is garbage bakes alike.
TEST_F(BakeCli, TexturesOfTheModelsAreNotRead) {
    test_scenes::MeshData d;
    const scene::Mesh fine = scene::make_icosphere(1.0f, 4);
    for (const scene::Vertex& v : fine.vertices) {
        d.positions.push_back(v.position);
        d.normals.push_back(v.normal);
        d.uv0.push_back(v.uv);
    }
    d.indices = fine.indices;
    test_scenes::GltfWriter writer(m_dir);
    image::Image pixel(1, 1, 4, image::PixelType::U8);
    auto img = writer.add_image("broken.png", pixel);
    ASSERT_TRUE(img.ok());
    const int material =
        writer.add_material(R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": )" +
                            std::to_string(writer.add_texture(*img, -1)) + "}}}");
    writer.add_node(R"({"mesh": )" + std::to_string(writer.add_mesh(d, material, "fine")) + "}");
    auto textured = writer.write("textured");
    ASSERT_TRUE(textured.ok());
    std::ofstream(m_dir / "broken.png", std::ios::binary) << "not a PNG at all";
    auto a = texel({"bake-normals", textured->string(), m_low, "-o", out("a.png"), "--size", "32",
                    "--cage", "0.1"});
    ASSERT_EQ(a.exit_code, 0) << a.err;
    auto b =
        texel({"bake-normals", m_high, m_low, "-o", out("b.png"), "--size", "32", "--cage", "0.1"});
    ASSERT_EQ(b.exit_code, 0) << b.err;
    EXPECT_EQ(slurp_binary(out("a.png")), slurp_binary(out("b.png")));
    // Rendering the same file does read it, and fails naming it.
    EXPECT_NE(texel({"render", textured->string(), "-o", out("r.png")}).exit_code, 0);
}

TEST_F(BakeCli, BadInputIsRefusedNamingItAndNothingIsWritten) {
    const std::string o = out("n.png");
    expect_failure({"bake-normals", out("missing.gltf"), m_low, "-o", o}, "missing.gltf", 1);
    expect_failure({"bake-normals", m_high, m_bare, "-o", o, "--size", "32"},
                   "no triangle of " + m_bare + " covers a texel", 1);
    expect_failure({"bake-normals", m_high, m_low, "-o", o, "--size", "32", "--uv-set", "1"},
                   m_low + " has no TEXCOORD_1", 1);
    const auto tight =
        expect_failure({"bake-normals", m_high, m_low, "-o", o, "--size", "32", "--cage", "0.001"},
                       "find no surface of " + m_high + " within the cage distance 0.001", 1);
    EXPECT_NE(tight.err.find("a --cage above that reaches it"), std::string::npos) << tight.err;
    expect_failure({"bake-normals", m_high, m_low, "-o", out("n.jpg")},
                   "unsupported output extension '.jpg'", 2);
    expect_failure({"bake-normals", m_high, m_low, "-o", out("n.exr")}, "written as .png", 2);
    expect_failure({"bake-normals", m_high, m_low, "-o", m_low}, "", 2);
    expect_failure({"bake-normals", m_high, m_low, "-o", o, "--size", "8"}, "--size", 2);
    expect_failure({"bake-normals", m_high, m_low, "-o", o, "--bits", "12"}, "--bits", 2);
    expect_failure({"bake-normals", m_high, m_low, "-o", o, "--cage", "nan"}, "--cage", 2);
    expect_failure(
        {"bake-normals", m_high, m_low, "-o", o, "--size", "8192", "--max-memory", "64M"},
        "more than the memory budget", 2);
    expect_no_outputs();
}

}  // namespace
}  // namespace texel::test
