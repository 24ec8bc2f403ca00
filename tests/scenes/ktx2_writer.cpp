#include "scenes/ktx2_writer.hpp"

#include <zstd.h>

#include <cstring>
#include <numeric>

#include "core/file_io.hpp"

namespace texel::test_scenes {

void put32(Bytes& b, std::size_t at, std::uint32_t v) {
    std::memcpy(b.data() + at, &v, 4);
}
void put64(Bytes& b, std::size_t at, std::uint64_t v) {
    std::memcpy(b.data() + at, &v, 8);
}

Spec rgbsda(std::uint32_t vk, std::uint32_t channels, std::uint32_t bits, bool srgb) {
    Spec s;
    s.vk_format = vk;
    s.type_size = bits / 8;
    s.transfer = srgb ? 2 : 1;
    s.plane0 = channels * bits / 8;
    for (std::uint32_t c = 0; c < channels; ++c) {
        s.samples.emplace_back(c * bits, bits);
    }
    return s;
}

Spec bc(std::uint32_t vk, std::uint32_t model, std::uint32_t block_bytes) {
    Spec s;
    s.vk_format = vk;
    s.model = model;
    s.block_dims = 0x0303;
    s.plane0 = block_bytes;
    s.samples = {{0, block_bytes * 8}};
    return s;
}

Bytes write_ktx2(const Spec& s, const std::vector<Bytes>& levels) {
    const std::uint32_t n = static_cast<std::uint32_t>(levels.size());
    Bytes dfd(4 + 24 + 16 * s.samples.size(), 0);
    put32(dfd, 0, static_cast<std::uint32_t>(dfd.size()));
    put32(dfd, 4, 0);
    put32(dfd, 8, 2u | (static_cast<std::uint32_t>(24 + 16 * s.samples.size()) << 16));
    put32(dfd, 12, s.model | (1u << 8) | (s.transfer << 16));
    put32(dfd, 16, s.block_dims);
    put32(dfd, 20, s.plane0);
    for (std::size_t i = 0; i < s.samples.size(); ++i) {
        const std::uint32_t channel = i == 3 ? 15 : static_cast<std::uint32_t>(i);
        put32(dfd, 28 + 16 * i,
              s.samples[i].first | ((s.samples[i].second - 1) << 16) | (channel << 24));
        put32(dfd, 28 + 16 * i + 12,
              s.samples[i].second >= 32 ? 0xFFFFFFFFu : (1u << s.samples[i].second) - 1);
    }
    Bytes kvd;
    for (const auto& [k, v] : s.kvd) {
        const std::uint32_t len = static_cast<std::uint32_t>(k.size() + 1 + v.size() + 1);
        Bytes entry(4);
        put32(entry, 0, len);
        entry.insert(entry.end(), k.begin(), k.end());
        entry.push_back(0);
        entry.insert(entry.end(), v.begin(), v.end());
        entry.push_back(0);
        entry.resize((entry.size() + 3) & ~std::size_t{3}, 0);
        kvd.insert(kvd.end(), entry.begin(), entry.end());
    }
    Bytes out(80 + 24 * n, 0);
    const unsigned char id[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
    std::memcpy(out.data(), id, 12);
    const std::uint32_t header[9] = {s.vk_format, s.type_size, s.width,       s.height,          0,
                                     s.layers,    s.faces,     s.level_count, s.supercompression};
    for (int i = 0; i < 9; ++i) {
        put32(out, 12 + 4 * i, header[i]);
    }
    put32(out, 48, static_cast<std::uint32_t>(out.size()));
    put32(out, 52, static_cast<std::uint32_t>(dfd.size()));
    out.insert(out.end(), dfd.begin(), dfd.end());
    put32(out, 56, kvd.empty() ? 0 : static_cast<std::uint32_t>(out.size()));
    put32(out, 60, static_cast<std::uint32_t>(kvd.size()));
    out.insert(out.end(), kvd.begin(), kvd.end());
    for (std::uint32_t l = n; l-- > 0;) {
        const std::size_t align = std::lcm<std::size_t>(16, s.plane0 ? s.plane0 : 1);
        out.resize((out.size() + align - 1) / align * align, 0);
        Bytes data = levels[l];
        if (s.supercompression == 2) {
            Bytes z(ZSTD_compressBound(data.size()));
            z.resize(ZSTD_compress(z.data(), z.size(), data.data(), data.size(), 3));
            data = z;
        }
        put64(out, 80 + 24 * l, out.size());
        put64(out, 80 + 24 * l + 8, data.size());
        put64(out, 80 + 24 * l + 16, levels[l].size());
        out.insert(out.end(), data.begin(), data.end());
    }
    return out;
}

// A unit quad with one unlit base-colour texture, the image `uri` (KTX2), as glTF.
void write_unlit_quad(const std::filesystem::path& gltf, const std::string& uri) {
    (void)write_file_atomic(gltf, R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
 "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
 "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}, "extensions": {"KHR_materials_unlit": {}}}],
 "extensionsUsed": ["KHR_materials_unlit"],
 "textures": [{"source": 0}], "images": [{"uri": ")" +
                                      uri + R"(", "mimeType": "image/ktx2"}],
 "buffers": [{"byteLength": 92, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAACAPwAAgD8AAAAAAAAAAAAAgD8AAAAAAAAAAAAAgD8AAIA/AACAPwAAgD8AAAAAAAAAAAAAAAAAAAEAAgAAAAIAAwA="}],
 "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                 {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
               {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
               {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]})");
}

}  // namespace texel::test_scenes
