#pragma once
// Scatter plots of labelled points (error against run time) drawn with OpenImageIO's
// ImageBufAlgo (render_line, render_box, render_text with DejaVu Sans).

#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"

namespace texel::image {

struct PlotPoint {
    double x = 0.0;
    double y = 0.0;
    std::string label;
    bool highlight = false;  // drawn filled (e.g. on the Pareto front)
    bool noisy = false;      // its time (x or y) is not to trust (Spread::noisy): drawn grey
};

struct PlotSeries {
    std::string name;
    float color[3] = {0.2f, 0.4f, 0.9f};
    std::vector<PlotPoint> points;
};

struct PlotSpec {
    std::string title;
    std::string x_label;
    std::string y_label;
    bool log_x = false;
    bool log_y = false;  // decades; y then need not start at 0
    std::uint32_t width = 900;
    std::uint32_t height = 600;
    std::vector<PlotSeries> series;
};

// A box in pixels: [x0, x1) x [y0, y1).
struct PlotRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool overlaps(const PlotRect& o) const {
        return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
    }
    bool inside(const PlotRect& o) const {
        return x0 >= o.x0 && y0 >= o.y0 && x1 <= o.x1 && y1 <= o.y1;
    }
};

// A label to place: the marker's centre and the text's width and height.
struct LabelAnchor {
    int x = 0, y = 0;
    int width = 0, height = 0;
};

// Where each label goes: beside its marker, at the first of eight places (right, left,
// above, below, then the four diagonals; then the same twice as far out) that lies inside
// `area` and overlaps neither a label placed before it nor anything in `blocked` (the
// markers, the legend). nullopt where no place is free: that label is left out (thinned),
// its point still drawn. Deterministic: anchors are placed in order.
std::vector<std::optional<PlotRect>> place_labels(const std::vector<LabelAnchor>& anchors,
                                                  PlotRect area, std::vector<PlotRect> blocked);

// An RGB 8-bit image; labels placed by place_labels (every point's marker is drawn).
// Non-finite values, and non-positive ones on a log axis, are left out.
Result<Image> scatter_plot(const PlotSpec& spec);

}  // namespace texel::image
