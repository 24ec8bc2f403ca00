// Sample `cube-map-uses`: the lecture's four uses of cube maps on one contact sheet.
//   Reflection: a mirror sphere looking its environment (builtin:sky) up by the reflected
//     view vector.
//   Skybox: the same environment drawn behind a lit sphere.
//   Highlights: four coloured lights on a shiny sphere shaded per light (direct), then by
//     one lookup of a 16^2 and a 256^2 light cube map (too coarse for the lobe, and big
//     enough: what is left is the lobe's shape away from the plane of N and V), and the
//     16^2 map's error (|cube - direct| x 4, linear HDR), each labelled with its RMSE
//     against direct.
//   Projection textures: builtin:stage lit by a slide projector (a marked checker slide)
//     and by an omni projector (builtin:faces: each wall shows its face's colour and
//     label), then both.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "common/sheet_output.hpp"
#include "image/environment_image.hpp"
#include "image/image_diff.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/primitives.hpp"
#include "scene/procedural.hpp"

namespace {

using namespace texel;

// |a - b| * scale in linear HDR, as a displayable image (alpha 1).
image::Image error_image(const image::Image& a, const image::Image& b, float scale) {
    image::Image e(a.width(), a.height(), 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < a.height(); ++y) {
        for (std::uint32_t x = 0; x < a.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                e.set(x, y, c, std::fabs(a.get(x, y, c) - b.get(x, y, c)) * scale);
            }
            e.set(x, y, 3, 1.0f);
        }
    }
    return e;
}

scene::Scene highlight_sphere() {
    scene::Scene s;
    s.name = "highlights";
    s.meshes.push_back(scene::make_uv_sphere(1.0f, 64, 32));
    scene::Material m;
    m.base_color = {0.25f, 0.25f, 0.3f, 1.0f};
    m.specular = 0.8f;
    m.shininess = 256.0f;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    const glm::vec3 dirs[4] = {
        {0.3f, 0.5f, 1.0f}, {-0.6f, 0.2f, 0.8f}, {0.1f, -0.5f, 0.9f}, {0.7f, -0.1f, 0.6f}};
    const glm::vec3 colours[4] = {
        {1.0f, 1.0f, 1.0f}, {0.3f, 0.5f, 1.0f}, {1.0f, 0.5f, 0.2f}, {0.3f, 1.0f, 0.4f}};
    s.lights.clear();
    for (int i = 0; i < 4; ++i) {
        scene::Light l;
        l.direction = glm::normalize(dirs[i]);
        l.color = colours[i];
        s.lights.push_back(l);
    }
    s.ambient = glm::vec3(0.03f);
    s.background = {0.0f, 0.0f, 0.0f, 1.0f};
    s.camera.pose = {{0.0f, 0.0f, 3.2f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "cube-map-uses: reflection, skybox, highlights from a light cube map, projection textures"};
    std::string output = "cube-map-uses.png";
    std::uint32_t cell = 160;
    session::DeviceOptions options;
    samples::add_cell_option(app, cell);
    samples::add_sample_options(app, output, options);
    if (auto stop = samples::parse_options(app, argc, argv)) {
        return *stop;
    }
    auto sphere = scene::make_builtin_scene("sphere");
    auto stage = scene::make_builtin_scene("stage");
    auto sky = image::builtin_environment("sky", 64);
    auto faces = image::builtin_environment("faces", 64);
    if (!sphere || !stage || !sky || !faces) {
        return samples::fail(!sphere  ? sphere.error()
                             : !stage ? stage.error()
                             : !sky   ? sky.error()
                                      : faces.error());
    }
    auto session = samples::open_session(output, options);
    if (!session) {
        return samples::fail(session.error());
    }
    render::Renderer& renderer = *(*session)->renderer;
    render::RenderSettings settings;
    settings.width = settings.height = cell;
    std::vector<image::SheetCell> cells;
    auto add = [&](const scene::Scene& s, const render::RenderSettings& rs,
                   const std::string& label) -> Result<render::RenderResult> {
        auto r = renderer.render(s, rs);
        TEXEL_TRY(r);
        cells.push_back({r->ldr, label});
        return r;
    };

    // Reflection and skybox.
    const auto env = std::make_shared<const image::EnvironmentImage>(std::move(*sky));
    scene::Scene mirror = *sphere;
    mirror.materials[0].chrome = 1.0f;
    mirror.environment.image = env;
    if (auto r = add(mirror, settings, "reflection"); !r) {
        return samples::fail(r.error());
    }
    scene::Scene skybox = *sphere;
    skybox.environment.image = env;
    render::RenderSettings sky_settings = settings;
    sky_settings.background_environment = true;
    if (auto r = add(skybox, sky_settings, "skybox"); !r) {
        return samples::fail(r.error());
    }

    // Highlights: direct, then light cube maps, then the error.
    const scene::Scene shiny = highlight_sphere();
    auto direct = add(shiny, settings, "highlights: direct");
    if (!direct) {
        return samples::fail(direct.error());
    }
    image::Image cube16_hdr;
    for (std::uint32_t size : {16u, 256u}) {
        render::RenderSettings cs = settings;
        cs.highlights = render::Highlights::Cube;
        cs.highlight_size = size;
        auto r = renderer.render(shiny, cs);
        if (!r) {
            return samples::fail(r.error());
        }
        char label[64];
        std::snprintf(label, sizeof label, "cube %u^2, RMSE %.3f", size,
                      image::rmse_rgb(r->hdr, direct->hdr));
        cells.push_back({r->ldr, label});
        if (size == 16) {
            cube16_hdr = r->hdr;
        }
    }
    render::RenderSettings err_settings = settings;
    const image::Image err = error_image(cube16_hdr, direct->hdr, 4.0f);
    err_settings.hdr_image = &err;
    err_settings.tonemap = render::Tonemap::None;
    if (auto r = add(shiny, err_settings, "|16^2 - direct| x 4"); !r) {
        return samples::fail(r.error());
    }

    // Projection textures in the stage.
    scene::Projector slide;
    slide.kind = scene::ProjectorKind::Spot;
    slide.file = "marked checker";
    slide.image = scene::marked_checker_texture(128, 4);
    slide.position = {-1.2f, 0.9f, 1.2f};
    slide.target = {0.4f, -0.2f, -2.0f};
    slide.fov_deg = 40.0f;
    scene::Projector omni;
    omni.kind = scene::ProjectorKind::Omni;
    omni.file = "builtin:faces";
    omni.cube = std::make_shared<const image::EnvironmentImage>(std::move(*faces));
    omni.position = {0.0f, 0.25f, 0.0f};
    omni.intensity = 1.5f;
    const std::pair<const char*, std::vector<scene::Projector>> rigs[] = {
        {"slide projector", {slide}}, {"omni projector", {omni}}, {"both", {slide, omni}}};
    for (const auto& [label, projectors] : rigs) {
        scene::Scene s = *stage;
        s.projectors = projectors;
        if (auto r = add(s, settings, label); !r) {
            return samples::fail(r.error());
        }
    }

    image::SheetLayout layout;
    layout.columns = 3;
    layout.label_height = 14;
    layout.title_height = 18;
    layout.title = "cube-map uses (highlights: RMSE vs direct, linear HDR)";
    return samples::write_sheet(**session, cells, layout, output);
}
