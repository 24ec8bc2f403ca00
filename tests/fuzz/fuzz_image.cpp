// libFuzzer target: image decoding through the texture loader, as a glTF image or a
// --texture file reaches it (image::decode_image: PNG and JPEG natively, anything else by
// OpenImageIO), then prepare_texture for colour and data use.
#include <cstdint>
#include <span>

#include "image/image_io.hpp"
#include "image/texture_load.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace texel::image;
    // A small side limit keeps each run fast; the decoders' checks are the same.
    constexpr std::uint32_t kMaxSide = 2048;
    auto decoded = decode_image(std::span<const unsigned char>(data, size), ".png", kMaxSide,
                                "fuzz input", true);
    if (!decoded) {
        return 0;
    }
    for (TextureUsage usage : {TextureUsage::Color, TextureUsage::Data}) {
        auto tex = prepare_texture(*decoded, usage, kMaxSide, "fuzz input");
        (void)tex;
    }
    return 0;
}
