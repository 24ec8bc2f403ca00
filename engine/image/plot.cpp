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

// The plot being drawn: the picture, its margins and the data range its axes show.
struct Canvas {
    const PlotSpec& spec;
    int w, h;
    // The legend has a column of its own right of the axes: it never covers a point.
    int left = 80, right = 200, top = 64, bottom = 60;
    OIIO::ImageBuf buf;
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // axis range, in axis units (log10 where log)
    bool text_ok = true;

    explicit Canvas(const PlotSpec& s)
        : spec(s),
          w(static_cast<int>(s.width)),
          h(static_cast<int>(s.height)),
          buf(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT)) {}

    double xt(double x) const { return spec.log_x ? std::log10(x) : x; }
    double yt(double y) const { return spec.log_y ? std::log10(y) : y; }
    bool shown(const PlotPoint& p) const {
        return std::isfinite(p.x) && std::isfinite(p.y) && !(spec.log_x && p.x <= 0.0) &&
               !(spec.log_y && p.y <= 0.0);
    }
    int px(double x) const {
        return left + static_cast<int>((xt(x) - x0) / (x1 - x0) * (w - left - right));
    }
    int py(double y) const {
        return h - bottom - static_cast<int>((yt(y) - y0) / (y1 - y0) * (h - top - bottom));
    }
    void text(int x, int y, const std::string& s, int size, const float* color) {
        text_ok = OIIO::ImageBufAlgo::render_text(buf, x, y, s, size, kFont, color) && text_ok;
    }
};

constexpr float kBlack[3] = {0.0f, 0.0f, 0.0f};
constexpr float kNoisyGrey[3] = {0.62f, 0.62f, 0.62f};

// The axes' range over every shown point, with margins; a linear y starts at 0 (an error
// axis). False when no point is finite.
bool fit_range(Canvas& c) {
    double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const PlotSeries& s : c.spec.series) {
        for (const PlotPoint& p : s.points) {
            if (!c.shown(p)) {
                continue;
            }
            x0 = std::min(x0, c.xt(p.x));
            x1 = std::max(x1, c.xt(p.x));
            y0 = std::min(y0, c.yt(p.y));
            y1 = std::max(y1, c.yt(p.y));
        }
    }
    if (x0 > x1) {
        return false;
    }
    const double xpad = std::max(1e-9, (x1 - x0) * 0.08);
    c.x0 = x0 - xpad;
    c.x1 = x1 + xpad;
    if (c.spec.log_y) {
        const double ypad = std::max(0.05, (y1 - y0) * 0.08);
        c.y0 = y0 - ypad;
        c.y1 = y1 + ypad;
    } else {
        c.y0 = std::min(0.0, y0);
        c.y1 = y1 + std::max(1e-9, (y1 - c.y0) * 0.08);
    }
    return true;
}

// Grid and ticks: decades on a log axis (within about a decade every step labelled, else
// 1, 2 and 5), five steps otherwise. `mark(value, labelled)` draws one.
template <typename Mark>
void ticks(bool log, double lo, double hi, const Mark& mark) {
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
}

// The grid, the ticks and their labels, the frame, the title and the axis labels.
void draw_axes(Canvas& c) {
    const float grid[3] = {0.88f, 0.88f, 0.88f};
    ticks(c.spec.log_x, c.x0, c.x1, [&](double v, bool label) {
        const int x = c.px(v);
        OIIO::ImageBufAlgo::render_line(c.buf, x, c.top, x, c.h - c.bottom, grid);
        if (label) {
            c.text(x - 8, c.h - c.bottom + 18, format_tick(v), 13, kBlack);
        }
    });
    ticks(c.spec.log_y, c.y0, c.y1, [&](double v, bool label) {
        const int y = c.py(v);
        OIIO::ImageBufAlgo::render_line(c.buf, c.left, y, c.w - c.right, y, grid);
        if (label) {
            c.text(8, y + 5, format_tick(v), 13, kBlack);
        }
    });
    OIIO::ImageBufAlgo::render_box(c.buf, c.left, c.top, c.w - c.right, c.h - c.bottom, kBlack);
    c.text(c.left, 26, c.spec.title, 18, kBlack);
    c.text(c.w / 2 - 80, c.h - 15, c.spec.x_label, 15, kBlack);
    c.text(8, c.top - 12, c.spec.y_label, 15, kBlack);
}

