// Image-based lighting on the CPU: the BRDF table, the brute-force integrals against
// closed forms (the white furnace, a sun cap along its axis), the spherical-harmonic
// window that keeps a point light's irradiance from ringing below zero, and the disk
// cache's refusal of truncated, corrupt and foreign files.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "image/environment_integrals.hpp"
#include "math/environment_math.hpp"
#include "math/ibl_math.hpp"
#include "render/ibl.hpp"

namespace texel::test {
namespace {

constexpr double kPi = std::numbers::pi;

image::EnvironmentImage constant_equirect(std::uint32_t w, float value) {
    image::Image img(w, w / 2, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < img.height(); ++y) {
        for (std::uint32_t x = 0; x < img.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                img.set(x, y, c, value);
            }
            img.set(x, y, 3, 1.0f);
        }
    }
    auto env = image::environment_from_equirect(img, "constant");
    EXPECT_TRUE(env.ok());
    return std::move(*env);
}

// Radiance `value` inside the cap of angular radius `radius` about +Y, 0 elsewhere, with
// each row's texels split exactly by their covered fraction of solid angle (a row either
// inside or outside the cap: the cap is bounded by a row edge).
image::EnvironmentImage cap_equirect(std::uint32_t w, std::uint32_t cap_rows, float value) {
    image::Image img(w, w / 2, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < img.height(); ++y) {
        for (std::uint32_t x = 0; x < img.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                img.set(x, y, c, y < cap_rows ? value : 0.0f);
            }
            img.set(x, y, 3, 1.0f);
        }
    }
    auto env = image::environment_from_equirect(img, "cap");
    EXPECT_TRUE(env.ok());
    return std::move(*env);
}

TEST(IblMath, HammersleyPointsLieInTheUnitSquare) {
    for (std::uint32_t n : {1u, 16u, 1024u}) {
        for (std::uint32_t i = 0; i < n; ++i) {
            const glm::dvec2 p = math::hammersley(i, n);
            EXPECT_GE(p.x, 0.0);
            EXPECT_LT(p.x, 1.0);
            EXPECT_GE(p.y, 0.0);
            EXPECT_LT(p.y, 1.0);
        }
    }
}

TEST(IblMath, BrdfIntegralStaysWithinEnergyAndMatchesItsLimits) {
    for (double nv : {0.0, 0.05, 0.3, 0.7, 1.0}) {
        for (double r : {0.0, 0.1, 0.5, 1.0}) {
            const glm::dvec2 ab = math::brdf_integral(nv, r, 1024);
            EXPECT_TRUE(std::isfinite(ab.x) && std::isfinite(ab.y));
            EXPECT_GE(ab.x, 0.0);
            EXPECT_GE(ab.y, 0.0);
            EXPECT_LE(ab.x + ab.y, 1.0 + 1e-12) << nv << " " << r;
        }
    }
    // A smooth mirror seen head-on returns everything with f0 = 1 and nothing extra.
    const glm::dvec2 mirror = math::brdf_integral(1.0, 0.0, 256);
    EXPECT_NEAR(mirror.x, 1.0, 1e-3);
    EXPECT_NEAR(mirror.y, 0.0, 1e-3);
    // Rough surfaces lose energy to single scattering, more at grazing view.
    const glm::dvec2 rough = math::brdf_integral(1.0, 1.0, 4096);
    EXPECT_LT(rough.x + rough.y, 0.9);
    EXPECT_GT(rough.x + rough.y, 0.3);
}

TEST(IblMath, BrdfTableHoldsTheIntegralAtItsGridPoints) {
    const math::BrdfTable t = math::make_brdf_table(16, 256);
    for (std::uint32_t j : {0u, 5u, 15u}) {
        for (std::uint32_t i : {0u, 7u, 15u}) {
            const double nv = i / 15.0, r = j / 15.0;
            const glm::dvec2 want = math::brdf_integral(nv, r, 256);
            const glm::dvec2 got = t.lookup(nv, r);
            EXPECT_NEAR(got.x, want.x, 1e-6);
            EXPECT_NEAR(got.y, want.y, 1e-6);
        }
    }
}

TEST(IblMath, SolidAnglesCoverTheSphere) {
    double total = 0.0;
    for (const image::EnvironmentTexel& t :
         image::environment_texels(constant_equirect(64, 1.0f))) {
        total += t.solid_angle;
    }
    EXPECT_NEAR(total, 4.0 * kPi, 1e-9);
    auto faces = image::builtin_environment("overcast", 16);
    ASSERT_TRUE(faces.ok());
    total = 0.0;
    for (const image::EnvironmentTexel& t : image::environment_texels(*faces)) {
        total += t.solid_angle;
    }
    EXPECT_NEAR(total, 4.0 * kPi, 1e-9);
}

