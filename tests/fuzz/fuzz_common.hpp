#pragma once
// Shared by the fuzz targets: a private work folder per process and whole-file writes.

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "image/codecs.hpp"
#include "image/image.hpp"

namespace texel::fuzz {

// $TMPDIR/texel-fuzz-NAME-PID, created empty, with tex.png (a 4x4 RGBA8 PNG) in it for
// the image references of the glTF seeds.
inline std::filesystem::path work_folder(const std::string& name) {
    const char* tmp = std::getenv("TMPDIR");
    const auto dir = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                     ("texel-fuzz-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    // Removed when the fuzzer exits (libFuzzer ends with exit(), which runs this).
    static const struct Cleanup {
        std::filesystem::path path;
        ~Cleanup() {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    } cleanup{dir};
    // 4x4 RGBA8, orange.
    image::Image tex(4, 4, 4, image::PixelType::U8);
    for (std::size_t i = 0; i < 16; ++i) {
        reinterpret_cast<std::uint8_t*>(tex.data())[4 * i] = 255;
        reinterpret_cast<std::uint8_t*>(tex.data())[4 * i + 1] = 128;
        reinterpret_cast<std::uint8_t*>(tex.data())[4 * i + 3] = 255;
    }
    if (auto png = image::codecs::encode_png(tex, "tex.png")) {
        std::ofstream(dir / "tex.png", std::ios::binary)
            .write(reinterpret_cast<const char*>(png->data()),
                   static_cast<std::streamsize>(png->size()));
    }
    return dir;
}

inline void write_file(const std::filesystem::path& path, const std::uint8_t* data,
                       std::size_t size) {
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace texel::fuzz
