#include "report/compressed.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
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
    render::GpuLab& lab = (*session)->lab();
    image::PlotSpec plot;
    plot.title = "compressed glTF: load time against file size";
    plot.x_label = "file bytes";
    plot.y_label = "load ms (median)";
    plot.log_x = true;
    image::PlotSeries ktx_series{"KTX2 UASTC"}, png_series{"PNG"}, geo_series{"glTF"};

    // Textures: each KTX2 against a PNG of the texels it decodes to.
    std::ostringstream tex;
    // max_difference and rmse: level 0 against the KTX2's RGBA8 decode, in 8-bit steps.
    tex << "texture,path,file_bytes,load_ms,gpu_bytes,mips_and_upload_ms,max_difference,rmse\n";
    const fs::path lamp = root / "AnisotropyBarnLamp-KTX2-BasisU";
    const char* const textures[] = {"basecolor", "normalbump", "occlusionroughnessmetal",
                                    "anisotropy"};
    constexpr std::size_t kModels = 5;  // the geometry pairs below
    Progress progress(std::size(textures) + kModels, options.progress);
    for (const char* name : textures) {
        progress.next(std::string("texture ") + name);
        const fs::path ktx = lamp / ("AnisotropyBarnLamp_" + std::string(name) + ".ktx2");
        const image::TextureUsage usage = std::string(name) == "basecolor"
                                              ? image::TextureUsage::Color
                                              : image::TextureUsage::Data;
        const std::uint64_t ktx_bytes = file_bytes(ktx);
        image::PreparedLevels levels;
        auto ktx_ms = median_ms(options.runs, [&]() -> Status {
            auto read = read_input_file(ktx);
            TEXEL_TRY(read);
            auto l = image::prepare_ktx2(*read, usage, 16384, ktx.string());
            TEXEL_TRY(l);
            levels = std::move(*l);
            return ok_status();
        });
        if (!ktx_ms) {
            return report_fail(ktx_ms.error());
        }
        const image::Image& base = levels.levels[0];
        const fs::path png = dir / ("AnisotropyBarnLamp_" + std::string(name) + ".png");
        if (auto saved = image::save_image(png, base); !saved) {
            return report_fail(saved.error());
        }
        image::TextureImage from_png;
        auto png_ms = median_ms(options.runs, [&]() -> Status {
            auto t = image::load_texture(png, usage, 16384);
            TEXEL_TRY(t);
            from_png = std::move(*t);
            return ok_status();
        });
        if (!png_ms) {
            return report_fail(png_ms.error());
        }
        if (from_png.format != levels.format && usage == image::TextureUsage::Data) {
            from_png.format = levels.format;  // both hold the same stored values
        }
        // GPU bytes, mips and upload: the file has one level, so the renderer makes the
        // KTX2's chain on the CPU (timed with its upload); the PNG's is blitted.
        const auto mips_start = Clock::now();
        const std::vector<image::Image> chain =
            image::build_mips(base, image::is_srgb(levels.format));
        const double mips_ms = ms_since(mips_start);
        std::vector<const image::Image*> chain_ptrs{&base};
        for (const image::Image& m : chain) {
            chain_ptrs.push_back(&m);
        }
        auto up_ktx = lab.upload_chain(chain_ptrs, levels.format, std::string(name) + " KTX2");
        auto up_png = lab.upload_texture(from_png.pixels, from_png.format, true,
                                         std::string(name) + " PNG", true);
        if (!up_ktx || !up_png) {
            return report_fail(up_ktx ? up_png.error() : up_ktx.error());
        }
        const int worst = difference(base, from_png.pixels).largest;
        // The renderer's default where the device samples BC7: the same chain encoded as BC7.
        const image::BlockFormat bc7_format = image::is_srgb(levels.format)
                                                  ? image::BlockFormat::Bc7Srgb
                                                  : image::BlockFormat::Bc7Unorm;
        std::optional<render::GpuUpload> up_bc7;
        double bc7_ms = 0.0;
        Difference bc7_error;
        if (lab.can_sample(bc7_format)) {
            const auto bc7_start = Clock::now();
            std::vector<std::vector<unsigned char>> bc7;
            for (const image::Image* level : chain_ptrs) {
                // The file's level 0 with its UASTC blocks' structure, as the renderer does.
                const bool file_level = level == &base && !levels.bc7_hints.empty();
                bc7.push_back(image::encode_bc7(
                    reinterpret_cast<const std::uint8_t*>(level->data()), level->width(),
                    level->height(),
                    file_level ? std::span<const image::Bc7Hint>(levels.bc7_hints[0])
                               : std::span<const image::Bc7Hint>()));
            }
            bc7_ms = ms_since(bc7_start);
            auto up = lab.upload_blocks(bc7_format, base.width(), base.height(), bc7,
                                        std::string(name) + " BC7");
            if (!up) {
                return report_fail(up.error());
            }
            up_bc7 = std::move(*up);
            bc7_error =
                difference(base, image::decode_bc(bc7[0], base.width(), base.height(), 146));
        }
        const std::uint64_t png_bytes = file_bytes(png);
        tex << name << ",KTX2 UASTC zstd -> RGBA8 (CPU) + CPU mips," << ktx_bytes << ","
            << fixed(*ktx_ms, 1) << "," << up_ktx->total_bytes << ","
            << fixed(mips_ms + up_ktx->staging_ms + up_ktx->submit_ms, 1) << ",0,0\n";
        if (up_bc7) {
            tex << name << ",KTX2 UASTC zstd -> RGBA8 -> BC7 (CPU) + CPU mips," << ktx_bytes << ","
                << fixed(*ktx_ms, 1) << "," << up_bc7->total_bytes << ","
                << fixed(mips_ms + bc7_ms + up_bc7->staging_ms + up_bc7->submit_ms, 1) << ","
                << bc7_error.largest << "," << fixed(bc7_error.rmse, 3) << "\n";
        }
        tex << name << ",PNG RGBA8 + blitted mips," << png_bytes << "," << fixed(*png_ms, 1) << ","
            << up_png->total_bytes << "," << fixed(up_png->staging_ms + up_png->submit_ms, 1) << ","
            << worst << ",0\n";
        ktx_series.points.push_back({static_cast<double>(ktx_bytes), *ktx_ms, name});
        png_series.points.push_back({static_cast<double>(png_bytes), *png_ms, name});
    }

    // Geometry: each compressed model against its original, loaded and rendered.
    std::ostringstream geo;
    geo << "model,original,file_bytes,load_ms,vertices,triangles,bounds_distance,render_rmse\n";
    struct Pair {
        const char* name;
        fs::path file, original;
    };
    const Pair pairs[] = {
        {"Duck", root / "Duck" / "Duck.gltf", root / "Duck" / "Duck.gltf"},
        {"Duck-Draco", root / "Duck-Draco" / "Duck.gltf", root / "Duck" / "Duck.gltf"},
        {"Duck-Quantized", root / "Duck-Quantized" / "Duck.gltf", root / "Duck" / "Duck.gltf"},
        {"Box", assets_dir() / "gltf" / "Box" / "Box.gltf",
         assets_dir() / "gltf" / "Box" / "Box.gltf"},
        {"Box-Draco", root / "Box-Draco" / "Box.gltf", assets_dir() / "gltf" / "Box" / "Box.gltf"},
    };
    static_assert(std::extent_v<decltype(pairs)> == kModels);
    for (const Pair& p : pairs) {
        progress.next(std::string("model ") + p.name);
        scene::Scene s;
        auto load_ms = median_ms(options.runs, [&]() -> Status {
            auto loaded = scene::load_gltf(p.file);
            TEXEL_TRY(loaded);
            s = std::move(*loaded);
            return ok_status();
        });
        if (!load_ms) {
            return report_fail(load_ms.error());
        }
        auto original = scene::load_gltf(p.original);
        if (!original) {
            return report_fail(original.error());
        }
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
        auto x = (*session)->renderer->render(*original, settings);
        auto y = (*session)->renderer->render(s, settings);
        if (!x || !y) {
            return report_fail(x ? y.error() : x.error());
        }
        auto d = image::compare_images(x->ldr, y->ldr, {0.1f, 1.0});
        if (!d) {
            return report_fail(d.error());
        }
        const std::uint64_t n = scene_bytes(s);
        geo << p.name << "," << p.original.parent_path().filename().string() << "," << n << ","
            << fixed(*load_ms, 1) << "," << vertices << "," << triangles << "," << fixed(bounds, 5)
            << "," << fixed(d->rmse, 4) << "\n";
        geo_series.points.push_back({static_cast<double>(n), *load_ms, p.name});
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
