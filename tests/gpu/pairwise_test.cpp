// The pairwise option matrix (issue 29): every pair of values of any two of the options
// people combine appears in at least one render - a covering array, not the full product -
// and every render checks what must hold whatever the combination:
//   - exit 0, or a refusal listed in kRefusals with its exit code and message (and then
//     nothing written); validation is on, so a validation message fails the render;
//   - no NaN or Inf in the picture (rendered to EXR: the linear image as computed);
//   - options visibly change the picture: --texture with a solid magenta image makes every
//     drawn pixel magenta-dominated, --background colour and transparent are exact where
//     nothing is drawn;
//   - --texture-levels view equals all, a warm cache equals the cold one, `texel batch`
//     equals `texel render`, bit for bit.
// A failing row prints the full command that reproduces it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <glm/glm.hpp>

#include <nlohmann/json.hpp>
#include "gpu/cli_fixture.hpp"

#include "image/image_io.hpp"
#include "scenes/ktx2_writer.hpp"

namespace texel::test {
namespace {

const fs::path kSource = fs::path(TEXEL_SOURCE_DIR);

// The dimensions and their values, in this order.
enum Dim {
    kScene,
    kTexture,
    kLevels,
    kCache,
    kMips,
    kFilter,
    kEnv,
    kIbl,
    kBackground,
    kSurface,
    kHighlights,
    kProjector,
    kMsaa,
    kTurntable,
    kUvMap,
    kDims
};
const std::vector<std::vector<std::string>> kValues = {
    {"builtin", "gltf-png", "gltf-basis", "gltf-draco", "batch"},
    {"own", "solid"},
    {"view", "all"},
    {"cold", "warm", "no-cache"},
    {"cpu", "blit"},
    {"default", "bilinear", "ripmap", "catmull-rom"},
    {"none", "cube", "dynamic", "traced"},
    {"on", "off"},
    {"scene", "colour", "transparent", "environment"},
    {"none", "bump"},
    {"direct", "cube:32"},
    {"none", "spot"},
    {"1", "4"},
    {"none", "2"},
    {"none", "triplanar"}};
const char* kDimNames[kDims] = {"scene",        "--texture",   "--texture-levels", "cache",
                                "--mips",       "--filter",    "--env-method",     "--ibl",
                                "--background", "--surface",   "--highlights",     "--projector",
                                "--msaa",       "--turntable", "--uv-map"};

using Row = std::array<int, kDims>;

// Combinations texel refuses, each with its exit code, the message it prints and why.
// The matrix gives each refused pair a row of its own and checks the refusal.
struct Refusal {
    Dim a;
    std::string a_value;
    Dim b;
    std::string b_value;
    int exit_code;
    std::string message;
    std::string reason;
};
const std::vector<Refusal> kRefusals = {
    {kBackground, "environment", kEnv, "none", 2,
     "--background environment needs --environment FILE", "there is no environment to show"},
    {kEnv, "traced", kMsaa, "4", 2, "--env-method traced traces one ray per pixel centre",
     "the reference is one ray per pixel centre; --trace-samples supersamples it"},
    {kEnv, "traced", kScene, "gltf-png", 2, "the traced reference shades unlit, Blinn-Phong",
     "the reference does not evaluate metallic-roughness materials"},
    {kEnv, "traced", kScene, "gltf-draco", 2, "the traced reference shades unlit, Blinn-Phong",
     "the reference does not evaluate metallic-roughness materials"},
    {kEnv, "traced", kSurface, "bump", 2, "--env-method traced does not trace --surface",
     "the reference traces the base surface only"},
    {kSurface, "bump", kScene, "gltf-basis", 1, "has only unlit materials",
     "unlit materials (the Basis quad's) have no surface detail"},
    {kUvMap, "triplanar", kSurface, "bump", 2, "cannot be combined with --surface bump",
     "triplanar reads three sets of coordinates; the surface modes differentiate one"},
    {kUvMap, "triplanar", kEnv, "traced", 2, "cannot be combined with --env-method traced",
     "the traced reference reads the mesh's own coordinates"},
};

// Pairs the test cannot express (not refusals of texel's): a job list has no turntable key
// (it lists each view). A batch row's scene is the PNG glTF.
const Refusal* refusal_of(const Row& r) {
    for (const Refusal& f : kRefusals) {
        const std::string& a = kValues[f.a][r[f.a]];
        const std::string& b = kValues[f.b][r[f.b]];
        std::string scene = kValues[kScene][r[kScene]];
        // A batch row renders the PNG glTF: it is refused as that scene is.
        auto same = [&](Dim d, const std::string& v, const std::string& want) {
            return v == want || (d == kScene && v == "batch" && want == "gltf-png");
        };
        if (same(f.a, a, f.a_value) && same(f.b, b, f.b_value)) {
            return &f;
        }
    }
    return nullptr;
}

bool refused_pair(int da, int va, int db, int vb) {
    for (const Refusal& f : kRefusals) {
        auto is = [&](Dim d, const std::string& v, int dim, int value) {
            return d == dim &&
                   (kValues[dim][value] == v ||
                    (dim == kScene && kValues[dim][value] == "batch" && v == "gltf-png"));
        };
        if ((is(f.a, f.a_value, da, va) && is(f.b, f.b_value, db, vb)) ||
            (is(f.a, f.a_value, db, vb) && is(f.b, f.b_value, da, va))) {
            return true;
        }
    }
    return da != db && ((da == kScene && kValues[da][va] == "batch" && db == kTurntable &&
                         kValues[db][vb] == "2") ||
                        (db == kScene && kValues[db][vb] == "batch" && da == kTurntable &&
                         kValues[da][va] == "2"));
}

// A covering array by the greedy method (AETG-like, deterministic): each row starts from
// the first pair not yet covered and fills the other dimensions with the value that
// covers most uncovered pairs while the row stays valid (not refused, expressible).
std::vector<Row> covering_rows() {
    std::set<std::array<int, 4>> uncovered;
    for (int a = 0; a < kDims; ++a) {
        for (int b = a + 1; b < kDims; ++b) {
            for (int va = 0; va < static_cast<int>(kValues[a].size()); ++va) {
                for (int vb = 0; vb < static_cast<int>(kValues[b].size()); ++vb) {
                    if (!refused_pair(a, va, b, vb)) {
                        uncovered.insert({a, va, b, vb});
                    }
                }
            }
        }
    }
    std::vector<Row> rows;
    while (!uncovered.empty()) {
        const auto seed = *uncovered.begin();
        Row row;
        std::array<bool, kDims> fixed{};
        row.fill(0);
        row[seed[0]] = seed[1];
        row[seed[2]] = seed[3];
        fixed[seed[0]] = fixed[seed[2]] = true;
        for (int d = 0; d < kDims; ++d) {
            if (fixed[d]) {
                continue;
            }
            int best = -1, best_gain = -1;
            for (int v = 0; v < static_cast<int>(kValues[d].size()); ++v) {
                bool ok = true;
                int gain = 0;
                for (int e = 0; e < kDims; ++e) {
                    if (e == d || !fixed[e]) {
                        continue;
                    }
                    if (refused_pair(d, v, e, row[e])) {
                        ok = false;
                        break;
                    }
                    const std::array<int, 4> p = d < e ? std::array<int, 4>{d, v, e, row[e]}
                                                       : std::array<int, 4>{e, row[e], d, v};
                    gain += uncovered.count(p) ? 1 : 0;
                }
                if (ok && gain > best_gain) {
                    best = v;
                    best_gain = gain;
                }
            }
            row[d] = best < 0 ? 0 : best;
            fixed[d] = true;
        }
        for (int a = 0; a < kDims; ++a) {
            for (int b = a + 1; b < kDims; ++b) {
                uncovered.erase({a, row[a], b, row[b]});
            }
        }
        uncovered.erase(seed);  // always progresses, even if the seed's row was constrained
        rows.push_back(row);
    }
    // One row per refusal: its pair on the first valid row's other values.
    for (const Refusal& f : kRefusals) {
        Row row = rows.front();
        for (Dim d : {f.a, f.b}) {
            const std::string& want = d == f.a ? f.a_value : f.b_value;
            row[d] = static_cast<int>(std::find(kValues[d].begin(), kValues[d].end(), want) -
                                      kValues[d].begin());
        }
        rows.push_back(row);
    }
    return rows;
}

const std::vector<Row>& matrix() {
    static const std::vector<Row> rows = covering_rows();
    return rows;
}

std::string value(const Row& r, Dim d) {
    return kValues[d][r[d]];
}

// The covering array covers every pair that texel accepts, and names each refused one.
TEST(Pairwise, EveryPairOfValuesIsCovered) {
    const std::vector<Row>& rows = matrix();
    std::size_t pairs = 0;
    for (int a = 0; a < kDims; ++a) {
        for (int b = a + 1; b < kDims; ++b) {
            for (int va = 0; va < static_cast<int>(kValues[a].size()); ++va) {
                for (int vb = 0; vb < static_cast<int>(kValues[b].size()); ++vb) {
                    if (refused_pair(a, va, b, vb)) {
                        continue;  // refused (a row of its own below) or inexpressible
                    }
                    bool covered = false;
                    for (const Row& r : rows) {
                        covered = covered || (r[a] == va && r[b] == vb);
                    }
                    EXPECT_TRUE(covered) << kDimNames[a] << "=" << kValues[a][va] << " with "
                                         << kDimNames[b] << "=" << kValues[b][vb];
                    ++pairs;
                }
            }
        }
    }
    std::size_t refused = 0;
    for (const Row& r : rows) {
        refused += refusal_of(r) ? 1 : 0;
    }
    EXPECT_EQ(refused, kRefusals.size());
    std::printf("pairwise: %zu rows (%zu refused) cover %zu pairs of %d options\n", rows.size(),
                refused, pairs, kDims);
}

class PairwiseMatrix : public Cli, public ::testing::WithParamInterface<std::size_t> {
protected:
    // The inputs every row may use, written once beside the rows' folders.
    void SetUp() override {
        Cli::SetUp();
        m_inputs = m_dir / ".." / "pairwise_inputs";
        fs::create_directories(m_inputs);
        if (!fs::exists(m_inputs / "quad.gltf")) {
            fs::copy_file(kSource / "tests/data/basis/etc1s_detail.ktx2", m_inputs / "etc1s.ktx2",
                          fs::copy_options::overwrite_existing);
            test_scenes::write_unlit_quad(m_inputs / "quad.gltf", "etc1s.ktx2");
        }
        auto solid = [](std::uint32_t w, std::uint32_t h, glm::vec3 rgb, bool cross) {
            image::Image img(w, h, 3, image::PixelType::U8);
            for (std::uint32_t y = 0; y < h; ++y) {
                for (std::uint32_t x = 0; x < w; ++x) {
                    const bool line = cross && (x == w / 2 || y == h / 2);
                    for (int c = 0; c < 3; ++c) {
                        img.set(x, y, c, line ? 0.0f : rgb[c]);
                    }
                }
            }
            return img;
        };
        ASSERT_TRUE(
            image::save_image(m_inputs / "magenta.png", solid(300, 200, {1, 0, 1}, false)).ok());
        ASSERT_TRUE(
            image::save_image(m_inputs / "slide.png", solid(32, 32, {0.8f, 0.8f, 0.8f}, true))
                .ok());
        image::Image height(64, 64, 1, image::PixelType::U8);  // round bumps
        for (std::uint32_t y = 0; y < 64; ++y) {
            for (std::uint32_t x = 0; x < 64; ++x) {
                height.set(
                    x, y, 0,
                    static_cast<float>(0.5 + 0.25 * (std::sin(x * 0.4) + std::sin(y * 0.4))));
            }
        }
        ASSERT_TRUE(image::save_image(m_inputs / "height.png", height).ok());
    }

