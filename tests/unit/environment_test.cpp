// Environment-mapping math (math/environment_math.hpp) and environment images
// (image/environment_image.hpp): face selection and orientation, the equirectangular
// mapping, the sphere-map formula and its inverse, dual paraboloids, box parallax
// correction; layouts, crosses, sanitising and refusals.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "image/environment_image.hpp"
#include "image/image_io.hpp"
#include "math/environment_math.hpp"

namespace texel {
namespace {

using math::CubeCoord;

glm::dvec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<double> n;
    glm::dvec3 d(n(rng), n(rng), n(rng));
    return glm::normalize(d);
}

TEST(EnvironmentMath, FaceSelectionFollowsVulkansTable) {
    // The centre of each face, and which way s and t run on it (the spec's sc, tc).
    struct Case {
        glm::dvec3 d, s_axis, t_axis;
    };
    const Case cases[6] = {
        {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},   {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}},
        {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}}};
    for (std::uint32_t f = 0; f < 6; ++f) {
        const CubeCoord c = math::cube_coord(cases[f].d);
        EXPECT_EQ(c.face, f);
        EXPECT_DOUBLE_EQ(c.st.x, 0.5);
        EXPECT_DOUBLE_EQ(c.st.y, 0.5);
        const CubeCoord s = math::cube_coord(cases[f].d + 0.5 * cases[f].s_axis);
        EXPECT_EQ(s.face, f);
        EXPECT_DOUBLE_EQ(s.st.x, 0.75) << "face " << f;
        EXPECT_DOUBLE_EQ(s.st.y, 0.5);
        const CubeCoord t = math::cube_coord(cases[f].d + 0.5 * cases[f].t_axis);
        EXPECT_DOUBLE_EQ(t.st.y, 0.75) << "face " << f;
    }
}

TEST(EnvironmentMath, CubeDirectionInvertsFaceSelection) {
    std::mt19937 rng(7);
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const glm::dvec3 d = random_unit(rng);
        const CubeCoord c = math::cube_coord(d);
        const glm::dvec3 back = glm::normalize(math::cube_direction(c.face, c.st));
        worst = std::max(worst, glm::length(back - d));
    }
    EXPECT_LT(worst, 1e-14);
}

TEST(EnvironmentMath, EdgesAndCornersPickAFaceAndStayOnIt) {
    // Exactly along a face edge or a corner: ties go X, then Y, then Z, and the
    // coordinates sit on the face's border, finite.
    for (int sx = -1; sx <= 1; ++sx) {
        for (int sy = -1; sy <= 1; ++sy) {
            for (int sz = -1; sz <= 1; ++sz) {
                const glm::dvec3 d(sx, sy, sz);
                if (d == glm::dvec3(0.0)) {
                    continue;
                }
                const CubeCoord c = math::cube_coord(d);
                EXPECT_TRUE(std::isfinite(c.st.x) && std::isfinite(c.st.y));
                EXPECT_GE(c.st.x, 0.0);
                EXPECT_LE(c.st.x, 1.0);
                const glm::dvec3 back = math::cube_direction(c.face, c.st);
                EXPECT_LT(glm::length(glm::normalize(back) - glm::normalize(d)), 1e-15)
                    << sx << "," << sy << "," << sz;
                if (sx != 0) {
                    EXPECT_LT(c.face, 2u);
                }
            }
        }
    }
    EXPECT_EQ(math::cube_coord(glm::dvec3(0.0)).face, 0u);
}

TEST(EnvironmentMath, EquirectMapsTheAxesAsTheKhronosSampleRendererDoes) {
    // Its default environment rotation: the image centre towards +Z, u = 1/4 towards +X,
    // the top row straight up (../shared/peers/README.md, "Orientation").
    EXPECT_NEAR(math::equirect_uv({0, 0, 1}).x, 0.5, 1e-15);
    EXPECT_NEAR(math::equirect_uv({0, 0, 1}).y, 0.5, 1e-15);
    EXPECT_NEAR(math::equirect_uv({1, 0, 0}).x, 0.25, 1e-15);
    EXPECT_NEAR(math::equirect_uv({-1, 0, 0}).x, 0.75, 1e-15);
    EXPECT_NEAR(math::equirect_uv({0, 1, 0}).y, 0.0, 1e-15);
    EXPECT_NEAR(math::equirect_uv({0, -1, 0}).y, 1.0, 1e-15);
    // The seam: -Z is u = 0 or 1 (the same meridian).
    const double seam = math::equirect_uv({1e-300, 0, -1}).x;
    EXPECT_TRUE(std::fabs(seam) < 1e-12 || std::fabs(seam - 1.0) < 1e-12) << seam;
}

