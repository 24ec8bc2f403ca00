// The texel program end to end, run as a child process: success paths, --stats, diff,
// and bad input (clear message, non-zero exit, no output file left behind).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>

#include "gpu/cli_fixture.hpp"
#include "gpu/golden.hpp"
#include "gpu/gpu_fixture.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "image/pyramid.hpp"
#include "scenes/test_scenes.hpp"

namespace texel::test {
namespace {

TEST_F(Cli, DefaultRenderWritesThePngAndSaysWhere) {
    const ProcessResult r = texel({"render", "-o", out("sphere.png"), "--validate"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + out("sphere.png")), std::string::npos) << r.out;
    auto img = image::load_image(out("sphere.png"));
    ASSERT_TRUE(img.ok()) << img.error().message;
    EXPECT_EQ(img->width(), 256u);
    EXPECT_EQ(img->channels(), 3u);
    EXPECT_EQ(r.err.find("validation"), std::string::npos) << r.err;
}

TEST_F(Cli, ExrOutputIsLinearHalf) {
    const ProcessResult r =
        texel({"render", "builtin:cube", "-o", out("cube.exr"), "--size", "64x48", "--validate"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto img = image::load_image(out("cube.exr"));
    ASSERT_TRUE(img.ok()) << img.error().message;
    EXPECT_EQ(img->width(), 64u);
    EXPECT_EQ(img->height(), 48u);
    EXPECT_EQ(img->type(), image::PixelType::F16);
}

TEST_F(Cli, StatsPrintEveryPhase) {
    const ProcessResult r = texel({"render", "-o", out("s.png"), "--stats", "--msaa", "4",
                                   "--validate", "--camera", "orbit:10,20", "--tonemap", "none"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* line :
         {"device: ", "instance creation: ", "device creation: ", "shader compilation: ",
          "shader variants: 4\n", "pipeline creation: ", "pipelines: 1\n",
          "post-process pipelines: 1\n", "upload and mips: ", "textures: 1 (",
          "default anisotropy: ", "  sampler: \"lat_long\": mag linear, min linear, mip linear",
          "draw: ", " ms GPU", "readback: ", "file write: ", "device memory: "}) {
        EXPECT_NE(r.out.find(line), std::string::npos) << "missing '" << line << "' in:\n" << r.out;
    }
}

TEST_F(Cli, SameInvocationGivesIdenticalFiles) {
    ASSERT_EQ(texel({"render", "builtin:plane", "-o", out("a.png"), "--size", "96x64"}).exit_code,
              0);
    ASSERT_EQ(
        texel({"render", "builtin:plane", "-o", out("b.png"), "--size", "96x64", "--no-cache"})
            .exit_code,
        0);
    EXPECT_EQ(*image::load_image(out("a.png")), *image::load_image(out("b.png")));
}

TEST_F(Cli, HelpForProgramAndSubcommands) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"--help"}, {"render", "--help"}, {"diff", "--help"}}) {
        const ProcessResult r = texel(args);
        EXPECT_EQ(r.exit_code, 0);
        EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
    }
    EXPECT_NE(texel({"render", "--help"}).out.find("--msaa"), std::string::npos);
}

TEST_F(Cli, UnknownSceneIsRefused) {
    expect_render_failure({"builtin:teapot"}, "unknown scene 'builtin:teapot'");
}

TEST_F(Cli, BadSceneFilesAreRefused) {
    expect_render_failure({"model.obj"}, "model.obj: not a scene texel reads");
    expect_render_failure({(m_dir / "missing.gltf").string()}, "missing.gltf: file not found");
    // Outside the checked folder, which must hold nothing but the captured output.
    const fs::path broken = m_dir.parent_path() / "broken_scene.gltf";
    std::ofstream(broken) << R"({"asset": {"version": "2.0"}, "scenes": [)";
    expect_render_failure({broken.string()}, "broken_scene.gltf: not valid JSON");
    // Each bad glTF names the file and the element, exits 1 and leaves no image.
    const fs::path truncated = m_dir.parent_path() / "truncated_scene.glb";
    std::ofstream(truncated, std::ios::binary)
        << std::string("glTF\x02\x00\x00\x00\x40\x00\x00\x00", 12);
    expect_render_failure(
        {truncated.string()},
        "truncated_scene.glb: GLB header: length 64 does not match the file's 12 bytes");
    // A valid scene (a project test scene) edited to break one element at a time.
    auto path = test_scenes::write_test_scene(*test_scenes::find_test_scene("base_color"),
                                              m_dir.parent_path() / "bad_scenes");
    ASSERT_TRUE(path.ok());
    const std::string good = slurp(*path);
    auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
        std::string text = good;
        const std::size_t at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
        const fs::path p = path->parent_path() / name;
        std::ofstream(p) << text;
        return p.string();
    };
    expect_render_failure({variant("missing_image.gltf", R"("uri": "quadrants.png")",
                                   R"("uri": "no such image.png")")},
                          "images[0].uri: \"no such image.png\": file not found");
    std::ofstream(path->parent_path() / "corrupt.png") << "\x89PNG\r\n\x1a\nnot an image";
    expect_render_failure(
        {variant("corrupt_image.gltf", R"("uri": "quadrants.png")", R"("uri": "corrupt.png")")},
        "corrupt_image.gltf: images[0] (corrupt.png)");
    expect_render_failure(
        {variant("bad_index.gltf", R"("indices": )", R"("indices": 40, "unused": )")},
        "bad_index.gltf: meshes[0].primitives[0].indices: accessors[40] does not exist (the file "
        "has 4)");
    expect_render_failure(
        {variant(
            "required.gltf", R"("scene": 0,)",
            R"("scene": 0, "extensionsRequired": ["EXT_mesh_gpu_instancing"], "extensionsUsed": ["EXT_mesh_gpu_instancing"],)")},
        "required.gltf: extensionsRequired lists EXT_mesh_gpu_instancing");
}

