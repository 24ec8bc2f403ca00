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

// The sheet being filled: each render of a scene under settings becomes a labelled cell.
struct Sheet {
    render::Renderer& renderer;
    render::RenderSettings settings;
    std::vector<image::SheetCell> cells;

    Result<render::RenderResult> add(const scene::Scene& s, const render::RenderSettings& rs,
                                     const std::string& label) {
        auto r = renderer.render(s, rs);
        TEXEL_TRY(r);
        cells.push_back({r->ldr, label});
        return r;
    }
};

// Reflection and skybox of one environment.
Status add_reflection_and_skybox(Sheet& sheet, const scene::Scene& sphere,
                                 std::shared_ptr<const image::EnvironmentImage> env) {
    scene::Scene mirror = sphere;
    mirror.materials[0].chrome = 1.0f;
    mirror.environment.image = env;
    TEXEL_TRY(sheet.add(mirror, sheet.settings, "reflection"));
    scene::Scene skybox = sphere;
    skybox.environment.image = env;
    render::RenderSettings sky_settings = sheet.settings;
    sky_settings.background_environment = true;
    TEXEL_TRY(sheet.add(skybox, sky_settings, "skybox"));
    return ok_status();
}

// Highlights: direct, then light cube maps, then the error.
Status add_highlights(Sheet& sheet) {
    const scene::Scene shiny = highlight_sphere();
    auto direct = sheet.add(shiny, sheet.settings, "highlights: direct");
    TEXEL_TRY(direct);
    image::Image cube16_hdr;
    for (std::uint32_t size : {16u, 256u}) {
        render::RenderSettings cs = sheet.settings;
        cs.highlights = render::Highlights::Cube;
        cs.highlight_size = size;
        auto r = sheet.renderer.render(shiny, cs);
        TEXEL_TRY(r);
        char label[64];
        std::snprintf(label, sizeof label, "cube %u^2, RMSE %.3f", size,
                      image::rmse_rgb(r->hdr, direct->hdr));
        sheet.cells.push_back({r->ldr, label});
        if (size == 16) {
            cube16_hdr = r->hdr;
        }
    }
    render::RenderSettings err_settings = sheet.settings;
    const image::Image err = error_image(cube16_hdr, direct->hdr, 4.0f);
    err_settings.hdr_image = &err;
    err_settings.tonemap = render::Tonemap::None;
    TEXEL_TRY(sheet.add(shiny, err_settings, "|16^2 - direct| x 4"));
    return ok_status();
}

// Projection textures in the stage: a slide projector, an omni projector of `faces`, both.
Status add_projectors(Sheet& sheet, const scene::Scene& stage,
                      std::shared_ptr<const image::EnvironmentImage> faces) {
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
    omni.cube = std::move(faces);
    omni.position = {0.0f, 0.25f, 0.0f};
    omni.intensity = 1.5f;
    const std::pair<const char*, std::vector<scene::Projector>> rigs[] = {
        {"slide projector", {slide}}, {"omni projector", {omni}}, {"both", {slide, omni}}};
    for (const auto& [label, projectors] : rigs) {
        scene::Scene s = stage;
        s.projectors = projectors;
        TEXEL_TRY(sheet.add(s, sheet.settings, label));
    }
    return ok_status();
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
    Sheet sheet{*(*session)->renderer, {}, {}};
    sheet.settings.width = sheet.settings.height = cell;
    const auto env = std::make_shared<const image::EnvironmentImage>(std::move(*sky));
    const auto cube_faces = std::make_shared<const image::EnvironmentImage>(std::move(*faces));
    if (auto st = add_reflection_and_skybox(sheet, *sphere, env); !st) {
        return samples::fail(st.error());
    }
    if (auto st = add_highlights(sheet); !st) {
        return samples::fail(st.error());
    }
    if (auto st = add_projectors(sheet, *stage, cube_faces); !st) {
        return samples::fail(st.error());
    }
    image::SheetLayout layout;
    layout.columns = 3;
    layout.label_height = 14;
    layout.title_height = 18;
    layout.title = "cube-map uses (highlights: RMSE vs direct, linear HDR)";
    return samples::write_sheet(**session, sheet.cells, layout, output);
}
