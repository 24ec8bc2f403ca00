// texel batch, texel render --turntable and texel bench, run as a user runs them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <cstring>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "gpu/cli_fixture.hpp"
#include "gpu/gpu_fixture.hpp"
#include "image/image_io.hpp"
#include "scenes/ktx2_writer.hpp"

// AddressSanitizer (GCC's macro, clang's feature test), whose quarantine keeps freed memory.
#if defined(__SANITIZE_ADDRESS__)
#define TEXEL_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TEXEL_TEST_ASAN 1
#endif
#endif

namespace texel::test {
namespace {

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream(path) << text;
}

TEST_F(Cli, BatchRunsEveryJobAndReportsTheOneThatFails) {
    write_text(out("jobs.json"), R"([
        {"scene": "builtin:sphere", "output": ")" +
                                     out("a.png") + R"(", "size": "64x64"},
        {"scene": ")" + out("missing.gltf") +
                                     R"(", "output": ")" + out("b.png") + R"("},
        {"scene": "builtin:cube", "output": ")" +
                                     out("c.png") + R"(", "size": "64x48", "msaa": 4}
    ])");
    const auto r = texel({"batch", out("jobs.json")});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    // The failing job: its index, its scene and why.
    EXPECT_NE(r.err.find("job 1 (" + out("missing.gltf") + ") failed"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out("b.png")));
    // Progress for every job, and the others' outputs exactly as texel render writes them.
    EXPECT_NE(r.err.find("[1/3]"), std::string::npos);
    EXPECT_NE(r.err.find("[3/3]"), std::string::npos);
    ASSERT_TRUE(fs::exists(out("a.png")));
    ASSERT_TRUE(fs::exists(out("c.png")));
    ASSERT_EQ(texel({"render", "builtin:cube", "-o", out("c_alone.png"), "--size", "64x48",
                     "--msaa", "4"})
                  .exit_code,
              0);
    EXPECT_EQ(*image::load_image(out("c.png")), *image::load_image(out("c_alone.png")));
}

