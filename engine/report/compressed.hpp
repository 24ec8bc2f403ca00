#pragma once
// `texel report compressed -o DIR`: compressed glTF assets against their uncompressed
// forms, from tests/assets/gltf-compressed run from a clone's root ($TEXEL_ASSETS_DIR
// overrides; the report says so and writes nothing
// else when the folder is absent):
//   DIR/compressed_textures.csv  per AnisotropyBarnLamp texture: the KTX2 file (Basis
//       Universal UASTC, Zstandard) and a PNG of the same decoded texels: file bytes, CPU
//       load time (read, decompress, transcode or decode; median of `runs`), GPU bytes
//       with the mip chain, mips and upload time (KTX2: the CPU chain the renderer makes for a
//       one-level file; PNG: blitted mips), and the largest difference between the two textures'
//       base levels (0: the PNG is lossless);
//   DIR/compressed_geometry.csv  Duck, Duck-Draco, Duck-Quantized, Box and Box-Draco: file
//       bytes (the .gltf and its buffers), load time (median of `runs`), vertices,
//       triangles, the bounds' distance from the original's and the render's RMSE against
//       the original's (256^2, the same orthographic camera);
//   DIR/compressed.png  load time against file bytes, textures and geometry.
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/progress.hpp"

namespace texel::report {

struct CompressedReportOptions {
    std::uint32_t runs = 5;
    bool validate = false;
    std::string device;
    Progress::Settings progress;  // a line per measurement on a pipe; redrawn on a terminal
};

int report_compressed(const std::filesystem::path& dir, const CompressedReportOptions& options);

}  // namespace texel::report