// The white furnace: a constant environment L gives irradiance pi L at every normal, a
// prefiltered value L at every roughness, and a specular integral L (f0 A + B).
TEST(IblMath, WhiteFurnaceClosedForms) {
    const float L = 0.75f;
    const auto texels = image::environment_texels(constant_equirect(512, L), 33.0, 1.0);
    const math::ShCoefficients sh = image::project_sh(texels);
    for (const glm::dvec3 n :
         {glm::dvec3(0, 1, 0), glm::dvec3(0.6, -0.48, 0.64), glm::dvec3(-1, 0, 0)}) {
        EXPECT_NEAR(image::exact_irradiance(texels, n).g, kPi * L, 2e-3);
        EXPECT_NEAR(math::sh_irradiance(sh, n).g, kPi * L, 1e-4);
        for (double r : {0.0, 0.3, 1.0}) {
            EXPECT_NEAR(image::exact_prefiltered(texels, n, r).g, L, 1e-9) << r;
        }
    }
    const glm::dvec3 n(0, 1, 0);
    for (double nv : {1.0, 0.5, 0.1}) {
        const glm::dvec3 v(std::sqrt(1.0 - nv * nv), nv, 0.0);
        for (double r : {0.3, 0.7, 1.0}) {
            const glm::dvec2 ab = math::brdf_integral(nv, r, 4096);
            const double got = image::exact_specular(texels, n, v, r, glm::dvec3(1.0)).g;
            EXPECT_NEAR(got, L * (ab.x + ab.y), 0.01 * L) << nv << " " << r;
        }
    }
}

// A cap of angular radius delta and radiance L about the normal: irradiance pi L sin^2
// delta. The cap is bounded by a row edge, and rows sit at their solid-angle centroid's
// height, so the sum is exact up to rounding.
TEST(IblMath, SunCapIrradianceAlongItsAxis) {
    const std::uint32_t w = 512, rows = 24;  // delta = 24 / 256 of pi
    const double delta = kPi * rows / (w / 2);
    const float L = 1000.0f;
    const auto texels = image::environment_texels(cap_equirect(w, rows, L));
    const double want = kPi * L * std::sin(delta) * std::sin(delta);
    EXPECT_NEAR(image::exact_irradiance(texels, {0, 1, 0}).r, want, want * 1e-6);
    // Nine windowed coefficients: the cap's irradiance is smooth enough to be within 6 %
    // along the axis (the band-limit and the window).
    const math::ShCoefficients sh = image::project_sh(texels);
    EXPECT_NEAR(math::sh_irradiance(sh, {0, 1, 0}).r, want, want * 0.06);
}

// A single very bright texel: the unwindowed irradiance rings below zero opposite it; the
// window keeps it >= 0 in every direction.
TEST(IblMath, ShWindowKeepsAPointLightFromRinging) {
    image::EnvironmentImage env = cap_equirect(64, 0, 0.0f);
    env.equirect.set(17, 9, 0, 60000.0f);
    env.equirect.set(17, 9, 1, 60000.0f);
    env.equirect.set(17, 9, 2, 60000.0f);
    const math::ShCoefficients sh = image::project_sh(image::environment_texels(env));
    double windowed_min = 1e30, raw_min = 1e30;
    for (const glm::dvec3& n : math::sphere_points(400)) {
        windowed_min = std::min(windowed_min, math::sh_irradiance(sh, n).r);
        raw_min = std::min(raw_min, math::sh_irradiance(sh, n, math::kShNoWindow).r);
    }
    const double peak = math::sh_irradiance(sh, math::equirect_direction({17.5 / 64, 9.5 / 32})).r;
    EXPECT_LT(raw_min, -0.03 * peak);
    EXPECT_GE(windowed_min, -1e-6 * peak);
}

