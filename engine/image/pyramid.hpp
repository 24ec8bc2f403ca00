#pragma once
// CPU reference mip pyramid: each level is a box filter of the one above it, computed on
// linear values. Used where the device cannot blit a format and as the reference that
// GPU-generated levels are tested against.

#include <vector>

#include "image/image.hpp"

namespace texel::image {

// sRGB transfer functions (IEC 61966-2-1), scalar.
float srgb_to_linear(float v);
float linear_to_srgb(float v);

// One level down: max(1, w/2) x max(1, h/2), each destination texel the area average of
// the source over its footprint (width n/m source texels: exactly 2 for even sizes, a
// little more for odd ones, e.g. 15 -> 7), so no source texel is dropped or shifted. With
// `srgb`, channels 0-2 are decoded before filtering and encoded after; alpha is linear.
Image downsample_box(const Image& src, bool srgb);

// As downsample_box, halving only the axes asked for (rip-map levels halve one at a time).
Image downsample_box_axes(const Image& src, bool srgb, bool halve_x, bool halve_y);

// Level 0 (a copy of `base`) down to 1x1.
std::vector<Image> build_pyramid(const Image& base, bool srgb);
// Levels 1 down to 1x1 (build_pyramid without the copy of the base).
std::vector<Image> build_mips(const Image& base, bool srgb);

}  // namespace texel::image
