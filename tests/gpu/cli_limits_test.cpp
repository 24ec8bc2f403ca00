// Limits and the memory budget (issue 16): 10^6 triangles, 1000 textures, the largest
// texture side the device allows and a 16384^2 render target each either render or fail
// with one clear message, and --max-memory refuses what would not fit before allocating it.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gpu/cli_fixture.hpp"
#include "image/codecs.hpp"
#include "image/image.hpp"
#include "scenes/gltf_writer.hpp"

namespace texel::test {
namespace {

void write_png(const fs::path& p, std::uint32_t w, std::uint32_t h, std::uint8_t grey) {
    image::Image img(w, h, 4, image::PixelType::U8);
    std::memset(img.data(), grey, img.row_bytes() * h);
    auto png = image::codecs::encode_png(img, p.string());
    ASSERT_TRUE(png) << png.error().message;
    test_scenes::write_file(p, *png);
}

// A textured quad whose one image is side x side.
fs::path textured_quad(const fs::path& dir, std::uint32_t side) {
    fs::create_directories(dir);
    test_scenes::GltfWriter w(dir);
    auto img = w.add_image("big.png", [&] {
        image::Image i(side, side, 4, image::PixelType::U8);
        std::memset(i.data(), 200, i.row_bytes() * side);
        return i;
    }());
    EXPECT_TRUE(img) << img.error().message;
    const int tex = w.add_texture(*img, -1);
    const int mat = w.add_material(R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": )" +
                                   std::to_string(tex) + "}}}");
    w.add_node(R"({"mesh": )" + std::to_string(w.add_mesh(test_scenes::make_quad({1, 1}), mat)) +
               "}");
    auto path = w.write("quad");
    EXPECT_TRUE(path);
    return *path;
}

TEST_F(Cli, MemoryBudgetRefusesBeforeAllocating) {
    // Render targets: 16384^2 with one sample needs about 11.5 GiB.
    expect_render_failure({"builtin:plane", "--size", "16384x16384", "--max-memory", "2G"},
                          "--size 16384x16384: the render targets need 12 GiB, more than the "
                          "memory budget of 2.0 GiB (--max-memory)",
                          2);
    expect_render_failure(
        {"builtin:plane", "--size", "2048x2048", "--msaa", "4", "--max-memory", "256M"},
        "--size 2048x2048 --msaa 4: the render targets need", 2);
    // A texture: 1024^2 RGBA with mips is 5.3 MiB; the quad's geometry a few hundred bytes.
    const fs::path quad = textured_quad(m_dir.parent_path() / "budget_scene", 1024);
    expect_render_failure({quad.string(), "--max-memory", "4M", "--no-cache"},
                          "quad.gltf: images[0] (big.png): its 1024x1024 texels decoded need "
                          "5.3 MiB, which with the ");
    const auto ok = texel({"render", quad.string(), "--max-memory", "64M", "--size", "32x32", "-o",
                           out("ok.png"), "--no-cache"});
    EXPECT_EQ(ok.exit_code, 0) << ok.err;
    for (const char* bad : {"0", "-4G", "lots", "4X"}) {
        expect_render_failure({"builtin:plane", "--max-memory", bad},
                              std::string("--max-memory ") + bad + ": expected a size", 2);
    }
}

TEST_F(Cli, LimitsRenderOrFailClearly) {
    const fs::path dir = m_dir.parent_path() / "limits_scenes";
    fs::create_directories(dir);
    // 10^6 triangles: a 708 x 708 grid of quads (1,002,528 triangles) in an external buffer.
    {
        constexpr std::uint32_t n = 708;
        std::vector<float> pos;
        for (std::uint32_t y = 0; y <= n; ++y) {
            for (std::uint32_t x = 0; x <= n; ++x) {
                pos.insert(pos.end(), {x / float(n) - 0.5f, y / float(n) - 0.5f,
                                       0.05f * std::sin(0.3f * x) * std::cos(0.2f * y)});
            }
        }
        std::vector<std::uint32_t> idx;
        for (std::uint32_t y = 0; y < n; ++y) {
            for (std::uint32_t x = 0; x < n; ++x) {
                const std::uint32_t a = y * (n + 1) + x;
                idx.insert(idx.end(), {a, a + 1, a + n + 2, a, a + n + 2, a + n + 1});
            }
        }
        std::ofstream bin(dir / "grid.bin", std::ios::binary);
        bin.write(reinterpret_cast<const char*>(pos.data()),
                  static_cast<std::streamsize>(pos.size() * 4));
        bin.write(reinterpret_cast<const char*>(idx.data()),
                  static_cast<std::streamsize>(idx.size() * 4));
        bin.close();
        const std::size_t pb = pos.size() * 4, ib = idx.size() * 4;
        nlohmann::json j = {
            {"asset", {{"version", "2.0"}}},
            {"buffers", {{{"uri", "grid.bin"}, {"byteLength", pb + ib}}}},
            {"bufferViews",
             {{{"buffer", 0}, {"byteLength", pb}},
              {{"buffer", 0}, {"byteOffset", pb}, {"byteLength", ib}}}},
            {"accessors",
             {{{"bufferView", 0},
               {"componentType", 5126},
               {"count", pos.size() / 3},
               {"type", "VEC3"},
               {"min", {-0.5, -0.5, -0.05}},
               {"max", {0.5, 0.5, 0.05}}},
              {{"bufferView", 1},
               {"componentType", 5125},
               {"count", idx.size()},
               {"type", "SCALAR"}}}},
            {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
            {"nodes", {{{"mesh", 0}}}},
            {"scenes", {{{"nodes", {0}}}}}};
        std::ofstream(dir / "grid.gltf") << j.dump();
        const auto r = texel({"render", (dir / "grid.gltf").string(), "--size", "64x64", "-o",
                              out("grid.png"), "--stats"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(r.out.find("wrote"), std::string::npos) << r.out;
    }
    // 1000 textures: 1000 quads, each with its own material and 4x4 image.
    {
        test_scenes::GltfWriter w(dir);
        for (int i = 0; i < 1000; ++i) {
            image::Image img(4, 4, 4, image::PixelType::U8);
            std::memset(img.data(), (i * 37) % 256, img.row_bytes() * 4);
            auto index =
                w.add_image(std::string("t").append(std::to_string(i)).append(".png"), img);
            ASSERT_TRUE(index);
            const int mat =
                w.add_material(R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": )" +
                               std::to_string(w.add_texture(*index, -1)) + "}}}");
            const int mesh = w.add_mesh(test_scenes::make_quad({0.45f, 0.45f}), mat);
            w.add_node(R"({"mesh": )" + std::to_string(mesh) + R"(, "translation": [)" +
                       std::to_string(i % 32) + ", " + std::to_string(i / 32) + ", 0]}");
        }
        auto path = w.write("thousand");
        ASSERT_TRUE(path);
        const auto r = texel({"render", path->string(), "--size", "64x64", "-o",
                              out("thousand.png"), "--stats", "--no-cache"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(r.out.find("textures: 1000"), std::string::npos) << r.out;
    }
    // The largest side the device allows (lavapipe's maxImageDimension2D, 16384) loads;
    // one texel more is refused by name.
    write_png(dir / "widest.png", 16384, 4, 90);
    write_png(dir / "too_wide.png", 16385, 4, 90);
    const auto widest =
        texel({"render", "builtin:plane", "--texture", (dir / "widest.png").string(), "--size",
               "32x32", "-o", out("widest.png")});
    EXPECT_EQ(widest.exit_code, 0) << widest.err;
    expect_render_failure({"builtin:plane", "--texture", (dir / "too_wide.png").string()},
                          "too_wide.png: 16385x4 exceeds the largest allowed side of 16384");
}

}  // namespace
}  // namespace texel::test
