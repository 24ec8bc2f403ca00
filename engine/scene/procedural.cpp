#include "scene/procedural.hpp"

#include <cmath>

namespace texel::scene {
namespace {

void put(image::Image& img, std::uint32_t x, std::uint32_t y, glm::vec3 c) {
    img.set(x, y, 0, c.r);
    img.set(x, y, 1, c.g);
    img.set(x, y, 2, c.b);
    img.set(x, y, 3, 1.0f);
}

glm::vec3 hue(float h) {
    const glm::vec3 k = glm::abs(glm::fract(glm::vec3(h) + glm::vec3(0.0f, 2.0f / 3.0f, 1.0f / 3.0f)) * 6.0f - 3.0f);
    return glm::clamp(k - 1.0f, 0.0f, 1.0f);
}

}  // namespace

image::Image checker_texture(std::uint32_t width, std::uint32_t height, std::uint32_t cells_x,
                             std::uint32_t cells_y, glm::vec3 a, glm::vec3 b) {
    image::Image img(width, height, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < height; ++y) {
        for (std::uint32_t x = 0; x < width; ++x) {
            const std::uint32_t cx = x * cells_x / width;
            const std::uint32_t cy = y * cells_y / height;
            put(img, x, y, ((cx + cy) & 1u) ? b : a);
        }
    }
    return img;
}

image::Image lat_long_texture(std::uint32_t width) {
    const std::uint32_t height = width / 2;
    image::Image img(width, height, 4, image::PixelType::U8);
    const std::uint32_t cell = width / 24;
    const std::uint32_t line = std::max(1u, width / 256);
    for (std::uint32_t y = 0; y < height; ++y) {
        for (std::uint32_t x = 0; x < width; ++x) {
            const float s = (static_cast<float>(x) + 0.5f) / static_cast<float>(width);
            const glm::vec3 tint = glm::mix(glm::vec3(1.0f), hue(s), 0.55f);
            const bool dark = ((x / cell + y / cell) & 1u) != 0;
            glm::vec3 c = dark ? tint * 0.55f : tint;
            const bool grid = (x % cell) < line || (y % cell) < line;
            const bool equator = y >= height / 2 - 2 * line && y < height / 2 + 2 * line;
            const bool meridian = x < 2 * line || x >= width - 2 * line;
            if (equator || meridian) {
                c = glm::vec3(0.9f, 0.1f, 0.1f);
            } else if (grid) {
                c = glm::vec3(0.08f);
            }
            put(img, x, y, c);
        }
    }
    return img;
}

image::Image marked_checker_texture(std::uint32_t size, std::uint32_t cells) {
    image::Image img = checker_texture(size, size, cells, cells, {0.85f, 0.82f, 0.75f}, {0.25f, 0.35f, 0.55f});
    const std::uint32_t m = size / 5;
    for (std::uint32_t y = size / 16; y < size / 16 + m; ++y) {
        for (std::uint32_t x = size / 16; x < size / 16 + m; ++x) {
            // An "L" shape: tells rotation and mirroring apart.
            if (x < size / 16 + m / 3 || y >= size / 16 + 2 * m / 3) {
                put(img, x, y, {0.9f, 0.15f, 0.1f});
            }
        }
    }
    return img;
}

}  // namespace texel::scene