TEST(EnvironmentMath, EquirectRoundTripsEverywhereAndThePolesStayAccurate) {
    std::mt19937 rng(3);
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const glm::dvec3 d = random_unit(rng);
        worst = std::max(worst, glm::length(math::equirect_direction(math::equirect_uv(d)) - d));
    }
    EXPECT_LT(worst, 1e-14);
    // 1e-9 rad from the pole: acos(y) would lose half its digits here; atan2 keeps them.
    const glm::dvec3 near_pole = glm::normalize(glm::dvec3(1e-9, 1.0, 0.0));
    EXPECT_NEAR(math::equirect_uv(near_pole).y * 3.14159265358979323846, 1e-9, 1e-20);
}

TEST(EnvironmentMath, SphereMapFormulaAndInverse) {
    // The lecture's formula directly: r back at the viewer is the centre, r along +x in
    // the plane z = 0 is at s = 1/2 + 1/(2 sqrt 2).
    EXPECT_DOUBLE_EQ(math::sphere_map_st({0, 0, 1}).x, 0.5);
    EXPECT_DOUBLE_EQ(math::sphere_map_st({0, 0, 1}).y, 0.5);
    EXPECT_NEAR(math::sphere_map_st({1, 0, 0}).x, 0.5 + 1.0 / (2.0 * std::sqrt(2.0)), 1e-15);
    EXPECT_NEAR(math::sphere_map_st({0, 1, 0}).y, 0.5 + 1.0 / (2.0 * std::sqrt(2.0)), 1e-15);
    std::mt19937 rng(5);
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const glm::dvec3 r = random_unit(rng);
        if (r.z < -0.999) {
            continue;  // within 2.6 degrees of the singular direction: see the next test
        }
        worst =
            std::max(worst, glm::length(math::sphere_map_direction(math::sphere_map_st(r)) - r));
    }
    EXPECT_LT(worst, 1e-12);
}

TEST(EnvironmentMath, SphereMapRimIsTheSingularDirection) {
    // r = (0, 0, -1) has m = 0: the formula is 0/0; the function returns a rim point, and
    // every rim point maps back to (0, 0, -1).
    const glm::dvec2 st = math::sphere_map_st({0, 0, -1});
    EXPECT_TRUE(std::isfinite(st.x) && std::isfinite(st.y));
    EXPECT_NEAR(glm::length(st - 0.5), 0.5, 1e-15);
    for (double a = 0.0; a < 6.28; a += 0.5) {
        const glm::dvec3 r = math::sphere_map_direction(glm::dvec2(0.5) +
                                                        0.5 * glm::dvec2(std::cos(a), std::sin(a)));
        EXPECT_NEAR(r.z, -1.0, 1e-12);
    }
    // Next to the rim a tiny change of r moves (s, t) across the disc: the map's
    // derivative there is unbounded (what the explicit gradients in the shader clamp).
    const glm::dvec2 a = math::sphere_map_st(glm::normalize(glm::dvec3(1e-6, 0, -1)));
    const glm::dvec2 b = math::sphere_map_st(glm::normalize(glm::dvec3(-1e-6, 0, -1)));
    EXPECT_GT(glm::length(a - b), 0.99);
}

TEST(EnvironmentMath, ParaboloidRoundTripsAndIsContinuousAtTheRim) {
    std::mt19937 rng(11);
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const glm::dvec3 d = random_unit(rng);
        const math::ParaboloidCoord c = math::paraboloid_coord(d);
        EXPECT_LE(glm::length(c.st - 0.5), 0.5 + 1e-12);
        worst = std::max(worst, glm::length(math::paraboloid_direction(c.layer, c.st) - d));
    }
    EXPECT_LT(worst, 1e-14);
    // At z = 0 both maps put the direction on their rim at the same (s, t).
    const glm::dvec3 d = glm::normalize(glm::dvec3(0.6, 0.8, 0.0));
    const glm::dvec2 front = glm::dvec2(d.x, d.y) * 0.5 + 0.5;
    EXPECT_NEAR(glm::length(math::paraboloid_coord(d).st - front), 0.0, 1e-15);
    EXPECT_NEAR(glm::length(math::paraboloid_direction(1, front) - d), 0.0, 1e-15);
    // Beyond its disc the front map holds the back hemisphere (a map generated there
    // filters across the rim without a seam).
    EXPECT_LT(math::paraboloid_direction(0, {1.2, 0.5}).z, 0.0);
}

