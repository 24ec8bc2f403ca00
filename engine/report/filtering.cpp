#include "report/filtering.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <span>
#include <sstream>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "core/stats.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "image/plot.hpp"
#include "image/pyramid.hpp"
#include "image/ripmap.hpp"
#include "report/magnification.hpp"
#include "report/output.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/filter_presets.hpp"
#include "scene/procedural.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

struct Row {
    std::string texture;
    std::string setting;
    std::string same_image_as;  // the other settings whose images are bit-identical
    double rmse = 0, psnr = 0, max_abs = 0;
    std::vector<double> gpu, wall;  // per timed frame (pooled over a group)
    double gpu_median = 0, gpu_min = 0, gpu_iqr = 0, wall_median = 0;
    bool noisy = false;  // its GPU time: Spread::noisy
    std::uint64_t texture_bytes = 0;
    bool pareto = false;
};

}  // namespace

std::string strip_file_name(const std::string& texture, const std::string& setting) {
    std::string name = texture + "_" + setting;
    for (char& c : name) {
        c = std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
    }
    return name + ".png";
}

namespace {

void summarise(Row& r) {
    const Spread gpu = spread(r.gpu);
    r.gpu_median = gpu.median;
    r.gpu_min = gpu.min;
    r.gpu_iqr = gpu.iqr;
    r.wall_median = percentile(r.wall, 0.5);
    r.noisy = gpu.noisy();
}

// A row is on the front when no other row of its texture is at least as good in both
// error and median time and better in one. A noisy row's time cannot be trusted: it is on
// the front only when no other row has an error as low as its own.
void mark_pareto(std::vector<Row>& rows) {
    for (Row& p : rows) {
        p.pareto = std::none_of(rows.begin(), rows.end(), [&](const Row& q) {
            if (&q == &p || q.texture != p.texture) {
                return false;
            }
            if (p.noisy) {
                return q.rmse <= p.rmse;
            }
            return q.gpu_median <= p.gpu_median && q.rmse <= p.rmse &&
                   (q.gpu_median < p.gpu_median || q.rmse < p.rmse);
        });
    }
}

}  // namespace

namespace {

// DIR/strips/TEXTURE_NAME.png for the HTML page: the band just below the horizon, where
// the settings differ most.
Status save_band(const std::filesystem::path& dir, const std::string& texture_name,
                 const image::Image& display, const std::string& name) {
    std::error_code ec;
    std::filesystem::create_directories(dir / "strips", ec);
    const std::uint32_t h = std::max(display.height() / 4, 1u);
    const std::uint32_t y0 = std::min(display.height() * 9 / 20, display.height() - h);
    image::Image strip(display.width(), h, 3, image::PixelType::U8);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < display.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                strip.set(x, y, c, display.get(x, y0 + y, c));
            }
        }
    }
    return image::save_image(dir / "strips" / strip_file_name(texture_name, name), strip);
}

// What measuring one texture reads.
struct FilteringRun {
    render::Renderer& renderer;
    const FilteringReportOptions& o;
    const std::filesystem::path& dir;
    const std::vector<scene::FilterPreset>& presets;
    Progress& progress;
};

// The reference: supersampled, level 0 bilinear, box-filtered per output pixel (display
// values), saved as the reference's strip.
Result<image::Image> filtering_reference(FilteringRun& run, scene::Scene base,
                                         const std::string& texture_name) {
    const FilteringReportOptions& o = run.o;
    run.progress.next(texture_name + " reference (" + std::to_string(o.supersample) + "x" +
                      std::to_string(o.supersample) + " supersampled)");
    base.textures[0].sampler = scene::minification_presets()[1].sampler;  // bilinear
    render::RenderSettings ref_settings;
    ref_settings.width = o.width * o.supersample;
    ref_settings.height = o.height * o.supersample;
    ref_settings.tonemap = render::Tonemap::None;
    auto ref = run.renderer.render(base, ref_settings);
    TEXEL_TRY(ref);
    image::Image reference = encode_display(ref->hdr, o.supersample);
    TEXEL_TRY(save_band(run.dir, texture_name, reference, "reference"));
    return reference;
}

