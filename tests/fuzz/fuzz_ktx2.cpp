// libFuzzer target: KTX2 files through texel's reader as a glTF texture or --texture file
// reaches it: the header claim (codecs::peek_size, decoded_claim), the header, Data Format
// Descriptor, key/value data and level index (read_ktx2, which undoes Zstandard and BasisLZ),
// then every image of every level decoded (ktx2_image: texels, BC, BC6H, UASTC, ETC1S).
#include <cstdint>
#include <span>

#include "image/codecs.hpp"
#include "image/ktx2.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace texel::image;
    const std::span<const unsigned char> bytes(data, size);
    // What the loaders check against --max-memory first: a small budget here, as a job
    // with --max-memory 64M would have.
    constexpr std::uint64_t kBudget = std::uint64_t{64} << 20;
    const auto claim = codecs::peek_size(bytes);
    if (!claim || codecs::decoded_claim(*claim, true) > kBudget) {
        return 0;
    }
    auto texture = read_ktx2(bytes, "fuzz input", 2048);
    if (!texture) {
        return 0;
    }
    const Ktx2Info& info = texture->info;
    for (std::uint32_t level = 0; level < texture->levels.size(); ++level) {
        for (std::uint32_t layer = 0; layer < info.layers; ++layer) {
            for (std::uint32_t face = 0; face < info.faces; ++face) {
                auto img = ktx2_image(*texture, level, layer, face, "fuzz input");
                (void)img;
            }
        }
    }
    return 0;
}
