#include "image/image_io.hpp"

#include "core/file_io.hpp"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <system_error>

namespace texel::image {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    return ext;
}

OIIO::TypeDesc oiio_type(PixelType type) {
    switch (type) {
        case PixelType::U8:
            return OIIO::TypeDesc::UINT8;
        case PixelType::U16:
            return OIIO::TypeDesc::UINT16;
        case PixelType::F16:
            return OIIO::TypeDesc::HALF;
        case PixelType::F32:
            return OIIO::TypeDesc::FLOAT;
    }
    return OIIO::TypeDesc::UNKNOWN;
}

fs::path parent_or_dot(const fs::path& path) {
    return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

}  // namespace

Result<FileKind> output_kind(const fs::path& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".png") {
        return FileKind::Png;
    }
    if (ext == ".exr") {
        return FileKind::Exr;
    }
    return make_error(ErrorCode::InvalidArgument,
                      path.string() + ": unsupported output extension '" + ext +
                          "' (use .png for 8-bit sRGB or .exr for linear half float)");
}

Status check_writable(const fs::path& path) {
    TEXEL_TRY(output_kind(path));
    const fs::path dir = parent_or_dot(path);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return make_error(ErrorCode::IoError, path.string() + ": cannot write: folder '" +
                                                  dir.string() + "' does not exist");
    }
    if (::access(dir.c_str(), W_OK) != 0) {
        return make_error(ErrorCode::IoError, path.string() + ": cannot write: folder '" +
                                                  dir.string() + "' is not writable");
    }
    if (fs::is_directory(path, ec)) {
        return make_error(ErrorCode::IoError, path.string() + ": cannot write: it is a folder");
    }
    return ok_status();
}

Status save_image(const fs::path& path, const Image& image) {
    auto kind = output_kind(path);
    TEXEL_TRY(kind);
    if (image.empty()) {
        return make_error(ErrorCode::InvalidArgument,
                          path.string() + ": refusing to write an empty image");
    }
    if (*kind == FileKind::Png && image.type() != PixelType::U8 && image.type() != PixelType::U16) {
        return make_error(ErrorCode::InvalidArgument,
                          path.string() + ": PNG output needs 8- or 16-bit pixels");
    }
    if (*kind == FileKind::Exr &&
        (image.type() == PixelType::U8 || image.type() == PixelType::U16)) {
        return make_error(ErrorCode::InvalidArgument,
                          path.string() + ": EXR output needs half or float pixels");
    }
    TEXEL_TRY(check_writable(path));

    // The temporary keeps the extension: OpenImageIO picks the writer from it.
    const fs::path tmp = temporary_path_for(path);
    auto fail = [&](const std::string& why) -> Status {
        std::error_code ec;
        fs::remove(tmp, ec);
        return make_error(ErrorCode::IoError, path.string() + ": write failed: " + why);
    };

    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) {
        return fail(OIIO::geterror());
    }
    OIIO::ImageSpec spec(static_cast<int>(image.width()), static_cast<int>(image.height()),
                         static_cast<int>(image.channels()), oiio_type(image.type()));
    if (*kind == FileKind::Exr) {
        spec.attribute("compression", "zip");  // EXR alpha is associated: written as it is
    } else if (image.channels() == 4 || image.channels() == 2) {
        // Straight alpha, as texel keeps it: without this OIIO would divide by alpha again.
        spec.attribute("oiio:UnassociatedAlpha", 1);
    }
    if (!out->open(tmp.string(), spec)) {
        return fail(out->geterror());
    }
    if (!out->write_image(oiio_type(image.type()), image.data())) {
        const std::string why = out->geterror();
        out->close();
        return fail(why);
    }
    if (!out->close()) {
        return fail(out->geterror());
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        return fail("rename: " + ec.message());
    }
    return ok_status();
}

namespace {
Result<Image> read_image(const fs::path& path, std::uint32_t max_dimension, bool* associated_alpha);
}  // namespace

Result<Image> load_image(const fs::path& path, std::uint32_t max_dimension,
                         bool* associated_alpha) {
    // Nothing a reader throws escapes: a file that starts like a GIF and goes on with
    // garbage made OpenImageIO throw std::length_error.
    try {
        return read_image(path, max_dimension, associated_alpha);
    } catch (const std::bad_alloc&) {
        return make_error(
            ErrorCode::InvalidArgument,
            path.string() + ": cannot read image: it needs more memory than there is");
    } catch (const std::exception& e) {
        return make_error(
            ErrorCode::ParseError,
            path.string() + ": cannot read image: its decoder failed (" + e.what() + ")");
    }
}

namespace {
Result<Image> read_image(const fs::path& path, std::uint32_t max_dimension,
                         bool* associated_alpha) {
    // Only a regular file of a bounded size: a device (/dev/zero) or FIFO would keep a
    // reader waiting for ever, a directory is no image.
    TEXEL_TRY(check_input_file(path));
    // Without this hint OIIO premultiplies files that store straight alpha (PNG, TGA,
    // TIFF ...) while reading them.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path.string(), &config);
    if (!in) {
        return make_error(ErrorCode::ParseError,
                          path.string() + ": cannot read image: " + OIIO::geterror());
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0) {
        return make_error(ErrorCode::ParseError, path.string() + ": image has no pixels (" +
                                                     std::to_string(spec.width) + "x" +
                                                     std::to_string(spec.height) + ")");
    }
    if (static_cast<std::uint64_t>(spec.width) > max_dimension ||
        static_cast<std::uint64_t>(spec.height) > max_dimension) {
        return make_error(
            ErrorCode::InvalidArgument,
            path.string() + ": " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                " exceeds the largest allowed side of " + std::to_string(max_dimension));
    }
    if (spec.nchannels < 1 || spec.nchannels > 4) {
        return make_error(ErrorCode::Unsupported, path.string() + ": " +
                                                      std::to_string(spec.nchannels) +
                                                      " channels (texel reads 1 to 4)");
    }
    PixelType type = PixelType::F32;
    if (spec.format == OIIO::TypeDesc::UINT8) {
        type = PixelType::U8;
    } else if (spec.format == OIIO::TypeDesc::UINT16) {
        type = PixelType::U16;
    } else if (spec.format == OIIO::TypeDesc::HALF) {
        type = PixelType::F16;
    }
    Image image(static_cast<std::uint32_t>(spec.width), static_cast<std::uint32_t>(spec.height),
                static_cast<std::uint32_t>(spec.nchannels), type);
    if (!in->read_image(0, 0, 0, spec.nchannels, oiio_type(type), image.data())) {
        return make_error(ErrorCode::ParseError,
                          path.string() + ": cannot decode image: " + in->geterror());
    }
    if (associated_alpha) {
        // Readers that honour the hint say so; the rest (EXR: associated by convention)
        // deliver what the file stores.
        *associated_alpha =
            spec.alpha_channel >= 0 && spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0;
    }
    return image;
}
}  // namespace

}  // namespace texel::image
