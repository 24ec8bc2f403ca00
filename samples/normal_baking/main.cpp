// Sample `normal-baking`: the lecture's argument for normal mapping on one contact sheet. A
// geodesic sphere of 20480 triangles (HIGH); a twice-subdivided icosahedron of 320 flat ones
// (LOW); LOW with the normal map texel bake-normals bakes from HIGH into LOW's atlas; the
// difference of that render from HIGH's (x4), which is left at the silhouette only; and the
// baked map itself. The figures are texel report bake-normals' (report/normal_bake.hpp).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "common/sheet_output.hpp"
#include "report/normal_bake.hpp"

int main(int argc, char** argv) {
    using namespace texel;
    CLI::App app{"normal-baking: HIGH, LOW, LOW with the normal map baked from HIGH, the error"};
    std::string output = "normal-baking.png";
    std::uint32_t cell = 192;
    std::uint32_t map = 256;
    std::uint32_t low = report::kBakeDemoLow;
    session::DeviceOptions options;
    samples::add_cell_option(app, cell);
    app.add_option("--map", map, "The baked map's side in texels")
        ->check(CLI::Range(16u, 4096u))
        ->capture_default_str();
    app.add_option("--low", low, "LOW's subdivisions of the icosahedron")
        ->check(CLI::Range(0u, 4u));
    samples::add_sample_options(app, output, options);
    if (auto stop = samples::parse_options(app, argc, argv)) {
        return *stop;
    }
    auto session = samples::open_session(output, options);
    if (!session) {
        return samples::fail(session.error());
    }
    const report::BakeDemo demo = report::bake_demo(5, low);
    auto c = report::compare_bake(*(*session)->renderer, demo, map, cell);
    if (!c) {
        return samples::fail(c.error());
    }
    char baked_label[64], low_label[64];
    std::snprintf(low_label, sizeof low_label, "LOW: %zu (RMSE %.3f)", c->stats.low_triangles,
                  c->rmse_low);
    std::snprintf(baked_label, sizeof baked_label, "LOW + map (RMSE %.3f)", c->rmse_baked);
    image::Image map_cell(cell, cell, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < cell; ++y) {
        for (std::uint32_t x = 0; x < cell; ++x) {
            for (std::uint32_t ch = 0; ch < 3; ++ch) {
                map_cell.set(x, y, ch, c->map.get(x * map / cell, y * map / cell, ch));
            }
            map_cell.set(x, y, 3, 1.0f);
        }
    }
    std::vector<image::SheetCell> cells;
    cells.push_back({c->high, "HIGH: " + std::to_string(c->stats.high_triangles) + " triangles"});
    cells.push_back({c->low, low_label});
    cells.push_back({c->baked, baked_label});
    cells.push_back({report::bake_error_image(c->baked, c->high, 4.0f), "|LOW + map - HIGH| x4"});
    cells.push_back({std::move(map_cell), "the baked map"});
    image::SheetLayout layout;
    layout.columns = 5;
    layout.label_height = 14;
    layout.title_height = 18;
    layout.title = "normal-baking: " + std::to_string(c->stats.low_triangles) +
                   " flat triangles with the normals of " + std::to_string(c->stats.high_triangles);
    return samples::write_sheet(**session, cells, layout, output);
}
