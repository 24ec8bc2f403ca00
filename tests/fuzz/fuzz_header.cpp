// libFuzzer target: the image headers texel reads before deciding what a file may take
// (codecs::peek_size: PNG, JPEG, WebP, KTX2, Radiance HDR's resolution line, OpenEXR's
// attributes) and the claim made from them (decoded_claim), as the --max-memory checks of
// glTF images and of --texture, --environment and --projector files use them.
#include <cstdint>
#include <span>

#include "image/codecs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace texel::image;
    const auto claim = codecs::peek_size(std::span<const unsigned char>(data, size));
    if (claim) {
        // Never wraps: at most 2^32 x 2^32 texels x 16 bytes x the images.
        volatile std::uint64_t bytes = codecs::decoded_claim(*claim, true);
        (void)bytes;
    }
    return 0;
}
