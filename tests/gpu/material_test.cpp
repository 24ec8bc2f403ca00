// The material modules (scene/material_modules.hpp) on the project's own scenes
// (tests/scenes/material_scenes.cpp): each rendered under validation at 256x256 with the
// constant ambient term, compared with its golden (tests/golden/gltf/NAME.png, 2/255 per
// channel, at most 0.5% of pixels beyond), and measured where the extension changes the
// light: the highlight of a sphere lies where the half vector of its light and the view
// meets it, so a coat, a specular strength or an IOR shows there and nowhere else.
#include <algorithm>

#include "gpu/gltf_scene_fixture.hpp"
#include "gpu/golden.hpp"

namespace texel::test {
namespace {

class Materials : public GltfScene {
protected:
    // The point of the sphere (centre c, radius r) whose normal is the half vector of the
    // light coming from `towards_light` and the view from the scene's camera.
    glm::vec3 highlight(glm::vec3 c, float r, glm::vec3 towards_light) const {
        const glm::vec3 v = glm::normalize(m_scene.camera.pose.eye - c);
        return c + r * glm::normalize(glm::normalize(towards_light) + v);
    }
    float lum(const render::RenderResult& r, glm::vec3 p) const { return luminance(hdr_at(r, p)); }
    // The brightest pixel within 3 of the point's: a highlight's peak, wherever the pixel
    // grid puts it.
    float peak(const render::RenderResult& r, glm::vec3 p) const {
        const glm::vec2 q = pixel(p);
        return max_lum_px(r, q - 3.0f, q + 3.0f);
    }
    float max_lum(const render::RenderResult& r, glm::vec3 lo, glm::vec3 hi) const {
        return max_lum_px(r, pixel(lo), pixel(hi));
    }
    // The largest luminance of the pixels between two pixel positions.
    float max_lum_px(const render::RenderResult& r, glm::vec2 a, glm::vec2 b) const {
        a = glm::clamp(a, glm::vec2(0.0f), glm::vec2(255.0f));
        b = glm::clamp(b, glm::vec2(0.0f), glm::vec2(255.0f));
        float best = 0.0f;
        for (int y = static_cast<int>(std::min(a.y, b.y));
             y <= static_cast<int>(std::max(a.y, b.y)); ++y) {
            for (int x = static_cast<int>(std::min(a.x, b.x));
                 x <= static_cast<int>(std::max(a.x, b.x)); ++x) {
                const auto ux = static_cast<std::uint32_t>(x), uy = static_cast<std::uint32_t>(y);
                best = std::max(best, luminance({r.hdr.get(ux, uy, 0), r.hdr.get(ux, uy, 1),
                                                 r.hdr.get(ux, uy, 2)}));
            }
        }
        return best;
    }
};

const glm::vec3 kUpperLeft{-1.0f, 1.0f, 1.0f};  // towards the key light
const glm::vec3 kLowerLeft{-1.0f, -1.0f, 1.0f};

// The coat's own lobe: a sharp highlight where the plain sphere has only its rough one; it
// takes what it reflects from the light below (1 - F); its factor texture removes it on the
// southern half, and its roughness texture multiplies the factor.
TEST_F(Materials, ClearcoatAddsAHighlightOfItsOwnAndTakesFromTheLayerBelow) {
    const auto r = render("clearcoat");
    expect_image_matches(r.ldr, "gltf/clearcoat", kSceneTolerance);
    const glm::vec3 plain(-1.0f, 0, 0), coat(0, 0, 0), textured(1.0f, 0, 0);
    const float radius = 0.42f;
    auto at_highlight = [&](glm::vec3 c) { return peak(r, highlight(c, radius, kUpperLeft)); };
    EXPECT_GT(at_highlight(coat), 2.0f * at_highlight(plain));
    EXPECT_NEAR(at_highlight(textured) / at_highlight(coat), 1.0f, 0.15f);
    auto south = [&](glm::vec3 c) {
        return lum(r, c + radius * glm::normalize(glm::vec3(-0.5f, -0.2f, 0.84f)));
    };
    EXPECT_NEAR(south(textured) / south(plain), 1.0f, 0.01f) << "a factor texel of 0: no coat";
    EXPECT_LT(south(coat) / south(plain), 0.99f) << "the coat takes its Fresnel share";
    EXPECT_GT(south(coat) / south(plain), 0.9f);
    EXPECT_EQ(r.stats.textures, 2u);
    std::vector<std::string> f = r.stats.pipeline_features;
    std::sort(f.begin(), f.end());
    EXPECT_EQ(
        f, (std::vector<std::string>{"CLEARCOAT_TEXTURE|CLEARCOAT_ROUGHNESS_TEXTURE|PBR|CLEARCOAT",
                                     "PBR", "PBR|CLEARCOAT"}));
}

// The coat's normal map bends the coat's highlight onto the domes; the base and the flat
// parts between the domes stay as the flat coat has them.
TEST_F(Materials, ClearcoatNormalMapShapesTheCoatAlone) {
    const auto r = render("clearcoat_normal");
    expect_image_matches(r.ldr, "gltf/clearcoat_normal", kSceneTolerance);
    const float flat_peak = max_lum(r, {-0.9f, 0.4f, 0}, {-0.1f, -0.4f, 0});
    const float domed_peak = max_lum(r, {0.1f, 0.4f, 0}, {0.9f, -0.4f, 0});
    EXPECT_GT(domed_peak, 2.0f * flat_peak);
    EXPECT_NEAR(lum(r, {0.5f, 0, 0}) / lum(r, {-0.5f, 0, 0}), 1.0f, 0.01f)
        << "between the domes the coat's normal is the surface's";
    bool tangents = false;
    for (const std::string& f : r.stats.pipeline_features) {
        tangents |= f.find("CLEARCOAT_NORMAL_TEXTURE") != std::string::npos;
    }
    EXPECT_TRUE(tangents);
}

// The specular strength scales the dielectric's reflection (0: none), its colour tints F0,
// and the strength texture's alpha removes the southern highlight of the fourth sphere.
TEST_F(Materials, SpecularSetsTheDielectricsReflection) {
    const auto r = render("specular");
    expect_image_matches(r.ldr, "gltf/specular", kSceneTolerance);
    const float radius = 0.4f;
    auto at = [&](int i, glm::vec3 light) {
        return hdr_at(r, highlight({-1.5f + 1.0f * i, 0, 0}, radius, light));
    };
    const glm::vec3 def = at(0, kUpperLeft), tinted = at(2, kUpperLeft);
    EXPECT_LT(peak(r, highlight({-0.5f, 0, 0}, radius, kUpperLeft)),
              0.2f * peak(r, highlight({-1.5f, 0, 0}, radius, kUpperLeft)));
    EXPECT_GT(tinted.r / tinted.g, 2.0f * def.r / def.g);
    const glm::vec3 north = at(3, kUpperLeft);
    EXPECT_GT(north.r, 2.0f * north.b) << "the orange specular colour texture";
    // The same normal on the fourth sphere and on the second (only diffuse light there).
    const glm::vec3 c3(1.5f, 0, 0), c1(-0.5f, 0, 0);
    const glm::vec3 n = glm::normalize(highlight(c3, radius, kLowerLeft) - c3);
    EXPECT_NEAR(lum(r, c3 + radius * n) / lum(r, c1 + radius * n), 1.0f, 0.02f)
        << "a strength texel of 0 is specularFactor 0";
    EXPECT_EQ(r.stats.textures, 2u);
    EXPECT_EQ(r.stats.pipelines, 3u);  // the default; factors alike; textures
}

// On black spheres only the specular lobe shows: F0 = ((ior - 1) / (ior + 1))^2 is 0 at
// ior 1 and 0.25 at ior 3, 6.25 times glTF's 0.04. An ior of 1.5 written out is the default
// and compiles nothing of the module.
TEST_F(Materials, IorSetsTheFresnelReflectance) {
    const auto r = render("ior");
    expect_image_matches(r.ldr, "gltf/ior", kSceneTolerance);
    auto at = [&](int i) {
        return peak(r, highlight({-1.0f + 1.0f * i, 0, 0}, 0.42f, kUpperLeft));
    };
    EXPECT_LT(at(0), 0.01f * at(1));
    EXPECT_NEAR(at(2) / at(1), 6.25f, 0.5f);
    std::vector<std::string> f = r.stats.pipeline_features;
    std::sort(f.begin(), f.end());
    EXPECT_EQ(f, (std::vector<std::string>{"PBR", "PBR|IOR"}));
}

// The anisotropic lobe stretches the highlight along the direction: the spread of the
// highlight's pixels (weighted by their luminance above half the peak) is wider
// horizontally than vertically with the direction along the tangent, narrower with the
// direction texture's (0, 1), and about even without anisotropy.
TEST_F(Materials, AnisotropyStretchesTheHighlightAlongItsDirection) {
    const auto r = render("anisotropy");
    expect_image_matches(r.ldr, "gltf/anisotropy", kSceneTolerance);
    auto spread = [&](int i) {
        const glm::vec3 c(-1.0f + 1.0f * i, 0, 0);
        const glm::vec2 q = pixel(highlight(c, 0.42f, kUpperLeft));
        const float top = peak(r, highlight(c, 0.42f, kUpperLeft));
        double w = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0;
        for (int y = static_cast<int>(q.y) - 20; y <= static_cast<int>(q.y) + 20; ++y) {
            for (int x = static_cast<int>(q.x) - 20; x <= static_cast<int>(q.x) + 20; ++x) {
                if (x < 0 || y < 0 || x > 255 || y > 255) {
                    continue;
                }
                const auto ux = static_cast<std::uint32_t>(x), uy = static_cast<std::uint32_t>(y);
                const double k = std::max(
                    0.0f,
                    luminance({r.hdr.get(ux, uy, 0), r.hdr.get(ux, uy, 1), r.hdr.get(ux, uy, 2)}) -
                        0.5f * top);
                w += k;
                sx += k * x;
                sy += k * y;
                sxx += k * x * x;
                syy += k * y * y;
            }
        }
        const double mx = sx / w, my = sy / w;
        return (sxx / w - mx * mx) / std::max(syy / w - my * my, 1e-6);  // var x / var y
    };
    EXPECT_GT(spread(0), 0.6);
    EXPECT_LT(spread(0), 1.6);
    EXPECT_GT(spread(1), 2.5 * spread(0)) << "stretched along the tangent (horizontally)";
    EXPECT_LT(spread(2), spread(0) / 2.5) << "stretched across it (vertically)";
    std::vector<std::string> f = r.stats.pipeline_features;
    std::sort(f.begin(), f.end());
    EXPECT_EQ(f, (std::vector<std::string>{"ANISOTROPY_TEXTURE|PBR|TANGENT_FRAME|ANISOTROPY", "PBR",
                                           "PBR|TANGENT_FRAME|ANISOTROPY"}));
}

// The thin film tints the reflection (its interference depends on wavelength): the
// highlight of the 400 nm film is coloured where the bare one is grey; a film of 0 nm is
// no film.
TEST_F(Materials, IridescenceTintsTheReflectionAndAFilmOfZeroIsNone) {
    const auto r = render("iridescence");
    expect_image_matches(r.ldr, "gltf/iridescence", kSceneTolerance);
    auto chroma = [&](int i) {
        const glm::vec3 c = hdr_at(r, highlight({-1.0f + 1.0f * i, 0, 0}, 0.42f, kUpperLeft));
        const float hi = std::max({c.r, c.g, c.b}), lo = std::min({c.r, c.g, c.b});
        return (hi - lo) / std::max(hi, 1e-6f);
    };
    EXPECT_LT(chroma(0), 0.05f);
    EXPECT_GT(chroma(1), 0.2f);
    // A film of 0 nm: grey like the bare sphere, its highlight as bright (the stability case
    // iridescence/thickness-0 holds it to the bare BRDF per pixel).
    EXPECT_LT(chroma(2), 0.05f);
    auto top = [&](int i) {
        return peak(r, highlight({-1.0f + 1.0f * i, 0, 0}, 0.42f, kUpperLeft));
    };
    EXPECT_NEAR(top(2) / top(0), 1.0f, 0.1f);
    std::vector<std::string> f = r.stats.pipeline_features;
    std::sort(f.begin(), f.end());
    EXPECT_EQ(f, (std::vector<std::string>{"IRIDESCENCE_THICKNESS_TEXTURE|PBR|IRIDESCENCE", "PBR",
                                           "PBR|IRIDESCENCE"}));
}

// The modules with the renderer's other lighting paths: image-based light (the coat
// mirrors the environment: the coated sphere is brighter on average than the plain one),
// light cube maps and MSAA 4. Every picture finite (the fixture checks), validation clean.
TEST_F(Materials, CombineWithImageBasedLightLightCubesAndMsaa) {
    const auto lit = render("clearcoat", 0, true);
    const float radius = 0.42f;
    auto disc_mean = [&](const render::RenderResult& res, glm::vec3 c) {
        float sum = 0.0f;
        int n = 0;
        for (float dy = -0.6f; dy <= 0.61f; dy += 0.2f) {
            for (float dx = -0.6f; dx <= 0.61f; dx += 0.2f) {
                const float dz = std::sqrt(std::max(0.0f, 1.0f - dx * dx - dy * dy));
                sum += lum(res, c + radius * glm::vec3(dx, dy, dz));
                ++n;
            }
        }
        return sum / n;
    };
    EXPECT_GT(disc_mean(lit, {0, 0, 0}), disc_mean(lit, {-1.0f, 0, 0}));
    for (const char* name :
         {"clearcoat", "clearcoat_normal", "specular", "ior", "anisotropy", "iridescence"}) {
        const auto cubes = render(name, 0, true, [](render::RenderSettings& s) {
            s.highlights = render::Highlights::Cube;
            s.msaa = 4;
        });
        EXPECT_GT(cubes.hdr.width(), 0u) << name;
    }
}

}  // namespace
}  // namespace texel::test