TEST_F(Cli, BatchSharesOneSceneUploadAcrossItsJobs) {
    write_text(out("jobs.json"), R"([
        {"scene": "builtin:sphere", "output": ")" +
                                     out("a.png") + R"(", "size": "64x64",
         "azimuth": 10},
        {"scene": "builtin:sphere", "output": ")" +
                                     out("b.png") + R"(", "size": "64x64",
         "azimuth": 100, "tonemap": "none"},
        {"scene": "builtin:sphere", "output": ")" +
                                     out("c.exr") + R"(", "size": "32x32"}
    ])");
    const auto r = texel({"batch", out("jobs.json"), "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("scenes loaded: 1, uploads: 1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("jobs: 3 (0 failed)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("job 2: "), std::string::npos) << r.out;
    ASSERT_EQ(texel({"render", "builtin:sphere", "-o", out("b_alone.png"), "--size", "64x64",
                     "--azimuth", "100", "--tonemap", "none"})
                  .exit_code,
              0);
    EXPECT_EQ(*image::load_image(out("b.png")), *image::load_image(out("b_alone.png")));
    EXPECT_NE(*image::load_image(out("a.png")), *image::load_image(out("b.png")));
}

// Jobs on one file that differ in an option that changes the loaded scene (--surface,
// --height-scale) each get their own load, and render as they render alone; jobs that
// differ only in the view share one. The scene cache's key was a hand-kept list of options
// that left the surface options out: the second job drew the first one's surface.
TEST_F(Cli, BatchJobsThatChangeTheSceneDifferentlyEachLoadIt) {
    write_text(out("jobs.json"), R"([
        {"scene": "builtin:blob", "output": ")" +
                                     out("bump.png") + R"(", "size": "64x64", "surface": "bump"},
        {"scene": "builtin:blob", "output": ")" +
                                     out("flat.png") + R"(", "size": "64x64", "surface": "flat"},
        {"scene": "builtin:blob", "output": ")" +
                                     out("flat_turned.png") +
                                     R"(", "size": "64x64", "surface": "flat", "azimuth": 80},
        {"scene": "builtin:blob", "output": ")" +
                                     out("bump_low.png") +
                                     R"(", "size": "64x64", "surface": "bump", "height-scale": 0.01}
    ])");
    const auto r = texel({"batch", out("jobs.json"), "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("scenes loaded: 3, uploads: 3"), std::string::npos) << r.out;
    for (const auto& [name, args] : std::map<std::string, std::vector<std::string>>{
             {"bump", {"--surface", "bump"}},
             {"flat", {"--surface", "flat"}},
             {"flat_turned", {"--surface", "flat", "--azimuth", "80"}},
             {"bump_low", {"--surface", "bump", "--height-scale", "0.01"}}}) {
        std::vector<std::string> alone = {"render", "builtin:blob", "-o", out(name + "_alone.png"),
                                          "--size", "64x64"};
        alone.insert(alone.end(), args.begin(), args.end());
        ASSERT_EQ(texel(alone).exit_code, 0) << name;
        EXPECT_EQ(*image::load_image(out(name + ".png")),
                  *image::load_image(out(name + "_alone.png")))
            << name;
    }
    EXPECT_NE(*image::load_image(out("bump.png")), *image::load_image(out("flat.png")));
}

TEST_F(Cli, BatchJobsWithBadKeysFailAloneAndNameTheJob) {
    write_text(out("jobs.json"), R"([
        {"scene": "builtin:sphere", "output": ")" +
                                     out("a.png") + R"(", "colour": 3},
        {"scene": "builtin:sphere", "output": ")" +
                                     out("b.png") + R"(", "msaa": "four"},
        {"scene": "builtin:sphere"},
        {"scene": "builtin:sphere", "output": ")" +
                                     out("d.png") + R"(", "size": "32x32"}
    ])");
    const auto r = texel({"batch", out("jobs.json")});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("job 0: unknown key \"colour\""), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("job 1: \"msaa\": 'four' is not UINT:{1,4}"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("job 2: \"scene\" and \"output\" are required"), std::string::npos);
    EXPECT_FALSE(fs::exists(out("a.png")));
    EXPECT_FALSE(fs::exists(out("b.png")));
    EXPECT_TRUE(fs::exists(out("d.png")));
}

// Issue 35: a job's output may not name the job list (it rendered over it, exit 0); integer
// keys are range-checked before narrowing ("msaa": 4294967297 wrapped to 1 and rendered);
// a list is bounded and its entries checked before any job is built.
TEST_F(Cli, BatchNeverOverwritesItsJobListAndRangeChecksBeforeNarrowing) {
    const std::string list = out("J.png");
    const std::string text =
        R"([{"scene":"builtin:plane","output":")" + list + R"(","size":"8x8"}])";
    write_text(list, text);
    const auto own = texel({"batch", list});
    EXPECT_EQ(own.exit_code, 1);
    EXPECT_NE(own.err.find("is the job list"), std::string::npos) << own.err;
    EXPECT_EQ(slurp(list), text) << "the job list was written over";

    write_text(out("wrap.json"), R"([
        {"scene": "builtin:plane", "output": ")" +
                                     out("m.png") + R"(", "msaa": 4294967297},
        {"scene": "builtin:plane", "output": ")" +
                                     out("c.png") + R"(", "camera": 4294967296},
        {"scene": "builtin:plane", "output": ")" +
                                     out("f.png") + R"(", "fov": 1e300}
    ])");
    const auto wrap = texel({"batch", out("wrap.json")});
    EXPECT_EQ(wrap.exit_code, 1);
    EXPECT_NE(wrap.err.find("job 0: \"msaa\": '4294967297' is not UINT:{1,4}"), std::string::npos)
        << wrap.err;
    EXPECT_NE(wrap.err.find("--camera 4294967296: expected default, N"), std::string::npos)
        << wrap.err;
    EXPECT_NE(wrap.err.find("job 2: \"fov\" must be a finite number"), std::string::npos)
        << wrap.err;
    for (const char* f : {"m.png", "c.png", "f.png"}) {
        EXPECT_FALSE(fs::exists(out(f))) << f;
    }

    // A million numbers: refused whole, by count, before a job is built.
    std::string numbers = "[";
    for (int i = 0; i < 1000000; ++i) {
        numbers += i ? ",1" : "1";
    }
    write_text(out("numbers.json"), numbers + "]");
    expect_failure({"batch", out("numbers.json")}, "1000000 jobs; a list holds at most 100000", 2);
    write_text(out("mixed.json"),
               R"([{"scene": "builtin:plane", "output": ")" + out("x.png") + R"("}, 7])");
    expect_failure({"batch", out("mixed.json")}, "job 1 is not an object", 2);
    EXPECT_FALSE(fs::exists(out("x.png")));
}

// Issue 35: one model named through different spellings of its path is loaded once, and
// distinct models are each kept only until the last job that uses it: a batch holds one
// scene at a time, so its peak memory does not grow with the number of models.
TEST_F(Cli, BatchKeysScenesByFileAndKeepsEachOnlyUntilItsLastJob) {
    image::Image tex(1024, 1024, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 1024; ++y) {
        for (std::uint32_t x = 0; x < 1024; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                tex.set(x, y, c,
                        c == 3 ? 1.0f : static_cast<float>((x ^ y ^ (c * 77)) & 255) / 255.0f);
            }
        }
    }
    ASSERT_TRUE(image::save_image(out("tex.png"), tex).ok());
    // Names built by appending (GCC 12's -Wrestrict misfires on "literal" + std::string).
    auto numbered = [](const char* prefix, int k, const char* suffix) {
        std::string n(prefix);
        n += std::to_string(k);
        n += suffix;
        return n;
    };
    auto model = [&](int k) {
        const std::string name = numbered("m", k, ".gltf");
        test_scenes::write_unlit_quad(out(name), "tex.png");
        std::string text = slurp(out(name));
        const std::size_t mime = text.find("image/ktx2");
        write_text(out(name), text.substr(0, mime) + "image/png" + text.substr(mime + 10));
        return name;
    };
    auto batch = [&](int models, const std::string& list) {
        std::string jobs = "[";
        for (int k = 0; k < models; ++k) {
            const std::string name = model(k);
            jobs += std::string(k ? "," : "") + R"({"scene": ")" + out(name) + R"(", "output": ")" +
                    out(numbered("o", k, ".png")) +
                    R"(", "size": "16x16", "texture-levels": "all"})";
        }
        write_text(out(list), jobs + "]");
        const auto r = texel({"batch", out(list), "--stats", "--quiet"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return r.out;
    };
    auto number_after = [](const std::string& text, const std::string& what) {
        const std::size_t at = text.find(what);
        return at == std::string::npos ? -1.0 : std::stod(text.substr(at + what.size()));
    };
    const std::string two = batch(2, "two.json"), six = batch(6, "six.json");
    EXPECT_NE(six.find("scenes loaded: 6, uploads: 6, held at once at most: 1"), std::string::npos)
        << six;
    const double peak2 = number_after(two, "peak resident memory: "),
                 peak6 = number_after(six, "peak resident memory: ");
    ASSERT_GT(peak2, 0.0) << two;
    // Each model holds its 1024^2 texture decoded and uploaded (about 10 MiB): kept to the
    // end, six would add some 40 MiB over two. (Not under AddressSanitizer, whose quarantine
    // keeps freed memory resident: there the scene count above is what is checked.)
#ifndef TEXEL_TEST_ASAN
    EXPECT_LT(peak6, peak2 + 15.0) << "MiB: two models " << peak2 << ", six " << peak6;
#else
    (void)peak6;
#endif
    // One file, three spellings of its path: one load.
    const std::string m0 = out("m0.gltf");
    const fs::path dir = fs::path(m0).parent_path();
    std::string jobs = "[";
    const std::vector<std::string> spellings = {m0, (dir / "." / "m0.gltf").string(),
                                                (dir / "." / "." / "m0.gltf").string()};
    for (std::size_t k = 0; k < spellings.size(); ++k) {
        jobs += std::string(k ? "," : "") + R"({"scene": ")" + spellings[k] + R"(", "output": ")" +
                out(numbered("s", static_cast<int>(k), ".png")) + R"(", "size": "16x16"})";
    }
    write_text(out("spellings.json"), jobs + "]");
    const auto r = texel({"batch", out("spellings.json"), "--stats", "--quiet"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("scenes loaded: 1,"), std::string::npos) << r.out;
}

