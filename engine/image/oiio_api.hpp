#pragma once
// What texel needs of OpenImageIO, behind a plugin (libtexel_oiio.so, built from
// oiio_plugin.cpp, plot.cpp and contact_sheet.cpp) loaded with dlopen the first time a
// format other than PNG and JPEG is read or written, or a plot or contact sheet is drawn.
// OpenImageIO brings about 260 shared libraries whose loading and symbol binding cost each
// process some 0.4 s on the development machine; a render of PNG and JPEG textures to a
// PNG never pays it.
//
// The plugin is found at $TEXEL_OIIO_PLUGIN, else <exe>/../lib/texel/libtexel_oiio.so (the
// build tree and the install tree alike). It is built with the engine, by the same
// compiler, so the table passes C++ types.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/contact_sheet.hpp"
#include "image/image.hpp"
#include "image/plot.hpp"

namespace texel::image::oiio {

inline constexpr std::uint32_t kApiVersion = 2;

struct Api {
    std::uint32_t version = kApiVersion;
    // load_image's contract (image_io.hpp), the file already checked as an input and its
    // format found from its first bytes (image_format): `format` names OpenImageIO's
    // reader ("bmp", "targa", "hdr", "openexr"), and no other reader is tried.
    Result<Image> (*read_file)(const std::filesystem::path& path, const std::string& format,
                               std::uint32_t max_dimension, bool* associated_alpha);
    // An image held in memory, read by the reader `format` names. Alpha is read straight
    // (never premultiplied on the way).
    Result<Image> (*read_memory)(std::span<const unsigned char> bytes, const std::string& format,
                                 std::uint32_t max_dimension, const std::string& where);
    // Writes `image` to `path` (the writer chosen by its extension): EXR with zip
    // compression, other formats with straight alpha.
    Status (*write_file)(const std::filesystem::path& path, const Image& image);
    Result<Image> (*scatter_plot)(const PlotSpec& spec);
    Result<Image> (*contact_sheet)(const std::vector<SheetCell>& cells, const SheetLayout& layout);
};

// The plugin's table, loaded on the first call; an error names the path tried and dlerror.
Result<const Api*> api();

// Plugin side: the drawing functions as plot.cpp and contact_sheet.cpp define them.
Result<Image> draw_scatter_plot(const PlotSpec& spec);
Result<Image> draw_contact_sheet(const std::vector<SheetCell>& cells, const SheetLayout& layout);

}  // namespace texel::image::oiio

extern "C" const texel::image::oiio::Api* texel_oiio_api();
