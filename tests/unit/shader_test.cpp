#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/paths.hpp"
#include "shader/shader_compiler.hpp"

namespace texel::shader {
namespace {
namespace fs = std::filesystem;

// A private shader tree per test, so edits to it cannot disturb other tests.
class ShaderCompilerTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "shader" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir / "root" / "include");
        write("include/common.glsl", "vec4 common_color() { return vec4(COLOR_VALUE); }\n");
        write("test.frag",
              "#version 460\n"
              "#include <common.glsl>\n"
              "layout(location = 0) out vec4 o;\n"
              "void main() { o = common_color(); }\n");
    }
    void write(const std::string& name, const std::string& text) {
        std::ofstream(m_dir / "root" / name) << text;
    }
    fs::path root() const { return m_dir / "root"; }
    fs::path cache() const { return m_dir / "cache"; }

    fs::path m_dir;
};

TEST_F(ShaderCompilerTest, CompilesWithIncludesAndDefinesToSpirv) {
    ShaderCompiler c(root(), {});
    auto r = c.compile_file("test.frag", {{"COLOR_VALUE", "0.5"}});
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_GE(r->spirv.size(), 5u);
    EXPECT_EQ(r->spirv[0], 0x07230203u);
    EXPECT_EQ(r->spirv[1], 0x00010600u) << "SPIR-V 1.6";
    EXPECT_EQ(r->stage, ShaderStage::Fragment);
}

TEST_F(ShaderCompilerTest, MissingDefineIsAnErrorWithFileLineAndSource) {
    ShaderCompiler c(root(), {});
    auto r = c.compile_file("test.frag");
    ASSERT_FALSE(r.ok());
    const std::string& m = r.error().message;
    EXPECT_EQ(r.error().code, ErrorCode::CompileError);
    EXPECT_NE(m.find("include/common.glsl:1: error:"), std::string::npos) << m;
    EXPECT_NE(m.find("COLOR_VALUE"), std::string::npos) << m;
    EXPECT_NE(m.find("1 | vec4 common_color()"), std::string::npos) << m;
}

TEST_F(ShaderCompilerTest, SyntaxErrorQuotesTheOffendingLine) {
    ShaderCompiler c(root(), {});
    auto r = c.compile_source("broken.vert",
                              "#version 460\nvoid main() {\n  gl_Position = vec4(1.0) +;\n}\n",
                              ShaderStage::Vertex);
    ASSERT_FALSE(r.ok());
    const std::string& m = r.error().message;
    EXPECT_NE(m.find("broken.vert:3: error:"), std::string::npos) << m;
    EXPECT_NE(m.find("3 |   gl_Position = vec4(1.0) +;"), std::string::npos) << m;
}

TEST_F(ShaderCompilerTest, MissingIncludeNamesIt) {
    write("bad.frag", "#version 460\n#include \"nowhere.glsl\"\nvoid main() {}\n");
    ShaderCompiler c(root(), cache());
    auto r = c.compile_file("bad.frag");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("nowhere.glsl"), std::string::npos) << r.error().message;
}

TEST_F(ShaderCompilerTest, MissingFileAndUnknownStageAreErrors) {
    ShaderCompiler c(root(), {});
    EXPECT_EQ(c.compile_file("absent.frag").error().code, ErrorCode::NotFound);
    EXPECT_EQ(c.compile_file("test.txt").error().code, ErrorCode::InvalidArgument);
}

TEST_F(ShaderCompilerTest, CacheHitsUntilAnIncludeOrDefineChanges) {
    ShaderCompiler c(root(), cache());
    const Defines d = {{"COLOR_VALUE", "0.5"}};
    auto first = c.compile_file("test.frag", d);
    ASSERT_TRUE(first.ok()) << first.error().message;
    EXPECT_FALSE(first->cache_hit);
    auto second = c.compile_file("test.frag", d);
    ASSERT_TRUE(second.ok());
    EXPECT_TRUE(second->cache_hit);
    EXPECT_EQ(second->spirv, first->spirv);
    EXPECT_EQ(second->key, first->key);

    auto other_define = c.compile_file("test.frag", {{"COLOR_VALUE", "0.25"}});
    ASSERT_TRUE(other_define.ok());
    EXPECT_FALSE(other_define->cache_hit);
    EXPECT_NE(other_define->key, first->key);

    write("include/common.glsl", "vec4 common_color() { return vec4(COLOR_VALUE * 2.0); }\n");
    auto edited_include = c.compile_file("test.frag", d);
    ASSERT_TRUE(edited_include.ok());
    EXPECT_FALSE(edited_include->cache_hit);
    EXPECT_NE(edited_include->key, first->key);
    EXPECT_EQ(c.stats().compiled, 3u);
    EXPECT_EQ(c.stats().cache_hits, 1u);
}