TEST_F(Cli, MalformedJobListsAreUsageErrorsThatWriteNothing) {
    write_text(out("jobs.json"), R"([{"scene": "builtin:sphere", "output": "x.png"},)");
    const std::vector<std::string> args = {"batch", out("jobs.json")};
    expect_failure(args, "jobs.json: not valid JSON", 2);
    write_text(out("jobs.json"), R"({"scene": "builtin:sphere"})");
    expect_failure(args, "the top level must be a list", 2);
    expect_failure({"batch", out("none.json")}, "cannot read the job list", 1);
    expect_failure({"batch", out("none.json")}, "none.json: file not found", 1);
}

TEST_F(Cli, TurntableWritesEvenlySpacedViews) {
    const auto r = texel(
        {"render", "builtin:cube", "--turntable", "3", "-o", out("t_%02d.png"), "--size", "48x48"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* name : {"t_00.png", "t_01.png", "t_02.png"}) {
        EXPECT_TRUE(fs::exists(out(name))) << name;
    }
    // View 1 is 120 degrees on from the default azimuth of 30.
    ASSERT_EQ(texel({"render", "builtin:cube", "--azimuth", "150", "-o", out("one.png"), "--size",
                     "48x48"})
                  .exit_code,
              0);
    EXPECT_EQ(*image::load_image(out("t_01.png")), *image::load_image(out("one.png")));
    EXPECT_NE(*image::load_image(out("t_00.png")), *image::load_image(out("t_01.png")));
}

// Long work on a pipe (the tests read stderr through one): a plain line per finished job
// or view; --quiet keeps only the failures.
TEST_F(Cli, QuietSilencesProgressButNotFailures) {
    write_text(out("jobs_q.json"), R"([
        {"scene": "builtin:sphere", "output": ")" +
                                       out("qa.png") + R"(", "size": "32x32"},
        {"scene": ")" + out("missing.gltf") +
                                       R"(", "output": ")" + out("qb.png") + R"("}
    ])");
    const auto loud = texel({"batch", out("jobs_q.json")});
    EXPECT_NE(loud.err.find("[1/2] job 0 (builtin:sphere) -> "), std::string::npos) << loud.err;
    EXPECT_EQ(loud.err.find('\r'), std::string::npos) << "no redrawn line on a pipe";
    const auto quiet = texel({"batch", out("jobs_q.json"), "--quiet"});
    EXPECT_EQ(quiet.exit_code, 1);
    EXPECT_EQ(quiet.err.find("job 0 (builtin:sphere) ->"), std::string::npos) << quiet.err;
    EXPECT_NE(quiet.err.find("job 1 (" + out("missing.gltf") + ") failed"), std::string::npos)
        << quiet.err;
    const auto views = texel(
        {"render", "builtin:cube", "--turntable", "2", "-o", out("q_%02d.png"), "--size", "32x32"});
    ASSERT_EQ(views.exit_code, 0) << views.err;
    EXPECT_NE(views.err.find("[2/2] view 1 -> " + out("q_01.png")), std::string::npos) << views.err;
    const auto hushed = texel({"render", "builtin:cube", "--turntable", "2", "-o",
                               out("q_%02d.png"), "--size", "32x32", "--quiet"});
    ASSERT_EQ(hushed.exit_code, 0) << hushed.err;
    EXPECT_EQ(hushed.err.find("view 1 ->"), std::string::npos) << hushed.err;
}