// Every setting of one texture: uploaded once, rendered twice untimed (pipelines, caches),
// its error measured on the first image; then timed frames interleaved across the settings.
struct Measured {
    std::vector<Row> rows;
    std::vector<image::Image> images;  // each setting's first HDR image
};
Result<Measured> measure_settings(FilteringRun& run, const scene::Scene& base,
                                  const std::string& texture_name, const image::Image& reference,
                                  const render::RenderSettings& settings) {
    Measured out;
    std::vector<scene::Scene> scenes(run.presets.size(), base);
    std::vector<std::shared_ptr<render::PreparedScene>> prepared;
    for (std::size_t k = 0; k < run.presets.size(); ++k) {
        run.progress.next(texture_name + " " + run.presets[k].name);
        scenes[k].textures[0].sampler = run.presets[k].sampler;
        auto p = run.renderer.prepare(scenes[k]);
        TEXEL_TRY(p);
        prepared.push_back(*p);
        Row row{texture_name, run.presets[k].name};
        for (int warm = 0; warm < 2; ++warm) {
            auto frame = run.renderer.render(**p, settings);
            TEXEL_TRY(frame);
            if (warm == 0) {
                const image::Image display = encode_display(frame->hdr, 1);
                auto d = image::compare_images(display, reference, {1.0f, 1.0});
                TEXEL_TRY(d);
                TEXEL_TRY(save_band(run.dir, texture_name, display, run.presets[k].name));
                row.rmse = d->rmse;
                row.psnr = d->psnr;
                row.max_abs = d->max_abs;
                row.texture_bytes = frame->stats.texture_bytes;
                out.images.push_back(std::move(frame->hdr));
            }
        }
        out.rows.push_back(row);
    }
    // Timed frames interleaved across the settings (A B C ... A B C ...), so a burst of
    // background load reaches all of them alike.
    for (std::uint32_t f = 0; f < std::max(1u, run.o.frames); ++f) {
        run.progress.next(texture_name + " timing round " + std::to_string(f + 1) + "/" +
                          std::to_string(run.o.frames));
        for (std::size_t k = 0; k < run.presets.size(); ++k) {
            auto frame = run.renderer.render(*prepared[k], settings);
            TEXEL_TRY(frame);
            out.rows[k].gpu.push_back(
                frame->stats.scene_gpu_ms.value_or(frame->stats.draw_submit_ms));
            out.rows[k].wall.push_back(frame->stats.draw_submit_ms);
        }
    }
    return out;
}

// Settings with bit-identical images are one group (one row, timings pooled).
void group_identical(Measured& measured, std::vector<Row>& rows) {
    const std::size_t count = measured.rows.size();
    std::vector<bool> merged(count, false);
    for (std::size_t k = 0; k < count; ++k) {
        if (merged[k]) {
            continue;
        }
        Row group = measured.rows[k];
        for (std::size_t m = k + 1; m < count; ++m) {
            if (!merged[m] && measured.images[m] == measured.images[k]) {
                merged[m] = true;
                const Row& same = measured.rows[m];
                group.same_image_as += (group.same_image_as.empty() ? "" : " ") + same.setting;
                group.gpu.insert(group.gpu.end(), same.gpu.begin(), same.gpu.end());
                group.wall.insert(group.wall.end(), same.wall.begin(), same.wall.end());
            }
        }
        summarise(group);
        rows.push_back(std::move(group));
    }
}

// One texture on the plane: its reference, every setting, the groups.
Status measure_texture(FilteringRun& run, const scene::Scene& plane,
                       const std::string& texture_name, const image::Image& pixels,
                       std::vector<Row>& rows) {
    scene::Scene base = plane;
    base.textures[0].pixels = pixels;
    auto reference = filtering_reference(run, base, texture_name);
    TEXEL_TRY(reference);
    render::RenderSettings settings;
    settings.width = run.o.width;
    settings.height = run.o.height;
    settings.tonemap = render::Tonemap::None;
    settings.msaa = run.o.msaa;
    auto measured = measure_settings(run, base, texture_name, *reference, settings);
    TEXEL_TRY(measured);
    group_identical(*measured, rows);
    return ok_status();
}

