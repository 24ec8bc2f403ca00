#pragma once
// CPU images: a tightly packed, row-major array of pixels, row 0 at the top.
// The pixel type says how values are stored; it does not say what colour space they are
// in: the code that creates an image knows that (PNG output is sRGB-encoded 8-bit,
// EXR output and HDR render targets are linear).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace texel::image {

enum class PixelType : std::uint8_t { U8, U16, F16, F32 };

std::size_t pixel_type_size(PixelType type);
const char* pixel_type_name(PixelType type);

class Image {
public:
    Image() = default;
    Image(std::uint32_t width, std::uint32_t height, std::uint32_t channels, PixelType type);
    // The same shape with its pixels left unset, for code that writes every byte (decoders,
    // filters, file reads): skips zeroing what is overwritten anyway.
    static Image uninitialized(std::uint32_t width, std::uint32_t height, std::uint32_t channels,
                               PixelType type);

    std::uint32_t width() const { return m_width; }
    std::uint32_t height() const { return m_height; }
    std::uint32_t channels() const { return m_channels; }
    PixelType type() const { return m_type; }
    bool empty() const { return m_pixels.empty(); }

    std::size_t pixel_bytes() const { return m_channels * pixel_type_size(m_type); }
    std::size_t row_bytes() const { return m_width * pixel_bytes(); }
    std::size_t size_bytes() const { return m_pixels.size(); }

    std::byte* data() { return m_pixels.data(); }
    const std::byte* data() const { return m_pixels.data(); }
    std::span<const std::byte> bytes() const { return m_pixels; }

    // Channel value as float: U8/U16 are normalised to [0, 1]; F16/F32 are returned as stored.
    float get(std::uint32_t x, std::uint32_t y, std::uint32_t c) const;
    // Stores v: U8/U16 round to nearest after clamping to [0, 1] (NaN stores 0).
    void set(std::uint32_t x, std::uint32_t y, std::uint32_t c, float v);

    // Same pixels converted to another type and/or channel count. Dropped channels are
    // discarded; added channels are 0, except alpha (channel 3) which is 1.
    Image converted(PixelType type, std::uint32_t channels) const;

    bool operator==(const Image& other) const = default;

private:
    std::uint32_t m_width = 0;
    std::uint32_t m_height = 0;
    std::uint32_t m_channels = 0;
    PixelType m_type = PixelType::U8;
    // Allocates without value-initialising: resize() leaves bytes unset (uninitialized);
    // the constructor zeroes them explicitly.
    template <typename T>
    struct DefaultInit : std::allocator<T> {
        template <typename U>
        struct rebind {
            using other = DefaultInit<U>;
        };
        using std::allocator<T>::allocator;
        template <typename U>
        void construct(U* p) noexcept {
            ::new (static_cast<void*>(p)) U;
        }
        template <typename U, typename... Args>
        void construct(U* p, Args&&... args) {
            ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
        }
    };
    std::vector<std::byte, DefaultInit<std::byte>> m_pixels;
};

}  // namespace texel::image