// The irradiance cube the renderer reads (image::irradiance_cube, binned sources) against
// the exact cosine sum over every texel, at texel centres: within 1 % of the largest
// irradiance for a cap, a single-texel sun and the studio (whose key light makes 9 SH
// coefficients miss by 22 % facing away from it). The bound: a bin is 2.8 degrees, and
// the cube spreads a texel larger than that (the 5.6-degree sun) over its area where the
// reference puts it at its centre: cos moves by at most sin(2.8 deg) = 4.9 % of that one
// texel's power (measured: 0.9 % of the peak for the sun, under 0.3 % for the others).
TEST(IblMath, IrradianceCubeMatchesTheExactSums) {
    image::EnvironmentImage sun = cap_equirect(64, 0, 0.0f);
    sun.equirect.set(17, 9, 0, 60000.0f);
    auto studio = image::builtin_environment("studio", 32);
    ASSERT_TRUE(studio.ok());
    const image::EnvironmentImage cap = cap_equirect(256, 12, 1000.0f);
    const image::EnvironmentImage* envs[] = {&sun, &*studio, &cap};
    for (const image::EnvironmentImage* env : envs) {
        const image::EnvironmentImage& e = *env;
        const auto texels = image::environment_texels(e);
        const std::array<image::Image, 6> cube = image::irradiance_cube(e, 0.0, 1.0, 8, 1);
        double peak = 0.0, worst = 0.0;
        for (std::uint32_t f = 0; f < 6; ++f) {
            for (std::uint32_t y = 0; y < 8; ++y) {
                for (std::uint32_t x = 0; x < 8; ++x) {
                    const glm::dvec3 n =
                        glm::normalize(math::cube_direction(f, {(x + 0.5) / 8, (y + 0.5) / 8}));
                    const double want = image::exact_irradiance(texels, n).r;
                    peak = std::max(peak, want);
                    worst = std::max(worst, std::fabs(cube[f].get(x, y, 0) - want));
                }
            }
        }
        EXPECT_GT(peak, 0.0);
        EXPECT_LT(worst, 0.01 * peak) << e.name;
    }
}

class IblCacheTest : public ::testing::Test {
protected:
    void SetUp() override {
        m_dir = std::filesystem::path(TEXEL_TEST_OUTPUT_DIR) / "ibl_cache_unit";
        std::filesystem::remove_all(m_dir);
        m_data.size = 8;
        m_data.levels = render::prefilter_levels(8);
        for (std::uint32_t level = 0; level < m_data.levels; ++level) {
            for (int f = 0; f < 6; ++f) {
                image::Image img(8 >> level, 8 >> level, 4, image::PixelType::F16);
                img.set(0, 0, 0, static_cast<float>(level + f));
                m_data.prefiltered.push_back(std::move(img));
            }
        }
        for (int f = 0; f < 6; ++f) {
            image::Image img(render::kIrradianceSize, render::kIrradianceSize, 4,
                             image::PixelType::F16);
            img.set(1, 2, 1, static_cast<float>(f) + 0.5f);
            m_data.irradiance.push_back(std::move(img));
        }
        m_data.sh[3] = glm::dvec3(1.0, 2.0, 3.0);
        m_data.lost_fraction.assign(m_data.levels, 0.25);
        m_file = render::ibl_cache_file(m_dir, 42);
        ASSERT_TRUE(render::write_ibl_cache(m_file, 42, m_data).ok());
    }
    std::filesystem::path m_dir, m_file;
    render::IblData m_data;
};

TEST_F(IblCacheTest, RoundTrips) {
    auto read = render::read_ibl_cache(m_file, 42);
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_EQ(read->levels, m_data.levels);
    EXPECT_EQ(read->sh[3], m_data.sh[3]);
    ASSERT_EQ(read->prefiltered.size(), m_data.prefiltered.size());
    for (std::size_t i = 0; i < m_data.prefiltered.size(); ++i) {
        EXPECT_TRUE(read->prefiltered[i] == m_data.prefiltered[i]);
    }
    ASSERT_EQ(read->irradiance.size(), 6u);
    for (std::size_t f = 0; f < 6; ++f) {
        EXPECT_TRUE(read->irradiance[f] == m_data.irradiance[f]);
    }
}

TEST_F(IblCacheTest, RefusesForeignTruncatedAndCorruptFiles) {
    auto other = render::read_ibl_cache(m_file, 43);
    ASSERT_FALSE(other.ok());
    EXPECT_NE(other.error().message.find("another environment"), std::string::npos);
    const auto size = std::filesystem::file_size(m_file);
    {
        std::fstream f(m_file, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(size / 2));
        f.put('\x5a');
    }
    auto corrupt = render::read_ibl_cache(m_file, 42);
    ASSERT_FALSE(corrupt.ok());
    EXPECT_NE(corrupt.error().message.find("checksum"), std::string::npos);
    std::filesystem::resize_file(m_file, size - 9);
    auto truncated = render::read_ibl_cache(m_file, 42);
    ASSERT_FALSE(truncated.ok());
    EXPECT_NE(truncated.error().message.find("truncated"), std::string::npos);
}

