#pragma once
// Labelled contact sheets: equally sized images in a grid, each with an optional caption
// strip above it, optional row and column headers, and an optional title. Text is drawn by
// OpenImageIO (FreeType) with the DejaVu Sans font from fonts-dejavu-core.

#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"

namespace texel::image {

struct SheetCell {
    Image image;  // 8-bit, 3 or 4 channels; all cells the same size
    std::string label;
};

struct SheetLayout {
    std::uint32_t columns = 3;
    std::uint32_t label_height = 16;  // pixels of caption above each cell
    std::uint32_t title_height = 0;   // 0: no title row
    std::string title;
    // Grid headers: a caption strip above each column and a column of captions left of each
    // row (width `row_header_width`). Empty vectors: no headers.
    std::vector<std::string> column_headers;
    std::vector<std::string> row_headers;
    std::uint32_t row_header_width = 0;
    std::uint32_t header_height = 16;  // pixels of the column-header strip
    float background = 0.08f;          // grey level of the gaps and caption strips (sRGB)
};

// An RGB 8-bit sheet. Fails when cells differ in size or the font cannot be found.
Result<Image> make_contact_sheet(const std::vector<SheetCell>& cells, const SheetLayout& layout);

}  // namespace texel::image
