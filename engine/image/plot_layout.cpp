// Label placement for image/plot.hpp's scatter plots. Here, not in plot.cpp, because it
// needs no OpenImageIO: the engine library and its unit tests have it without the plugin.
#include <algorithm>

#include "image/plot.hpp"

namespace texel::image {

std::vector<std::optional<PlotRect>> place_labels(const std::vector<LabelAnchor>& anchors,
                                                  PlotRect area, std::vector<PlotRect> blocked) {
    std::vector<std::optional<PlotRect>> out;
    out.reserve(anchors.size());
    for (const LabelAnchor& a : anchors) {
        std::optional<PlotRect> chosen;
        for (int reach : {7, 16}) {
            const int w = a.width, h = a.height;
            // (x0, y0) of each place, in the order above.
            const int places[8][2] = {
                {a.x + reach, a.y - h / 2},         {a.x - reach - w, a.y - h / 2},
                {a.x - w / 2, a.y - reach - h},     {a.x - w / 2, a.y + reach},
                {a.x + reach, a.y - reach - h},     {a.x + reach, a.y + reach},
                {a.x - reach - w, a.y - reach - h}, {a.x - reach - w, a.y + reach},
            };
            for (const auto& p : places) {
                const PlotRect r{p[0], p[1], p[0] + w, p[1] + h};
                if (!r.inside(area)) {
                    continue;
                }
                if (std::none_of(blocked.begin(), blocked.end(),
                                 [&](const PlotRect& b) { return r.overlaps(b); })) {
                    chosen = r;
                    break;
                }
            }
            if (chosen) {
                break;
            }
        }
        if (chosen) {
            blocked.push_back(*chosen);
        }
        out.push_back(chosen);
    }
    return out;
}

}  // namespace texel::image
