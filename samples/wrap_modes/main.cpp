// Sample `wrap-modes`: a quad whose texture coordinates run from -1 to 2, in every
// address mode on s (columns) and t (rows), 25 combinations. The border colour is a
// custom magenta where the device supports custom border colours (opaque black otherwise).
#include <CLI/CLI.hpp>

#include "common/sheet_output.hpp"
#include "scene/primitives.hpp"
#include "scene/procedural.hpp"

namespace {

using texel::scene::Wrap;

struct Mode {
    Wrap wrap;
    const char* label;
};
constexpr Mode kModes[] = {{Wrap::Repeat, "repeat"},
                           {Wrap::MirroredRepeat, "mirrored"},
                           {Wrap::ClampToEdge, "clamp-edge"},
                           {Wrap::ClampToBorder, "clamp-border"},
                           {Wrap::MirrorClampToEdge, "mirror-clamp"}};

}  // namespace

int main(int argc, char** argv) {
    using namespace texel;
    CLI::App app{"wrap-modes: texture coordinates -1..2 in every address mode, per axis"};
    std::string output = "wrap-modes.png";
    std::uint32_t cell = 96;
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
    const bool custom_border = (*session)->custom_border_color();
    render::RenderSettings settings;
    settings.width = settings.height = cell;
    settings.tonemap = render::Tonemap::None;
    image::SheetLayout layout;
    layout.columns = 5;
    layout.title_height = 18;
    layout.title = "s modes (columns) x t modes (rows), coordinates -1..2";
    layout.header_height = 14;
    layout.row_header_width = 92;
    std::vector<image::SheetCell> cells;
    for (const Mode& t_mode : kModes) {
        layout.row_headers.push_back(t_mode.label);
        for (const Mode& s_mode : kModes) {
            scene::Scene s;
            s.name = "wrap-modes";
            s.meshes.push_back(scene::make_quad(2.0f, {-1.0f, -1.0f}, {2.0f, 2.0f}));
            scene::Texture tex{"marked checker", scene::marked_checker_texture(64, 4)};
            tex.sampler.wrap_s = s_mode.wrap;
            tex.sampler.wrap_t = t_mode.wrap;
            tex.sampler.border = custom_border ? scene::Border::Custom : scene::Border::OpaqueBlack;
            tex.sampler.border_color = {0.8f, 0.1f, 0.6f, 1.0f};
            s.textures.push_back(std::move(tex));
            scene::Material m;
            m.base_color_texture = 0;
            m.specular = 0.0f;
            s.materials.push_back(m);
            s.instances.push_back({0, 0, glm::mat4(1.0f)});
            s.camera.pose = {{0.0f, 2.45f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}};
            s.lights[0].direction = {0.0f, 1.0f, 0.0f};
            s.ambient = glm::vec3(0.0f);
            auto frame = (*session)->renderer->render(s, settings);
            if (!frame) {
                return samples::fail(frame.error());
            }
            cells.push_back({std::move(frame->ldr), ""});
        }
    }
    for (const Mode& s_mode : kModes) {
        layout.column_headers.push_back(s_mode.label);
    }
    return samples::write_sheet(**session, cells, layout, output);
}