TEST_F(Cli, TurntableNeedsAPatternAndTheAutomaticCamera) {
    expect_failure({"render", "builtin:cube", "--turntable", "3", "-o", out("t.png")},
                   "exactly one integer conversion", 2);
    expect_failure({"render", "builtin:cube", "--turntable", "3", "-o", out("t_%s.png")},
                   "one integer conversion", 2);
    expect_failure({"render", "builtin:cube", "--turntable", "3", "--camera", "orbit:0,0", "-o",
                    out("t_%d.png")},
                   "cannot be combined with --camera", 2);
}

TEST_F(Cli, BenchPrintsJsonWithPositiveMedians) {
    const auto r =
        texel({"bench", "builtin:sphere", "--size", "64x64", "--frames", "4", "--warmup", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << r.out;
    EXPECT_EQ(j["frames"], 4);
    EXPECT_EQ(j["wall_ms"]["samples"], 4);
    EXPECT_GT(j["wall_ms"]["median"].get<double>(), 0.0);
    EXPECT_GE(j["wall_ms"]["median"].get<double>(), j["wall_ms"]["min"].get<double>());
    EXPECT_GE(j["wall_ms"]["iqr"].get<double>(), 0.0);
    EXPECT_GT(j["gpu_ms"]["median"].get<double>(), 0.0);
    EXPECT_TRUE(j["passes"].contains("scene"));
    EXPECT_GT(j["first_frame"]["render_ms"].get<double>(), 0.0);
    EXPECT_EQ(j["first_frame"]["pipelines_built"], 2);
}

// --floor: the same view timed with the floor view, and texel's medians as multiples of its.
TEST_F(Cli, BenchFloorTimesTheSameViewAndPrintsTheMultiples) {
    const auto r = texel({"bench", "builtin:sphere", "--size", "64x64", "--frames", "3", "--warmup",
                          "0", "--floor"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << r.out;
    ASSERT_TRUE(j.contains("floor")) << r.out;
    EXPECT_EQ(j["floor"]["wall_ms"]["samples"], 3);
    EXPECT_GT(j["floor"]["gpu_ms"]["median"].get<double>(), 0.0);
    for (const char* pass : {"scene", "tonemap", "readback"}) {
        EXPECT_TRUE(j["floor"]["passes"].contains(pass)) << pass;
        EXPECT_GT(j["over_floor"]["passes"][pass].get<double>(), 0.0) << pass;
    }
    EXPECT_GT(j["over_floor"]["gpu_ms"].get<double>(), 0.0);
    const auto plain =
        texel({"bench", "builtin:sphere", "--size", "64x64", "--frames", "1", "--warmup", "0"});
    ASSERT_EQ(plain.exit_code, 0) << plain.err;
    EXPECT_EQ(plain.out.find("floor"), std::string::npos) << "only with --floor";
}

TEST_F(Cli, StatsPrintOnePassLineEach) {
    const auto r =
        texel({"render", "builtin:sphere", "-o", out("s.png"), "--size", "32x32", "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* pass : {"\npass: scene ", "\npass: tonemap ", "\npass: readback "}) {
        EXPECT_NE(r.out.find(pass), std::string::npos) << pass << " in\n" << r.out;
    }
    EXPECT_NE(r.out.find(" ms\n", r.out.find("\npass: scene ")), std::string::npos);
}

}  // namespace
}  // namespace texel::test

namespace texel::test {
namespace {

TEST_F(Cli, DevicesListTheOptionalFeatures) {
    const auto r = texel({"devices"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("optional features: "), std::string::npos) << r.out;
    // lavapipe has tessellation (level 64) and non-seamless cube maps (LAVAPIPE.md).
    if (r.out.find("llvmpipe") != std::string::npos) {
        EXPECT_NE(r.out.find("tessellation (level 64)"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("non-seamless cube maps,"), std::string::npos) << r.out;
    }
}

}  // namespace
}  // namespace texel::test

namespace texel::test {
namespace {

// The rows of a CSV file (quoted fields may hold commas).
std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> f(1);
        bool quoted = false;
        for (char c : line) {
            if (c == '"') {
                quoted = !quoted;
            } else if (c == ',' && !quoted) {
                f.emplace_back();
            } else {
                f.back() += c;
            }
        }
        rows.push_back(f);
    }
    return rows;
}

// `texel report compressed`: the compressed sample models against their originals, one
// row per texture path and per model; the Draco and quantized Ducks render within their
// tests' bounds of the Duck.
TEST_F(Cli, ReportCompressedMeasuresTheSampleModels) {
    ASSERT_TRUE(fs::exists(test_assets_dir() / "gltf-compressed")) << test_assets_dir();
    const auto r = texel({"report", "compressed", "--quick", "-o", out("compressed"), "--validate"},
                         "TEXEL_ASSETS_DIR='" + test_assets_dir().string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string textures = slurp(out("compressed") + "/compressed_textures.csv");
    const std::string geometry = slurp(out("compressed") + "/compressed_geometry.csv");
    EXPECT_EQ(std::count(textures.begin(), textures.end(), '\n'), 13) << textures;
    // The BC7 rows: a quarter of the RGBA8 rows' GPU bytes, within the encoder's error.
    for (std::size_t at = textures.find("BC7"); at != std::string::npos;
         at = textures.find("BC7", at + 1)) {
        const std::size_t begin = textures.rfind('\n', at) + 1;
        const std::string line = textures.substr(begin, textures.find('\n', at) - begin);
        EXPECT_LT(std::stod(line.substr(line.rfind(',') + 1)), 3.0) << line;
        EXPECT_NE(line.find(",5592432,"), std::string::npos) << line;
    }
    EXPECT_EQ(std::count(geometry.begin(), geometry.end(), '\n'), 6) << geometry;
    EXPECT_TRUE(fs::exists(out("compressed") + "/compressed.png"));
    for (const char* model : {"Duck-Draco,", "Duck-Quantized,"}) {
        const std::size_t at = geometry.find(model);
        ASSERT_NE(at, std::string::npos) << geometry;
        const std::string line = geometry.substr(at, geometry.find('\n', at) - at);
        const double rmse = std::stod(line.substr(line.rfind(',') + 1));
        EXPECT_LT(rmse, 0.02) << line;
    }
}

// Every image and table the report page links to is in its folder: at least fourteen
// plots, each texture's reference and settings.
void expect_links_present(const std::string& dir, const std::string& html) {
    // Every image and table the page links to is in the folder.
    std::size_t images = 0;
    for (const char* attr : {"src=\"", "href=\""}) {
        for (std::size_t at = html.find(attr); at != std::string::npos;
             at = html.find(attr, at + 1)) {
            const std::size_t start = at + std::strlen(attr);
            const std::string link = html.substr(start, html.find('"', start) - start);
            if (link.empty() || link[0] == '#') {
                continue;
            }
            images += attr[0] == 's';
            EXPECT_TRUE(fs::exists(dir + "/" + link)) << link;
        }
    }
    EXPECT_GE(images, 14u + 2u * 12u);  // fourteen plots, each texture's reference and settings
}

void expect_magnification_order(const std::string& dir) {
    // Magnification against the exact band-limited functions (issue 31): at every
    // magnification, Catmull-Rom (interpolating, cubic) beats bilinear, which beats nearest;
    // the B-spline (approximating: it blurs the samples) is worse than Catmull-Rom.
    const auto magnified = csv_rows(dir + "/filtering/filtering_magnification.csv");
    ASSERT_EQ(magnified.size(), 1u + 2u * 4u * 4u);
    for (std::size_t i = 1; i + 3 < magnified.size(); i += 4) {
        const std::string what = magnified[i][0] + " " + magnified[i][1] + "x";
        ASSERT_EQ(magnified[i][2], "point") << what;
        const double point = std::stod(magnified[i][3]), bilinear = std::stod(magnified[i + 1][3]),
                     bspline = std::stod(magnified[i + 2][3]),
                     catmull = std::stod(magnified[i + 3][3]);
        EXPECT_LT(catmull, bilinear) << what;
        EXPECT_LT(bilinear, point) << what;
        EXPECT_LT(catmull, bspline) << what;
        EXPECT_GT(catmull, 0.0) << what;
    }
}

void expect_temporal_flicker(const std::string& dir) {
    // Temporal flicker (issue 31): point sampling shimmers along the dolly where trilinear
    // does not (measured 0.17 against 0.043); every parallax search holds still better than
    // the flat surface does against true geometry (0.072 against 0.107).
    const auto temporal = csv_rows(dir + "/temporal/temporal.csv");
    auto temporal_row = [&](const std::string& part, const std::string& setting) {
        for (const auto& row : temporal) {
            if (row.size() > 4 && row[0] == part && row[1] == setting) {
                return std::pair{std::stod(row[3]), std::stod(row[4])};
            }
        }
        ADD_FAILURE() << "no temporal row " << part << " " << setting;
        return std::pair{0.0, 0.0};
    };
    EXPECT_GT(temporal_row("filters", "point").first,
              2.0 * temporal_row("filters", "linear-mipmap-linear").first);
    for (const char* m : {"steep 32", "occlusion 32", "relief 16"}) {
        EXPECT_LT(temporal_row("parallax", m).second, 0.8 * temporal_row("parallax", "flat").second)
            << m;
    }
}

// texel report materials: the clear coat's split sum is never further from the exact
// integral than the Khronos renderer's prefiltered x F(n.v) (1 %), and at roughness 1 seen
// head-on the latter is more than half off where the split sum is within 10 %; every
// module's cost row was timed.
void expect_material_lobes(const std::string& dir) {
    const auto rows = csv_rows(dir + "/materials/materials_lobes.csv");
    ASSERT_EQ(rows[0][5], "relative_rmse");
    std::map<std::pair<std::string, std::string>, double> khronos, split;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const double e = std::stod(rows[i][5]);
        EXPECT_TRUE(std::isfinite(e)) << rows[i][0];
        if (rows[i][0].rfind("clearcoat, prefiltered", 0) == 0) {
            khronos[{rows[i][1], rows[i][2]}] = e;
        } else if (rows[i][0].rfind("clearcoat, split sum", 0) == 0) {
            split[{rows[i][1], rows[i][2]}] = e;
        }
    }
    ASSERT_FALSE(split.empty());
    for (const auto& [at, e] : split) {
        // Alike where the lobe is a mirror (A + B is then 1 and F0 A close to F(n.v)).
        EXPECT_LE(e, 1.01 * khronos.at(at)) << "roughness " << at.first << ", n.v " << at.second;
    }
    EXPECT_LT(split.at({"1", "1"}), 0.1);
    EXPECT_GT(khronos.at({"1", "1"}), 0.5);
    const auto cost = csv_rows(dir + "/materials/materials_cost.csv");
    EXPECT_EQ(cost.size(), 9u);
}

// texel report scale's texture files: only the levels a view samples are uploaded, so a
// quad seen 64 pixels wide uploads as much from a 1024^2 file as from a 256^2 one, and seen
// across the view more; every single shot took time.
void expect_scale_files(const std::string& dir) {
    std::map<std::string, double> memory;
    for (const auto& row : csv_rows(dir + "/scale/scale.csv")) {
        if (row.size() == 11 && row[0].rfind("texture file side", 0) == 0) {
            memory[row[0] + " " + row[1]] = std::stod(row[10]);
            EXPECT_GT(std::stod(row[8]), 0.0) << row[0] << " cold";
            EXPECT_GT(std::stod(row[9]), 0.0) << row[0] << " warm";
        }
    }
    ASSERT_EQ(memory.size(), 4u);
    const double far_small = memory["texture file side, seen at 64 px 65536"];
    EXPECT_GT(far_small, 0.0);
    EXPECT_EQ(memory["texture file side, seen at 64 px 1048576"], far_small);
    EXPECT_GT(memory["texture file side, full view 1048576"],
              2.0 * memory["texture file side, full view 65536"]);
}

void expect_environment_rows(const std::string& dir) {
    // Every environment method has a finite, positive error against the traced reference,
    // and the box proxy beats the plain static cube away from the capture point.
    const auto env = csv_rows(dir + "/environment/environment_methods.csv");
    ASSERT_GE(env.size(), 1u + 4u * 2u + 1u);
    for (std::size_t i = 1; i + 1 < env.size(); ++i) {
        const double e = std::stod(env[i][2]);
        EXPECT_TRUE(std::isfinite(e) && e > 0.0) << env[i][0] << " " << env[i][1];
    }
    // Times: --quick's are marked noisy (one or two frames), the traced row's GPU time is
    // empty (not measured), never 0.
    for (std::size_t i = 1; i < env.size(); ++i) {
        ASSERT_EQ(env[i].size(), 8u) << env[i][0];
        EXPECT_EQ(env[i][7], "yes") << env[i][0] << " " << env[i][1];
        if (env[i][0] == "traced") {
            EXPECT_EQ(env[i][6], "") << "traced frame_gpu_ms";
        } else {
            EXPECT_GT(std::stod(env[i][6]), 0.0) << env[i][0] << " " << env[i][1];
        }
    }
    const auto parallax = csv_rows(dir + "/environment/environment_parallax.csv");
    ASSERT_EQ(parallax.size(), 1u + 3u * 2u);
    EXPECT_LT(std::stod(parallax[5][2]), std::stod(parallax[4][2])) << "proxy vs cube at d/D 0.5";
}

void expect_parallax_convergence(const std::string& dir) {
    // The parallax searches converge on the exact hit of the tile field (issue 31: the
    // reference used half the height scale, and they levelled off at 0.18 texels): steep
    // falls with steps, occlusion and relief end within 0.05 texels (the ramp test's floor
    // of 0.02 from the RGBA16F coordinates, plus the tiles' step edges).
    const auto surface = csv_rows(dir + "/surface/surface.csv");
    std::map<std::string, double> hit;
    for (const auto& row : surface) {
        if (row.size() > 4 && row[1] == "steps") {
            hit[row[0] + " " + row[2]] = std::stod(row[4]);
        }
    }
    ASSERT_EQ(hit.size(), 6u);
    EXPECT_GT(hit["steep 4"], 2.0 * hit["steep 32"]);
    for (const char* converged : {"steep 32", "occlusion 32", "relief 32"}) {
        EXPECT_LT(hit[converged], std::string(converged) == "steep 32" ? 0.12 : 0.05) << converged;
    }
}

TEST_F(Cli, ReportAllQuickWritesOneSelfContainedFolder) {
    const auto r = texel({"report", "all", "--quick", "-o", out("all"), "--validate"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("report 12 of 12: scale"), std::string::npos) << "progress";
    const std::string html = slurp(out("all") + "/index.html");
    for (const char* id :
         {"id=\"filtering\"", "id=\"uv-distortion\"", "id=\"environment\"", "id=\"surface\"",
          "id=\"temporal\"", "id=\"ibl\"", "id=\"highlights\"", "id=\"materials\"",
          "id=\"stability\"", "id=\"bake-normals\"", "id=\"tess-surface\"", "id=\"scale\""}) {
        EXPECT_NE(html.find(id), std::string::npos) << id;
    }
    expect_links_present(out("all"), html);
    // Every CSV parses into rows as wide as its header.
    for (const char* csv : {"filtering/filtering.csv",
                            "filtering/filtering_memory.csv",
                            "filtering/filtering_magnification.csv",
                            "uv-distortion/uv_distortion.csv",
                            "stability/stability.csv",
                            "environment/environment_methods.csv",
                            "environment/environment_parallax.csv",
                            "environment/environment_seams.csv",
                            "surface/surface.csv",
                            "ibl/ibl_roughness.csv",
                            "ibl/ibl_samples.csv",
                            "ibl/ibl_clamp.csv",
                            "ibl/ibl_diffuse.csv",
                            "highlights/highlights_error.csv",
                            "highlights/highlights_time.csv",
                            "materials/materials_lobes.csv",
                            "materials/materials_cost.csv",
                            "bake-normals/bake_normals.csv",
                            "tess-surface/tess_surface.csv",
                            "tess-surface/tess_surface_cracks.csv",
                            "scale/scale.csv",
                            "scale/scale_slopes.csv"}) {
        const auto rows = csv_rows(out("all") + "/" + csv);
        ASSERT_GT(rows.size(), 1u) << csv;
        for (const auto& row : rows) {
            EXPECT_EQ(row.size(), rows[0].size()) << csv;
        }
    }
    // The reference beats every setting; every stiff case passes.
    const auto filtering = csv_rows(out("all") + "/filtering/filtering.csv");
    for (std::size_t i = 1; i < filtering.size(); ++i) {
        EXPECT_GT(std::stod(filtering[i][3]), 0.0) << filtering[i][1];
    }
    expect_magnification_order(out("all"));
    expect_temporal_flicker(out("all"));
    // The projectors against the traced projection: every setting within RMSE 0.05.
    const auto projector = csv_rows(out("all") + "/highlights/projector.csv");
    ASSERT_EQ(projector.size(), 1u + 4u + 4u + 2u);
    for (std::size_t i = 1; i < projector.size(); ++i) {
        EXPECT_LT(std::stod(projector[i][3]), 0.05) << projector[i][0];
    }
    expect_environment_rows(out("all"));
    expect_scale_files(out("all"));
    expect_material_lobes(out("all"));
    expect_parallax_convergence(out("all"));
    const auto stability = csv_rows(out("all") + "/stability/stability.csv");
    EXPECT_GE(stability.size(), 91u);
    ASSERT_EQ(stability[0][2], "expected");
    ASSERT_EQ(stability[0][7], "passed");
    for (std::size_t i = 1; i < stability.size(); ++i) {
        EXPECT_EQ(stability[i][7], "yes") << stability[i][0];
        EXPECT_FALSE(stability[i][2].empty()) << stability[i][0];
    }
    // Deterministic: the same errors again (times differ).
    const auto again = texel({"report", "filtering", "-o", out("again"), "--size", "128x80",
                              "--supersample", "4", "--frames", "3"});
    ASSERT_EQ(again.exit_code, 0) << again.err;
    const auto second = csv_rows(out("again") + "/filtering.csv");
    ASSERT_EQ(second.size(), filtering.size());
    for (std::size_t i = 1; i < filtering.size(); ++i) {
        EXPECT_EQ(second[i][3], filtering[i][3]) << filtering[i][1];
    }
}

}  // namespace
}  // namespace texel::test
