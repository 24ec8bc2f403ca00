#include "scenes/test_scenes.hpp"

#include "scenes/scene_helpers.hpp"

#include <sys/resource.h>

#include <cmath>
#include <cstdio>

namespace texel::test_scenes {

long peak_rss_kib() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}
namespace fs = std::filesystem;

using image::Image;
using image::PixelType;

std::string vec(std::initializer_list<float> v) {
    std::string s = "[";
    bool first = true;
    for (float x : v) {
        char b[32];
        std::snprintf(b, sizeof b, "%s%.7g", first ? "" : ", ", static_cast<double>(x));
        s += b;
        first = false;
    }
    return s + "]";
}

std::string node(int mesh, std::initializer_list<float> translation, const std::string& extra) {
    return R"({"mesh": )" + std::to_string(mesh) + R"(, "translation": )" + vec(translation) +
           extra + "}";
}

// The rotation turning a node's -z (where cameras look and lights shine) to `dir`, as
// glTF's [x, y, z, w]: the shortest arc, so a pitch alone adds no roll.
std::string aim(glm::vec3 dir) {
    dir = glm::normalize(dir);
    glm::vec4 q(dir.y, -dir.x, 0.0f, 1.0f - dir.z);  // cross(-z, dir), 1 + dot(-z, dir)
    q = glm::normalize(q);
    return vec({q.x, q.y, q.z, q.w});
}

// Camera 0 of every scene: perspective, at (0, 0, distance) looking down -z.
void front_camera(GltfWriter& w, float distance) {
    const int cam = w.add_camera(
        R"({"type": "perspective", "name": "front", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 50}})");
    w.add_node(R"({"camera": )" + std::to_string(cam) + R"(, "translation": )" +
               vec({0, 0, distance}) + "}");
}

// A light shining from behind the quads (along -z... from -z towards +z), so only the
// ambient term and emission light their front faces.
void back_light(GltfWriter& w) {
    w.use_extension("KHR_lights_punctual");
    const int l = w.add_light(R"({"type": "directional", "intensity": 3})");
    // The light shines along its node's -z; turned half a turn about y it shines along +z.
    w.add_node(R"({"rotation": [0, 1, 0, 0], "extensions": {"KHR_lights_punctual": {"light": )" +
               std::to_string(l) + "}}}");
}

Image rgba8(std::uint32_t w, std::uint32_t h, const std::function<glm::vec4(float, float)>& f) {
    Image img(w, h, 4, PixelType::U8);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            const glm::vec4 c = f((x + 0.5f) / w, (y + 0.5f) / h);
            for (std::uint32_t k = 0; k < 4; ++k) {
                img.set(x, y, k, c[k]);
            }
        }
    }
    return img;
}

namespace {

// Four coloured quadrants (red, green / blue, yellow) with a white bar along the top
// edge and a dark dot near the top-left corner: any flip, turn or offset shows.
Image quadrant_texture(std::uint32_t size) {
    return rgba8(size, size, [](float u, float v) {
        if (v < 0.08f) {
            return glm::vec4(1.0f);
        }
        if (std::hypot(u - 0.2f, v - 0.25f) < 0.07f) {
            return glm::vec4(0.05f, 0.05f, 0.05f, 1.0f);
        }
        const bool right = u >= 0.5f, bottom = v >= 0.5f;
        if (!right && !bottom)
            return glm::vec4(0.9f, 0.15f, 0.1f, 1.0f);
        if (right && !bottom)
            return glm::vec4(0.15f, 0.8f, 0.2f, 1.0f);
        if (!right)
            return glm::vec4(0.15f, 0.25f, 0.9f, 1.0f);
        return glm::vec4(0.95f, 0.85f, 0.15f, 1.0f);
    });
}

Image checker(std::uint32_t size, int cells, glm::vec4 a, glm::vec4 b) {
    return rgba8(size, size, [=](float u, float v) {
        const int i = static_cast<int>(u * cells), j = static_cast<int>(v * cells);
        return (i + j) % 2 ? b : a;
    });
}

}  // namespace

