// Sample `image-based-lighting`: spheres of roughness 0, 0.25, 0.5, 0.75, 1 (columns),
// dielectric and metal (rows), lit only by builtin:sky through the prefiltered maps, and
// beside them the brute-force reference for three of them: every pixel's full
// metallic-roughness BRDF summed over every texel of the environment (exact solid angles,
// image/environment_integrals.hpp), shown through the same display transform. Each of
// those three cells is labelled with its RMSE (linear, over the sphere's inner pixels)
// against its reference; the sun's highlight (radiance 40) dominates it.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "common/sheet_output.hpp"
#include "image/environment_image.hpp"
#include "image/environment_integrals.hpp"
#include "image/image_diff.hpp"
#include "math/camera.hpp"
#include "scene/primitives.hpp"

namespace {

using namespace texel;

constexpr float kFov = 40.0f;
constexpr float kDistance = 3.2f;

// The reference image: each pixel whose centre's ray meets the unit sphere gets the exact
// integral there; the others the background. `inside` marks pixels whose 3x3 neighbourhood
// all meets it (the comparison leaves silhouette pixels out).
image::Image reference(const std::vector<image::EnvironmentTexel>& texels, std::uint32_t size,
                       glm::dvec3 base, double metallic, double roughness, glm::vec4 background,
                       std::vector<bool>& inside) {
    const glm::dvec3 eye(0.0, 0.0, kDistance);
    const double t = std::tan(glm::radians(kFov) * 0.5);
    image::Image img(size, size, 4, image::PixelType::F32);
    std::vector<bool> hit(static_cast<std::size_t>(size) * size, false);
    for (std::uint32_t y = 0; y < size; ++y) {
        for (std::uint32_t x = 0; x < size; ++x) {
            const glm::dvec3 d = glm::normalize(glm::dvec3(
                (2.0 * (x + 0.5) / size - 1.0) * t, (1.0 - 2.0 * (y + 0.5) / size) * t, -1.0));
            // |eye + s d| = 1: s^2 + 2 b s + c = 0 with b = eye.d, c = |eye|^2 - 1.
            const double b = glm::dot(eye, d), c = glm::dot(eye, eye) - 1.0;
            const double disc = b * b - c;
            glm::dvec3 colour(background);
            if (disc > 0.0) {
                const double s = -b - std::sqrt(disc);
                const glm::dvec3 n = glm::normalize(eye + s * d);
                colour = image::exact_radiance(texels, n, -d, base, metallic, roughness);
                hit[static_cast<std::size_t>(y) * size + x] = true;
            }
            for (std::uint32_t ch = 0; ch < 3; ++ch) {
                img.set(x, y, ch, static_cast<float>(colour[ch]));
            }
            img.set(x, y, 3, 1.0f);
        }
    }
    inside = image::erode_mask(hit, size, size);
    return img;
}

// The spheres' scene: one sphere of `base` colour under `env`, metallic-roughness shaded.
scene::Scene ibl_sphere(std::shared_ptr<const image::EnvironmentImage> env, glm::dvec3 base) {
    scene::Scene s;
    s.name = "image-based lighting";
    s.meshes.push_back(scene::make_uv_sphere(1.0f, 96, 48));
    scene::Material m;
    m.shading = scene::Shading::MetallicRoughness;
    m.base_color = glm::vec4(glm::vec3(base), 1.0f);
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.lights.clear();
    s.environment.image = std::move(env);
    s.camera.pose = {{0.0f, 0.0f, kDistance}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    s.camera.fov_y_deg = kFov;
    return s;
}

// A cell of the sheet's gap colour (a blank in the reference row).
image::SheetCell blank_cell(std::uint32_t cell) {
    image::SheetCell c;
    c.image = image::Image(cell, cell, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < cell; ++y) {
        for (std::uint32_t x = 0; x < cell; ++x) {
            for (std::uint32_t ch = 0; ch < 4; ++ch) {
                c.image.set(x, y, ch, ch < 3 ? 0.08f : 1.0f);
            }
        }
    }
    return c;
}

struct Reference {
    float metallic, roughness;
};
constexpr Reference kReferences[] = {{0.0f, 0.5f}, {1.0f, 0.25f}, {1.0f, 1.0f}};
constexpr float kRoughnesses[] = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};

// The brute-force reference of the sphere `frame` shows, as a cell, and the frame's RMSE
// against it as its label.
Result<image::SheetCell> reference_cell(render::Renderer& renderer, const scene::Scene& s,
                                        const render::RenderSettings& settings,
                                        const std::vector<image::EnvironmentTexel>& texels,
                                        glm::dvec3 base, const image::Image& frame_hdr,
                                        std::string& label) {
    const scene::Material& m = s.materials[0];
    std::vector<bool> inside;
    const image::Image exact =
        reference(texels, settings.width, base, m.metallic, m.roughness, s.background, inside);
    const double err =
        image::rmse_rgb(frame_hdr.converted(image::PixelType::F32, 4), exact, inside);
    char text[32];
    std::snprintf(text, sizeof text, "RMSE %.4f", err);
    label = text;
    render::RenderSettings shown = settings;
    shown.hdr_image = &exact;
    auto ref_frame = renderer.render(s, shown);
    TEXEL_TRY(ref_frame);
    return image::SheetCell{std::move(ref_frame->ldr),
                            m.metallic > 0.5f ? "of the metal" : "of the dielectric"};
}

// Two rows of spheres (dielectric, metal) over the roughnesses, then the reference row:
// each reference under its own sphere's column, blank elsewhere.
Result<std::vector<image::SheetCell>> sphere_cells(render::Renderer& renderer,
                                                   const image::EnvironmentImage& sky,
                                                   std::uint32_t cell) {
    const glm::dvec3 base(0.95, 0.64, 0.54);
    const std::vector<image::EnvironmentTexel> texels = image::environment_texels(sky);
    scene::Scene s = ibl_sphere(std::make_shared<const image::EnvironmentImage>(sky), base);
    std::vector<image::SheetCell> cells;
    std::vector<image::SheetCell> reference_row(5, blank_cell(cell));
    for (float metallic : {0.0f, 1.0f}) {
        for (int column = 0; column < 5; ++column) {
            const float roughness = kRoughnesses[column];
            s.materials[0].metallic = metallic;
            s.materials[0].roughness = roughness;
            render::RenderSettings settings;
            settings.width = settings.height = cell;
            auto frame = renderer.render(s, settings);
            TEXEL_TRY(frame);
            std::string text;
            for (const Reference& r : kReferences) {
                if (r.metallic == metallic && r.roughness == roughness) {
                    auto ref =
                        reference_cell(renderer, s, settings, texels, base, frame->hdr, text);
                    TEXEL_TRY(ref);
                    reference_row[column] = std::move(*ref);
                }
            }
            cells.push_back({std::move(frame->ldr), text});
        }
    }
    for (image::SheetCell& c : reference_row) {
        cells.push_back(std::move(c));
    }
    return cells;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "image-based-lighting: roughness x metallic spheres under an environment, "
        "three beside their brute-force reference"};
    std::string output = "image-based-lighting.png";
    std::uint32_t cell = 112;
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
    auto sky = image::builtin_environment("sky", 32);
    if (!sky) {
        return samples::fail(sky.error());
    }
    auto cells = sphere_cells(*(*session)->renderer, *sky, cell);
    if (!cells) {
        return samples::fail(cells.error());
    }
    image::SheetLayout layout;
    layout.columns = 5;
    layout.label_height = 14;
    layout.title_height = 18;
    layout.title = "image-based lighting under builtin:sky; last row: brute force";
    layout.column_headers = {"roughness 0", "0.25", "0.5", "0.75", "1"};
    layout.row_headers = {"dielectric", "metal", "exact"};
    layout.row_header_width = 64;
    return samples::write_sheet(**session, *cells, layout, output);
}