// The glTF sample models (tests/assets), each rendered with validation on. Pass criteria beyond
// "renders cleanly" come with the PBR work.
class SharedModel : public Cli, public ::testing::WithParamInterface<const char*> {};

TEST_P(SharedModel, RendersWithValidation) {
    const fs::path assets = test_assets_dir();
    const fs::path gltf = assets / "gltf" / GetParam();
    ASSERT_TRUE(fs::exists(gltf)) << gltf;
    const ProcessResult r =
        texel({"render", gltf.string(), "-o", out("model.png"), "--size", "96x96", "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("pipelines: "), std::string::npos);
    if (std::string(GetParam()) == "BoxTextured/BoxTextured.gltf") {
        EXPECT_NE(r.out.find("\npipelines: 1\n"), std::string::npos)
            << "BoxTextured builds exactly one pipeline";
        EXPECT_NE(r.out.find("textures: 1 ("), std::string::npos);
    }
    auto img = image::load_image(out("model.png"));
    ASSERT_TRUE(img.ok());
    // Something was drawn: the centre region is not all background.
    bool drawn = false;
    for (std::uint32_t y = 32; y < 64 && !drawn; ++y) {
        for (std::uint32_t x = 32; x < 64 && !drawn; ++x) {
            drawn =
                img->get(x, y, 0) != img->get(0, 0, 0) || img->get(x, y, 2) != img->get(0, 0, 2);
        }
    }
    EXPECT_TRUE(drawn) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(
    Gltf, SharedModel,
    ::testing::Values(
        "Box/Box.gltf", "BoxTextured/BoxTextured.gltf",
        "BoxTexturedNonPowerOfTwo/BoxTexturedNonPowerOfTwo.gltf",
        "TextureSettingsTest/TextureSettingsTest.gltf", "NormalTangentTest/NormalTangentTest.gltf",
        "TextureTransformTest/TextureTransformTest.gltf", "OrientationTest/OrientationTest.gltf",
        "MultiUVTest/MultiUVTest.gltf", "TextureEncodingTest/TextureEncodingTest.gltf",
        "VertexColorTest/VertexColorTest.gltf", "NegativeScaleTest/NegativeScaleTest.gltf",
        "BoxWithSpaces/Box With Spaces.gltf",
        "MetalRoughSpheresNoTextures/MetalRoughSpheresNoTextures.gltf",
        "DamagedHelmet/DamagedHelmet.gltf", "Avocado/Avocado.gltf", "WaterBottle/WaterBottle.gltf",
        "Suzanne/Suzanne.gltf", "BoxVertexColors/BoxVertexColors.gltf",
        "TextureLinearInterpolationTest/TextureLinearInterpolationTest.gltf", "Cube/Cube.gltf"),
    [](const auto& param_info) {
        std::string n = fs::path(param_info.param).parent_path().string();
        n.erase(std::remove_if(n.begin(), n.end(),
                               [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }),
                n.end());
        return n;
    });

// The HDR environments in tests/assets (the IBL comparisons' lighting) light a model:
// each gives a finite picture of its own.
TEST_F(Cli, AssetEnvironmentsLightAModel) {
    const std::string box =
        (test_assets_dir() / "gltf" / "BoxTextured" / "BoxTextured.gltf").string();
    std::vector<image::Image> pictures;
    for (const char* hdr : {"studio_small_03_1k.hdr", "venice_sunset_1k.hdr"}) {
        const std::string env = (test_assets_dir() / "env" / hdr).string();
        const ProcessResult r = texel({"render", box, "--environment", env, "--size", "48x48",
                                       "--background", "environment", "-o", out("env.png")});
        ASSERT_EQ(r.exit_code, 0) << hdr << ": " << r.err;
        auto img = image::load_image(out("env.png"));
        ASSERT_TRUE(img.ok()) << hdr;
        pictures.push_back(*img);
    }
    EXPECT_GT(image::rmse_rgb(pictures[0], pictures[1]), 0.02) << "the two environments differ";
}

TEST_F(Cli, InvalidSizesAreRefused) {
    expect_render_failure({"--size", "0x0"}, "at least 1", 2);
    expect_render_failure({"--size", "-5x10"}, "positive", 2);
    expect_render_failure({"--size", "banana"}, "--size banana", 2);
    expect_render_failure({"--size", "100000x16"}, "maxImageDimension2D");
}

TEST_F(Cli, UnknownOptionAndBadValuesAreUsageErrors) {
    expect_render_failure({"--frobnicate"}, "--frobnicate", 2);
    expect_render_failure({"--msaa", "3"}, "--msaa", 2);
    expect_render_failure({"--tonemap", "reinhard"}, "--tonemap: unknown tonemap 'reinhard'", 2);
    expect_render_failure({"--camera", "orbit:1"}, "--camera orbit:1", 2);
    expect_render_failure({"--device", "no-such-gpu"}, "no-such-gpu");
    const ProcessResult r = texel({"paint"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_FALSE(r.err.empty());
}

TEST_F(Cli, UnwritableOutputsAreRefusedBeforeRendering) {
    ProcessResult r = texel({"render", "-o", (m_dir / "missing" / "x.png").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
    r = texel({"render", "-o", out("x.jpg")});
    EXPECT_EQ(r.exit_code, 2) << "an extension texel cannot write is a usage error";
    EXPECT_NE(r.err.find("unsupported output extension"), std::string::npos) << r.err;
    fs::create_directories(m_dir / "folder.png");
    r = texel({"render", "-o", out("folder.png")});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("it is a folder"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_directory(m_dir / "folder.png"));
    fs::remove(m_dir / "folder.png");
    expect_no_outputs();
}

TEST_F(Cli, DiffReportsMetricsAndExitsByTolerance) {
    ASSERT_EQ(texel({"render", "-o", out("a.png"), "--size", "64x64"}).exit_code, 0);
    ASSERT_EQ(texel({"render", "-o", out("b.png"), "--size", "64x64", "--exposure", "1"}).exit_code,
              0);
    ProcessResult same = texel({"diff", out("a.png"), out("a.png")});
    EXPECT_EQ(same.exit_code, 0) << same.err;
    EXPECT_NE(same.out.find("PSNR: inf"), std::string::npos) << same.out;
    EXPECT_NE(same.out.find("PASS"), std::string::npos);

    ProcessResult differ =
        texel({"diff", out("a.png"), out("b.png"), "--max-abs", "0.01", "-o", out("d.png")});
    EXPECT_EQ(differ.exit_code, 1);
    for (const char* key :
         {"max abs error:", "mean abs error:", "RMSE:", "PSNR:", "failing pixels:", "FAIL"}) {
        EXPECT_NE(differ.out.find(key), std::string::npos) << key << " in " << differ.out;
    }
    EXPECT_TRUE(fs::exists(out("d.png")));
    EXPECT_EQ(texel({"diff", out("a.png"), out("b.png"), "--max-abs", "1"}).exit_code, 0);
    EXPECT_EQ(
        texel({"diff", out("a.png"), out("b.png"), "--max-abs", "0", "--max-fail-fraction", "1"})
            .exit_code,
        0);
}

TEST_F(Cli, DiffBadInputNamesTheFile) {
    ASSERT_EQ(texel({"render", "-o", out("a.png"), "--size", "32x32"}).exit_code, 0);
    ASSERT_EQ(texel({"render", "-o", out("small.png"), "--size", "16x16"}).exit_code, 0);
    ProcessResult missing = texel({"diff", out("a.png"), out("nope.png")});
    EXPECT_EQ(missing.exit_code, 1);
    EXPECT_NE(missing.err.find("nope.png: file not found"), std::string::npos) << missing.err;
    std::ofstream(out("corrupt.png")) << "definitely not a png";
    ProcessResult corrupt = texel({"diff", out("a.png"), out("corrupt.png")});
    EXPECT_EQ(corrupt.exit_code, 1);
    EXPECT_NE(corrupt.err.find("corrupt.png"), std::string::npos) << corrupt.err;
    ProcessResult shape = texel({"diff", out("a.png"), out("small.png")});
    EXPECT_EQ(shape.exit_code, 1);
    EXPECT_NE(shape.err.find("differ in shape"), std::string::npos) << shape.err;
}

TEST_F(Cli, VerbosePrintsTheChosenDevice) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"-v", "render", "-o", out("v.png"), "--size", "8x8"},
          {"render", "-o", out("v.png"), "--size", "8x8", "--verbose"}}) {
        const ProcessResult r = texel(args);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(r.err.find("device: llvmpipe"), std::string::npos) << r.err;
    }
}

TEST_F(Cli, MissingValidationLayerIsAClearFailure) {
    // An empty explicit-layer path hides the installed layer from the loader.
    fs::create_directories(m_dir / "no_layers");
    const ProcessResult r = texel({"render", "-o", out("x.png"), "--size", "8x8"},
                                  "VK_LAYER_PATH='" + (m_dir / "no_layers").string() + "'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("VK_LAYER_KHRONOS_validation is not installed"), std::string::npos)
        << r.err;
    fs::remove(m_dir / "no_layers");
    expect_no_outputs();
}

TEST_F(Cli, TextureFileAndFilterOptions) {
    // A texture written by texel itself, then used on the plane with a chosen filter.
    ASSERT_EQ(texel({"render", "builtin:cube", "-o", out("tex.png"), "--size", "64x64"}).exit_code,
              0);
    ProcessResult r = texel({"render", "builtin:plane", "-o", out("p.png"), "--size", "64x40",
                             "--texture", out("tex.png"), "--filter", "aniso-4", "--stats"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("textures: 1 (21844)"), std::string::npos) << r.out;  // 64x64 RGBA8 + mips
    r = texel({"render", "builtin:plane", "-o", out("p.png"), "--size", "64x40", "--filter",
               "ripmap", "--stats"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("mips: ripmap (cpu)"), std::string::npos) << r.out;
    EXPECT_NE(
        r.out.find("lit.frag[HAVE_BASE_COLOR_TEXTURE,HAVE_RIPMAP,BASE_COLOR_FILTER=FILTER_RIPMAP]"),
        std::string::npos)
        << r.out;
    for (const char* f : {"tex.png", "p.png"}) {
        fs::remove(out(f));
    }
    expect_render_failure({"--filter", "trilinear"}, "--filter trilinear: unknown", 2);
    expect_render_failure({"--texture", out("missing.png")}, "missing.png: file not found");
    std::ofstream(out("corrupt.jpg")) << "\xff\xd8\xff garbage";
    const ProcessResult bad =
        texel({"render", "-o", out("x.png"), "--texture", out("corrupt.jpg")});
    EXPECT_EQ(bad.exit_code, 1);
    EXPECT_NE(bad.err.find("corrupt.jpg"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(out("x.png")));
}

TEST_F(Cli, UvMappingOptions) {
    ProcessResult r = texel({"render", "builtin:torus", "-o", out("t.png"), "--size", "32x32",
                             "--uv-map", "box", "--uv-method", "centroid"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    r = texel(
        {"render", "builtin:blob", "-o", out("b.png"), "--size", "32x32", "--uv-map", "cylinder"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    // Generated coordinates change the picture.
    ASSERT_EQ(texel({"render", "builtin:blob", "-o", out("n.png"), "--size", "32x32"}).exit_code,
              0);
    EXPECT_NE(*image::load_image(out("b.png")), *image::load_image(out("n.png")));
    fs::remove(out("t.png"));
    fs::remove(out("b.png"));
    fs::remove(out("n.png"));
    expect_render_failure({"--uv-map", "torus"}, "--uv-map: unknown intermediate surface 'torus'",
                          2);
    expect_render_failure({"--uv-map", "sphere", "--uv-method", "normal"},
                          "--uv-method: unknown projection method 'normal'", 2);
    expect_render_failure({"--uv-method", "centroid"}, "--uv-method needs --uv-map", 2);
}

TEST_F(Cli, UvDistortionReportWritesOneRowPerCombination) {
    const ProcessResult r = texel({"report", "uv-distortion", "-o", out("report")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // On a pipe, one plain line per measurement (no carriage return redrawing it), each
    // with the count done, the time and the item.
    EXPECT_NE(r.err.find("[1/36] 0 s, ~"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("[36/36] "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(": torus box centroid\n"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
    // --quiet: none of them.
    const ProcessResult quiet = texel({"report", "uv-distortion", "-o", out("quiet"), "--quiet"});
    ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
    EXPECT_EQ(quiet.err, "");
    std::ifstream csv(out("report") + "/uv_distortion.csv");
    ASSERT_TRUE(csv) << "uv_distortion.csv missing";
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line.rfind("object,intermediate,method,", 0), 0u) << line;
    EXPECT_NE(line.find(",area_median,area_p95,angle_median,angle_p95"), std::string::npos) << line;
    EXPECT_TRUE(fs::exists(out("report") + "/uv_distortion.png")) << "the plot beside the CSV";
    int rows = 0;
    bool cube_box_exact = false;
    std::map<std::string, std::pair<double, double>> blob_p95;  // area, angle
    while (std::getline(csv, line)) {
        ++rows;
        // Near-collapsed triangles move the mean, not the median: torus through the cylinder
        // by object normals has a mean area distortion in the thousands, a median below 2.
        if (line.rfind("torus,cylinder,object-normal,", 0) == 0) {
            std::vector<double> v;
            std::stringstream fields(line);
            std::string f;
            while (std::getline(fields, f, ',')) {
                v.push_back(std::atof(f.c_str()));
            }
            ASSERT_EQ(v.size(), 22u);
            EXPECT_GT(v[6], 100.0) << "area_mean";
            EXPECT_GT(v[19], 0.0) << "cpu_ms_median";  // its CPU time (issue 31)
            EXPECT_LT(v[15], 2.0) << "area_median";
            EXPECT_GE(v[16], v[15]) << "p95 >= median";
        }
        EXPECT_EQ(line.find("nan"), std::string::npos) << line;
        EXPECT_EQ(line.find("inf"), std::string::npos) << line;
        // A cube mapped through a box of its own size is undistorted.
        if (line.rfind("cube,box,intermediate-normal,", 0) == 0) {
            cube_box_exact = line.find(",1.0000,1.0000,1.0000,1.0000,") != std::string::npos;
        }
        if (line.rfind("blob,box,intermediate-normal,", 0) == 0 ||
            line.rfind("blob,box,triplanar:4,", 0) == 0) {
            std::vector<std::string> f;
            std::stringstream fields(line);
            for (std::string x; std::getline(fields, x, ',');) {
                f.push_back(x);
            }
            f.resize(22);
            blob_p95[f[2]] = {std::atof(f[16].c_str()), std::atof(f[18].c_str())};
        }
    }
    EXPECT_EQ(rows, 36 + 12);  // and triplanar at three sharpnesses per object
    // Blending the box's projections stretches the blob's texture less than cutting it:
    // area and angle p95 both lower (measured 1.30 against 2.34, 1.68 against 3.07).
    ASSERT_EQ(blob_p95.size(), 2u);
    EXPECT_LT(blob_p95["triplanar:4"].first, blob_p95["intermediate-normal"].first);
    EXPECT_LT(blob_p95["triplanar:4"].second, blob_p95["intermediate-normal"].second);
    EXPECT_TRUE(cube_box_exact);
    EXPECT_EQ(texel({"report", "nonsense", "-o", out("report")}).exit_code, 2);
}

TEST_F(Cli, FilteringReportWritesCsvAndPlot) {
    // Small and quick; the real report runs at 512x320 with a 16x16 reference.
    const ProcessResult r = texel({"report", "filtering", "-o", out("filtering"), "--size", "96x60",
                                   "--supersample", "8", "--frames", "3", "--validate"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // 2 textures x (20 presets + the reference + 3 interleaved timing rounds), then the
    // magnification section: 2 functions x 4 magnifications x 4 filters + 3 timing rounds.
    EXPECT_NE(r.err.find("[83/83]"), std::string::npos) << "progress line";
    EXPECT_TRUE(fs::exists(out("filtering") + "/filtering.png"));
    EXPECT_TRUE(fs::exists(out("filtering") + "/filtering_magnification.png"));
    EXPECT_TRUE(fs::exists(out("filtering") + "/filtering_magnification.csv"));
    std::ifstream csv(out("filtering") + "/filtering.csv");
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line,
              "texture,setting,same_image_as,rmse,psnr_db,max_abs,gpu_ms_median,gpu_ms_min,"
              "gpu_ms_iqr,wall_ms_median,noisy,texture_bytes,pareto,msaa");
    std::map<std::string, double> rmse;
    int pareto = 0, settings = 0;
    while (std::getline(csv, line)) {
        std::stringstream fields(line);
        std::string texture, setting, same, value;
        std::getline(fields, texture, ',');
        std::getline(fields, setting, ',');
        std::getline(fields, same, ',');
        std::getline(fields, value, ',');
        // A group of bit-identical settings is one row naming the others.
        std::stringstream members(setting + " " + same);
        for (std::string m; members >> m;) {
            rmse[texture + "/" + m] = std::stod(value);
            ++settings;
        }
        pareto += line.find(",yes,") != std::string::npos;
        EXPECT_EQ(line.find("nan"), std::string::npos) << line;
    }
    EXPECT_EQ(settings, 40);  // 20 --filter presets x 2 textures, grouped or not
    EXPECT_GE(pareto, 2);
    // The reference is sound if better filters come closer to it.
    for (const char* t : {"checker", "text"}) {
        const std::string k = t;
        EXPECT_GT(rmse[k + "/point"], rmse[k + "/linear-mipmap-linear"]) << t;
        EXPECT_GT(rmse[k + "/linear-mipmap-linear"], rmse[k + "/aniso-16"]) << t;
        EXPECT_GT(rmse[k + "/aniso-16"], 0.0) << t;
        EXPECT_GT(rmse[k + "/point"], rmse[k + "/ripmap"]) << t;
        EXPECT_GT(rmse[k + "/linear-mipmap-linear"], rmse[k + "/footprint-8"]) << t;
        EXPECT_GE(rmse[k + "/footprint-2"], rmse[k + "/footprint-8"]) << t;
    }
    // The memory claims, each with a verdict.
    std::ifstream mem(out("filtering") + "/filtering_memory.csv");
    std::getline(mem, line);
    EXPECT_EQ(line, "what,claimed_extra,measured_extra,atlas_extra,atlas_waste,verdict");
    int claims = 0;
    while (std::getline(mem, line)) {
        ++claims;
        EXPECT_TRUE(line.find(",confirmed") != std::string::npos ||
                    line.find(",wrong") != std::string::npos)
            << line;
    }
    EXPECT_EQ(claims, 4);
}

TEST_F(Cli, TwoPartMappingSampleMatchesGolden) {
    const ProcessResult r =
        run(std::string(TEXEL_BIN_DIR) + "/two-part-mapping", {"-o", out("tpm.png"), "--validate"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto img = image::load_image(out("tpm.png"));
    ASSERT_TRUE(img.ok()) << img.error().message;
    // 3x3 views of 128^2 plus headers (444x419): a grid needs more than 256^2. Text is
    // rasterised by FreeType, which is deterministic for a given font file.
    expect_image_matches(*img, "samples/two-part-mapping", {2.0f / 255.0f, 0.005});
}

// The texture samples: each renders its contact sheet with validation on and matches its
// golden (sizes above 256^2 because each sheet holds 4 to 25 views).
class SampleGolden : public Cli, public ::testing::WithParamInterface<const char*> {};

TEST_P(SampleGolden, MatchesGolden) {
    const std::string name = GetParam();
    const ProcessResult r =
        run(std::string(TEXEL_BIN_DIR) + "/" + name, {"-o", out("sheet.png"), "--validate"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto img = image::load_image(out("sheet.png"));
    ASSERT_TRUE(img.ok()) << img.error().message;
    expect_image_matches(*img, "samples/" + name, {2.0f / 255.0f, 0.005});
}

TEST_P(SampleGolden, UsageErrorsExitTwoAndHelpZero) {
    const std::string program = std::string(TEXEL_BIN_DIR) + "/" + GetParam();
    EXPECT_EQ(run(program, {"--frobnicate"}).exit_code, 2);
    EXPECT_EQ(run(program, {"--cell", "3"}).exit_code, 2);
    EXPECT_EQ(run(program, {"--help"}).exit_code, 0);
}

INSTANTIATE_TEST_SUITE_P(TextureSamples, SampleGolden,
                         ::testing::Values("magnification", "wrap-modes", "minification",
                                           "environment-mapping", "orange", "image-based-lighting",
                                           "cube-map-uses", "normal-baking"),
                         [](const auto& param_info) {
                             std::string n = param_info.param;
                             std::replace(n.begin(), n.end(), '-', '_');
                             return n;
                         });

TEST_F(Cli, GltfCamerasAndTheAutomaticCamera) {
    const std::string gltf = write_scene(m_dir, "cameras").string();
    ProcessResult r =
        texel({"render", gltf, "-o", out("ortho.png"), "--camera", "1", "--size", "64x64"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = texel({"render", gltf, "-o", out("auto.png"), "--size", "64x64"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = texel({"render", gltf, "-o", out("turned.png"), "--size", "64x64", "--azimuth", "60",
               "--elevation", "-10", "--distance-scale", "1.5", "--fov", "30"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(image::load_image(out("ortho.png"))->bytes().size(), 0u);
    EXPECT_FALSE(*image::load_image(out("auto.png")) == *image::load_image(out("turned.png")));
    EXPECT_FALSE(*image::load_image(out("auto.png")) == *image::load_image(out("ortho.png")));
    fs::remove(out("ortho.png"));
    fs::remove(out("auto.png"));
    fs::remove(out("turned.png"));
    expect_render_failure({gltf, "--camera", "5"}, "--camera 5: cameras.gltf has 2 camera(s)");
    expect_render_failure({gltf, "--camera", "1", "--azimuth", "10"},
                          "cannot be combined with --camera 1", 2);
    expect_render_failure({gltf, "--fov", "0"}, "--fov must be between 1 and 170 degrees", 2);
    expect_render_failure({gltf, "--elevation", "95"}, "--elevation must be between -90 and 90", 2);
    expect_render_failure({gltf, "--distance-scale", "-1"}, "--distance-scale must be above 0", 2);
    expect_render_failure({"builtin:cube", "--camera", "0"}, "--camera 0: cube has 0 camera(s)");
}

TEST_F(Cli, PbrNeutralTonemap) {
    ProcessResult r = texel({"render", "-o", out("neutral.png"), "--tonemap", "pbr-neutral",
                             "--size", "64x64", "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("post/tonemap.frag[TONEMAP_PBR_NEUTRAL]"), std::string::npos) << r.out;
    r = texel({"render", "-o", out("aces.png"), "--size", "64x64"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(*image::load_image(out("neutral.png")) == *image::load_image(out("aces.png")));
    fs::remove(out("neutral.png"));
    fs::remove(out("aces.png"));
    expect_render_failure({"--tonemap", "filmic"},
                          "unknown tonemap 'filmic' (none, aces, pbr-neutral)", 2);
}

TEST_F(Cli, StatsNameEachPipelineAndTheBlendedDraws) {
    const std::string gltf = write_scene(m_dir, "alpha_modes").string();
    const ProcessResult r =
        texel({"render", gltf, "-o", out("alpha.png"), "--size", "64x64", "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("\npipelines: 3\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("  pipeline: PBR|ALPHA_BLEND|IBL\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("  pipeline: BASE_COLOR_TEXTURE|PBR|ALPHA_MASK|IBL\n"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("draws: 4 (2 blended)"), std::string::npos) << r.out;
    // The file has no lights: the loader's stand-in key light is off under image-based light.
    EXPECT_NE(r.out.find("lights: 0"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("stand-in key light is off"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("NORMAL_MAP"), std::string::npos)
        << "no normal-mapping variant without normal maps";
}

TEST_F(Cli, WorksFromAnyWorkingDirectory) {
    const std::string cmd = "cd / && '" + std::string(TEXEL_CLI_PATH) + "' render -o '" +
                            out("cwd.png") + "' --size 16x16 --validate >/dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_TRUE(fs::exists(out("cwd.png")));
}

}  // namespace
}  // namespace texel::test