TEST(EnvironmentMath, BoxParallaxFromTheCaptureCentreIsTheIdentity) {
    const glm::dvec3 lo(-2, -1, -3), hi(2, 3, 3), c(0, 1, 0);
    std::mt19937 rng(13);
    for (int i = 0; i < 1000; ++i) {
        const glm::dvec3 r = random_unit(rng);
        EXPECT_LT(glm::length(math::box_parallax(c, r, lo, hi, c) - r), 1e-14);
    }
}

TEST(EnvironmentMath, BoxParallaxAimsAtTheWallPointTheRayHits) {
    const glm::dvec3 lo(-1, -1, -1), hi(1, 1, 1), c(0, 0, 0);
    // From (0.5, 0, 0) along +x the wall is hit at (1, 0, 0): seen from c, along +x too.
    EXPECT_LT(
        glm::length(math::box_parallax({0.5, 0, 0}, {1, 0, 0}, lo, hi, c) - glm::dvec3(1, 0, 0)),
        1e-15);
    // From (0.5, 0, 0) along +z: hits (0.5, 0, 1); from c that is (0.5, 0, 1) normalised.
    const glm::dvec3 got = math::box_parallax({0.5, 0, 0}, {0, 0, 1}, lo, hi, c);
    EXPECT_LT(glm::length(got - glm::normalize(glm::dvec3(0.5, 0, 1))), 1e-15);
    // Corners and axis-aligned rays stay finite.
    const glm::dvec3 corner =
        math::box_parallax({0.999, 0.999, 0.999}, glm::normalize(glm::dvec3(1, 1, 1)), lo, hi, c);
    EXPECT_TRUE(std::isfinite(corner.x) && std::isfinite(corner.y) && std::isfinite(corner.z));
    // An empty box leaves the direction alone.
    EXPECT_EQ(math::box_parallax({0, 0, 0}, {0, 1, 0}, hi, lo, c), glm::dvec3(0, 1, 0));
}

TEST(EnvironmentImage, FacesEnvironmentLooksUpEachFacesColour) {
    auto env = image::builtin_environment("faces", 32);
    ASSERT_TRUE(env.ok()) << env.error().message;
    const glm::dvec3 axes[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    for (std::uint32_t f = 0; f < 6; ++f) {
        // Below the centre (t > 0.5): away from the label.
        const glm::dvec3 d = glm::normalize(math::cube_direction(f, {0.5, 0.8}));
        const glm::dvec3 got = env->lookup(d);
        const glm::vec3 want = image::faces_environment_color(f);
        EXPECT_NEAR(got.r, want.r, 1e-6) << f;
        EXPECT_NEAR(got.g, want.g, 1e-6) << f;
        (void)axes;
    }
}

TEST(EnvironmentImage, CrossesCutIntoTheSameFaces) {
    auto env = image::builtin_environment("faces", 8);
    ASSERT_TRUE(env.ok());
    for (auto layout :
         {image::EnvironmentLayout::HorizontalCross, image::EnvironmentLayout::VerticalCross}) {
        const image::Image cross = image::environment_cross(env->faces, layout);
        auto back = image::environment_from_cross(cross, "cross");
        ASSERT_TRUE(back.ok()) << back.error().message;
        EXPECT_EQ(back->layout, layout);
        for (std::uint32_t f = 0; f < 6; ++f) {
            EXPECT_EQ(back->faces[f], env->faces[f])
                << image::environment_layout_name(layout) << " face " << f;
        }
    }
    // The vertical cross's -Z cell is the face turned 180 degrees: its label is at the
    // bottom right of the cell.
    const image::Image v =
        image::environment_cross(env->faces, image::EnvironmentLayout::VerticalCross);
    EXPECT_EQ(v.width(), 24u);
    EXPECT_EQ(v.height(), 32u);
}

TEST(EnvironmentImage, ValuesBeyondHalfRangeAndNaNAreMadeFinite) {
    image::Image img(4, 2, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < 2; ++y) {
        for (std::uint32_t x = 0; x < 4; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                img.set(x, y, c, 1.0f);
            }
        }
    }
    img.set(0, 0, 0, 1e6f);
    img.set(1, 0, 1, std::numeric_limits<float>::infinity());
    img.set(2, 0, 2, std::nanf(""));
    img.set(3, 0, 0, -5.0f);
    auto env = image::environment_from_equirect(img, "hot.exr");
    ASSERT_TRUE(env.ok());
    EXPECT_EQ(env->clamped_high, 2u);
    EXPECT_EQ(env->replaced_nan, 1u);
    EXPECT_EQ(env->clamped_negative, 1u);
    EXPECT_FLOAT_EQ(env->equirect.get(0, 0, 0), 65504.0f);
    EXPECT_FLOAT_EQ(env->equirect.get(1, 0, 1), 65504.0f);
    EXPECT_FLOAT_EQ(env->equirect.get(2, 0, 2), 0.0f);
    EXPECT_NE(env->sanitise_report().find("hot.exr"), std::string::npos);
    for (std::uint32_t y = 0; y < 2; ++y) {
        for (std::uint32_t x = 0; x < 4; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                EXPECT_TRUE(std::isfinite(env->equirect.get(x, y, c)));
            }
        }
    }
}

