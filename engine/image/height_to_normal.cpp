#include "image/height_to_normal.hpp"

#include <cmath>

namespace texel::image {

Image height_to_normal(const Image& height, float scale) {
    const std::uint32_t w = height.width(), h = height.height();
    Image out(w, h, 4, PixelType::U8);
    auto at = [&](std::int64_t x, std::int64_t y) {
        const auto wx = static_cast<std::uint32_t>(((x % w) + w) % w);
        const auto wy = static_cast<std::uint32_t>(((y % h) + h) % h);
        return static_cast<double>(height.get(wx, wy, 0));
    };
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            // dh/du and dh/dv per unit of texture coordinate.
            const double hu = (at(x + 1, y) - at(x - 1, y)) * 0.5 * w;
            const double hv = (at(x, y + 1) - at(x, y - 1)) * 0.5 * h;
            // The surface z = scale h(u, v) has normal (-scale h_u, -scale h_v, 1) in (u, v)
            // axes; +Y points up the image (-v), so its component is +scale h_v.
            double nx = -scale * hu, ny = scale * hv, nz = 1.0;
            const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
            nx /= len;
            ny /= len;
            nz /= len;
            out.set(x, y, 0, static_cast<float>(nx * 0.5 + 0.5));
            out.set(x, y, 1, static_cast<float>(ny * 0.5 + 0.5));
            out.set(x, y, 2, static_cast<float>(nz * 0.5 + 0.5));
            out.set(x, y, 3, 1.0f);
        }
    }
    return out;
}

}  // namespace texel::image
