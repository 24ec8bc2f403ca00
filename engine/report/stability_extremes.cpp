// The decoder, level-picking and camera cases of `texel report stability`
// (report_stability.hpp): BC6H at its unsigned and signed limits, BC1/BC4/BC5/BC7 at their
// extremes, zero-area triangles in the view-dependent level picking, and cameras inside
// closed geometry.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include <Imath/half.h>

#include "image/bc6h.hpp"
#include "image/bc7.hpp"
#include "image/ktx2.hpp"
#include "render/renderer.hpp"
#include "render/texture_levels.hpp"
#include "report/stability.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/primitives.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

using Measure = Result<StabilityMeasure>;

// A 128-bit block written bit by bit, least significant first.
struct BlockBits {
    std::array<unsigned char, 16> bytes{};
    std::uint32_t at = 0;
    void put(std::uint32_t value, std::uint32_t bits) {
        for (std::uint32_t i = 0; i < bits; ++i, ++at) {
            if (value >> i & 1u) {
                bytes[at / 8] |= static_cast<unsigned char>(1u << (at % 8));
            }
        }
    }
};

// BC6H mode 11 (one region, 10-bit endpoints, no delta): both endpoints `endpoint` in
// every channel, every index 0, so every texel decodes endpoint A.
std::array<unsigned char, 16> bc6h_mode11(std::uint32_t endpoint) {
    BlockBits b;
    b.put(0x03, 5);  // mode 11
    for (int i = 0; i < 6; ++i) {
        b.put(endpoint, 10);  // rw gw bw rx gx bx
    }
    return b.bytes;  // indices: all zero
}

// The sixteen texels' RGB of a BC6H block as floats; `worst` gets the largest
// |value - expected| and m.nonfinite the non-finite ones.
Measure bc6h_case(std::uint32_t endpoint, bool is_signed, double expected) {
    const auto block = bc6h_mode11(endpoint);
    std::array<std::uint16_t, 48> rgb{};
    image::decode_bc6h_block(block.data(), is_signed, rgb.data());
    StabilityMeasure m;
    double worst = 0.0, first = 0.0;
    for (std::size_t i = 0; i < rgb.size(); ++i) {
        Imath::half h;
        h.setBits(rgb[i]);
        const double v = static_cast<float>(h);
        if (i == 0) {
            first = v;
        }
        m.nonfinite += std::isfinite(v) ? 0 : 1;
        worst = std::max(worst, std::fabs(v - expected));
    }
    m.value = worst;
    char d[96];
    std::snprintf(d, sizeof d, "expected %.6g, decoded %.6g (half 0x%04x)", expected, first,
                  static_cast<unsigned>(rgb[0]));
    m.detail = d;
    return m;
}

// Blocks of one BC format decoded by the loader's path (image::decode_bc), against the
// RGBA8 values each must give exactly.
Measure bc_case(std::uint32_t vk_format, const std::vector<std::array<unsigned char, 16>>& blocks,
                std::size_t block_bytes, const std::vector<std::array<int, 4>>& expected) {
    StabilityMeasure m;
    double worst = 0.0;
    std::string seen;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        const image::Image img = image::decode_bc(
            std::span<const unsigned char>(blocks[k].data(), block_bytes), 4, 4, vk_format);
        for (std::uint32_t y = 0; y < 4; ++y) {
            for (std::uint32_t x = 0; x < 4; ++x) {
                for (std::uint32_t c = 0; c < 4; ++c) {
                    const double v = std::lround(img.get(x, y, c) * 255.0);
                    worst = std::max(worst, std::fabs(v - expected[k][c]));
                }
            }
        }
        char d[64];
        std::snprintf(d, sizeof d, "%s(%ld,%ld,%ld,%ld)", k ? " " : "",
                      std::lround(img.get(0, 0, 0) * 255.0), std::lround(img.get(0, 0, 1) * 255.0),
                      std::lround(img.get(0, 0, 2) * 255.0), std::lround(img.get(0, 0, 3) * 255.0));
        seen += d;
    }
    m.value = worst;
    m.detail = "decoded " + seen;
    return m;
}

std::array<unsigned char, 16> bytes_of(std::initializer_list<unsigned> v) {
    std::array<unsigned char, 16> b{};
    std::size_t i = 0;
    for (unsigned x : v) {
        b[i++] = static_cast<unsigned char>(x);
    }
    return b;
}