Result<int> texture(GltfWriter& w, const std::string& file, const Image& img,
                    const std::string& sampler) {
    auto image = w.add_image(file, img);
    TEXEL_TRY(image);
    return w.add_texture(*image, sampler.empty() ? -1 : w.add_sampler(sampler));
}

std::string tex_ref(int index, const std::string& extra) {
    return R"({"index": )" + std::to_string(index) + extra + "}";
}

namespace {

Status base_color(GltfWriter& w) {
    auto tex = texture(w, "quadrants.png", quadrant_texture(64));
    TEXEL_TRY(tex);
    const int mat = w.add_material(
        R"({"name": "base colour", "pbrMetallicRoughness": {"baseColorFactor": [1, 0.9, 0.8, 1], "baseColorTexture": )" +
        tex_ref(*tex) + R"(, "metallicFactor": 0, "roughnessFactor": 0.8}})");
    w.add_node(node(w.add_mesh(make_quad({1.0f, 1.0f}), mat, "quad"), {0, 0, 0}));
    front_camera(w);
    return ok_status();
}

Status metallic_roughness(GltfWriter& w) {
    // G = roughness rising with s, B = metal 0 in the top half, 1 in the bottom half.
    auto tex = texture(w, "metal_rough.png", rgba8(64, 64, [](float u, float v) {
                           return glm::vec4(0.0f, 0.05f + 0.95f * u, v < 0.5f ? 0.0f : 1.0f, 1.0f);
                       }));
    TEXEL_TRY(tex);
    const MeshData sphere = make_sphere(0.45f, 48, 24);
    const int textured = w.add_material(
        R"({"name": "textured", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.6, 0.3, 1], "metallicRoughnessTexture": )" +
        tex_ref(*tex) + "}}");
    const int shiny_metal = w.add_material(
        R"({"name": "metal 1 rough 0.25", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.6, 0.3, 1], "metallicFactor": 1, "roughnessFactor": 0.25}})");
    const int rough_plastic = w.add_material(
        R"({"name": "metal 0 rough 0.7", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.6, 0.3, 1], "metallicFactor": 0, "roughnessFactor": 0.7}})");
    w.add_node(node(w.add_mesh(sphere, textured, "textured"), {0, 0, 0},
                    R"(, "rotation": [0, 0.3826834, 0, 0.9238795])"));
    w.add_node(node(w.add_mesh(sphere, shiny_metal, "metal"), {-1.0f, 0, 0}));
    w.add_node(node(w.add_mesh(sphere, rough_plastic, "dielectric"), {1.0f, 0, 0}));
    front_camera(w, 3.9f);
    return ok_status();
}

}  // namespace

Image dome_normal_map(std::uint32_t size, int cells) {
    return rgba8(size, size, [=](float u, float v) {
        const float cu = (std::floor(u * cells) + 0.5f) / cells,
                    cv = (std::floor(v * cells) + 0.5f) / cells;
        const float r = 0.4f / cells;
        const float dx = (u - cu) / r, dy = (cv - v) / r;  // dy > 0 above the centre
        glm::vec3 n(0.0f, 0.0f, 1.0f);
        const float d2 = dx * dx + dy * dy;
        if (d2 < 1.0f) {
            n = glm::normalize(glm::vec3(dx, dy, std::sqrt(1.0f - d2) + 0.3f));
        }
        return glm::vec4(n * 0.5f + 0.5f, 1.0f);
    });
}