// filtering.csv, printed as a table too.
std::string filtering_csv(const std::vector<Row>& rows, std::uint32_t msaa) {
    std::ostringstream csv;
    csv << "texture,setting,same_image_as,rmse,psnr_db,max_abs,gpu_ms_median,gpu_ms_min,"
           "gpu_ms_iqr,wall_ms_median,noisy,texture_bytes,pareto,msaa\n";
    std::printf("%-8s %-24s %8s %8s %9s %8s %9s %10s %s\n", "texture", "setting", "RMSE", "PSNR",
                "GPU ms", "IQR", "wall ms", "tex bytes", "pareto");
    for (const Row& r : rows) {
        char line[512];
        std::snprintf(
            line, sizeof line, "%s,%s,%s,%.6f,%.3f,%.6f,%.3f,%.3f,%.3f,%.3f,%s,%llu,%s,%u\n",
            r.texture.c_str(), r.setting.c_str(), r.same_image_as.c_str(), r.rmse, r.psnr,
            r.max_abs, r.gpu_median, r.gpu_min, r.gpu_iqr, r.wall_median, r.noisy ? "yes" : "no",
            static_cast<unsigned long long>(r.texture_bytes), r.pareto ? "yes" : "no", msaa);
        csv << line;
        std::printf("%-8s %-24s %8.5f %8.2f %9.3f %8.3f %9.3f %10llu %s%s%s\n", r.texture.c_str(),
                    r.setting.c_str(), r.rmse, r.psnr, r.gpu_median, r.gpu_iqr, r.wall_median,
                    static_cast<unsigned long long>(r.texture_bytes), r.pareto ? "yes" : "",
                    r.noisy ? " (noisy)" : "",
                    r.same_image_as.empty() ? "" : (" = " + r.same_image_as).c_str());
    }
    return csv.str();
}

// Memory: each claim of the lecture notes against the measured extra bytes over the base
// level (level data), and the rip-map atlas as allocated (its packing waste).
std::string memory_csv(const std::vector<Row>& rows) {
    std::ostringstream mem;
    mem << "what,claimed_extra,measured_extra,atlas_extra,atlas_waste,verdict\n";
    std::printf("\n%-28s %8s %9s %9s %8s %s\n", "memory (256x256 RGBA8)", "claimed", "measured",
                "atlas", "waste", "verdict");
    const std::uint32_t side = 256;
    const double base_bytes = static_cast<double>(side) * side * 4;
    struct Claim {
        const char* what;
        const char* setting;
        double claimed;
        std::uint32_t ratio_limit;  // rip-maps; ~0u for the mip chain
    };
    const Claim claims[] = {{"mip chain (square)", "linear-mipmap-linear", 1.0 / 3.0, ~0u},
                            {"rip-map (all levels)", "ripmap", 3.0, 0},
                            {"rip-map 2:1", "ripmap-2:1", 2.0 / 3.0, 1},
                            {"rip-map 4:1", "ripmap-4:1", 5.0 / 6.0, 2}};
    for (const Claim& c : claims) {
        const auto row = std::find_if(rows.begin(), rows.end(), [&](const Row& r) {
            return r.setting == c.setting || r.same_image_as.find(c.setting) != std::string::npos;
        });
        const double allocated = row == rows.end() ? 0.0 : static_cast<double>(row->texture_bytes);
        const double measured = c.ratio_limit == ~0u
                                    ? allocated / base_bytes - 1.0
                                    : image::ripmap_size_ratio(side, side, c.ratio_limit) - 1.0;
        const double atlas = allocated / base_bytes - 1.0;
        const double waste = c.ratio_limit == ~0u ? 0.0 : (atlas - measured) / (1.0 + atlas);
        const bool confirmed = std::fabs(measured - c.claimed) <= 0.02 * (1.0 + c.claimed);
        char line[256];
        std::snprintf(line, sizeof line, "%s,%.4f,%.4f,%.4f,%.4f,%s\n", c.what, c.claimed, measured,
                      atlas, waste, confirmed ? "confirmed" : "wrong");
        mem << line;
        std::printf("%-28s %8.4f %9.4f %9.4f %7.1f%% %s\n", c.what, c.claimed, measured, atlas,
                    100.0 * waste, confirmed ? "confirmed" : "wrong");
    }
    return mem.str();
}

