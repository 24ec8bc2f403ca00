#pragma once
// Scatter plots of labelled points (error against run time) drawn with OpenImageIO's
// ImageBufAlgo (render_line, render_box, render_text with DejaVu Sans).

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
    std::uint32_t width = 900;
    std::uint32_t height = 600;
    std::vector<PlotSeries> series;
};

// An RGB 8-bit image. Non-finite or (with log_x) non-positive x values are left out.
Result<Image> scatter_plot(const PlotSpec& spec);

}  // namespace texel::image