namespace {

Status normal_mirrored(GltfWriter& w) {
    auto normal = texture(w, "domes_normal.png", dome_normal_map(128, 2));
    TEXEL_TRY(normal);
    // Two halves sharing the middle column of vertices: s runs 0 -> 1 on the left half and
    // back 1 -> 0 on the right, so the right half's texture is mirrored. No TANGENT: the
    // loader generates tangents and must split the middle vertices by handedness.
    MeshData m;
    for (int j = 0; j <= 1; ++j) {
        for (int i = 0; i <= 2; ++i) {
            m.positions.emplace_back(-1.0f + i, 0.5f - j, 0.0f);
            m.normals.emplace_back(0.0f, 0.0f, 1.0f);
            m.uv0.emplace_back(i == 1 ? 1.0f : 0.0f, static_cast<float>(j));
        }
    }
    m.indices = {0, 3, 4, 0, 4, 1, 1, 4, 5, 1, 5, 2};
    const int mat = w.add_material(
        R"({"name": "bumps", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0, "roughnessFactor": 0.5}, "normalTexture": )" +
        tex_ref(*normal, R"(, "scale": 1.0)") + "}");
    w.add_node(node(w.add_mesh(m, mat, "mirrored quad"), {0, 0, 0}));
    // Light from the upper left: every dome on both halves must be lit on its upper left.
    w.use_extension("KHR_lights_punctual");
    const int l = w.add_light(R"({"type": "directional", "intensity": 3})");
    w.add_node(R"({"rotation": )" + aim({1.0f, -1.0f, -1.0f}) +
               R"(, "extensions": {"KHR_lights_punctual": {"light": )" + std::to_string(l) + "}}}");
    front_camera(w, 2.9f);
    return ok_status();
}

Status occlusion(GltfWriter& w) {
    // Three vertical stripes of occlusion 1, 0.5 and 0.
    auto ao = texture(w, "occlusion.png", rgba8(48, 48, [](float u, float) {
                          const float a = u < 1.0f / 3.0f ? 1.0f : (u < 2.0f / 3.0f ? 0.5f : 0.0f);
                          return glm::vec4(a, a, a, 1.0f);
                      }));
    TEXEL_TRY(ao);
    for (float strength : {1.0f, 0.5f}) {
        char json[256];
        std::snprintf(
            json, sizeof json,
            R"({"name": "strength %.1f", "pbrMetallicRoughness": {"metallicFactor": 0}, "occlusionTexture": {"index": %d, "strength": %.2f}})",
            strength, *ao, strength);
        w.add_node(node(w.add_mesh(make_quad({0.9f, 0.45f}), w.add_material(json)),
                        {0, strength > 0.75f ? 0.5f : -0.5f, 0}));
    }
    back_light(w);
    front_camera(w, 2.6f);
    return ok_status();
}

Status emissive(GltfWriter& w) {
    auto tex = texture(w, "emissive.png", rgba8(64, 64, [](float u, float v) {
                           const float r = std::hypot(u - 0.5f, v - 0.5f);
                           return r < 0.35f ? glm::vec4(1.0f, 1.0f, 1.0f, 1.0f)
                                            : glm::vec4(0.25f, 0.25f, 0.25f, 1.0f);
                       }));
    TEXEL_TRY(tex);
    w.use_extension("KHR_materials_emissive_strength");
    const int textured = w.add_material(
        R"({"name": "emissive texture x strength 4", "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1]}, "emissiveFactor": [1, 0.5, 0.25], "emissiveTexture": )" +
        tex_ref(*tex) +
        R"(, "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}})");
    const int plain = w.add_material(
        R"({"name": "emissive factor", "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1]}, "emissiveFactor": [0.2, 0.6, 1.0]})");
    w.add_node(node(w.add_mesh(make_quad({0.45f, 0.45f}), textured, "textured"), {-0.5f, 0, 0}));
    w.add_node(node(w.add_mesh(make_quad({0.45f, 0.45f}), plain, "factor"), {0.5f, 0, 0}));
    back_light(w);
    front_camera(w, 2.4f);
    return ok_status();
}

Status vertex_colors(GltfWriter& w) {
    MeshData lit = make_quad({0.45f, 0.45f});
    lit.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 1, 1}};
    MeshData unlit = lit;
    unlit.colors_as_unorm8_vec3 = true;
    w.use_extension("KHR_materials_unlit");
    const int lit_mat =
        w.add_material(R"({"name": "lit", "pbrMetallicRoughness": {"metallicFactor": 0}})");
    const int unlit_mat =
        w.add_material(R"({"name": "unlit", "extensions": {"KHR_materials_unlit": {}}})");
    w.add_node(node(w.add_mesh(lit, lit_mat, "float vec4 colours"), {-0.5f, 0, 0}));
    w.add_node(node(w.add_mesh(unlit, unlit_mat, "unorm8 vec3 colours, unlit"), {0.5f, 0, 0}));
    front_camera(w, 2.4f);
    return ok_status();
}

