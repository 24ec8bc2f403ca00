#include "texel/report_filtering.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/render_session.hpp"
#include "core/file_io.hpp"
#include "core/log.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "image/plot.hpp"
#include "image/pyramid.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/filter_presets.hpp"
#include "scene/procedural.hpp"
#include "texel/cli_options.hpp"

namespace texel::cli {
namespace {

struct Row {
    std::string texture;
    std::string setting;
    double rmse = 0, psnr = 0, max_abs = 0;
    double gpu_ms = 0, gpu_min = 0, gpu_max = 0;
    std::uint64_t texture_bytes = 0;
    bool pareto = false;
};

// Linear RGBA (any float type) -> clamped, sRGB-encoded RGB floats, optionally averaging
// `factor` x `factor` blocks in linear space first.
image::Image encode_display(const image::Image& linear, std::uint32_t factor) {
    const std::uint32_t w = linear.width() / factor, h = linear.height() / factor;
    image::Image out(w, h, 3, image::PixelType::F32);
    const double n = static_cast<double>(factor) * factor;
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                double sum = 0.0;
                for (std::uint32_t j = 0; j < factor; ++j) {
                    for (std::uint32_t i = 0; i < factor; ++i) {
                        sum += linear.get(x * factor + i, y * factor + j, c);
                    }
                }
                const float v = static_cast<float>(std::clamp(sum / n, 0.0, 1.0));
                out.set(x, y, c, image::linear_to_srgb(v));
            }
        }
    }
    return out;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty()
               ? 0.0
               : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

void mark_pareto(std::vector<Row>& rows) {
    for (Row& p : rows) {
        p.pareto = std::none_of(rows.begin(), rows.end(), [&](const Row& q) {
            return &q != &p && q.texture == p.texture && q.gpu_ms <= p.gpu_ms && q.rmse <= p.rmse &&
                   (q.gpu_ms < p.gpu_ms || q.rmse < p.rmse);
        });
    }
}

}  // namespace