// A textured quad facing the camera, and `extra` triangles that use the same texture:
// the levels the view picks with them, against the quad's alone (and their bounds'
// finiteness).
Measure levels_case(const std::array<scene::Vertex, 3>& extra, bool expect_level0) {
    auto base = scene::make_builtin_scene("cube");
    TEXEL_TRY(base);
    scene::Scene s;
    s.name = "level picking";
    s.meshes.push_back(scene::make_quad(2.0f, {0, 0}, {1, 1}));
    s.textures.push_back(base->textures[0]);
    scene::Material m;
    m.base_color_texture = 0;
    m.double_sided = true;  // the extra triangle counts whichever way it winds
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = {{0.0f, 6.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}};
    const auto alone = render::sampled_levels(s, s.camera, 64, 64, 1.0f);
    scene::Mesh degenerate;
    degenerate.name = "degenerate";
    for (const scene::Vertex& v : extra) {
        degenerate.vertices.push_back(v);
    }
    degenerate.indices = {0, 1, 2};
    s.meshes.push_back(degenerate);
    s.instances.push_back({1, 0, glm::mat4(1.0f)});
    const auto with = render::sampled_levels(s, s.camera, 64, 64, 1.0f);
    StabilityMeasure out;
    out.nonfinite = std::isnan(with[0].finest_lod) ? 1 : 0;
    const std::uint32_t want = expect_level0 ? 0u : alone[0].first_level;
    out.value = std::fabs(static_cast<double>(with[0].first_level) - want);
    char d[160];
    std::snprintf(d, sizeof d, "first level %u (the quad alone: %u), finest lod %.3g",
                  with[0].first_level, alone[0].first_level, with[0].finest_lod);
    out.detail = d;
    return out;
}

// `name` seen from `eye` towards `target` against magenta: the largest difference from
// magenta over every pixel (back faces are culled, so a closed surface seen from inside
// shows nothing).
Measure inside_case(StabilityEnv& env, const char* name, glm::vec3 eye, glm::vec3 target) {
    auto session = env.session();
    TEXEL_TRY(session);
    auto s = scene::make_builtin_scene(name);
    TEXEL_TRY(s);
    s->camera.pose = {eye, target, {0.0f, 1.0f, 0.0f}};
    render::RenderSettings settings;
    settings.width = settings.height = 32;
    settings.background = glm::vec4(1.0f, 0.0f, 1.0f, 1.0f);
    settings.tonemap = render::Tonemap::None;
    auto r = (*session)->renderer->render(*s, settings);
    TEXEL_TRY(r);
    StabilityMeasure m;
    scan_image(r->hdr, m);
    const float magenta[4] = {1.0f, 0.0f, 1.0f, 1.0f};
    for (std::uint32_t y = 0; y < r->hdr.height(); ++y) {
        for (std::uint32_t x = 0; x < r->hdr.width(); ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                m.value = std::max(
                    m.value, std::fabs(static_cast<double>(r->hdr.get(x, y, c)) - magenta[c]));
            }
        }
    }
    return m;
}

constexpr const char* kHalfUnit = "largest |decoded - expected|";
// VkFormat numbers of the BC formats (the KTX2 reader's).
constexpr std::uint32_t kBc1Unorm = 133, kBc4Unorm = 139, kBc5Unorm = 141;