Status texture_transform(GltfWriter& w) {
    auto tex = texture(w, "quadrants.png", quadrant_texture(64),
                       R"({"magFilter": 9728, "minFilter": 9728, "wrapS": 10497, "wrapT": 10497})");
    TEXEL_TRY(tex);
    w.use_extension("KHR_texture_transform");
    const char* transforms[] = {
        R"("offset": [0.5, 0])",                      // shifted half a texture along s
        R"("rotation": 1.5707963, "scale": [2, 2])",  // a quarter turn, tiled 2x2
        R"("texCoord": 1, "offset": [0, 0.25])",      // reads TEXCOORD_1 (mirrored in s)
    };
    MeshData quad = make_quad({0.4f, 0.4f});
    for (const glm::vec2& uv : quad.uv0) {
        quad.uv1.emplace_back(1.0f - uv.x, uv.y);
    }
    for (int i = 0; i < 3; ++i) {
        const int mat = w.add_material(
            R"({"name": "transform )" + std::to_string(i) +
            R"(", "pbrMetallicRoughness": {"metallicFactor": 0, "baseColorTexture": )" +
            tex_ref(*tex, std::string(R"(, "extensions": {"KHR_texture_transform": {)") +
                              transforms[i] + "}}") +
            "}}");
        w.add_node(node(w.add_mesh(quad, mat), {-0.9f + 0.9f * i, 0, 0}));
    }
    front_camera(w, 2.6f);
    return ok_status();
}

Status alpha_modes(GltfWriter& w) {
    auto back =
        texture(w, "checker.png", checker(64, 8, {0.9f, 0.9f, 0.9f, 1}, {0.3f, 0.3f, 0.3f, 1}));
    TEXEL_TRY(back);
    // Alpha falls from 1 at the left to 0 at the right; MASK keeps the left half.
    auto ramp =
        texture(w, "alpha_ramp.png",
                rgba8(64, 8, [](float u, float) { return glm::vec4(0.2f, 0.8f, 0.3f, 1.0f - u); }));
    TEXEL_TRY(ramp);
    const int opaque = w.add_material(
        R"({"name": "opaque, alpha ignored", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.2], "metallicFactor": 0, "baseColorTexture": )" +
        tex_ref(*back) + "}}");
    const int mask = w.add_material(
        R"({"name": "mask", "alphaMode": "MASK", "alphaCutoff": 0.5, "pbrMetallicRoughness": {"metallicFactor": 0, "baseColorTexture": )" +
        tex_ref(*ramp) + "}}");
    const int red = w.add_material(
        R"({"name": "blend red", "alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [1, 0.05, 0.05, 0.5], "metallicFactor": 0}})");
    const int blue = w.add_material(
        R"({"name": "blend blue", "alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [0.05, 0.1, 1, 0.5], "metallicFactor": 0}})");
    w.add_node(node(w.add_mesh(make_quad({1.2f, 1.0f}), opaque, "opaque"), {0, 0, 0}));
    w.add_node(node(w.add_mesh(make_quad({0.9f, 0.25f}), mask, "mask"), {0, 0.6f, 0.2f}));
    // Listed nearest first: drawn in file order the far red one would cover the blue one.
    w.add_node(
        node(w.add_mesh(make_quad({0.45f, 0.35f}), blue, "blend near"), {0.2f, -0.35f, 0.6f}));
    w.add_node(node(w.add_mesh(make_quad({0.45f, 0.35f}), red, "blend far"), {-0.2f, -0.2f, 0.4f}));
    front_camera(w, 3.0f);
    return ok_status();
}