    std::string scene_file(const Row& r) const {
        const std::string s = value(r, kScene);
        if (s == "builtin") {
            return "builtin:sphere";
        }
        if (s == "gltf-basis") {
            return (m_inputs / "quad.gltf").string();
        }
        if (s == "gltf-draco") {
            return (kSource / "tests/assets/gltf-compressed/Duck-Draco/Duck.gltf").string();
        }
        return (kSource / "tests/assets/gltf/BoxTextured/BoxTextured.gltf").string();
    }

    // The row's options after the scene, as `texel render` takes them (no -o, no cache).
    std::vector<std::string> options(const Row& r) const {
        std::vector<std::string> o = {"--size", "48x48"};
        auto add = [&o](std::initializer_list<std::string> items) {
            o.insert(o.end(), items.begin(), items.end());
        };
        if (value(r, kTexture) == "solid") {
            add({"--texture", (m_inputs / "magenta.png").string()});
        }
        add({"--texture-levels", value(r, kLevels), "--mips", value(r, kMips)});
        if (value(r, kFilter) != "default") {
            add({"--filter", value(r, kFilter)});
        }
        if (value(r, kEnv) != "none") {
            add({"--environment", "builtin:sky", "--env-method", value(r, kEnv)});
        }
        add({"--ibl", value(r, kIbl)});
        const std::string bg = value(r, kBackground);
        if (bg == "colour") {
            add({"--background", "0.1,0.3,0.2"});
        } else if (bg != "scene") {
            add({"--background", bg});
        }
        if (value(r, kSurface) != "none") {
            add({"--surface", value(r, kSurface)});
            if (value(r, kScene) != "builtin") {  // built-in objects carry their own
                add({"--height", (m_inputs / "height.png").string(), "--height-scale", "0.02"});
            }
        }
        add({"--highlights", value(r, kHighlights)});
        if (value(r, kProjector) == "spot") {
            add({"--projector", "spot:" + (m_inputs / "slide.png").string() + ",0,2,3,0,0,0,40"});
        }
        add({"--msaa", value(r, kMsaa)});
        if (value(r, kUvMap) == "triplanar") {
            add({"--uv-map", "box", "--uv-method", "triplanar:4"});
        }
        return o;
    }