TEST_F(ShaderCompilerTest, CorruptCacheEntryIsRecompiled) {
    ShaderCompiler c(root(), cache());
    auto first = c.compile_file("test.frag", {{"COLOR_VALUE", "1.0"}});
    ASSERT_TRUE(first.ok());
    std::ofstream(cache() / "spirv" / (first->key + ".spv"), std::ios::trunc) << "garbage";
    auto again = c.compile_file("test.frag", {{"COLOR_VALUE", "1.0"}});
    ASSERT_TRUE(again.ok());
    EXPECT_FALSE(again->cache_hit);
    EXPECT_EQ(again->spirv, first->spirv);
}

// A cache entry cut at a word boundary (its magic intact) or with one byte flipped inside
// is detected by its trailer and compiled again, never handed on.
TEST_F(ShaderCompilerTest, TruncatedOrFlippedCacheEntryIsRecompiled) {
    ShaderCompiler c(root(), cache());
    auto first = c.compile_file("test.frag", {{"COLOR_VALUE", "1.0"}});
    ASSERT_TRUE(first.ok());
    const fs::path file = cache() / "spirv" / (first->key + ".spv");
    const auto size = fs::file_size(file);
    for (int damage = 0; damage < 2; ++damage) {
        if (damage == 0) {
            fs::resize_file(file, (size / 2) & ~std::uintmax_t{3});
        } else {
            std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
            f.seekp(static_cast<std::streamoff>(size / 2));
            f.put('\x5a');
        }
        ShaderCompiler fresh(root(), cache());
        auto again = fresh.compile_file("test.frag", {{"COLOR_VALUE", "1.0"}});
        ASSERT_TRUE(again.ok());
        EXPECT_FALSE(again->cache_hit) << (damage == 0 ? "truncated" : "flipped");
        EXPECT_EQ(again->spirv, first->spirv);
        // It was written back whole: the next compile hits.
        ShaderCompiler next(root(), cache());
        auto hit = next.compile_file("test.frag", {{"COLOR_VALUE", "1.0"}});
        ASSERT_TRUE(hit.ok());
        EXPECT_TRUE(hit->cache_hit);
    }
}

TEST_F(ShaderCompilerTest, DisabledCacheWritesNothing) {
    ShaderCompiler c(root(), {});
    ASSERT_TRUE(c.compile_file("test.frag", {{"COLOR_VALUE", "1.0"}}).ok());
    ASSERT_TRUE(c.compile_file("test.frag", {{"COLOR_VALUE", "1.0"}}).ok());
    EXPECT_EQ(c.stats().cache_hits, 0u);
    EXPECT_FALSE(fs::exists(cache()));
}

TEST(ProjectShaders, EveryShaderAndVariantCompiles) {
    const fs::path dir = paths::shader_dir();
    ASSERT_FALSE(dir.empty()) << "shaders not found next to the test binary";
    ShaderCompiler c(dir, {});
    for (const char* file : {"basic/lit.vert", "post/fullscreen.vert"}) {
        auto r = c.compile_file(file);
        EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    }
    for (const Defines& d : {Defines{}, Defines{{"HAVE_BASE_COLOR_TEXTURE", "1"}}}) {
        auto r = c.compile_file("basic/lit.frag", d);
        EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    }
    for (const char* tm : {"TONEMAP_NONE", "TONEMAP_ACES"}) {
        auto r = c.compile_file("post/tonemap.frag", {{tm, "1"}});
        EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    }
    // The tonemap shader refuses to build without a curve chosen.
    EXPECT_FALSE(c.compile_file("post/tonemap.frag").ok());
}

}  // namespace
}  // namespace texel::shader