// A floor receding from the camera in four strips, one per mipmapped min filter.
Status min_filters(GltfWriter& w) {
    const Image tex = checker(64, 8, {0.95f, 0.95f, 0.9f, 1}, {0.1f, 0.1f, 0.15f, 1});
    auto image = w.add_image("checker.png", tex);
    TEXEL_TRY(image);
    const int filters[] = {9984, 9985, 9986,
                           9987};  // NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST,
                                   // NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR
    for (int i = 0; i < 4; ++i) {
        const int sampler = w.add_sampler(R"({"magFilter": 9729, "minFilter": )" +
                                          std::to_string(filters[i]) + "}");
        const int t = w.add_texture(*image, sampler);
        const int mat = w.add_material(
            R"({"name": "min filter )" + std::to_string(filters[i]) +
            R"(", "pbrMetallicRoughness": {"metallicFactor": 0, "baseColorTexture": )" +
            tex_ref(t) + "}}");
        // A strip 0.5 wide and 12 deep, 24 texture repeats along its length.
        MeshData strip = make_quad({0.25f, 6.0f}, {0, 0}, {1, 24}, 1);
        w.add_node(node(w.add_mesh(strip, mat), {-0.75f + 0.5f * i, 0, -6.0f},
                        R"(, "rotation": [-0.7071068, 0, 0, 0.7071068])"));
    }
    const int cam = w.add_camera(
        R"({"type": "perspective", "name": "low", "perspective": {"yfov": 0.9, "znear": 0.05, "zfar": 50}})");
    w.add_node(R"({"camera": )" + std::to_string(cam) +
               R"(, "translation": [0, 0.6, 0.6], "rotation": )" + aim({0.0f, -0.6f, -2.6f}) + "}");
    return ok_status();
}

Status wrap_modes(GltfWriter& w) {
    auto image = w.add_image("quadrants.png", quadrant_texture(32));
    TEXEL_TRY(image);
    const int wraps[] = {10497, 33071, 33648};  // REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT
    for (int i = 0; i < 3; ++i) {
        const std::string wrap = std::to_string(wraps[i]);
        const int sampler = w.add_sampler(R"({"magFilter": 9728, "minFilter": 9728, "wrapS": )" +
                                          wrap + R"(, "wrapT": )" + wrap + "}");
        const int mat = w.add_material(
            R"({"name": "wrap )" + wrap +
            R"(", "pbrMetallicRoughness": {"metallicFactor": 0, "baseColorTexture": )" +
            tex_ref(w.add_texture(*image, sampler)) + "}}");
        // Coordinates from -1 to 2: the texture once in the middle, wrapped around it.
        w.add_node(node(w.add_mesh(make_quad({0.42f, 0.42f}, {-1, -1}, {2, 2}), mat),
                        {-0.9f + 0.9f * i, 0, 0}));
    }
    front_camera(w, 2.6f);
    return ok_status();
}

Status lights(GltfWriter& w) {
    w.use_extension("KHR_lights_punctual");
    const int mat = w.add_material(
        R"({"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0, "roughnessFactor": 0.6}})");
    w.add_node(node(w.add_mesh(make_quad({2.0f, 2.0f}, {0, 0}, {1, 1}, 8), mat, "floor"), {0, 0, 0},
                    R"(, "rotation": [-0.7071068, 0, 0, 0.7071068])"));
    const int ball = w.add_material(
        R"({"name": "ball", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.9, 0.9, 1], "metallicFactor": 0, "roughnessFactor": 0.4}})");
    w.add_node(node(w.add_mesh(make_sphere(0.3f, 32, 16), ball, "ball"), {0, 0.3f, 0}));
    const int point = w.add_light(
        R"({"type": "point", "name": "red point, range 2", "color": [1, 0.2, 0.1], "intensity": 4, "range": 2})");
    const int spot = w.add_light(
        R"({"type": "spot", "name": "blue spot", "color": [0.2, 0.4, 1], "intensity": 12, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.45}})");
    w.add_node(
        R"({"translation": [-1, 0.5, 0.5], "extensions": {"KHR_lights_punctual": {"light": )" +
        std::to_string(point) + "}}}");
    // Straight down from 1.5 above (x = 0.8): -z turned to -y.
    w.add_node(
        R"({"translation": [0.8, 1.5, -0.3], "rotation": [-0.7071068, 0, 0, 0.7071068], "extensions": {"KHR_lights_punctual": {"light": )" +
        std::to_string(spot) + "}}}");
    const int cam = w.add_camera(
        R"({"type": "perspective", "name": "above", "perspective": {"yfov": 0.8, "znear": 0.1}})");
    w.add_node(R"({"camera": )" + std::to_string(cam) +
               R"(, "translation": [0, 2.5, 3.5], "rotation": )" + aim({0.0f, -2.5f, -3.5f}) + "}");
    return ok_status();
}

