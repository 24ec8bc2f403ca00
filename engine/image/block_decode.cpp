// The block decoders of KTX2 payloads (declared in image/ktx2.hpp): UASTC, ETC1S, BC6H and
// BC1-BC5/BC7 blocks into images, one 4x4 block at a time.
#include "image/ktx2.hpp"

#include <algorithm>
#include <array>
#include <cstring>

#include "image/bc6h.hpp"
#include "image/bc7.hpp"
#include "image/etc1s.hpp"
#include "image/uastc.hpp"

namespace texel::image {

namespace {

// A w x h 8-bit RGBA image from its 4x4 blocks in rows: `block(index, texels)` fills the
// 16 RGBA texels (64 bytes) of block `index`; partial blocks are clipped.
template <class Block>
Image rgba8_from_blocks(std::uint32_t width, std::uint32_t height, Block&& block) {
    Image img = Image::uninitialized(width, height, 4, PixelType::U8);
    const std::uint32_t bw = (width + 3) / 4, bh = (height + 3) / 4;
    auto* dst = reinterpret_cast<std::uint8_t*>(img.data());
    std::array<std::uint8_t, 64> texels{};
    for (std::uint32_t by = 0; by < bh; ++by) {
        for (std::uint32_t bx = 0; bx < bw; ++bx) {
            block(std::size_t{by} * bw + bx, texels);
            const std::uint32_t n = std::min(4u, width - bx * 4);
            for (std::uint32_t y = 0; y < 4 && by * 4 + y < height; ++y) {
                std::memcpy(dst + ((std::size_t{by} * 4 + y) * width + bx * 4) * 4, &texels[y * 16],
                            n * 4);
            }
        }
    }
    return img;
}

// BC1's colour block: two RGB565 end points and 2-bit indices. `four` forces the
// four-colour mode (BC2 and BC3 colour); otherwise c0 <= c1 selects three colours and
// index 3 is black, transparent where `alpha` is set (BC1 RGBA).
void bc1_block(const unsigned char* b, bool four, bool alpha, std::array<std::uint8_t, 64>& out) {
    const std::uint32_t c0 = b[0] | (b[1] << 8), c1 = b[2] | (b[3] << 8);
    auto rgb = [](std::uint32_t c) {
        const std::uint32_t r = (c >> 11) & 31, g = (c >> 5) & 63, bl = c & 31;
        return std::array<int, 3>{static_cast<int>((r << 3) | (r >> 2)),
                                  static_cast<int>((g << 2) | (g >> 4)),
                                  static_cast<int>((bl << 3) | (bl >> 2))};
    };
    const std::array<int, 3> e0 = rgb(c0), e1 = rgb(c1);
    std::array<std::array<int, 4>, 4> palette{};
    palette[0] = {e0[0], e0[1], e0[2], 255};
    palette[1] = {e1[0], e1[1], e1[2], 255};
    if (four || c0 > c1) {
        for (int k = 0; k < 3; ++k) {
            palette[2][k] = (2 * e0[k] + e1[k]) / 3;
            palette[3][k] = (e0[k] + 2 * e1[k]) / 3;
        }
        palette[2][3] = palette[3][3] = 255;
    } else {
        for (int k = 0; k < 3; ++k) {
            palette[2][k] = (e0[k] + e1[k]) / 2;
        }
        palette[2][3] = 255;
        palette[3] = {0, 0, 0, alpha ? 0 : 255};
    }
    const std::uint32_t bits = b[4] | (b[5] << 8) | (b[6] << 16) | (std::uint32_t{b[7]} << 24);
    for (int i = 0; i < 16; ++i) {
        const auto& c = palette[(bits >> (2 * i)) & 3];
        for (int k = 0; k < 4; ++k) {
            out[i * 4 + k] = static_cast<std::uint8_t>(c[k]);
        }
    }
}

// BC4's block: two 8-bit end points and 3-bit indices, into channel `channel` of `out`.
void bc4_block(const unsigned char* b, int channel, std::array<std::uint8_t, 64>& out) {
    const int r0 = b[0], r1 = b[1];
    std::array<int, 8> v{r0, r1};
    if (r0 > r1) {
        for (int k = 1; k < 7; ++k) {
            v[k + 1] = ((7 - k) * r0 + k * r1) / 7;
        }
    } else {
        for (int k = 1; k < 5; ++k) {
            v[k + 1] = ((5 - k) * r0 + k * r1) / 5;
        }
        v[6] = 0;
        v[7] = 255;
    }
    std::uint64_t bits = 0;
    for (int k = 0; k < 6; ++k) {
        bits |= std::uint64_t{b[2 + k]} << (8 * k);
    }
    for (int i = 0; i < 16; ++i) {
        out[i * 4 + channel] = static_cast<std::uint8_t>(v[(bits >> (3 * i)) & 7]);
    }
}

}  // namespace

Result<Image> decode_uastc(std::span<const unsigned char> blocks, std::uint32_t width,
                           std::uint32_t height) {
    std::uint64_t bad = 0;
    std::uint64_t first_bad = 0;
    Image img = rgba8_from_blocks(width, height, [&](std::size_t b, auto& texels) {
        if (!decode_uastc_block(std::span<const unsigned char, 16>(blocks.data() + b * 16, 16),
                                texels.data())) {
            first_bad = bad++ == 0 ? b : first_bad;
        }
    });
    if (bad != 0) {
        const std::uint32_t bw = (width + 3) / 4;
        return make_error(
            ErrorCode::ParseError,
            std::to_string(bad) + " of " + std::to_string(std::uint64_t{bw} * ((height + 3) / 4)) +
                " blocks are not valid UASTC (the first is block " +
                std::to_string(first_bad % bw) + ", " + std::to_string(first_bad / bw) + ")");
    }
    return img;
}

Image decode_etc1s(std::span<const unsigned char> blocks, std::uint32_t width, std::uint32_t height,
                   bool alpha) {
    const std::size_t stride = kEtc1sBlockBytes * (alpha ? 2 : 1);
    return rgba8_from_blocks(width, height, [&](std::size_t b, auto& texels) {
        const unsigned char* at = blocks.data() + b * stride;
        decode_etc1s_block(at, alpha ? at + kEtc1sBlockBytes : nullptr, texels.data());
    });
}

Image decode_bc6h(std::span<const unsigned char> blocks, std::uint32_t width, std::uint32_t height,
                  bool is_signed) {
    Image img = Image::uninitialized(width, height, 4, PixelType::F16);
    const std::uint32_t bw = (width + 3) / 4, bh = (height + 3) / 4;
    auto* dst = reinterpret_cast<std::uint16_t*>(img.data());
    std::array<std::uint16_t, 48> texels{};
    for (std::uint32_t by = 0; by < bh; ++by) {
        for (std::uint32_t bx = 0; bx < bw; ++bx) {
            decode_bc6h_block(blocks.data() + (std::size_t{by} * bw + bx) * 16, is_signed,
                              texels.data());
            for (std::uint32_t y = 0; y < 4 && by * 4 + y < height; ++y) {
                for (std::uint32_t x = 0; x < 4 && bx * 4 + x < width; ++x) {
                    std::uint16_t* t = dst + ((std::size_t{by} * 4 + y) * width + bx * 4 + x) * 4;
                    std::memcpy(t, &texels[(y * 4 + x) * 3], 6);
                    t[3] = 0x3C00;  // 1.0
                }
            }
        }
    }
    return img;
}

Image decode_bc(std::span<const unsigned char> blocks, std::uint32_t width, std::uint32_t height,
                std::uint32_t format) {
    const bool bc1 = format >= 131 && format <= 134;
    const std::size_t block_bytes = bc1 || format == 139 ? 8 : 16;
    return rgba8_from_blocks(width, height, [&](std::size_t index, auto& texels) {
        const unsigned char* b = blocks.data() + index * block_bytes;
        if (bc1) {
            bc1_block(b, false, format == 133 || format == 134, texels);
        } else if (format == 135 || format == 136) {  // BC2: explicit 4-bit alpha
            bc1_block(b + 8, true, false, texels);
            for (int i = 0; i < 16; ++i) {
                const int a = (b[i / 2] >> (4 * (i % 2))) & 15;
                texels[i * 4 + 3] = static_cast<std::uint8_t>(a * 17);
            }
        } else if (format == 145 || format == 146) {
            decode_bc7_block(b, texels.data());
        } else if (format == 137 || format == 138) {  // BC3: BC4 alpha + colour
            bc1_block(b + 8, true, false, texels);
            bc4_block(b, 3, texels);
        } else {  // BC4 (r), BC5 (r, g)
            for (int i = 0; i < 16; ++i) {
                texels[i * 4 + 0] = texels[i * 4 + 1] = texels[i * 4 + 2] = 0;
                texels[i * 4 + 3] = 255;
            }
            bc4_block(b, 0, texels);
            if (format == 141) {
                bc4_block(b + 8, 1, texels);
            }
        }
    });
}

}  // namespace texel::image
