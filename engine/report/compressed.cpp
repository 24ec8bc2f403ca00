#include "report/compressed.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <span>
#include <sstream>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "image/bc7.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "image/ktx2.hpp"
#include "image/plot.hpp"
#include "image/pyramid.hpp"
#include "image/texture_load.hpp"
#include "render/gpu_lab.hpp"
#include "report/output.hpp"
#include "scene/gltf_loader.hpp"

namespace texel::report {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The median of `runs` timings of `f` (which returns false on failure).
template <typename F>
Result<double> median_ms(std::uint32_t runs, F&& f) {
    std::vector<double> t;
    for (std::uint32_t i = 0; i < std::max(1u, runs); ++i) {
        const auto start = Clock::now();
        TEXEL_TRY(f());
        t.push_back(ms_since(start));
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

fs::path assets_dir() {
    const char* env = std::getenv("TEXEL_ASSETS_DIR");
    // Run from a clone's root, its test models; else the shared assets beside it.
    if (env && *env) {
        return fs::path(env);
    }
    std::error_code ec;
    return fs::exists("tests/assets/gltf-compressed", ec) ? fs::path("tests/assets")
                                                          : fs::path("../shared/assets");
}

std::uint64_t file_bytes(const fs::path& p) {
    std::error_code ec;
    const auto n = fs::file_size(p, ec);
    return ec ? 0 : n;
}

// A glTF file and the buffers and images it reads.
std::uint64_t scene_bytes(const scene::Scene& s) {
    std::uint64_t n = 0;
    for (const fs::path& p : s.source_files) {
        n += file_bytes(p);
    }
    return n;
}

// The largest and the RMS difference of two 8-bit images' values, in 8-bit steps (over
// the shorter of the two).
struct Difference {
    int largest = 0;
    double rmse = 0.0;
};
Difference difference(const image::Image& x, const image::Image& y) {
    Difference d;
    double sq = 0.0;
    const auto* a = reinterpret_cast<const std::uint8_t*>(x.data());
    const auto* b = reinterpret_cast<const std::uint8_t*>(y.data());
    const std::size_t n = std::min(x.size_bytes(), y.size_bytes());
    for (std::size_t i = 0; i < n; ++i) {
        const int e = std::abs(int{a[i]} - int{b[i]});
        d.largest = std::max(d.largest, e);
        sq += double(e) * e;
    }
    d.rmse = n == 0 ? 0.0 : std::sqrt(sq / static_cast<double>(n));
    return d;
}

std::string fixed(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

}  // namespace

namespace {

// What every part of the compressed report reads.
struct CompressedRun {
    session::Device& device;
    const CompressedReportOptions& options;
    const fs::path& dir;
    Progress& progress;
};

// A KTX2 file read and decoded as texel does, timed; the PNG of the texels it decodes to,
// loaded as texel does, timed.
struct TextureLoads {
    image::PreparedLevels levels;
    double ktx_ms = 0.0;
    image::TextureImage from_png;
    double png_ms = 0.0;
    fs::path png;
};
Result<TextureLoads> load_texture_pair(CompressedRun& run, const fs::path& ktx,
                                       const std::string& name, image::TextureUsage usage) {
    TextureLoads t;
    auto ktx_ms = median_ms(run.options.runs, [&]() -> Status {
        auto read = read_input_file(ktx);
        TEXEL_TRY(read);
        auto l = image::prepare_ktx2(*read, usage, 16384, ktx.string());
        TEXEL_TRY(l);
        t.levels = std::move(*l);
        return ok_status();
    });
    TEXEL_TRY(ktx_ms);
    t.ktx_ms = *ktx_ms;
    t.png = run.dir / ("AnisotropyBarnLamp_" + name + ".png");
    TEXEL_TRY(image::save_image(t.png, t.levels.levels[0]));
    auto png_ms = median_ms(run.options.runs, [&]() -> Status {
        auto loaded = image::load_texture(t.png, usage, 16384);
        TEXEL_TRY(loaded);
        t.from_png = std::move(*loaded);
        return ok_status();
    });
    TEXEL_TRY(png_ms);
    t.png_ms = *png_ms;
    if (t.from_png.format != t.levels.format && usage == image::TextureUsage::Data) {
        t.from_png.format = t.levels.format;  // both hold the same stored values
    }
    return t;
}

// The renderer's default where the device samples BC7: the chain encoded as BC7 (the
// file's level 0 with its UASTC blocks' structure, as the renderer does), uploaded; its
// CSV row, or nothing where the device cannot sample BC7.
Result<std::string> bc7_row(CompressedRun& run, const std::string& name, const TextureLoads& t,
                            std::span<const image::Image* const> chain, double mips_ms,
                            std::uint64_t ktx_bytes) {
    const image::Image& base = t.levels.levels[0];
    const image::BlockFormat bc7_format = image::is_srgb(t.levels.format)
                                              ? image::BlockFormat::Bc7Srgb
                                              : image::BlockFormat::Bc7Unorm;
    render::GpuLab& lab = run.device.lab();
    if (!lab.can_sample(bc7_format)) {
        return std::string();
    }
    const auto bc7_start = Clock::now();
    std::vector<std::vector<unsigned char>> bc7;
    for (const image::Image* level : chain) {
        const bool file_level = level == &base && !t.levels.bc7_hints.empty();
        bc7.push_back(image::encode_bc7(
            reinterpret_cast<const std::uint8_t*>(level->data()), level->width(), level->height(),
            file_level ? std::span<const image::Bc7Hint>(t.levels.bc7_hints[0])
                       : std::span<const image::Bc7Hint>()));
    }
    const double bc7_ms = ms_since(bc7_start);
    auto up = lab.upload_blocks(bc7_format, base.width(), base.height(), bc7, name + " BC7");
    TEXEL_TRY(up);
    const Difference error =
        difference(base, image::decode_bc(bc7[0], base.width(), base.height(), 146));
    std::ostringstream row;
    row << name << ",KTX2 UASTC zstd -> RGBA8 -> BC7 (CPU) + CPU mips," << ktx_bytes << ","
        << fixed(t.ktx_ms, 1) << "," << up->total_bytes << ","
        << fixed(mips_ms + bc7_ms + up->staging_ms + up->submit_ms, 1) << "," << error.largest
        << "," << fixed(error.rmse, 3) << "\n";
    return row.str();
}

// One texture of the lamp: the KTX2 against a PNG of the texels it decodes to, with the
// GPU bytes, mips and upload of each path (the file has one level, so the renderer makes
// the KTX2's chain on the CPU, timed with its upload; the PNG's is blitted).
Status texture_rows(CompressedRun& run, const std::string& name, std::ostringstream& tex,
                    image::PlotSeries& ktx_series, image::PlotSeries& png_series) {
    const fs::path ktx = assets_dir() / "gltf-compressed" / "AnisotropyBarnLamp-KTX2-BasisU" /
                         ("AnisotropyBarnLamp_" + name + ".ktx2");
    const image::TextureUsage usage =
        name == "basecolor" ? image::TextureUsage::Color : image::TextureUsage::Data;
    const std::uint64_t ktx_bytes = file_bytes(ktx);
    auto t = load_texture_pair(run, ktx, name, usage);
    TEXEL_TRY(t);
    const image::Image& base = t->levels.levels[0];
    const auto mips_start = Clock::now();
    const std::vector<image::Image> chain =
        image::build_mips(base, image::is_srgb(t->levels.format));
    const double mips_ms = ms_since(mips_start);
    std::vector<const image::Image*> chain_ptrs{&base};
    for (const image::Image& m : chain) {
        chain_ptrs.push_back(&m);
    }
    render::GpuLab& lab = run.device.lab();
    auto up_ktx = lab.upload_chain(chain_ptrs, t->levels.format, name + " KTX2");
    TEXEL_TRY(up_ktx);
    auto up_png =
        lab.upload_texture(t->from_png.pixels, t->from_png.format, true, name + " PNG", true);
    TEXEL_TRY(up_png);
    const int worst = difference(base, t->from_png.pixels).largest;
    auto bc7 = bc7_row(run, name, *t, chain_ptrs, mips_ms, ktx_bytes);
    TEXEL_TRY(bc7);
    const std::uint64_t png_bytes = file_bytes(t->png);
    tex << name << ",KTX2 UASTC zstd -> RGBA8 (CPU) + CPU mips," << ktx_bytes << ","
        << fixed(t->ktx_ms, 1) << "," << up_ktx->total_bytes << ","
        << fixed(mips_ms + up_ktx->staging_ms + up_ktx->submit_ms, 1) << ",0,0\n";
    tex << *bc7;
    tex << name << ",PNG RGBA8 + blitted mips," << png_bytes << "," << fixed(t->png_ms, 1) << ","
        << up_png->total_bytes << "," << fixed(up_png->staging_ms + up_png->submit_ms, 1) << ","
        << worst << ",0\n";
    ktx_series.points.push_back({static_cast<double>(ktx_bytes), t->ktx_ms, name});
    png_series.points.push_back({static_cast<double>(png_bytes), t->png_ms, name});
    return ok_status();
}

struct ModelPair {
    const char* name;
    fs::path file, original;
};

// One compressed model against its original: loaded (timed), its size and bounds, and
// both rendered from the front.
Status model_row(CompressedRun& run, const ModelPair& p, std::ostringstream& geo,
                 image::PlotSeries& geo_series) {
    scene::Scene s;
    auto load_ms = median_ms(run.options.runs, [&]() -> Status {
        auto loaded = scene::load_gltf(p.file);
        TEXEL_TRY(loaded);
        s = std::move(*loaded);
        return ok_status();
    });
    TEXEL_TRY(load_ms);
    auto original = scene::load_gltf(p.original);
    TEXEL_TRY(original);
    std::size_t vertices = 0, triangles = 0;
    for (const scene::Mesh& m : s.meshes) {
        vertices += m.vertices.size();
        triangles += m.indices.size() / 3;
    }
    const scene::Bounds a = original->bounds(), b = s.bounds();
    const double bounds = std::max(glm::length(a.min - b.min), glm::length(a.max - b.max));
    original->camera = scene::front_orthographic(*original);
    s.camera = original->camera;
    render::RenderSettings settings;
    settings.width = settings.height = 256;
    auto x = run.device.renderer->render(*original, settings);
    TEXEL_TRY(x);
    auto y = run.device.renderer->render(s, settings);
    TEXEL_TRY(y);
    auto d = image::compare_images(x->ldr, y->ldr, {0.1f, 1.0});
    TEXEL_TRY(d);
    const std::uint64_t n = scene_bytes(s);
    geo << p.name << "," << p.original.parent_path().filename().string() << "," << n << ","
        << fixed(*load_ms, 1) << "," << vertices << "," << triangles << "," << fixed(bounds, 5)
        << "," << fixed(d->rmse, 4) << "\n";
    geo_series.points.push_back({static_cast<double>(n), *load_ms, p.name});
    return ok_status();
}

}  // namespace

int report_compressed(const fs::path& dir, const CompressedReportOptions& options) {
    const fs::path root = assets_dir() / "gltf-compressed";
    if (!fs::is_directory(root)) {
        std::fprintf(
            stderr,
            "texel: report compressed: %s is absent (run it from a clone's root, or set "
            "TEXEL_ASSETS_DIR to a folder with gltf/ and gltf-compressed/); nothing to measure\n",
            root.string().c_str());
        return kExitFailure;
    }
    auto session = open_report(dir, options.validate, options.device);
    if (!session) {
        return report_fail(session.error());
    }
    image::PlotSpec plot;
    plot.title = "compressed glTF: load time against file size";
    plot.x_label = "file bytes";
    plot.y_label = "load ms (median)";
    plot.log_x = true;
    image::PlotSeries ktx_series{"KTX2 UASTC"}, png_series{"PNG"}, geo_series{"glTF"};
    const char* const textures[] = {"basecolor", "normalbump", "occlusionroughnessmetal",
                                    "anisotropy"};
    const fs::path box = assets_dir() / "gltf" / "Box" / "Box.gltf";
    const ModelPair pairs[] = {
        {"Duck", root / "Duck" / "Duck.gltf", root / "Duck" / "Duck.gltf"},
        {"Duck-Draco", root / "Duck-Draco" / "Duck.gltf", root / "Duck" / "Duck.gltf"},
        {"Duck-Quantized", root / "Duck-Quantized" / "Duck.gltf", root / "Duck" / "Duck.gltf"},
        {"Box", box, box},
        {"Box-Draco", root / "Box-Draco" / "Box.gltf", box},
    };
    Progress progress(std::size(textures) + std::size(pairs), options.progress);
    CompressedRun run{**session, options, dir, progress};

    // Textures: each KTX2 against a PNG of the texels it decodes to.
    std::ostringstream tex;
    // max_difference and rmse: level 0 against the KTX2's RGBA8 decode, in 8-bit steps.
    tex << "texture,path,file_bytes,load_ms,gpu_bytes,mips_and_upload_ms,max_difference,rmse\n";
    for (const char* name : textures) {
        progress.next(std::string("texture ") + name);
        if (auto t = texture_rows(run, name, tex, ktx_series, png_series); !t) {
            return report_fail(t.error());
        }
    }
    // Geometry: each compressed model against its original, loaded and rendered.
    std::ostringstream geo;
    geo << "model,original,file_bytes,load_ms,vertices,triangles,bounds_distance,render_rmse\n";
    for (const ModelPair& p : pairs) {
        progress.next(std::string("model ") + p.name);
        if (auto m = model_row(run, p, geo, geo_series); !m) {
            return report_fail(m.error());
        }
    }
    progress.end();
    set_series_color(ktx_series, 0);
    set_series_color(png_series, 1);
    set_series_color(geo_series, 2);
    plot.series = {ktx_series, png_series, geo_series};
    if (auto status = (*session)->check_validation(); !status) {
        return report_fail(status.error());
    }
    auto written = write_report(
        dir, {{"compressed_textures.csv", tex.str()}, {"compressed_geometry.csv", geo.str()}},
        {{"compressed.png", &plot}});
    if (!written) {
        return report_fail(written.error());
    }
    std::printf("%s%s", tex.str().c_str(), geo.str().c_str());
    std::printf("wrote %s (compressed_textures.csv, compressed_geometry.csv, compressed.png)\n",
                dir.string().c_str());
    return kExitOk;
}

}  // namespace texel::report
