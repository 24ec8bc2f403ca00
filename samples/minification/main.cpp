// Sample `minification`: a ground plane at a grazing angle, textured with a checkerboard
// (top block) and a high-frequency text-like texture (bottom block), once per filtering
// setting: point, bilinear, the four GL mipmap modes, anisotropy 2/4/8/16, and a view
// colouring each pixel by the mip level it sampled.
#include <CLI/CLI.hpp>

#include "common/sheet_output.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/filter_presets.hpp"
#include "scene/procedural.hpp"

int main(int argc, char** argv) {
    using namespace texel;
    CLI::App app{"minification: filtering settings on a plane seen at a grazing angle"};
    std::string output = "minification.png";
    std::uint32_t width = 160;
    std::uint32_t height = 80;
    session::DeviceOptions options;
    app.add_option("--cell-width", width, "Width of each view")
        ->check(CLI::Range(16u, 1024u))
        ->capture_default_str();
    app.add_option("--cell-height", height, "Height of each view")
        ->check(CLI::Range(16u, 1024u))
        ->capture_default_str();
    samples::add_sample_options(app, output, options);
    if (auto stop = samples::parse_options(app, argc, argv)) {
        return *stop;
    }

    auto plane = scene::make_builtin_scene("plane");
    if (!plane) {
        return samples::fail(plane.error());
    }
    auto session = samples::open_session(output, options);
    if (!session) {
        return samples::fail(session.error());
    }
    image::SheetLayout layout;
    layout.columns = 4;
    layout.label_height = 14;
    layout.title_height = 18;
    layout.title = "minification: checker (rows 1-4), text (rows 5-8)";
    std::vector<image::SheetCell> cells;
    const image::Image textures[] = {plane->textures[0].pixels, scene::text_like_texture(256)};
    for (const image::Image& pixels : textures) {
        auto presets = scene::minification_presets();
        presets.push_back({"mip levels", presets[5].sampler});  // trilinear, coloured by level
        for (std::size_t i = 0; i < presets.size(); ++i) {
            scene::Scene s = *plane;
            s.textures[0].pixels = pixels;
            s.textures[0].sampler = presets[i].sampler;
            render::RenderSettings settings;
            settings.width = width;
            settings.height = height;
            settings.tonemap = render::Tonemap::None;
            settings.debug_view =
                i + 1 == presets.size() ? render::DebugView::MipLevel : render::DebugView::None;
            auto frame = (*session)->renderer->render(s, settings);
            if (!frame) {
                return samples::fail(frame.error());
            }
            cells.push_back({std::move(frame->ldr), presets[i].name});
        }
        while (cells.size() % layout.columns != 0) {
            cells.push_back({image::Image(width, height, 4, image::PixelType::U8), ""});
        }
    }
    return samples::write_sheet(**session, cells, layout, output);
}
