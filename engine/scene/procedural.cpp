#include "scene/procedural.hpp"

#include <algorithm>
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

namespace {

// A hash of a cell to a point in [0.2, 0.8]^2 of it (the same every run).
glm::vec2 cell_point(std::int64_t cx, std::int64_t cy) {
    std::uint64_t h = static_cast<std::uint64_t>(cx) * 0x9E3779B97F4A7C15ull ^
                      static_cast<std::uint64_t>(cy) * 0xC2B2AE3D27D4EB4Full;
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 32;
    const float a = static_cast<float>(h & 0xFFFF) / 65535.0f;
    const float b = static_cast<float>((h >> 16) & 0xFFFF) / 65535.0f;
    return glm::vec2(0.2f + 0.6f * a, 0.2f + 0.6f * b);
}

void set_grey(image::Image& img, std::uint32_t x, std::uint32_t y, float v) {
    for (std::uint32_t c = 0; c < 3; ++c) {
        img.set(x, y, c, v);
    }
    img.set(x, y, 3, 1.0f);
}

}  // namespace

image::Image dimple_height_texture(std::uint32_t width, std::uint32_t height, std::uint32_t cells_x,
                                   std::uint32_t cells_y) {
    image::Image img(width, height, 4, image::PixelType::U8);
    const auto nx = static_cast<std::int64_t>(cells_x), ny = static_cast<std::int64_t>(cells_y);
    for (std::uint32_t y = 0; y < height; ++y) {
        for (std::uint32_t x = 0; x < width; ++x) {
            const glm::vec2 p((x + 0.5f) / width * cells_x, (y + 0.5f) / height * cells_y);
            const auto cx = static_cast<std::int64_t>(std::floor(p.x));
            const auto cy = static_cast<std::int64_t>(std::floor(p.y));
            float nearest = 10.0f;
            for (std::int64_t j = -1; j <= 1; ++j) {
                for (std::int64_t i = -1; i <= 1; ++i) {
                    // Wrapped cell indices: the pattern repeats across the image's edges.
                    const std::int64_t wx = ((cx + i) % nx + nx) % nx;
                    const std::int64_t wy = ((cy + j) % ny + ny) % ny;
                    const glm::vec2 q = glm::vec2(cx + i, cy + j) + cell_point(wx, wy);
                    nearest = std::min(nearest, glm::length(p - q));
                }
            }
            // A cup of radius 0.35 cells: depth 1 at its centre, 0 on the rim.
            const float t = std::clamp(nearest / 0.35f, 0.0f, 1.0f);
            set_grey(img, x, y, 1.0f - 0.8f * (1.0f - t * t) * (1.0f - t * t));
        }
    }
    return img;
}

image::Image orange_peel_texture(std::uint32_t width, std::uint32_t height, std::uint32_t cells_x,
                                 std::uint32_t cells_y) {
    const image::Image pits = dimple_height_texture(width, height, cells_x, cells_y);
    image::Image img(width, height, 4, image::PixelType::U8);
    const glm::vec3 rim(0.98f, 0.55f, 0.08f), pit(0.85f, 0.38f, 0.04f);
    for (std::uint32_t y = 0; y < height; ++y) {
        for (std::uint32_t x = 0; x < width; ++x) {
            const glm::vec3 c = glm::mix(pit, rim, pits.get(x, y, 0));
            for (std::uint32_t k = 0; k < 3; ++k) {
                img.set(x, y, k, c[k]);
            }
            img.set(x, y, 3, 1.0f);
        }
    }
    return img;
}

image::Image tile_height_texture(std::uint32_t size, std::uint32_t cells) {
    image::Image img(size, size, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < size; ++y) {
        for (std::uint32_t x = 0; x < size; ++x) {
            const glm::vec2 p((x + 0.5f) / size * cells, (y + 0.5f) / size * cells);
            const glm::vec2 f = p - glm::floor(p);
            // Distance to the tile's edge, in cells: grooves 0.06 wide, bevels 0.1.
            const float edge = std::min(std::min(f.x, 1.0f - f.x), std::min(f.y, 1.0f - f.y));
            const float v = std::clamp((edge - 0.03f) / 0.1f, 0.0f, 1.0f);
            set_grey(img, x, y, v * v * (3.0f - 2.0f * v));
        }
    }
    return img;
}

}  // namespace texel::scene