// Error against GPU time, one series per texture; filled points are on the Pareto front.
image::PlotSpec filtering_plot(const std::vector<Row>& rows,
                               std::span<const std::string> texture_names,
                               const FilteringReportOptions& o) {
    image::PlotSpec plot;
    plot.title = "texture filtering: error against GPU time (" + std::to_string(o.width) + "x" +
                 std::to_string(o.height) + ", MSAA " + std::to_string(o.msaa) +
                 ", filled = Pareto front)";
    plot.x_label = "scene pass GPU time, ms (timestamps; median, log scale)";
    plot.y_label = "RMSE vs supersampled reference";
    plot.log_x = true;
    const float colors[2][3] = {{0.15f, 0.35f, 0.8f}, {0.85f, 0.4f, 0.1f}};
    for (std::size_t t = 0; t < texture_names.size(); ++t) {
        image::PlotSeries series;
        series.name = texture_names[t];
        std::copy(colors[t % 2], colors[t % 2] + 3, series.color);
        for (const Row& r : rows) {
            if (r.texture == texture_names[t]) {
                series.points.push_back({r.gpu_median, r.rmse, r.setting, r.pareto, r.noisy});
            }
        }
        plot.series.push_back(series);
    }
    return plot;
}

}  // namespace

int report_filtering(const std::filesystem::path& dir, const FilteringReportOptions& o) {
    auto plane = scene::make_builtin_scene("plane");
    if (!plane) {
        return report_fail(plane.error());
    }
    auto session = session::Device::create({o.validate, o.device, false});
    if (!session) {
        return report_fail(session.error());
    }
    render::Renderer& renderer = *(*session)->renderer;
    const std::string texture_names[] = {"checker", "text"};
    const image::Image textures[] = {plane->textures[0].pixels, scene::text_like_texture(256)};
    const auto presets = scene::render_filter_presets();
    // Magnification: a square view as large as the plane's shorter side allows (a power of
    // two, at least 64).
    MagnificationOptions magnification;
    magnification.side = std::max(64u, std::bit_floor(std::min(o.width, o.height)));
    magnification.frames = o.frames;
    const std::size_t total = std::size(textures) * (presets.size() + 1 + std::max(1u, o.frames)) +
                              magnification_items(magnification);
    Progress progress(total, o.progress);
    FilteringRun run{renderer, o, dir, presets, progress};
    std::vector<Row> rows;
    for (std::size_t t = 0; t < std::size(textures); ++t) {
        if (auto m = measure_texture(run, *plane, texture_names[t], textures[t], rows); !m) {
            return report_fail(m.error());
        }
    }
    std::error_code dir_ec;
    std::filesystem::create_directories(dir, dir_ec);
    if (auto mag = report_magnification(renderer, dir, magnification, progress); !mag) {
        return report_fail(mag.error());
    }
    progress.end();
    if (auto v = (*session)->check_validation(); !v) {
        return report_fail(v.error());
    }
    mark_pareto(rows);
    const std::string csv = filtering_csv(rows, o.msaa);
    const std::string mem = memory_csv(rows);
    auto png = image::scatter_plot(filtering_plot(rows, texture_names, o));
    if (!png) {
        return report_fail(png.error());
    }
    if (auto s1 = write_file_atomic(dir / "filtering.csv", csv); !s1) {
        return report_fail(s1.error());
    }
    if (auto s2 = image::save_image(dir / "filtering.png", *png); !s2) {
        return report_fail(s2.error());
    }
    if (auto s3 = write_file_atomic(dir / "filtering_memory.csv", mem); !s3) {
        return report_fail(s3.error());
    }
    std::printf("wrote %s and %s\n", (dir / "filtering.csv").c_str(),
                (dir / "filtering.png").c_str());
    return kExitOk;
}

}  // namespace texel::report