    std::string cache_env(const std::string& name) const {
        return "TEXEL_CACHE_DIR='" + out(name) + "'";
    }

    static std::string command_line(const std::string& env, const std::vector<std::string>& args) {
        std::string s = env + " texel";
        for (const std::string& a : args) {
            s += " '" + a + "'";
        }
        return s;
    }

    // One render of the row into `output` (a pattern with --turntable); its command line
    // in `*line`.
    ProcessResult render(const Row& r, const std::string& output, const std::string& env,
                         std::vector<std::string> extra, std::string* line) {
        std::vector<std::string> args = {"render", scene_file(r), "-o", output};
        const std::vector<std::string> o = options(r);
        args.insert(args.end(), o.begin(), o.end());
        if (value(r, kCache) == "no-cache") {
            args.push_back("--no-cache");
        }
        if (value(r, kTurntable) != "none") {
            args.insert(args.end(), {"--turntable", value(r, kTurntable)});
        }
        args.insert(args.end(), extra.begin(), extra.end());
        *line = command_line(env, args);
        return texel(args, env);
    }

    // The same job through `texel batch`: each "--key value" becomes "key": "value".
    ProcessResult batch(const Row& r, const std::string& output, const std::string& env,
                        std::string* line) {
        nlohmann::json job;
        job["scene"] = scene_file(r);
        job["output"] = output;
        const std::vector<std::string> o = options(r);
        for (std::size_t i = 0; i + 1 < o.size(); i += 2) {
            const std::string key = o[i].substr(2);
            if (key == "msaa") {
                job[key] = std::stoi(o[i + 1]);
            } else if (key == "height-scale") {
                job[key] = std::stod(o[i + 1]);
            } else if (key == "projector") {
                job[key] = nlohmann::json::array({o[i + 1]});
            } else {
                job[key] = o[i + 1];
            }
        }
        std::ofstream(out("jobs.json")) << nlohmann::json::array({job}).dump(2);
        std::vector<std::string> args = {"batch", out("jobs.json")};
        if (value(r, kCache) == "no-cache") {
            args.push_back("--no-cache");
        }
        *line = command_line(env, args) + "   # jobs.json: " + job.dump();
        return texel(args, env);
    }

