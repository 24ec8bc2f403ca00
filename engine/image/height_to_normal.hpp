#pragma once
// Height map -> tangent-space normal map (glTF convention: +X along u, +Y green pointing
// up the image, i.e. towards v = 0; encoded n * 0.5 + 0.5 in 8-bit UNORM).
// `scale` is the height of white above black in texture-coordinate units (the texture's
// width is 1). The slopes are central differences over one texel, wrapping at the edges
// (height maps tile), so a bump-shaded surface and the converted map shade alike
// (tests/gpu/surface_test.cpp).

#include "image/image.hpp"

namespace texel::image {

// The R channel of `height` (any pixel type, 0..1) -> RGBA U8 normal map, alpha 1.
Image height_to_normal(const Image& height, float scale);

}  // namespace texel::image
