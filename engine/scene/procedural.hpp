#pragma once
// Textures the project generates itself, so built-in scenes need no files. All return
// 4-channel U8 images holding sRGB-encoded colour.

#include <cstdint>

#include <glm/glm.hpp>

#include "image/image.hpp"

namespace texel::scene {

// Checkerboard of `cells_x` x `cells_y` squares alternating between two colours (sRGB, 0..1).
image::Image checker_texture(std::uint32_t width, std::uint32_t height, std::uint32_t cells_x,
                             std::uint32_t cells_y, glm::vec3 a, glm::vec3 b);

// Latitude/longitude grid for spheres: 2:1 image, a checker of 24 x 12 cells tinted by
// longitude (hue goes once round the sphere), dark lines every 15 degrees, a thicker line
// at the equator and the prime meridian (s = 0), so orientation and seams are visible.
image::Image lat_long_texture(std::uint32_t width);

// Checker with a marker in the top-left corner of the image (shows orientation per face).
image::Image marked_checker_texture(std::uint32_t size, std::uint32_t cells);

// 16x16 test card for magnification: a diagonal, a ring, a one-texel cross and colour
// blocks, so nearest, bilinear and bicubic look plainly different close up.
image::Image magnification_texture();

// High-frequency "text": rows of 5x7 pseudo-glyphs with one-texel strokes, dark on light,
// from a fixed seed (the same image every run).
image::Image text_like_texture(std::uint32_t size);

// Height maps (4-channel U8, the height in every colour channel, linear 0..1, 1 high),
// seamless when repeated:
// Dimples: the peel of an orange; jittered pits, `cells_x` x `cells_y` of them, each a
// smooth cup between flat rims (from a fixed seed).
image::Image dimple_height_texture(std::uint32_t width, std::uint32_t height, std::uint32_t cells_x,
                                   std::uint32_t cells_y);
// Orange peel colour (sRGB): a deep orange, darker and redder in the pits of
// dimple_height_texture(width, height, cells_x, cells_y), which it matches texel for texel.
image::Image orange_peel_texture(std::uint32_t width, std::uint32_t height, std::uint32_t cells_x,
                                 std::uint32_t cells_y);
// Tiles: `cells` x `cells` raised squares with rounded edges and grooves between them.
image::Image tile_height_texture(std::uint32_t size, std::uint32_t cells);

}  // namespace texel::scene