TEST(IblSettings, LevelsEndAtRoughnessOne) {
    EXPECT_EQ(render::prefilter_levels(128), 6u);
    EXPECT_EQ(render::prefilter_levels(4), 1u);
    EXPECT_FLOAT_EQ(render::prefilter_level_roughness(0, 6), 0.0f);
    EXPECT_FLOAT_EQ(render::prefilter_level_roughness(5, 6), 1.0f);
    EXPECT_FLOAT_EQ(render::prefilter_level_roughness(0, 1), 1.0f);
    // The shaders' lod inverts the level's roughness, for every spacing and chain length.
    for (render::RoughnessLevels spacing :
         {render::RoughnessLevels::Resolved, render::RoughnessLevels::Quadratic,
          render::RoughnessLevels::Linear}) {
        for (std::uint32_t levels = 2; levels <= 10; ++levels) {
            for (std::uint32_t level = 0; level < levels; ++level) {
                EXPECT_NEAR(
                    render::prefilter_lod(render::prefilter_level_roughness(level, levels, spacing),
                                          levels, spacing),
                    static_cast<float>(level), 1e-4f)
                    << levels << " levels, level " << level;
            }
            // Monotone in roughness, from level 0 to the last.
            float last = -1.0f;
            for (int i = 0; i <= 100; ++i) {
                const float lod = render::prefilter_lod(i / 100.0f, levels, spacing);
                EXPECT_GE(lod, last);
                last = lod;
            }
            EXPECT_FLOAT_EQ(last, static_cast<float>(levels - 1));
        }
    }
}

// The default spacing: each level between the mirror and roughness 1 holds a lobe at least
// kLobeTexels of its own face's texels wide (GGX alpha against the face-centre texel angle
// 2 / side), the smallest such roughness; at 128^2 the values the header documents.
TEST(IblSettings, ResolvedLevelsFitTheirFaces) {
    const float at128[] = {0.0f, 0.306f, 0.433f, 0.612f, 0.866f, 1.0f};
    for (std::uint32_t level = 0; level < 6; ++level) {
        EXPECT_NEAR(render::prefilter_level_roughness(level, 6), at128[level], 1e-3f);
    }
    for (std::uint32_t levels = 3; levels <= 10; ++levels) {
        for (std::uint32_t level = 1; level + 1 < levels; ++level) {
            const double side = 4.0 * std::exp2(levels - 1.0 - level);
            const double r = render::prefilter_level_roughness(level, levels);
            EXPECT_NEAR(r * r * side / 2.0, render::kLobeTexels, 1e-4) << levels << ", " << level;
        }
    }
}

}  // namespace
}  // namespace texel::test

namespace texel::test {
namespace {

// The two references of the specular integral (the texel sum with sub-patches near the
// lobe, importance sampling the same constant patches) agree where both resolve the lobe.
TEST(IblMath, TexelSumAndImportanceSamplingAgree) {
    auto sky = image::builtin_environment("sky", 32);
    ASSERT_TRUE(sky.ok());
    const auto texels = image::environment_texels(*sky);
    const glm::dvec3 normals[] = {{0, 1, 0}, {0.48, 0.6, 0.64}, {-0.8, 0.0, 0.6}};
    for (const glm::dvec3& n : normals) {
        const glm::dvec3 t = math::from_tangent_space({1, 0, 0}, n);
        for (double nv : {1.0, 0.4}) {
            const glm::dvec3 v = nv * n + std::sqrt(1.0 - nv * nv) * t;
            for (double r : {0.05, 0.3, 0.7}) {
                const double a = image::exact_specular(texels, n, v, r, glm::dvec3(1.0)).g;
                const double b =
                    image::sampled_specular(*sky, n, v, r, glm::dvec3(1.0), 1u << 16).g;
                EXPECT_NEAR(a, b, 0.03 * std::max(a, 0.1)) << nv << " " << r;
            }
        }
    }
}

}  // namespace
}  // namespace texel::test

namespace texel::render {
namespace {

TEST(BrdfTable, TheBuiltInTableIsTheOneMakeBrdfTableComputes) {
    // Computed by texel-brdf-table when texel was built, written as hexadecimal floats:
    // bit for bit what the same function gives now.
    const BrdfTableLoad built_in = load_brdf_table();
    const math::BrdfTable now = math::make_brdf_table(kBrdfTableSize, kBrdfTableSamples);
    ASSERT_EQ(built_in.table.size, now.size);
    ASSERT_EQ(built_in.table.values.size(), now.values.size());
    for (std::size_t i = 0; i < now.values.size(); ++i) {
        ASSERT_EQ(built_in.table.values[i], now.values[i]) << "entry " << i;
    }
}

}  // namespace
}  // namespace texel::render
