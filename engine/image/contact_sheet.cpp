#include "image/contact_sheet.hpp"
#include "image/oiio_api.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>

namespace texel::image {
namespace {

constexpr const char* kFont = "DejaVuSans";

OIIO::ImageBuf to_buf(const Image& img) {
    const Image rgb = img.converted(PixelType::F32, 3);
    OIIO::ImageBuf buf(OIIO::ImageSpec(static_cast<int>(rgb.width()),
                                       static_cast<int>(rgb.height()), 3, OIIO::TypeDesc::FLOAT));
    buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb.data());
    return buf;
}

}  // namespace

Result<Image> oiio::draw_contact_sheet(const std::vector<SheetCell>& cells,
                                       const SheetLayout& layout) {
    if (cells.empty()) {
        return make_error(ErrorCode::InvalidArgument, "contact sheet: no images");
    }
    const std::uint32_t cw = cells.front().image.width();
    const std::uint32_t ch = cells.front().image.height();
    for (const SheetCell& c : cells) {
        if (c.image.width() != cw || c.image.height() != ch) {
            return make_error(ErrorCode::InvalidArgument,
                              "contact sheet: cell '" + c.label + "' is " +
                                  std::to_string(c.image.width()) + "x" +
                                  std::to_string(c.image.height()) + ", expected " +
                                  std::to_string(cw) + "x" + std::to_string(ch));
        }
    }
    const std::uint32_t cols = std::max<std::uint32_t>(1, layout.columns);
    const auto rows = static_cast<std::uint32_t>((cells.size() + cols - 1) / cols);
    const std::uint32_t cell_h = ch + layout.label_height;
    const std::uint32_t left = layout.row_headers.empty() ? 0 : layout.row_header_width;
    const std::uint32_t top =
        layout.title_height + (layout.column_headers.empty() ? 0 : layout.header_height);
    const int width = static_cast<int>(left + cols * cw);
    const int height = static_cast<int>(top + rows * cell_h);

    OIIO::ImageBuf sheet(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
    const float bg[3] = {layout.background, layout.background, layout.background};
    OIIO::ImageBufAlgo::fill(sheet, bg);
    const float text_color[3] = {0.92f, 0.92f, 0.92f};
    const int font_size =
        std::max(8, static_cast<int>(std::max(layout.label_height, layout.header_height)) - 4);
    if (layout.title_height > 0 && !layout.title.empty()) {
        if (!OIIO::ImageBufAlgo::render_text(
                sheet, 4, static_cast<int>(layout.title_height) - 5, layout.title,
                std::max(8, static_cast<int>(layout.title_height) - 6), kFont, text_color)) {
            return make_error(ErrorCode::NotFound,
                              "contact sheet: cannot draw text with font " + std::string(kFont) +
                                  " (install fonts-dejavu-core): " + sheet.geterror());
        }
    }
    auto text = [&](int x, int y, const std::string& str) -> Status {
        if (str.empty() ||
            OIIO::ImageBufAlgo::render_text(sheet, x, y, str, font_size, kFont, text_color)) {
            return ok_status();
        }
        return make_error(ErrorCode::NotFound,
                          "contact sheet: cannot draw text with font " + std::string(kFont) +
                              " (install fonts-dejavu-core): " + sheet.geterror());
    };
    for (std::size_t c = 0; c < layout.column_headers.size() && c < cols; ++c) {
        TEXEL_TRY(text(static_cast<int>(left + c * cw + 3), static_cast<int>(top) - 4,
                       layout.column_headers[c]));
    }
    for (std::size_t r = 0; r < layout.row_headers.size() && r < rows; ++r) {
        TEXEL_TRY(text(3, static_cast<int>(top + r * cell_h + layout.label_height + ch / 2),
                       layout.row_headers[r]));
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const int x = static_cast<int>(left + (i % cols) * cw);
        const int y = static_cast<int>(top + (i / cols) * cell_h);
        if (!OIIO::ImageBufAlgo::paste(sheet, x, y + static_cast<int>(layout.label_height), 0, 0,
                                       to_buf(cells[i].image))) {
            return make_error(ErrorCode::InvalidArgument,
                              "contact sheet: paste failed: " + sheet.geterror());
        }
        TEXEL_TRY(text(x + 3, y + static_cast<int>(layout.label_height) - 4, cells[i].label));
    }
    Image out(static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height), 3,
              PixelType::F32);
    sheet.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, out.data());
    return out.converted(PixelType::U8, 3);
}

}  // namespace texel::image
