// Writes the fuzzers' seed corpus (tests/fuzz/make_corpus.sh runs it): small valid files
// of each kind and the hostile glTF cases, all generated here, none downloaded.
//   OUT/gltf   every case of tests/scenes/hostile_inputs.cpp, the sound ones included
//   OUT/image  PNG (1-4 channels, 8/16-bit, interlaced), JPEG (colour, grey, progressive),
//              GIF, TGA, BMP, Radiance HDR, WebP
//   OUT/cli    argument lists (NUL-separated) and texel batch job lists
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

// jpeglib.h needs size_t and FILE declared before it.
#include <jpeglib.h>

#include "image/codecs.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "scenes/gltf_writer.hpp"
#include "scenes/hostile_inputs.hpp"
#include "scenes/ktx2_writer.hpp"

namespace fs = std::filesystem;
using namespace texel;

namespace {

using test_scenes::write_file;

image::Image gradient(std::uint32_t w, std::uint32_t h, std::uint32_t channels,
                      image::PixelType type) {
    image::Image img(w, h, channels, type);
    const std::size_t bytes = img.row_bytes() * h;
    for (std::size_t i = 0; i < bytes; ++i) {
        reinterpret_cast<std::uint8_t*>(img.data())[i] = static_cast<std::uint8_t>(i * 37 + 11);
    }
    return img;
}

std::vector<unsigned char> jpeg(int w, int h, int components, bool progressive) {
    jpeg_compress_struct c{};
    jpeg_error_mgr err{};
    c.err = jpeg_std_error(&err);
    jpeg_create_compress(&c);
    unsigned char* out = nullptr;
    unsigned long size = 0;
    jpeg_mem_dest(&c, &out, &size);
    c.image_width = static_cast<JDIMENSION>(w);
    c.image_height = static_cast<JDIMENSION>(h);
    c.input_components = components;
    c.in_color_space = components == 3 ? JCS_RGB : JCS_GRAYSCALE;
    jpeg_set_defaults(&c);
    jpeg_set_quality(&c, 80, TRUE);
    if (progressive) {
        jpeg_simple_progression(&c);
    }
    jpeg_start_compress(&c, TRUE);
    std::vector<unsigned char> row(static_cast<std::size_t>(w * components));
    for (int y = 0; y < h; ++y) {
        for (std::size_t x = 0; x < row.size(); ++x) {
            row[x] = static_cast<unsigned char>(x * 13 + static_cast<std::size_t>(y) * 29);
        }
        JSAMPROW r = row.data();
        jpeg_write_scanlines(&c, &r, 1);
    }
    jpeg_finish_compress(&c);
    std::vector<unsigned char> bytes(out, out + size);
    jpeg_destroy_compress(&c);
    std::free(out);
    return bytes;
}

void images(const fs::path& dir) {
    int n = 0;
    for (std::uint32_t ch = 1; ch <= 4; ++ch) {
        for (auto type : {image::PixelType::U8, image::PixelType::U16}) {
            if (auto png = image::codecs::encode_png(gradient(5, 3, ch, type), "seed")) {
                write_file(dir / ("png_" + std::to_string(n++) + ".png"), *png);
            }
        }
    }
    write_file(dir / "jpeg_rgb.jpg", jpeg(17, 9, 3, false));
    write_file(dir / "jpeg_grey.jpg", jpeg(8, 8, 1, false));
    write_file(dir / "jpeg_progressive.jpg", jpeg(16, 16, 3, true));
    // GIF89a, 1x1, a two-colour global table, one image, LZW minimum code size 2.
    write_file(dir / "gif.gif",
               std::vector<unsigned char>{'G', 'I', 'F', '8', '9', 'a', 1,   0,    1,    0, 0x80, 0,
                                          0,   255, 0,   0,   0,   0,   255, ',',  0,    0, 0,    0,
                                          1,   0,   1,   0,   0,   2,   2,   0x44, 0x01, 0, ';'});
    // TGA: uncompressed true-colour 2x2, 24 bits, bottom-up.
    std::vector<unsigned char> tga = {0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 2, 0, 24, 0};
    for (int i = 0; i < 12; ++i) {
        tga.push_back(static_cast<unsigned char>(i * 20));
    }
    write_file(dir / "tga.tga", tga);
    // BMP: 2x2, 24 bits, rows padded to 4 bytes.
    std::vector<unsigned char> bmp = {'B', 'M', 70, 0, 0, 0, 0, 0, 0, 0, 54, 0, 0, 0, 40, 0, 0,  0,
                                      2,   0,   0,  0, 2, 0, 0, 0, 1, 0, 24, 0, 0, 0, 0,  0, 16, 0,
                                      0,   0,   0,  0, 0, 0, 0, 0, 0, 0, 0,  0, 0, 0, 0,  0, 0,  0};
    for (int i = 0; i < 16; ++i) {
        bmp.push_back(static_cast<unsigned char>(i * 15));
    }
    write_file(dir / "bmp.bmp", bmp);
    std::string hdr = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n";
    for (int i = 0; i < 4; ++i) {
        hdr +=
            std::string{static_cast<char>(128), static_cast<char>(64), 32, static_cast<char>(129)};
    }
    write_file(dir / "hdr.hdr", hdr);
    // WebP: a 1x1 lossless (VP8L) image.
    write_file(dir / "webp.webp",
               std::vector<unsigned char>{0x52, 0x49, 0x46, 0x46, 0x1a, 0x00, 0x00, 0x00, 0x57,
                                          0x45, 0x42, 0x50, 0x56, 0x50, 0x38, 0x4c, 0x0d, 0x00,
                                          0x00, 0x00, 0x2f, 0x00, 0x00, 0x00, 0x10, 0x07, 0x10,
                                          0x11, 0x11, 0x88, 0x88, 0xfe, 0x07, 0x00});
    // KTX2: an 8x8 RGBA8 sRGB file with its 4x4 level, a Zstandard 8x8 UASTC one (four
    // blocks of modes 8, 0, 11 and 10), a 4x4 BC3 block and an ETC1S file.
    test_scenes::Spec rgba = test_scenes::rgbsda(43, 4, 8, true);
    rgba.level_count = 2;
    write_file(dir / "rgba8.ktx2", test_scenes::write_ktx2(rgba, {test_scenes::Bytes(256, 0x40),
                                                                  test_scenes::Bytes(64, 0x80)}));
    test_scenes::Spec uastc = test_scenes::bc(0, 166, 16);
    uastc.supercompression = 2;
    test_scenes::Bytes blocks(64, 0x5a);
    blocks[0] = 0x17;  // solid
    blocks[16] = 0x01;
    blocks[32] = 0x00;
    blocks[48] = 0x02;
    write_file(dir / "uastc.ktx2", test_scenes::write_ktx2(uastc, {blocks}));
    test_scenes::Spec bc3 = test_scenes::bc(137, 130, 16);
    bc3.width = bc3.height = 4;
    write_file(dir / "bc3.ktx2", test_scenes::write_ktx2(bc3, {test_scenes::Bytes(16, 0x33)}));
    // Three layers of a Zstandard RGBA8 image (layers count in the claim), a BC6H block, and
    // an OpenEXR image (its attributes are what the header peek reads).
    test_scenes::Spec layered = test_scenes::rgbsda(37, 4, 8, false);
    layered.width = layered.height = 4;
    layered.layers = 3;
    layered.supercompression = 2;
    write_file(dir / "layers.ktx2", test_scenes::write_ktx2(layered, {test_scenes::Bytes(192, 7)}));
    test_scenes::Spec bc6h = test_scenes::bc(143, 131, 16);
    bc6h.width = bc6h.height = 4;
    write_file(dir / "bc6h.ktx2", test_scenes::write_ktx2(bc6h, {test_scenes::Bytes(16, 0x63)}));
    if (!image::save_image(dir / "exr.exr", gradient(6, 4, 4, image::PixelType::F32))) {
        std::fprintf(stderr, "texel-fuzz-seeds: no EXR seed (OpenImageIO plugin?)\n");
    }
    // ETC1S with BasisLZ and alpha, as the Basis Universal encoder made it (tests/data/basis).
    fs::copy_file(fs::path(TEXEL_SOURCE_DIR) / "tests/data/basis/etc1s_rgba.ktx2",
                  dir / "etc1s.ktx2", fs::copy_options::overwrite_existing);
}

void cli(const fs::path& dir) {
    const std::vector<std::vector<std::string>> lines = {
        {"render", "-o", "x.png"},
        {"render", "builtin:plane", "-o", "p.png", "--size", "512x256", "--msaa", "4", "--stats"},
        {"render", "m.gltf", "--camera", "lookat:0,1,2,0,0,0", "--filter", "aniso-16",
         "--background", "transparent", "--scene", "1"},
        {"render", "builtin:blob", "--uv-map", "cylinder", "--uv-method", "object-normal",
         "--camera", "orbit:30,25,3", "--tonemap", "none", "-o", "b.exr"},
        {"render", "builtin:sphere", "--material", "mirror", "--environment", "builtin:sky",
         "--background", "#336699", "--turntable", "8", "-o", "t_%03d.png"},
        {"batch", "jobs.json", "--stats"},
        {"bench", "m.gltf", "--frames", "30", "--size", "64x64"},
        {"diff", "a.png", "b.png", "--max-abs", "0.008", "--max-fail-fraction", "0.001"},
        {"report", "filtering", "-o", "report"},
        {"height-to-normal", "h.png", "n.png", "--scale", "0.02"},
        {"devices"},
        {"--help"},
    };
    int n = 0;
    for (const auto& line : lines) {
        std::string joined;
        for (std::size_t i = 0; i < line.size(); ++i) {
            joined += (i ? std::string(1, '\0') : std::string()) + line[i];
        }
        write_file(dir / ("args_" + std::to_string(n++)), joined);
    }
    write_file(dir / "jobs_0.json", R"({"jobs": [{"scene": "builtin:plane", "output": "a.png"}]})");
    write_file(
        dir / "jobs_1.json",
        R"({"defaults": {"size": "64x64", "msaa": 4}, "jobs": [{"scene": "m.gltf", "output": )"
        R"("m_%02d.png", "turntable": 4, "gltf-scene": 0, "camera": "orbit:10,20"}]})");
    write_file(dir / "jobs_2.json", R"([{"scene": "builtin:cube", "output": "c.png"}])");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: texel-fuzz-seeds OUT_DIR\n");
        return 2;
    }
    const fs::path out = argv[1];
    for (const char* sub : {"gltf", "image", "cli"}) {
        fs::create_directories(out / sub);
    }
    const fs::path cases_dir = out / "gltf_cases";
    for (const auto& c : test_scenes::write_hostile_gltf_cases(cases_dir)) {
        fs::copy_file(c.file, out / "gltf" / c.file.filename(),
                      fs::copy_options::overwrite_existing);
    }
    fs::remove_all(cases_dir);
    images(out / "image");
    cli(out / "cli");
    std::printf("texel-fuzz-seeds: wrote the seed corpus to %s\n", out.c_str());
    return 0;
}
