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
    const glm::vec3 k = glm::abs(
        glm::fract(glm::vec3(h) + glm::vec3(0.0f, 2.0f / 3.0f, 1.0f / 3.0f)) * 6.0f - 3.0f);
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
    image::Image img =
        checker_texture(size, size, cells, cells, {0.85f, 0.82f, 0.75f}, {0.25f, 0.35f, 0.55f});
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

image::Image magnification_texture() {
    image::Image img = checker_texture(16, 16, 2, 2, {0.85f, 0.85f, 0.8f}, {0.65f, 0.7f, 0.75f});
    for (std::uint32_t i = 0; i < 16; ++i) {
        put(img, i, i, {0.1f, 0.1f, 0.1f});  // diagonal
    }
    for (std::uint32_t y = 0; y < 16; ++y) {
        for (std::uint32_t x = 0; x < 16; ++x) {
            const float dx = static_cast<float>(x) - 10.5f, dy = static_cast<float>(y) - 5.5f;
            const float r = std::sqrt(dx * dx + dy * dy);
            if (r > 2.5f && r < 3.6f) {
                put(img, x, y, {0.85f, 0.1f, 0.1f});  // ring
            }
        }
    }
    for (std::uint32_t i = 9; i < 14; ++i) {
        put(img, i, 12, {0.1f, 0.2f, 0.8f});  // cross, one texel wide
        put(img, 11, i - 2, {0.1f, 0.2f, 0.8f});
    }
    for (std::uint32_t y = 11; y < 15; ++y) {
        for (std::uint32_t x = 1; x < 5; ++x) {
            put(img, x, y, {x < 3 ? 0.95f : 0.1f, 0.75f, y < 13 ? 0.1f : 0.9f});  // colour blocks
        }
    }
    return img;
}

image::Image text_like_texture(std::uint32_t size) {
    image::Image img(size, size, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < size; ++y) {
        for (std::uint32_t x = 0; x < size; ++x) {
            put(img, x, y, {0.92f, 0.9f, 0.84f});
        }
    }
    std::uint32_t state = 12345u;
    auto next = [&state] {
        state = state * 1664525u + 1013904223u;  // LCG: deterministic on every platform
        return state >> 8;
    };
    for (std::uint32_t row = 2; row + 8 < size; row += 10) {
        for (std::uint32_t col = 2; col + 5 < size; col += 6) {
            if (next() % 7 == 0) {
                continue;  // a space between words
            }
            const std::uint32_t bits = next();
            for (std::uint32_t gy = 0; gy < 7; ++gy) {
                for (std::uint32_t gx = 0; gx < 5; ++gx) {
                    // Strokes: full rows or columns of the glyph cell chosen by the bits.
                    const bool vertical = (bits >> gx) & 1u;
                    const bool horizontal = (gy % 3 == 0) && ((bits >> (8 + gy / 3)) & 1u);
                    if (vertical || horizontal) {
                        put(img, col + gx, row + gy, {0.08f, 0.08f, 0.1f});
                    }
                }
            }
        }
    }
    return img;
}

}  // namespace texel::scene