Status cameras(GltfWriter& w) {
    auto tex = texture(w, "quadrants.png", quadrant_texture(64));
    TEXEL_TRY(tex);
    const int mat = w.add_material(
        R"({"name": "cube", "pbrMetallicRoughness": {"metallicFactor": 0, "baseColorTexture": )" +
        tex_ref(*tex) + "}}");
    // Three quads at depths 0, -1, -2: perspective shrinks the far ones, orthographic does not.
    for (int i = 0; i < 3; ++i) {
        w.add_node(
            node(w.add_mesh(make_quad({0.3f, 0.3f}), mat), {-0.8f + 0.8f * i, 0.0f, -1.0f * i}));
    }
    front_camera(w, 3.0f);
    const int ortho = w.add_camera(
        R"({"type": "orthographic", "name": "ortho", "orthographic": {"xmag": 1.3, "ymag": 1.3, "znear": 0.1, "zfar": 20}})");
    w.add_node(R"({"camera": )" + std::to_string(ortho) + R"(, "translation": [0, 0, 3]})");
    return ok_status();
}

}  // namespace

const std::vector<TestScene>& test_scenes() {
    static const std::vector<TestScene> scenes = {
        {"base_color", "baseColorTexture times baseColorFactor on a quad (default sampler)", 0.0f,
         base_color},
        {"metallic_roughness",
         "metallicRoughnessTexture (G roughness, B metal) beside factor-only spheres", 0.0f,
         metallic_roughness},
        {"normal_mirrored", "normal map on a quad whose right half mirrors s; tangents generated",
         0.0f, normal_mirrored},
        {"occlusion",
         "occlusion stripes 1 / 0.5 / 0 at strength 1 (top) and 0.5 (bottom), ambient only", 3.0f,
         occlusion},
        {"emissive",
         "emissive texture x factor x KHR_materials_emissive_strength, and a factor alone", 0.0f,
         emissive},
        {"vertex_colors", "COLOR_0 as float vec4 (lit) and unorm8 vec3 (KHR_materials_unlit)", 0.0f,
         vertex_colors},
        {"texture_transform",
         "KHR_texture_transform: offset, rotation + scale, texCoord override to TEXCOORD_1", 0.0f,
         texture_transform},
        {"alpha_modes", "OPAQUE ignores alpha, MASK cuts at 0.5, BLEND sorted back to front", 0.0f,
         alpha_modes},
        {"min_filters", "the four mipmapped min filters on a receding floor", 0.0f, min_filters},
        {"wrap_modes", "REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT over coordinates -1..2", 0.0f,
         wrap_modes},
        {"lights", "KHR_lights_punctual: a point light with range and a spot light, no directional",
         0.0f, lights},
        {"cameras", "a perspective camera 0 and an orthographic camera 1", 0.0f, cameras},
    };
    static const std::vector<TestScene> all = [] {
        std::vector<TestScene> s = scenes;
        for (TestScene& m : material_test_scenes()) {
            s.push_back(std::move(m));
        }
        return s;
    }();
    return all;
}

const TestScene* find_test_scene(const std::string& name) {
    for (const auto& s : test_scenes()) {
        if (s.name == name) {
            return &s;
        }
    }
    return nullptr;
}

Result<fs::path> write_test_scene(const TestScene& scene, const fs::path& root) {
    const fs::path folder = root / scene.name;
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) {
        return make_error(ErrorCode::IoError, folder.string() + ": cannot create: " + ec.message());
    }
    GltfWriter writer(folder);
    TEXEL_TRY(scene.build(writer));
    return writer.write(scene.name);
}

}  // namespace texel::test_scenes