std::vector<StabilityCase> extreme_stability_cases_1() {
    return {
        {"bc6h/unsigned-max",
         "BC6H UFLOAT, mode 11, both endpoints 1023 (the largest 10-bit value)", kHalfUnit, 0.0,
         "expected 65504 exactly: the largest endpoint unquantizes to 0xFFFF, and 0xFFFF * 31 / "
         "64 = 0x7BFF, fp16's largest finite value (D3D11 BC6H)",
         [](StabilityEnv&) { return bc6h_case(1023, false, 65504.0); }},
        {"bc6h/signed-max", "BC6H SFLOAT, mode 11, both endpoints +511 (the largest signed)",
         kHalfUnit, 0.0,
         "expected 65504 exactly: +511 unquantizes to 0x7FFF, and 0x7FFF * 31 / 32 = 0x7BFF",
         [](StabilityEnv&) { return bc6h_case(0x1FF, true, 65504.0); }},
        {"bc6h/signed-min", "BC6H SFLOAT, mode 11, both endpoints -511 (the most negative used)",
         kHalfUnit, 0.0, "expected -65504 exactly: the sign is kept through the same scaling",
         [](StabilityEnv&) { return bc6h_case(0x201, true, -65504.0); }},
        {"bc6h/unsigned-zero", "BC6H UFLOAT, mode 11, both endpoints 0", kHalfUnit, 0.0,
         "expected 0 exactly (0 unquantizes to 0)",
         [](StabilityEnv&) { return bc6h_case(0, false, 0.0); }},
        {"bc6h/reserved-mode", "BC6H UFLOAT with a reserved mode code (10011)", kHalfUnit, 0.0,
         "expected 0 in every channel: the format decodes reserved modes to zeros",
         [](StabilityEnv&) -> Measure {
             BlockBits b;
             b.put(0x13, 5);
             b.put(0xFFFFFFFFu, 32);
             b.put(0xFFFFFFFFu, 32);
             std::array<std::uint16_t, 48> rgb{};
             image::decode_bc6h_block(b.bytes.data(), false, rgb.data());
             StabilityMeasure m;
             for (std::uint16_t h : rgb) {
                 Imath::half v;
                 v.setBits(h);
                 m.nonfinite += std::isfinite(static_cast<float>(v)) ? 0 : 1;
                 m.value = std::max(m.value, std::fabs(static_cast<double>(v)));
             }
             return m;
         }},
        {"bc1/white-and-transparent",
         "BC1: colours 0xFFFF = 0xFFFF with index 0, and colour0 <= colour1 with index 3",
         "largest |decoded - expected| in 1/255 steps", 0.0,
         "expected (255, 255, 255, 255) and (0, 0, 0, 0) exactly: 5:6:5 all ones expands to 255 "
         "by bit replication; index 3 of the three-colour mode is transparent black",
         [](StabilityEnv&) {
             return bc_case(kBc1Unorm,
                            {bytes_of({0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0, 0}),
                             bytes_of({0, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF})},
                            8, {{255, 255, 255, 255}, {0, 0, 0, 0}});
         }},
        {"bc4/extremes", "BC4 UNORM: red0 = red1 = 255, and red0 = red1 = 0",
         "largest |decoded - expected| in 1/255 steps", 0.0,
         "expected (255, 0, 0, 255) and (0, 0, 0, 255) exactly (equal endpoints: every index "
         "gives the endpoint)",
         [](StabilityEnv&) {
             return bc_case(kBc4Unorm, {bytes_of({255, 255}), bytes_of({0, 0})}, 8,
                            {{255, 0, 0, 255}, {0, 0, 0, 255}});
         }},
        {"bc5/extremes", "BC5 UNORM: both channels' endpoints 255, then 0 and 255",
         "largest |decoded - expected| in 1/255 steps", 0.0,
         "expected (255, 255, 0, 255) and (0, 255, 0, 255) exactly",
         [](StabilityEnv&) {
             return bc_case(kBc5Unorm,
                            {bytes_of({255, 255, 0, 0, 0, 0, 0, 0, 255, 255}),
                             bytes_of({0, 0, 0, 0, 0, 0, 0, 0, 255, 255})},
                            16, {{255, 255, 0, 255}, {0, 255, 0, 255}});
         }},
    };
}

