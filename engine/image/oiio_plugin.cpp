// The OpenImageIO plugin (image/oiio_api.hpp): every format texel does not decode itself,
// EXR output, and (in plot.cpp and contact_sheet.cpp) text drawn with FreeType.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>

#include "image/oiio_api.hpp"

namespace texel::image::oiio {
namespace {

// OpenImageIO 2.4's IOMemReader reads past its buffer when a reader asks at an offset
// beyond the end (its `size - offset` wraps around): a malformed OpenEXR file decoded
// from memory made it copy from outside the buffer (fuzz-image, under ASan). This one
// reads only what lies inside the buffer and returns 0 beyond it.
class BoundedMemReader final : public OIIO::Filesystem::IOMemReader {
public:
    using IOMemReader::IOMemReader;
    size_t read(void* buf, size_t size) override {
        const size_t n = pread(buf, size, m_pos);
        m_pos += static_cast<int64_t>(n);
        return n;
    }
    size_t pread(void* buf, size_t size, int64_t offset) override {
        const size_t total = m_buf.size();
        if (!buf || size == 0 || offset < 0 || static_cast<size_t>(offset) >= total) {
            return 0;
        }
        const size_t n = std::min(size, total - static_cast<size_t>(offset));
        std::memcpy(buf, m_buf.data() + offset, n);
        return n;
    }
};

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

// The pixels of an opened input, after its header is checked against the limits.
Result<Image> read_opened(OIIO::ImageInput& in, std::uint32_t max_dimension,
                          const std::string& where, bool* associated_alpha) {
    const OIIO::ImageSpec& spec = in.spec();
    if (spec.width <= 0 || spec.height <= 0) {
        return make_error(ErrorCode::ParseError, where + ": image has no pixels (" +
                                                     std::to_string(spec.width) + "x" +
                                                     std::to_string(spec.height) + ")");
    }
    if (static_cast<std::uint64_t>(spec.width) > max_dimension ||
        static_cast<std::uint64_t>(spec.height) > max_dimension) {
        return make_error(ErrorCode::InvalidArgument, where + ": " + std::to_string(spec.width) +
                                                          "x" + std::to_string(spec.height) +
                                                          " exceeds the largest allowed side of " +
                                                          std::to_string(max_dimension));
    }
    if (spec.nchannels < 1 || spec.nchannels > 4) {
        return make_error(ErrorCode::Unsupported, where + ": " + std::to_string(spec.nchannels) +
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
    if (!in.read_image(0, 0, 0, spec.nchannels, oiio_type(type), image.data())) {
        return make_error(ErrorCode::ParseError, where + ": cannot decode image: " + in.geterror());
    }
    if (associated_alpha) {
        // Readers that honour the hint say so; the rest (EXR: associated by convention)
        // deliver what the file stores.
        *associated_alpha =
            spec.alpha_channel >= 0 && spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0;
    }
    return image;
}

// Only the reader `format` names: OpenImageIO's open() tries every reader it has when the
// one for the extension refuses a file, and some (GIF) allocate what a header claims
// before checking anything (a 24390x19778 canvas, 1.9 GB, for 90 bytes of input).
Result<Image> read_file(const std::filesystem::path& path, const std::string& format,
                        std::uint32_t max_dimension, bool* associated_alpha) {
    // Without this hint OIIO premultiplies files that store straight alpha (PNG, TGA,
    // TIFF ...) while reading them.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::create(format, false, &config);
    OIIO::ImageSpec spec;
    if (!in || !in->open(path.string(), spec, config)) {
        return make_error(ErrorCode::ParseError, path.string() + ": cannot read image: " +
                                                     (in ? in->geterror() : OIIO::geterror()));
    }
    return read_opened(*in, max_dimension, path.string(), associated_alpha);
}

Result<Image> read_memory(std::span<const unsigned char> bytes, const std::string& format,
                          std::uint32_t max_dimension, const std::string& where) {
    BoundedMemReader proxy(bytes.data(), bytes.size());
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::create(format, false, &config, &proxy);
    OIIO::ImageSpec spec;
    if (!in || !in->set_ioproxy(&proxy) || !in->open("memory." + format, spec, config)) {
        return make_error(ErrorCode::ParseError, where + ": cannot decode image: " +
                                                     (in ? in->geterror() : OIIO::geterror()));
    }
    return read_opened(*in, max_dimension, where, nullptr);
}

Status write_file(const std::filesystem::path& path, const Image& image) {
    auto fail = [&](const std::string& why) -> Status {
        return make_error(ErrorCode::IoError, path.string() + ": write failed: " + why);
    };
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) {
        return fail(OIIO::geterror());
    }
    OIIO::ImageSpec spec(static_cast<int>(image.width()), static_cast<int>(image.height()),
                         static_cast<int>(image.channels()), oiio_type(image.type()));
    const std::string ext = path.extension().string();
    if (ext == ".exr" || ext == ".EXR") {
        spec.attribute("compression", "zip");  // EXR alpha is associated: written as it is
    } else if (image.channels() == 4 || image.channels() == 2) {
        // Straight alpha, as texel keeps it: without this OIIO would divide by alpha again.
        spec.attribute("oiio:UnassociatedAlpha", 1);
    }
    if (!out->open(path.string(), spec)) {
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
    return ok_status();
}

const Api kApi{kApiVersion, read_file,         read_memory,
               write_file,  draw_scatter_plot, draw_contact_sheet};

}  // namespace
}  // namespace texel::image::oiio

extern "C" __attribute__((visibility("default"))) const texel::image::oiio::Api* texel_oiio_api() {
    return &texel::image::oiio::kApi;
}
