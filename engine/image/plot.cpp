#include "image/plot.hpp"
#include "image/oiio_api.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace texel::image {
namespace {

constexpr const char* kFont = "DejaVuSans";

std::string format_tick(double v) {
    char buf[32];
    if (std::fabs(v) >= 100.0 || v == std::floor(v)) {
        std::snprintf(buf, sizeof buf, "%.0f", v);
    } else if (std::fabs(v) >= 1.0) {
        std::snprintf(buf, sizeof buf, "%.1f", v);
    } else {
        std::snprintf(buf, sizeof buf, "%.3g", v);
    }
    return buf;
}

}  // namespace

Result<Image> oiio::draw_scatter_plot(const PlotSpec& spec) {
    const int w = static_cast<int>(spec.width);
    const int h = static_cast<int>(spec.height);
    // The legend has a column of its own right of the axes: it never covers a point.
    const int left = 80, right = 200, top = 64, bottom = 60;
    OIIO::ImageBuf buf(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
    const float white[3] = {1.0f, 1.0f, 1.0f};
    const float black[3] = {0.0f, 0.0f, 0.0f};
    const float grid[3] = {0.88f, 0.88f, 0.88f};
    OIIO::ImageBufAlgo::fill(buf, white);

    double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
    auto xt = [&](double x) { return spec.log_x ? std::log10(x) : x; };
    auto yt = [&](double y) { return spec.log_y ? std::log10(y) : y; };
    auto shown = [&](const PlotPoint& p) {
        return std::isfinite(p.x) && std::isfinite(p.y) && !(spec.log_x && p.x <= 0.0) &&
               !(spec.log_y && p.y <= 0.0);
    };
    for (const PlotSeries& s : spec.series) {
        for (const PlotPoint& p : s.points) {
            if (!shown(p)) {
                continue;
            }
            x0 = std::min(x0, xt(p.x));
            x1 = std::max(x1, xt(p.x));
            y0 = std::min(y0, yt(p.y));
            y1 = std::max(y1, yt(p.y));
        }
    }
    if (x0 > x1) {
        return make_error(ErrorCode::InvalidArgument,
                          "plot '" + spec.title + "': no finite points");
    }
    // Margins around the data; a linear y starts at 0 (an error axis).
    const double xpad = std::max(1e-9, (x1 - x0) * 0.08);
    x0 -= xpad;
    x1 += xpad;
    if (spec.log_y) {
        const double ypad = std::max(0.05, (y1 - y0) * 0.08);
        y0 -= ypad;
        y1 += ypad;
    } else {
        y0 = std::min(0.0, y0);
        y1 = y1 + std::max(1e-9, (y1 - y0) * 0.08);
    }
    auto px = [&](double x) {
        return left + static_cast<int>((xt(x) - x0) / (x1 - x0) * (w - left - right));
    };
    auto py = [&](double y) {
        return h - bottom - static_cast<int>((yt(y) - y0) / (y1 - y0) * (h - top - bottom));
    };

    bool text_ok = true;
    auto text = [&](int x, int y, const std::string& s, int size, const float* color) {
        text_ok = OIIO::ImageBufAlgo::render_text(buf, x, y, s, size, kFont, color) && text_ok;
    };
    // Grid and ticks: decades on a log axis (within about a decade every step labelled,
    // else 1, 2 and 5), five steps otherwise. `mark(value)` draws one.
    auto ticks = [](bool log, double lo, double hi, const auto& mark) {
        if (!log) {
            for (int i = 0; i <= 5; ++i) {
                mark(lo + (hi - lo) * i / 5.0, true);
            }
            return;
        }
        for (int e = static_cast<int>(std::floor(lo)); e <= static_cast<int>(std::ceil(hi)); ++e) {
            for (int m = 1; m < 10; ++m) {
                const double v = m * std::pow(10.0, e);
                if (std::log10(v) >= lo && std::log10(v) <= hi) {
                    mark(v, hi - lo < 1.2 || m == 1 || m == 2 || m == 5);
                }
            }
        }
    };
    ticks(spec.log_x, x0, x1, [&](double v, bool label) {
        const int x = px(v);
        OIIO::ImageBufAlgo::render_line(buf, x, top, x, h - bottom, grid);
        if (label) {
            text(x - 8, h - bottom + 18, format_tick(v), 13, black);
        }
    });
    ticks(spec.log_y, y0, y1, [&](double v, bool label) {
        const int y = py(v);
        OIIO::ImageBufAlgo::render_line(buf, left, y, w - right, y, grid);
        if (label) {
            text(8, y + 5, format_tick(v), 13, black);
        }
    });
    OIIO::ImageBufAlgo::render_box(buf, left, top, w - right, h - bottom, black);
    text(left, 26, spec.title, 18, black);
    text(w / 2 - 80, h - 15, spec.x_label, 15, black);
    text(8, top - 12, spec.y_label, 15, black);

    int legend_y = top + 20;
    const float noisy_grey[3] = {0.62f, 0.62f, 0.62f};
    bool any_noisy = false;
    // Markers first, then the labels, placed where they overlap no other label, marker or
    // the legend (a label with no free place is left out).
    struct Drawn {
        int x, y;
        const PlotPoint* p;
        const PlotSeries* s;
    };
    std::vector<Drawn> drawn;
    for (const PlotSeries& s : spec.series) {
        OIIO::ImageBufAlgo::render_box(buf, w - right + 14, legend_y - 10, w - right + 24, legend_y,
                                       s.color, true);
        text(w - right + 32, legend_y, s.name, 14, black);
        legend_y += 20;
        for (const PlotPoint& p : s.points) {
            if (!shown(p)) {
                continue;
            }
            const int x = px(p.x), y = py(p.y);
            drawn.push_back({x, y, &p, &s});
            if (p.noisy) {
                // A cross in the series' colour, its label grey: a time not to trust.
                any_noisy = true;
                OIIO::ImageBufAlgo::render_line(buf, x - 4, y - 4, x + 4, y + 4, s.color);
                OIIO::ImageBufAlgo::render_line(buf, x - 4, y + 4, x + 4, y - 4, s.color);
                continue;
            }
            OIIO::ImageBufAlgo::render_box(buf, x - 4, y - 4, x + 4, y + 4, s.color, p.highlight);
            OIIO::ImageBufAlgo::render_box(buf, x - 4, y - 4, x + 4, y + 4, s.color, false);
        }
    }
    std::vector<PlotRect> blocked;
    std::vector<LabelAnchor> anchors;
    std::vector<OIIO::ROI> extents;
    // The Pareto front's labels are placed first, so thinning leaves those.
    std::stable_sort(drawn.begin(), drawn.end(), [](const Drawn& a, const Drawn& b) {
        return a.p->highlight && !b.p->highlight;
    });
    for (const Drawn& d : drawn) {
        blocked.push_back({d.x - 5, d.y - 5, d.x + 6, d.y + 6});
        // No label, no box (text_size of "" is an inverted box: its width overflows).
        const OIIO::ROI e =
            d.p->label.empty() ? OIIO::ROI() : OIIO::ImageBufAlgo::text_size(d.p->label, 12, kFont);
        const bool sized = e.defined() && e.xend > e.xbegin && e.yend > e.ybegin;
        extents.push_back(e);
        anchors.push_back({d.x, d.y, sized ? e.width() : 0, sized ? e.height() : 0});
    }
    const auto placed = place_labels(anchors, {left + 1, top + 1, w - right, h - bottom}, blocked);
    for (std::size_t i = 0; i < drawn.size(); ++i) {
        if (!placed[i] || drawn[i].p->label.empty() || anchors[i].width == 0) {
            continue;
        }
        // text_size's box is relative to the text's origin (its baseline's left end).
        text(placed[i]->x0 - extents[i].xbegin, placed[i]->y0 - extents[i].ybegin,
             drawn[i].p->label, 12, drawn[i].p->noisy ? noisy_grey : drawn[i].s->color);
    }
    if (any_noisy) {
        const int lx = w - right + 19;
        OIIO::ImageBufAlgo::render_line(buf, lx - 5, legend_y - 10, lx + 5, legend_y, black);
        OIIO::ImageBufAlgo::render_line(buf, lx - 5, legend_y, lx + 5, legend_y - 10, black);
        text(w - right + 32, legend_y, "time too noisy", 14, black);
    }
    if (!text_ok) {
        return make_error(ErrorCode::NotFound,
                          "plot: cannot draw text with font " + std::string(kFont) +
                              " (install fonts-dejavu-core): " + buf.geterror());
    }
    Image out(spec.width, spec.height, 3, PixelType::F32);
    buf.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, out.data());
    return out.converted(PixelType::U8, 3);
}

}  // namespace texel::image