std::vector<StabilityCase> extreme_stability_cases_2() {
    return {
        {"bc7/solid-extremes",
         "BC7: solid white, black, transparent black and opaque red encoded, then decoded",
         "largest |decoded - input| in 1/255 steps", 0.0,
         "solid colours at the ends of the range are representable exactly (mode 5/6 endpoints "
         "of 7 or 8 bits with p-bits), so the round trip is exact",
         [](StabilityEnv&) -> Measure {
             StabilityMeasure m;
             const std::array<std::array<std::uint8_t, 4>, 4> colours = {
                 {{255, 255, 255, 255}, {0, 0, 0, 255}, {0, 0, 0, 0}, {255, 0, 0, 255}}};
             for (const auto& col : colours) {
                 std::array<std::uint8_t, 64> rgba{};
                 for (int i = 0; i < 16; ++i) {
                     std::memcpy(&rgba[i * 4], col.data(), 4);
                 }
                 const std::vector<unsigned char> block = image::encode_bc7(rgba.data(), 4, 4);
                 std::array<std::uint8_t, 64> back{};
                 image::decode_bc7_block(block.data(), back.data());
                 for (int i = 0; i < 64; ++i) {
                     m.value = std::max(m.value, std::fabs(double(back[i]) - col[i % 4]));
                 }
                 char d[48];
                 std::snprintf(d, sizeof d, "%s(%u,%u,%u,%u) mode %d", m.detail.empty() ? "" : " ",
                               back[0], back[1], back[2], back[3],
                               block[0] ? __builtin_ctz(block[0]) : -1);
                 m.detail += d;
             }
             return m;
         }},
        {"levels/zero-area-triangle",
         "view-dependent level picking with a triangle whose three positions are equal (its "
         "texture coordinates apart)",
         "|first level - the quad's alone|", 0.0,
         "a triangle of no area covers no pixel: it cannot change the levels read (nor make "
         "the bound NaN)",
         [](StabilityEnv&) {
             const glm::vec3 p(0.2f, 0.0f, 0.1f), n(0.0f, 1.0f, 0.0f);
             return levels_case(
                 {{{p, n, {0.0f, 0.0f}}, {p, n, {1.0f, 0.0f}}, {p, n, {0.0f, 1.0f}}}}, false);
         }},
        {"levels/zero-uv-area",
         "level picking with a visible triangle whose texture coordinates are all equal",
         "|first level - 0|", 0.0,
         "zero derivatives give lambda = -infinity: the sampler reads level 0, so level 0 must "
         "be uploaded",
         [](StabilityEnv&) {
             const glm::vec3 n(0.0f, 1.0f, 0.0f);
             const glm::vec2 uv(0.3f, 0.3f);
             return levels_case({{{{-0.5f, 0.01f, -0.5f}, n, uv},
                                  {{0.5f, 0.01f, -0.5f}, n, uv},
                                  {{0.0f, 0.01f, 0.5f}, n, uv}}},
                                true);
         }},
        {"levels/edge-on-triangle",
         "level picking with a triangle seen exactly edge-on (in a plane through the eye)",
         "|first level - the quad's alone|", 0.0,
         "an edge-on triangle covers no area on screen (its Jacobian is singular): it adds no "
         "finer level than the quad needs",
         [](StabilityEnv&) {
             const glm::vec3 n(1.0f, 0.0f, 0.0f);
             return levels_case({{{{0.0f, 0.5f, -0.5f}, n, {0.0f, 0.0f}},
                                  {{0.0f, 0.5f, 0.5f}, n, {1.0f, 0.0f}},
                                  {{0.0f, 2.0f, 0.0f}, n, {0.5f, 1.0f}}}},
                                false);
         }},
    };
}

std::vector<StabilityCase> extreme_stability_cases_3() {
    return {
        {"levels/behind-the-eye", "level picking with a textured triangle wholly behind the camera",
         "|first level - the quad's alone|", 0.0,
         "clipped away by the near plane, it is not in the view and reads nothing (its "
         "projection through w < 0 would otherwise look near)",
         [](StabilityEnv&) {
             const glm::vec3 n(0.0f, -1.0f, 0.0f);
             return levels_case({{{{-0.1f, 6.5f, -0.1f}, n, {0.0f, 0.0f}},
                                  {{0.1f, 6.5f, -0.1f}, n, {100.0f, 0.0f}},
                                  {{0.0f, 6.5f, 0.1f}, n, {0.0f, 100.0f}}}},
                                false);
         }},
        {"camera/inside-cube", "the camera at the centre of builtin:cube",
         "largest |pixel - background|", 0.0,
         "single-sided faces seen from behind are culled: only the background, exactly",
         [](StabilityEnv& e) {
             return inside_case(e, "cube", {0.0f, 0.0f, 0.1f}, {0.0f, 0.0f, -1.0f});
         }},
        {"camera/inside-sphere", "the camera at the centre of builtin:sphere",
         "largest |pixel - background|", 0.0, "as the cube: the background, exactly",
         [](StabilityEnv& e) {
             return inside_case(e, "sphere", {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f});
         }},
        {"camera/eye-on-surface",
         "the eye exactly on builtin:sphere's surface, looking through its centre",
         "largest |pixel - background|", 0.0,
         "the near plane clips the faces at the eye, and every other face is seen from inside: "
         "the background, exactly",
         [](StabilityEnv& e) {
             return inside_case(e, "sphere", {0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f});
         }},
    };
}

}  // namespace

std::vector<StabilityCase> extreme_stability_cases() {
    return joined_cases(
        {extreme_stability_cases_1, extreme_stability_cases_2, extreme_stability_cases_3});
}

}  // namespace texel::report
