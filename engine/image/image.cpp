#include "image/image.hpp"

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/assert.hpp"

namespace texel::image {

std::size_t pixel_type_size(PixelType type) {
    switch (type) {
        case PixelType::U8:
            return 1;
        case PixelType::U16:
            return 2;
        case PixelType::F16:
            return 2;
        case PixelType::F32:
            return 4;
    }
    return 0;
}

const char* pixel_type_name(PixelType type) {
    switch (type) {
        case PixelType::U8:
            return "u8";
        case PixelType::U16:
            return "u16";
        case PixelType::F16:
            return "f16";
        case PixelType::F32:
            return "f32";
    }
    return "?";
}

Image::Image(std::uint32_t width, std::uint32_t height, std::uint32_t channels, PixelType type)
    : m_width(width), m_height(height), m_channels(channels), m_type(type) {
    TEXEL_ASSERT(channels >= 1 && channels <= 4, "images have 1 to 4 channels");
    m_pixels.assign(static_cast<std::size_t>(width) * height * channels * pixel_type_size(type),
                    std::byte{0});
}

Image Image::uninitialized(std::uint32_t width, std::uint32_t height, std::uint32_t channels,
                           PixelType type) {
    TEXEL_ASSERT(channels >= 1 && channels <= 4, "images have 1 to 4 channels");
    Image img;
    img.m_width = width;
    img.m_height = height;
    img.m_channels = channels;
    img.m_type = type;
    img.m_pixels.resize(static_cast<std::size_t>(width) * height * channels *
                        pixel_type_size(type));
    return img;
}

float Image::get(std::uint32_t x, std::uint32_t y, std::uint32_t c) const {
    TEXEL_ASSERT(x < m_width && y < m_height && c < m_channels, "pixel index out of range");
    const std::size_t i = (static_cast<std::size_t>(y) * m_width + x) * m_channels + c;
    switch (m_type) {
        case PixelType::U8:
            return static_cast<float>(std::to_integer<std::uint8_t>(m_pixels[i])) / 255.0f;
        case PixelType::U16: {
            std::uint16_t u;
            std::memcpy(&u, m_pixels.data() + i * 2, 2);
            return static_cast<float>(u) / 65535.0f;
        }
        case PixelType::F16: {
            Imath::half h;
            std::memcpy(&h, m_pixels.data() + i * 2, 2);
            return static_cast<float>(h);
        }
        case PixelType::F32: {
            float f;
            std::memcpy(&f, m_pixels.data() + i * 4, 4);
            return f;
        }
    }
    return 0.0f;
}

void Image::set(std::uint32_t x, std::uint32_t y, std::uint32_t c, float v) {
    TEXEL_ASSERT(x < m_width && y < m_height && c < m_channels, "pixel index out of range");
    const std::size_t i = (static_cast<std::size_t>(y) * m_width + x) * m_channels + c;
    switch (m_type) {
        case PixelType::U8: {
            const float clamped = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
            m_pixels[i] = static_cast<std::byte>(std::lround(clamped * 255.0f));
            break;
        }
        case PixelType::U16: {
            const float clamped = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
            const auto u = static_cast<std::uint16_t>(std::lround(clamped * 65535.0f));
            std::memcpy(m_pixels.data() + i * 2, &u, 2);
            break;
        }
        case PixelType::F16: {
            const Imath::half h(v);
            std::memcpy(m_pixels.data() + i * 2, &h, 2);
            break;
        }
        case PixelType::F32:
            std::memcpy(m_pixels.data() + i * 4, &v, 4);
            break;
    }
}

Image Image::converted(PixelType type, std::uint32_t channels) const {
    Image out(m_width, m_height, channels, type);
    for (std::uint32_t y = 0; y < m_height; ++y) {
        for (std::uint32_t x = 0; x < m_width; ++x) {
            for (std::uint32_t c = 0; c < channels; ++c) {
                const float v = c < m_channels ? get(x, y, c) : (c == 3 ? 1.0f : 0.0f);
                out.set(x, y, c, v);
            }
        }
    }
    return out;
}

}  // namespace texel::image