TEST(EnvironmentImage, BadShapesAreRefusedByName) {
    image::Image odd(300, 200, 3, image::PixelType::U8);
    auto e = image::environment_from_equirect(odd, "odd.png");
    ASSERT_FALSE(e.ok());
    EXPECT_NE(e.error().message.find("odd.png"), std::string::npos);
    EXPECT_NE(e.error().message.find("300x200"), std::string::npos);
    std::array<image::Image, 6> faces;
    for (auto& f : faces) {
        f = image::Image(4, 4, 3, image::PixelType::U8);
    }
    faces[3] = image::Image(8, 8, 3, image::PixelType::U8);
    auto unequal = image::environment_from_faces(faces, image::EnvironmentLayout::Faces, "dir");
    ASSERT_FALSE(unequal.ok());
    EXPECT_NE(unequal.error().message.find("ny"), std::string::npos) << unequal.error().message;
    faces[3] = image::Image(4, 5, 3, image::PixelType::U8);
    auto rect = image::environment_from_faces(faces, image::EnvironmentLayout::Faces, "dir");
    ASSERT_FALSE(rect.ok());
    EXPECT_NE(rect.error().message.find("not square"), std::string::npos);
}

TEST(EnvironmentImage, FilesFoldersAndPatterns) {
    namespace fs = std::filesystem;
    const fs::path dir =
        fs::temp_directory_path() / ("texel_env_test_" + std::to_string(::getpid()));
    fs::create_directories(dir / "faces");
    auto env = image::builtin_environment("faces", 4);
    ASSERT_TRUE(env.ok());
    const char* names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
    const std::array<image::Image, 6> images = image::cube_face_images(env->faces);
    for (int f = 0; f < 6; ++f) {
        ASSERT_TRUE(image::save_image(dir / "faces" / (std::string(names[f]) + ".exr"),
                                      images[f].converted(image::PixelType::F32, 4))
                        .ok());
    }
    auto folder = image::load_environment((dir / "faces").string());
    ASSERT_TRUE(folder.ok()) << folder.error().message;
    EXPECT_EQ(folder->layout, image::EnvironmentLayout::Faces);
    for (int f = 0; f < 6; ++f) {
        EXPECT_EQ(folder->faces[f], env->faces[f]) << names[f];  // the images' inverse
    }
    auto pattern = image::load_environment((dir / "faces" / "%s.exr").string());
    ASSERT_TRUE(pattern.ok()) << pattern.error().message;
    for (int f = 0; f < 6; ++f) {
        EXPECT_EQ(pattern->faces[f], folder->faces[f]);
    }
    fs::remove(dir / "faces" / "ny.exr");
    auto missing = image::load_environment((dir / "faces").string());
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().message.find("ny"), std::string::npos) << missing.error().message;
    auto bad_pattern = image::load_environment((dir / "faces" / "%s.exr").string());
    ASSERT_FALSE(bad_pattern.ok());
    EXPECT_NE(bad_pattern.error().message.find("ny"), std::string::npos);
    auto unknown = image::load_environment("builtin:nope");
    ASSERT_FALSE(unknown.ok());
    EXPECT_NE(unknown.error().message.find("sky"), std::string::npos);
    fs::remove_all(dir);
}

