// Sample `environment-mapping`: the lecture's comparison on one contact sheet. A mirror
// sphere and a mirror torus (non-convex: it reflects itself) in a textured room, under
// every method: the ray-traced reference, the static cube map, dynamic cubes rendered
// from each mirror, the view's sphere map, dual paraboloids, the parallax-corrected cube
// (the room's walls as its box proxy) and the static cube filtered face by face; each
// cell labelled with its error against the traced cell (RMSE of linear HDR). Last, a
// skybox view: the mirror sphere under builtin:sky with the environment behind it.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "common/sheet_output.hpp"
#include "image/environment_image.hpp"
#include "image/image_diff.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/ray_trace.hpp"

namespace {

using namespace texel;

// The traced reference of the room (its cell first), then each method's cell labelled with
// its RMSE against the reference.
Status add_methods(render::Renderer& renderer, const scene::Scene& room, std::uint32_t cell,
                   std::vector<image::SheetCell>& cells) {
    scene::TraceOptions trace;
    trace.width = trace.height = cell;
    trace.samples = 3;  // the pixel's box filter, which the rasterised methods' mips approximate
    auto reference = scene::trace_reference(room, room.camera, trace);
    TEXEL_TRY(reference);
    render::RenderSettings settings;
    settings.width = settings.height = cell;
    settings.hdr_image = &*reference;
    auto prepared = renderer.prepare(room);
    TEXEL_TRY(prepared);
    auto traced = renderer.render(**prepared, settings);
    TEXEL_TRY(traced);
    cells.push_back({std::move(traced->ldr), "traced"});
    scene::Scene boxed = room;
    boxed.environment_proxy = scene::Bounds{scene::kRoomMin, scene::kRoomMax};
    auto boxed_prepared = renderer.prepare(boxed);
    TEXEL_TRY(boxed_prepared);
    struct Method {
        const char* name;
        render::EnvMethod method;
        bool proxy;
        bool seamless;
    };
    const Method methods[] = {{"cube", render::EnvMethod::Cube, false, true},
                              {"dynamic", render::EnvMethod::Dynamic, false, true},
                              {"sphere map", render::EnvMethod::Sphere, false, true},
                              {"paraboloid", render::EnvMethod::Paraboloid, false, true},
                              {"parallax", render::EnvMethod::Cube, true, true},
                              {"seams off", render::EnvMethod::Cube, false, false}};
    for (const Method& m : methods) {
        render::RenderSettings s;
        s.width = s.height = cell;
        s.env_method = m.method;
        s.seamless_cube = m.seamless;
        s.probe_size = 128;
        auto frame = renderer.render(m.proxy ? **boxed_prepared : **prepared, s);
        TEXEL_TRY(frame);
        char label[96];
        std::snprintf(label, sizeof label, "%s %.3f", m.name,
                      image::rmse_rgb(frame->hdr, *reference));
        cells.push_back({std::move(frame->ldr), label});
    }
    return ok_status();
}

// The skybox: the mirror sphere under builtin:sky with the environment behind it.
Status add_skybox(render::Renderer& renderer, std::uint32_t cell,
                  std::vector<image::SheetCell>& cells) {
    auto sphere = scene::make_builtin_scene("sphere");
    TEXEL_TRY(sphere);
    auto sky = image::builtin_environment("sky", 64);
    TEXEL_TRY(sky);
    sphere->materials[0].chrome = 1.0f;
    sphere->environment.image = std::make_shared<const image::EnvironmentImage>(std::move(*sky));
    render::RenderSettings sky_settings;
    sky_settings.width = sky_settings.height = cell;
    sky_settings.background_environment = true;
    auto skybox = renderer.render(*sphere, sky_settings);
    TEXEL_TRY(skybox);
    cells.push_back({std::move(skybox->ldr), "skybox"});
    return ok_status();
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"environment-mapping: every environment-mapping method against a ray tracer"};
    std::string output = "environment-mapping.png";
    std::uint32_t cell = 160;
    session::DeviceOptions options;
    samples::add_cell_option(app, cell);
    samples::add_sample_options(app, output, options);
    if (auto stop = samples::parse_options(app, argc, argv)) {
        return *stop;
    }
    auto room = scene::make_builtin_scene("room");
    if (!room) {
        return samples::fail(room.error());
    }
    auto session = samples::open_session(output, options);
    if (!session) {
        return samples::fail(session.error());
    }
    std::vector<image::SheetCell> cells;
    if (auto st = add_methods(*(*session)->renderer, *room, cell, cells); !st) {
        return samples::fail(st.error());
    }
    if (auto st = add_skybox(*(*session)->renderer, cell, cells); !st) {
        return samples::fail(st.error());
    }
    image::SheetLayout layout;
    layout.columns = 4;
    layout.label_height = 14;
    layout.title_height = 18;
    layout.title = "environment mapping: method, RMSE vs traced (linear HDR)";
    return samples::write_sheet(**session, cells, layout, output);
}