    fs::path m_inputs;
};

// The linear picture: finite everywhere, and what its options must show.
// `frame`: the turntable view (a single-sided quad seen from behind draws nothing).
void check_picture(const Row& r, const std::string& file, std::size_t frame,
                   const std::string& line) {
    auto img = image::load_image(file);
    ASSERT_TRUE(img.ok()) << line << "\n" << (img.ok() ? "" : img.error().message);
    const std::uint32_t w = img->width(), h = img->height();
    std::size_t bad = 0;
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            for (std::uint32_t c = 0; c < img->channels(); ++c) {
                bad += std::isfinite(img->get(x, y, c)) ? 0 : 1;
            }
        }
    }
    EXPECT_EQ(bad, 0u) << "non-finite values in " << file << "\n" << line;
    const std::string bg = value(r, kBackground);
    if (bg == "colour") {  // EXR: associated alpha, exact where nothing is drawn
        EXPECT_NEAR(img->get(0, 0, 0), 0.1f, 1e-3f) << line;
        EXPECT_NEAR(img->get(0, 0, 1), 0.3f, 1e-3f) << line;
        EXPECT_NEAR(img->get(0, 0, 2), 0.2f, 1e-3f) << line;
        EXPECT_EQ(img->get(0, 0, 3), 1.0f) << line;
    } else if (bg == "transparent") {
        for (std::uint32_t c = 0; c < 4; ++c) {
            EXPECT_EQ(img->get(0, 0, c), 0.0f) << line;
        }
    }
    if (value(r, kTexture) == "solid") {
        // Every base colour is magenta: red well above green where the model is drawn.
        double red = 0.0, green = 0.0;
        std::size_t n = 0;
        for (std::uint32_t y = 0; y < h; ++y) {
            for (std::uint32_t x = 0; x < w; ++x) {
                bool differs = false;
                for (int c = 0; c < 3; ++c) {
                    differs = differs || std::fabs(img->get(x, y, c) - img->get(0, 0, c)) > 0.01f;
                }
                if (differs) {
                    red += img->get(x, y, 0);
                    green += img->get(x, y, 1);
                    ++n;
                }
            }
        }
        if (frame > 0 && n == 0) {
            return;
        }
        ASSERT_GT(n, 20u) << "nothing drawn\n" << line;
        EXPECT_GT(red, 1.5 * green + 0.02 * n) << "--texture magenta.png: not magenta (mean red "
                                               << red / n << ", green " << green / n << ")\n"
                                               << line;
    }
}