int report_filtering(const std::filesystem::path& dir, const FilteringReportOptions& o) {
    auto fail = [](const Error& e) {
        log::error(e.message);
        return kExitFailure;
    };
    auto plane = scene::make_builtin_scene("plane");
    if (!plane) {
        return fail(plane.error());
    }
    auto session = samples::RenderSession::create({o.validate, o.device, false});
    if (!session) {
        return fail(session.error());
    }
    render::Renderer& renderer = *(*session)->renderer;
    const std::pair<std::string, image::Image> textures[] = {
        {"checker", plane->textures[0].pixels}, {"text", scene::text_like_texture(256)}};
    const auto presets = scene::render_filter_presets();
    const std::size_t total = std::size(textures) * (presets.size() + 1);
    std::size_t step = 0;
    auto progress = [&](const std::string& what) {
        std::fprintf(stderr, "\r[%zu/%zu] %-40s", ++step, total, what.c_str());
        std::fflush(stderr);
    };

    std::vector<Row> rows;
    for (const auto& [texture_name, pixels] : textures) {
        scene::Scene s = *plane;
        s.textures[0].pixels = pixels;
        // Reference: supersampled, level 0 bilinear, box-filtered per output pixel.
        progress(texture_name + " reference (" + std::to_string(o.supersample) + "x" +
                 std::to_string(o.supersample) + " supersampled)");
        s.textures[0].sampler = scene::minification_presets()[1].sampler;  // bilinear, level 0
        render::RenderSettings ref_settings;
        ref_settings.width = o.width * o.supersample;
        ref_settings.height = o.height * o.supersample;
        ref_settings.tonemap = render::Tonemap::None;
        auto ref = renderer.render(s, ref_settings);
        if (!ref) {
            return fail(ref.error());
        }
        const image::Image reference = encode_display(ref->hdr, o.supersample);

        for (const scene::FilterPreset& preset : presets) {
            progress(texture_name + " " + preset.name);
            s.textures[0].sampler = preset.sampler;
            render::RenderSettings settings;
            settings.width = o.width;
            settings.height = o.height;
            settings.tonemap = render::Tonemap::None;
            settings.msaa = o.msaa;
            std::vector<double> times;
            Row row{texture_name, preset.name};
            // One upload per preset; every timed frame renders it again.
            auto prepared = renderer.prepare(s);
            if (!prepared) {
                return fail(prepared.error());
            }
            for (std::uint32_t f = 0; f < std::max(1u, o.frames); ++f) {
                auto frame = renderer.render(**prepared, settings);
                if (!frame) {
                    return fail(frame.error());
                }
                times.push_back(frame->stats.scene_gpu_ms.value_or(frame->stats.draw_submit_ms));
                if (f == 0) {
                    auto d = image::compare_images(encode_display(frame->hdr, 1), reference,
                                                   {1.0f, 1.0});
                    if (!d) {
                        return fail(d.error());
                    }
                    row.rmse = d->rmse;
                    row.psnr = d->psnr;
                    row.max_abs = d->max_abs;
                    row.texture_bytes = frame->stats.texture_bytes;
                }
            }
            row.gpu_ms = median(times);
            row.gpu_min = *std::min_element(times.begin(), times.end());
            row.gpu_max = *std::max_element(times.begin(), times.end());
            rows.push_back(row);
        }
    }
    std::fprintf(stderr, "\n");
    if (auto v = (*session)->check_validation(); !v) {
        return fail(v.error());
    }
    mark_pareto(rows);

    std::ostringstream csv;
    csv << "texture,setting,rmse,psnr_db,max_abs,gpu_ms_median,gpu_ms_min,gpu_ms_max,texture_bytes,"
           "pareto,msaa\n";
    std::printf("%-8s %-24s %8s %8s %8s %10s %10s %s\n", "texture", "setting", "RMSE", "PSNR",
                "max", "GPU ms", "tex bytes", "pareto");
    for (const Row& r : rows) {
        char line[256];
        std::snprintf(line, sizeof line, "%s,%s,%.6f,%.3f,%.6f,%.3f,%.3f,%.3f,%llu,%s,%u\n",
                      r.texture.c_str(), r.setting.c_str(), r.rmse, r.psnr, r.max_abs, r.gpu_ms,
                      r.gpu_min, r.gpu_max, static_cast<unsigned long long>(r.texture_bytes),
                      r.pareto ? "yes" : "no", o.msaa);
        csv << line;
        std::printf("%-8s %-24s %8.5f %8.2f %8.4f %10.3f %10llu %s\n", r.texture.c_str(),
                    r.setting.c_str(), r.rmse, r.psnr, r.max_abs, r.gpu_ms,
                    static_cast<unsigned long long>(r.texture_bytes), r.pareto ? "yes" : "");
    }

    image::PlotSpec plot;
    plot.title = "texture filtering: error against GPU time (" + std::to_string(o.width) + "x" +
                 std::to_string(o.height) + ", MSAA " + std::to_string(o.msaa) +
                 ", filled = Pareto front)";
    plot.x_label = "scene pass GPU time, ms (median, log scale)";
    plot.y_label = "RMSE vs supersampled reference";
    plot.log_x = true;
    const float colors[2][3] = {{0.15f, 0.35f, 0.8f}, {0.85f, 0.4f, 0.1f}};
    for (std::size_t t = 0; t < std::size(textures); ++t) {
        image::PlotSeries series;
        series.name = textures[t].first;
        std::copy(colors[t], colors[t] + 3, series.color);
        for (const Row& r : rows) {
            if (r.texture == textures[t].first) {
                series.points.push_back({r.gpu_ms, r.rmse, r.setting, r.pareto});
            }
        }
        plot.series.push_back(series);
    }
    auto png = image::scatter_plot(plot);
    if (!png) {
        return fail(png.error());
    }
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (auto s1 = write_file_atomic(dir / "filtering.csv", csv.str()); !s1) {
        return fail(s1.error());
    }
    if (auto s2 = image::save_image(dir / "filtering.png", *png); !s2) {
        return fail(s2.error());
    }
    std::printf("wrote %s and %s\n", (dir / "filtering.csv").c_str(),
                (dir / "filtering.png").c_str());
    return kExitOk;
}

}  // namespace texel::cli
