// Sample `two-part-mapping`: one object textured with a checker through each of the three
// intermediate surfaces (rows: cylinder, sphere, box) and the three ways of matching
// object points to them (columns: intermediate normal, object normal, centroid), as a
// labelled 3x3 contact sheet.
#include <CLI/CLI.hpp>

#include "common/sheet_output.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/uv_generation.hpp"

namespace {

using texel::math::Intermediate;
using texel::math::ProjectionMethod;

int run(const std::string& output, const std::string& object, std::uint32_t cell,
        const texel::session::DeviceOptions& options) {
    using namespace texel;
    auto base = scene::make_builtin_scene(object);
    if (!base) {
        return samples::fail(base.error());
    }
    auto session = samples::open_session(output, options);
    if (!session) {
        return samples::fail(session.error());
    }
    render::RenderSettings settings;
    settings.width = cell;
    settings.height = cell;
    settings.msaa = 4;
    std::vector<image::SheetCell> cells;
    for (Intermediate im : {Intermediate::Cylinder, Intermediate::Sphere, Intermediate::Box}) {
        for (ProjectionMethod pm : {ProjectionMethod::IntermediateNormal,
                                    ProjectionMethod::ObjectNormal, ProjectionMethod::Centroid}) {
            scene::Scene s = *base;
            scene::apply_uv_mapping(s, im, pm);
            auto frame = (*session)->renderer->render(s, settings);
            if (!frame) {
                return samples::fail(frame.error());
            }
            cells.push_back({std::move(frame->ldr), ""});
        }
    }
    image::SheetLayout layout;
    layout.columns = 3;
    layout.label_height = 0;
    layout.title_height = 20;
    layout.title = "builtin:" + object + ": intermediate (rows) x method (columns)";
    layout.row_headers = {"cylinder", "sphere", "box"};
    layout.row_header_width = 60;
    layout.header_height = 15;
    layout.column_headers = {"intermediate-normal", "object-normal", "centroid"};
    return samples::write_sheet(**session, cells, layout, output);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "two-part-mapping: cylinder, sphere and box intermediates x three projection methods"};
    std::string output = "two-part-mapping.png";
    std::string object = "blob";
    std::uint32_t cell = 128;
    texel::session::DeviceOptions options;
    app.add_option("--object", object, "Built-in object: blob, sphere, cube, torus")
        ->capture_default_str();
    texel::samples::add_cell_option(app, cell);
    texel::samples::add_sample_options(app, output, options);
    if (auto stop = texel::samples::parse_options(app, argc, argv)) {
        return *stop;
    }
    return run(output, object, cell, options);
}