// Bit for bit on the pixels (an EXR's header carries the time it was written).
void expect_same_file(const std::string& a, const std::string& b, const std::string& what,
                      const std::string& line) {
    auto ia = image::load_image(a);
    auto ib = image::load_image(b);
    ASSERT_TRUE(ia.ok() && ib.ok()) << what << "\n" << line;
    EXPECT_TRUE(*ia == *ib) << what << ": " << a << " and " << b << " differ\n" << line;
}

TEST_P(PairwiseMatrix, RowHoldsEveryInvariant) {
    const Row& r = matrix()[GetParam()];
    std::string desc;
    for (int d = 0; d < kDims; ++d) {
        desc += std::string(kDimNames[d]) + "=" + kValues[d][r[d]] + " ";
    }
    SCOPED_TRACE(desc);
    const bool turntable = value(r, kTurntable) != "none";
    const std::string output = out(turntable ? "view_%d.exr" : "view.exr");
    auto outputs = [&](const std::string& pattern) {
        std::vector<std::string> files;
        if (!turntable) {
            return std::vector<std::string>{pattern};
        }
        for (int i = 0; i < 2; ++i) {
            char buf[512];
            std::snprintf(buf, sizeof buf, pattern.c_str(), i);
            files.emplace_back(buf);
        }
        return files;
    };
    const std::string env = cache_env("cache");
    std::string line;
    const bool is_batch = value(r, kScene) == "batch";
    const ProcessResult first =
        is_batch ? batch(r, output, env, &line) : render(r, output, env, {}, &line);
    if (const Refusal* refusal = refusal_of(r)) {
        EXPECT_EQ(first.exit_code, refusal->exit_code) << line << "\n" << first.err;
        EXPECT_NE(first.err.find(refusal->message), std::string::npos) << line << "\n" << first.err;
        for (const std::string& f : outputs(output)) {
            EXPECT_FALSE(fs::exists(f)) << line;
        }
        return;
    }
    ASSERT_EQ(first.exit_code, 0) << line << "\n" << first.err;
    const std::vector<std::string> frames = outputs(output);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        check_picture(r, frames[i], i, line);
    }
    // The twins that must be bit-identical to it.
    std::string twin_line;
    if (is_batch) {
        const ProcessResult single =
            render(r, out("single.exr"), cache_env("cache_single"), {}, &twin_line);
        ASSERT_EQ(single.exit_code, 0) << twin_line << "\n" << single.err;
        expect_same_file(output, out("single.exr"), "texel batch against texel render",
                         line + "\n" + twin_line);
    }
    if (value(r, kCache) == "warm") {  // the same cache again: now every entry is warm
        const std::string warm = out(turntable ? "warm_%d.exr" : "warm.exr");
        const ProcessResult again =
            is_batch ? batch(r, warm, env, &twin_line) : render(r, warm, env, {}, &twin_line);
        ASSERT_EQ(again.exit_code, 0) << twin_line << "\n" << again.err;
        const auto a = outputs(output), b = outputs(warm);
        for (std::size_t i = 0; i < a.size(); ++i) {
            expect_same_file(a[i], b[i], "warm cache against cold", line + "\n" + twin_line);
        }
    }
    if (value(r, kLevels) == "view" && !is_batch) {
        const std::string all = out(turntable ? "all_%d.exr" : "all.exr");
        Row every_level = r;
        every_level[kLevels] = 1;  // all
        const ProcessResult every =
            render(every_level, all, cache_env("cache_all"), {}, &twin_line);
        ASSERT_EQ(every.exit_code, 0) << twin_line << "\n" << every.err;
        const auto a = outputs(output), b = outputs(all);
        for (std::size_t i = 0; i < a.size(); ++i) {
            expect_same_file(a[i], b[i], "--texture-levels view against all",
                             line + "\n" + twin_line);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Pairwise, PairwiseMatrix,
                         ::testing::Range<std::size_t>(0, matrix().size()));

}  // namespace
}  // namespace texel::test
