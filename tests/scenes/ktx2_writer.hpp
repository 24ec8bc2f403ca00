#pragma once
// KTX2 files written for tests, from the specification (independently of the engine's
// reader): header, level index, a basic Data Format Descriptor, key/value data, and the
// levels, optionally Zstandard-supercompressed.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace texel::test_scenes {

using Bytes = std::vector<unsigned char>;

void put32(Bytes& b, std::size_t at, std::uint32_t v);
void put64(Bytes& b, std::size_t at, std::uint64_t v);

struct Spec {
    std::uint32_t vk_format = 37;
    std::uint32_t type_size = 1;
    std::uint32_t width = 8, height = 8;
    std::uint32_t layers = 0, faces = 1;
    std::uint32_t level_count = 1;  // written in the header (0: "generate mips")
    std::uint32_t supercompression = 0;
    // The descriptor: colour model, transfer (1 linear, 2 sRGB), block dimensions - 1,
    // bytes per texel or block, per sample (bit offset, bit length).
    std::uint32_t model = 1, transfer = 1, block_dims = 0, plane0 = 4;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> samples;
    std::vector<std::pair<std::string, std::string>> kvd{{"KTXwriter", "texel tests"}};
};

// An uncompressed format's spec: `channels` samples of `bits` each.
Spec rgbsda(std::uint32_t vk, std::uint32_t channels, std::uint32_t bits, bool srgb);
// A block format's spec (4x4 blocks of `block_bytes`).
Spec bc(std::uint32_t vk, std::uint32_t model, std::uint32_t block_bytes);

// A KTX2 file: `levels[l]` holds level l's images (layers of faces) as stored; the levels
// are laid out smallest first, each on a multiple of 16 bytes and of the texel size.
Bytes write_ktx2(const Spec& s, const std::vector<Bytes>& levels);

// A unit quad (z = 0, texture coordinates 0-1) with one unlit base-colour texture, the
// image `uri` (a KTX2 file), written as glTF to `gltf`.
void write_unlit_quad(const std::filesystem::path& gltf, const std::string& uri);

}  // namespace texel::test_scenes
