// Sample `magnification`: a 16x16 texture seen close up, one view per magnification
// filter: nearest, bilinear, bicubic B-spline, bicubic Catmull-Rom (shader-side, from
// bilinear taps).
#include <CLI/CLI.hpp>

#include "common/sheet_output.hpp"
#include "scene/filter_presets.hpp"
#include "scene/primitives.hpp"
#include "scene/procedural.hpp"

namespace {

texel::scene::Scene close_up(const texel::scene::Sampler& sampler) {
    using namespace texel::scene;
    Scene s;
    s.name = "magnification";
    s.meshes.push_back(make_quad(2.0f, {0.0f, 0.0f}, {1.0f, 1.0f}));
    Texture tex{"test card", magnification_texture()};
    tex.sampler = sampler;
    s.textures.push_back(std::move(tex));
    Material m;
    m.base_color_texture = 0;
    m.specular = 0.0f;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    // Straight down onto the quad, texture upright (t grows towards +z, the image's bottom).
    s.camera.pose = {{0.0f, 2.3f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}};
    s.camera.fov_y_deg = 45.0f;
    s.lights[0].direction = {0.0f, 1.0f, 0.0f};
    s.ambient = glm::vec3(0.0f);
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace texel;
    CLI::App app{
        "magnification: nearest, bilinear and bicubic filtering of a 16x16 texture seen close up"};
    std::string output = "magnification.png";
    std::uint32_t cell = 128;
    session::DeviceOptions options;
    samples::add_cell_option(app, cell);
    samples::add_sample_options(app, output, options);
    if (auto stop = samples::parse_options(app, argc, argv)) {
        return *stop;
    }

    auto session = samples::open_session(output, options);
    if (!session) {
        return samples::fail(session.error());
    }
    render::RenderSettings settings;
    settings.width = settings.height = cell;
    settings.tonemap = render::Tonemap::None;
    image::SheetLayout layout;
    layout.columns = 4;
    layout.title_height = 18;
    layout.title = "magnification of a 16x16 texture";
    std::vector<image::SheetCell> cells;
    for (const scene::FilterPreset& preset : scene::magnification_presets()) {
        auto frame = (*session)->renderer->render(close_up(preset.sampler), settings);
        if (!frame) {
            return samples::fail(frame.error());
        }
        cells.push_back({std::move(frame->ldr), ""});
        layout.column_headers.push_back(preset.name);
    }
    return samples::write_sheet(**session, cells, layout, output);
}