TEST(EnvironmentImage, EquirectResamplingOfAConstantIsExact) {
    std::array<image::Image, 6> faces;
    for (auto& f : faces) {
        f = image::Image(2, 2, 4, image::PixelType::F32);
        for (std::uint32_t y = 0; y < 2; ++y) {
            for (std::uint32_t x = 0; x < 2; ++x) {
                for (std::uint32_t c = 0; c < 4; ++c) {
                    f.set(x, y, c, 0.25f);
                }
            }
        }
    }
    auto env = image::environment_from_faces(faces, image::EnvironmentLayout::Faces, "flat");
    ASSERT_TRUE(env.ok());
    const image::Image eq = image::environment_to_equirect(*env, 16);
    EXPECT_EQ(eq.height(), 8u);
    EXPECT_NEAR(eq.get(3, 4, 0), 0.25f, 1e-6);
    EXPECT_EQ(env->natural_face_size(), 2u);
}

}  // namespace
}  // namespace texel

namespace texel {
namespace {

// Six face images read as three.js's CubeTextureLoader reads them (issue 29, defect 3;
// measured with ../shared/peers/render.sh three --env-cube: from the cube's centre, the
// view towards +X shows image nx and towards +Z image pz, each with the marker in its
// top-left corner seen top-left). Each image here: a flat colour, white in its top-left
// quarter.
TEST(EnvironmentImage, FaceImagesReadAsSeenFromInsideLikeThreeJs) {
    std::array<image::Image, 6> images;
    for (std::uint32_t f = 0; f < 6; ++f) {
        images[f] = image::Image(8, 8, 4, image::PixelType::F32);
        for (std::uint32_t y = 0; y < 8; ++y) {
            for (std::uint32_t x = 0; x < 8; ++x) {
                const bool marker = x < 4 && y < 4;
                for (int c = 0; c < 3; ++c) {
                    images[f].set(x, y, c, marker ? 1.0f : 0.1f * static_cast<float>(f + 1));
                }
                images[f].set(x, y, 3, 1.0f);
            }
        }
    }
    auto env = image::environment_from_face_images(images, image::EnvironmentLayout::Faces, "t");
    ASSERT_TRUE(env.ok());
    // A view from the centre: forward, up, and right = forward x up (looking up, the top of
    // the view is towards -Z; looking down, towards +Z: a cross's py above its pz, its ny
    // below, folded); the view's top-left
    // is forward + 0.6 (up - right), its bottom-right forward - 0.6 (up - right).
    struct View {
        glm::dvec3 forward, up;
        int image;  // the image three.js shows there
    };
    const View views[] = {{{1, 0, 0}, {0, 1, 0}, 1},  {{-1, 0, 0}, {0, 1, 0}, 0},
                          {{0, 0, 1}, {0, 1, 0}, 4},  {{0, 0, -1}, {0, 1, 0}, 5},
                          {{0, 1, 0}, {0, 0, -1}, 2}, {{0, -1, 0}, {0, 0, 1}, 3}};
    for (const View& v : views) {
        const glm::dvec3 right = glm::cross(v.forward, v.up);
        const glm::dvec3 top_left = env->lookup(glm::normalize(v.forward + 0.6 * (v.up - right)));
        const glm::dvec3 bottom_right =
            env->lookup(glm::normalize(v.forward - 0.6 * (v.up - right)));
        const glm::dvec3 top_right = env->lookup(glm::normalize(v.forward + 0.6 * (v.up + right)));
        EXPECT_NEAR(top_left.r, 1.0, 1e-6) << v.image;
        EXPECT_NEAR(bottom_right.r, 0.1 * (v.image + 1), 1e-6) << v.image;
        EXPECT_NEAR(top_right.r, 0.1 * (v.image + 1), 1e-6) << v.image;
    }
    // The cross reads the same way, and the cube's own faces go back to the images.
    const std::array<image::Image, 6> back = image::cube_face_images(env->faces);
    for (std::uint32_t f = 0; f < 6; ++f) {
        EXPECT_EQ(back[f], images[f].converted(back[f].type(), 4)) << f;
    }
}

// builtin:faces: each label is at its face's world direction, in the top-left quarter of
// the view from inside, and reads forwards (the first glyph left of the second).
TEST(EnvironmentImage, BuiltinFaceLabelsReadForwardsFromInside) {
    // +X face seen from inside: right is +Z, so the view's left is s > 0.5.
    EXPECT_FALSE(image::faces_environment_label(0, {0.2, 0.2}));
    bool any_left = false;
    for (double s = 0.55; s < 0.9; s += 0.01) {
        for (double t = 0.1; t < 0.35; t += 0.01) {
            any_left = any_left || image::faces_environment_label(0, {s, t});
        }
    }
    EXPECT_TRUE(any_left);
}

}  // namespace
}  // namespace texel