struct Drawn {
    int x, y;
    const PlotPoint* p;
    const PlotSeries* s;
};

// Each series' legend entry and markers (a noisy point a cross: a time not to trust);
// returns the markers drawn, and sets `legend_y` below the legend and `any_noisy`.
std::vector<Drawn> draw_markers(Canvas& c, int& legend_y, bool& any_noisy) {
    std::vector<Drawn> drawn;
    for (const PlotSeries& s : c.spec.series) {
        const int lx = c.w - c.right;
        OIIO::ImageBufAlgo::render_box(c.buf, lx + 14, legend_y - 10, lx + 24, legend_y, s.color,
                                       true);
        c.text(lx + 32, legend_y, s.name, 14, kBlack);
        legend_y += 20;
        for (const PlotPoint& p : s.points) {
            if (!c.shown(p)) {
                continue;
            }
            const int x = c.px(p.x), y = c.py(p.y);
            drawn.push_back({x, y, &p, &s});
            if (p.noisy) {
                any_noisy = true;
                OIIO::ImageBufAlgo::render_line(c.buf, x - 4, y - 4, x + 4, y + 4, s.color);
                OIIO::ImageBufAlgo::render_line(c.buf, x - 4, y + 4, x + 4, y - 4, s.color);
                continue;
            }
            OIIO::ImageBufAlgo::render_box(c.buf, x - 4, y - 4, x + 4, y + 4, s.color, p.highlight);
            OIIO::ImageBufAlgo::render_box(c.buf, x - 4, y - 4, x + 4, y + 4, s.color, false);
        }
    }
    return drawn;
}

// The markers' labels, placed where they overlap no other label, marker or the legend (a
// label with no free place is left out); the Pareto front's first, so thinning keeps those.
void draw_labels(Canvas& c, std::vector<Drawn>& drawn) {
    std::vector<PlotRect> blocked;
    std::vector<LabelAnchor> anchors;
    std::vector<OIIO::ROI> extents;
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
    const auto placed =
        place_labels(anchors, {c.left + 1, c.top + 1, c.w - c.right, c.h - c.bottom}, blocked);
    for (std::size_t i = 0; i < drawn.size(); ++i) {
        if (!placed[i] || drawn[i].p->label.empty() || anchors[i].width == 0) {
            continue;
        }
        // text_size's box is relative to the text's origin (its baseline's left end).
        c.text(placed[i]->x0 - extents[i].xbegin, placed[i]->y0 - extents[i].ybegin,
               drawn[i].p->label, 12, drawn[i].p->noisy ? kNoisyGrey : drawn[i].s->color);
    }
}

}  // namespace

Result<Image> oiio::draw_scatter_plot(const PlotSpec& spec) {
    Canvas c(spec);
    const float white[3] = {1.0f, 1.0f, 1.0f};
    OIIO::ImageBufAlgo::fill(c.buf, white);
    if (!fit_range(c)) {
        return make_error(ErrorCode::InvalidArgument,
                          "plot '" + spec.title + "': no finite points");
    }
    draw_axes(c);
    int legend_y = c.top + 20;
    bool any_noisy = false;
    std::vector<Drawn> drawn = draw_markers(c, legend_y, any_noisy);
    draw_labels(c, drawn);
    if (any_noisy) {
        const int lx = c.w - c.right + 19;
        OIIO::ImageBufAlgo::render_line(c.buf, lx - 5, legend_y - 10, lx + 5, legend_y, kBlack);
        OIIO::ImageBufAlgo::render_line(c.buf, lx - 5, legend_y, lx + 5, legend_y - 10, kBlack);
        c.text(c.w - c.right + 32, legend_y, "time too noisy", 14, kBlack);
    }
    if (!c.text_ok) {
        return make_error(ErrorCode::NotFound,
                          "plot: cannot draw text with font " + std::string(kFont) +
                              " (install fonts-dejavu-core): " + c.buf.geterror());
    }
    Image out(spec.width, spec.height, 3, PixelType::F32);
    c.buf.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, out.data());
    return out.converted(PixelType::U8, 3);
}

}  // namespace texel::image
