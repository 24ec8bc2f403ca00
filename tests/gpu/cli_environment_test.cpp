// `texel render` with environment maps: every method from the command line, --stats
// showing what was made, and bad environments and options refused with a message naming
// the file or option, the right exit code, and no file changed.

#include <gtest/gtest.h>

#include <cmath>

#include "gpu/cli_fixture.hpp"
#include "image/environment_image.hpp"
#include "image/image_io.hpp"

namespace texel::test {
namespace {

// builtin:faces written as a horizontal cross EXR, faces 16^2.
std::string write_cross(const fs::path& path) {
    auto env = image::builtin_environment("faces", 16);
    EXPECT_TRUE(env.ok());
    EXPECT_TRUE(image::save_image(path, image::environment_cross(
                                            env->faces, image::EnvironmentLayout::HorizontalCross))
                    .ok());
    return path.string();
}

TEST_F(Cli, EveryEnvironmentMethodRendersFromTheCommandLine) {
    const std::string cross = write_cross(m_dir / ".." / "env_cross.exr");
    for (const char* method : {"cube", "sphere", "paraboloid", "dynamic", "traced"}) {
        const std::string output = out(std::string("mirror_") + method + ".png");
        const ProcessResult r = texel({"render", "builtin:sphere", "--size", "64x64", "--material",
                                       "mirror", "--environment", cross, "--background",
                                       "environment", "--env-method", method, "-o", output});
        EXPECT_EQ(r.exit_code, 0) << method << ": " << r.err;
        EXPECT_TRUE(fs::exists(output)) << method;
    }
    // Metallic-roughness materials as mirrors (PBR and the environment in one shader).
    const std::string gltf = write_scene(m_dir / "..", "metallic_roughness").string();
    for (const char* method : {"cube", "sphere", "paraboloid"}) {
        const ProcessResult r =
            texel({"render", gltf, "--size", "64x64", "--material", "mirror", "--chrome", "0.5",
                   "--env-method", method, "-o", out(std::string("pbr_") + method + ".png")});
        EXPECT_EQ(r.exit_code, 0) << method << ": " << r.err;
    }
    // The room, parallax-corrected, with --stats naming the probe it rendered.
    const ProcessResult room = texel({"render", "builtin:room", "--size", "64x64", "--env-proxy",
                                      "box:-2,-1,-2,2,1.5,2", "--stats", "-o", out("room.png")});
    EXPECT_EQ(room.exit_code, 0) << room.err;
    EXPECT_NE(room.out.find("environment: probe at"), std::string::npos) << room.out;
    EXPECT_NE(room.out.find("ENV_PROXY"), std::string::npos) << room.out;
}

TEST_F(Cli, NonFiniteAndHugeEnvironmentValuesAreReplacedAndSaidSo) {
    image::Image eq(16, 8, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < 8; ++y) {
        for (std::uint32_t x = 0; x < 16; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                eq.set(x, y, c, 0.5f);
            }
        }
    }
    eq.set(3, 3, 0, std::nanf(""));
    eq.set(4, 4, 1, 1e6f);
    const fs::path file = m_dir / ".." / "hot_env.exr";
    ASSERT_TRUE(image::save_image(file, eq).ok());
    const ProcessResult r = texel({"render", "builtin:sphere", "--size", "32x32", "--material",
                                   "mirror", "--environment", file.string(), "--background",
                                   "environment", "-o", out("hot.exr")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("1 NaN values replaced by 0"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("clamped to 65504"), std::string::npos) << r.err;
    auto img = image::load_image(out("hot.exr"));
    ASSERT_TRUE(img.ok());
    for (std::uint32_t y = 0; y < img->height(); ++y) {
        for (std::uint32_t x = 0; x < img->width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                EXPECT_TRUE(std::isfinite(img->get(x, y, c)));
            }
        }
    }
}

TEST_F(Cli, BadEnvironmentsAreRefusedByName) {
    const fs::path inputs = m_dir / ".." / "bad_environments";
    fs::create_directories(inputs);
    // 300x200: no layout has that aspect.
    image::Image odd(300, 200, 3, image::PixelType::U8);
    ASSERT_TRUE(image::save_image(inputs / "odd.png", odd).ok());
    expect_render_failure({"builtin:sphere", "--environment", (inputs / "odd.png").string()},
                          "300x200 is not an environment layout");
    // A corrupt file.
    {
        std::ofstream f(inputs / "corrupt.hdr", std::ios::binary);
        f << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 9999999 +X 9999999\ngarbage";
    }
    expect_render_failure({"builtin:sphere", "--environment", (inputs / "corrupt.hdr").string()},
                          "corrupt.hdr");
    expect_render_failure({"builtin:sphere", "--environment", (inputs / "missing.exr").string()},
                          "missing.exr");
    // Six faces: one missing, one of another size, one not square.
    auto env = image::builtin_environment("faces", 8);
    ASSERT_TRUE(env.ok());
    const char* names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
    for (const char* set : {"missing", "unequal", "oblong"}) {
        const fs::path dir = inputs / set;
        fs::create_directories(dir);
        for (int f = 0; f < 6; ++f) {
            image::Image face = env->faces[f];
            if (f == 3 && std::string(set) == "missing") {
                continue;
            }
            if (f == 3 && std::string(set) == "unequal") {
                face = image::Image(16, 16, 4, image::PixelType::F32);
            }
            if (f == 3 && std::string(set) == "oblong") {
                face = image::Image(8, 4, 4, image::PixelType::F32);
            }
            ASSERT_TRUE(image::save_image(dir / (std::string(names[f]) + ".exr"),
                                          face.converted(image::PixelType::F32, 4))
                            .ok());
        }
    }
    expect_render_failure({"builtin:sphere", "--environment", (inputs / "missing").string()},
                          "face ny is missing");
    expect_render_failure({"builtin:sphere", "--environment", (inputs / "unequal").string()},
                          "face ny (16x16) differs in size");
    expect_render_failure({"builtin:sphere", "--environment", (inputs / "oblong").string()},
                          "face ny (8x4) is not square");
    expect_render_failure(
        {"builtin:sphere", "--environment", (inputs / "missing" / "%s.exr").string()}, "ny");
    expect_render_failure({"builtin:sphere", "--environment", "builtin:nope"}, "builtin:nope");
}

TEST_F(Cli, EnvironmentOptionMistakesAreUsageErrors) {
    expect_render_failure({"builtin:sphere", "--background", "environment"},
                          "--background environment needs --environment", 2);
    expect_render_failure({"builtin:sphere", "--env-proxy", "box:1,2,3"}, "--env-proxy", 2);
    expect_render_failure({"builtin:sphere", "--env-proxy", "box:1,1,1,0,2,2"},
                          "each minimum below its maximum", 2);
    expect_render_failure({"builtin:sphere", "--chrome", "0.5"}, "--chrome needs --material mirror",
                          2);
    expect_render_failure({"builtin:sphere", "--trace-samples", "4"},
                          "--trace-samples needs --env-method traced", 2);
    expect_render_failure({"builtin:sphere", "--env-method", "traced", "--msaa", "4"}, "--msaa 1",
                          2);
    expect_render_failure({"builtin:sphere", "--environment-rotation", "30"}, "need --environment",
                          2);
    expect_render_failure({"builtin:sphere", "--env-method", "magic"}, "--env-method", 2);
    expect_render_failure({"builtin:sphere", "--environment-intensity", "nan"},
                          "--environment-intensity", 2);
}

TEST_F(Cli, HeightToNormalWritesANormalMapAndRefusesBadInput) {
    image::Image h(16, 16, 1, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 16; ++y) {
        for (std::uint32_t x = 0; x < 16; ++x) {
            h.set(x, y, 0, ((x / 4 + y / 4) % 2) ? 1.0f : 0.0f);
        }
    }
    const fs::path in = m_dir / ".." / "h2n_height.png";
    ASSERT_TRUE(image::save_image(in, h).ok());
    const ProcessResult r =
        texel({"height-to-normal", in.string(), out("normals.png"), "--scale", "0.05"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto n = image::load_image(out("normals.png"));
    ASSERT_TRUE(n.ok());
    EXPECT_EQ(n->width(), 16u);
    EXPECT_EQ(n->channels(), 3u);
    fs::remove(out("normals.png"));
    expect_failure({"height-to-normal", (m_dir / "missing.png").string(), out("n.png")},
                   "missing.png", 1);
    expect_failure({"height-to-normal", in.string(), in.string()}, "refusing", 2);
    expect_failure({"height-to-normal", in.string(), out("n.exr")}, ".png", 2);
    expect_failure({"height-to-normal", in.string(), out("n.png"), "--scale", "nan"}, "--scale", 2);
}

TEST_F(Cli, LookAtNearerThanTheAutomaticCameraDoesNotClipTheModel) {
    // A glTF file's planes were fitted to the automatic camera's distance; a lookat eye
    // nearer than the near plane it implied used to cut the model away (a mirror sphere
    // rendered as a ring). The quad at the origin, seen from 0.6 away, fills the centre.
    const std::string gltf = write_scene(m_dir / "..", "base_color").string();
    const ProcessResult r = texel({"render", gltf, "--camera", "lookat:0,0,0.6,0,0,0", "--size",
                                   "32x32", "--background", "1,0,1", "-o", out("near.png")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto img = image::load_image(out("near.png"));
    ASSERT_TRUE(img.ok());
    EXPECT_FALSE(img->get(16, 16, 0) > 0.99f && img->get(16, 16, 1) < 0.01f &&
                 img->get(16, 16, 2) > 0.99f)
        << "the centre shows the background: the quad was clipped";
}

}  // namespace
}  // namespace texel::test

namespace texel::test {
namespace {

// Image-based lighting from the command line: on by default for a glTF, prefiltered once
// and then read from the cache ($TEXEL_CACHE_DIR), --ibl off leaving it all out, and bad
// values refused as usage errors.
TEST_F(Cli, IblIsPrefilteredOnceThenCachedAndCanBeTurnedOff) {
    const std::string gltf = write_scene(m_dir, "base_color").string();
    const fs::path cache = m_dir / "cache";
    fs::remove_all(cache);
    const std::string env = "TEXEL_CACHE_DIR='" + cache.string() + "'";
    ProcessResult r =
        texel({"render", gltf, "-o", out("ibl.png"), "--size", "64x64", "--stats"}, env);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("\nprefilter: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" ms\n", r.out.find("\nprefilter: ")), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("ibl: environment builtin:studio"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("HAVE_IBL"), std::string::npos);
    r = texel({"render", gltf, "-o", out("ibl2.png"), "--size", "64x64", "--stats"}, env);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("\nprefilter: cached\n"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("prefilter.comp"), std::string::npos) << "no prefilter pass on a hit";
    EXPECT_TRUE(*image::load_image(out("ibl.png")) == *image::load_image(out("ibl2.png")));

    r = texel({"render", gltf, "-o", out("off.png"), "--size", "64x64", "--stats", "--ibl", "off"},
              env);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.find("prefilter"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("HAVE_IBL"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("environment.comp"), std::string::npos) << "no cube made";

    // A different sample count is another cache entry.
    r = texel(
        {"render", gltf, "-o", out("s16.png"), "--size", "64x64", "--stats", "--ibl-samples", "16"},
        env);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find(" ms\n", r.out.find("\nprefilter: ")), std::string::npos) << r.out;

    expect_render_failure({gltf, "--ibl", "maybe"}, "--ibl", 2);
    expect_render_failure({gltf, "--ibl-samples", "0"}, "--ibl-samples", 2);
    expect_render_failure({gltf, "--ibl-size", "3"}, "--ibl-size", 2);
    expect_render_failure({gltf, "--ibl-clamp", "-1"}, "--ibl-clamp", 2);
}

}  // namespace
}  // namespace texel::test

namespace texel::test {
namespace {

// A 32x24 PNG slide (a gradient), written beside the test's folder.
std::string write_slide(const fs::path& path) {
    image::Image img(32, 24, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 24; ++y) {
        for (std::uint32_t x = 0; x < 32; ++x) {
            img.set(x, y, 0, x / 31.0f);
            img.set(x, y, 1, y / 23.0f);
            img.set(x, y, 2, 0.5f);
            img.set(x, y, 3, 1.0f);
        }
    }
    EXPECT_TRUE(image::save_image(path, img).ok());
    return path.string();
}

TEST_F(Cli, ProjectorsAndLightCubesRenderFromTheCommandLine) {
    const std::string slide = write_slide(m_dir / ".." / "slide.png");
    const std::string cross = write_cross(m_dir / ".." / "omni_cross.exr");
    const ProcessResult r = texel({"render", "builtin:stage", "--size", "64x64", "--projector",
                                   "spot:" + slide + ",0,0.2,1.5,0,0.2,-2,40", "--projector",
                                   "omni:" + cross + ",0,0.25,0,2", "--highlights", "cube:32",
                                   "--stats", "-o", out("stage.png")});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out("stage.png")));
    EXPECT_NE(r.out.find("light maps: spot projector"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("light maps: omni projector"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("HIGHLIGHT_CUBE"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("SPOT_PROJECTOR"), std::string::npos) << r.out;
    // On a glTF scene with metallic-roughness materials and image-based lighting.
    const std::string gltf = write_scene(m_dir / "..", "metallic_roughness").string();
    const ProcessResult g =
        texel({"render", gltf, "--size", "64x64", "--highlights", "cube", "--projector",
               "omni:builtin:faces,0,1,1", "-o", out("gltf.png")});
    EXPECT_EQ(g.exit_code, 0) << g.err;
    // Left out where nothing needs it: no set-4 variant without the options.
    const ProcessResult plain =
        texel({"render", "builtin:stage", "--size", "32x32", "--stats", "-o", out("plain.png")});
    EXPECT_EQ(plain.exit_code, 0) << plain.err;
    EXPECT_EQ(plain.out.find("PROJECTOR"), std::string::npos) << plain.out;
    EXPECT_EQ(plain.out.find("HIGHLIGHT_CUBE"), std::string::npos) << plain.out;
    EXPECT_EQ(plain.out.find("light maps: "), std::string::npos) << plain.out;
}

// The ray-traced reference lights a scene with the projectors as the rasteriser does (it
// refused them before, issue 31): the slide with its border, 1/d^2 and N.L, the omni cube
// by direction. One ray per pixel centre against MSAA 1, linear HDR.
TEST_F(Cli, TracedReferenceLightsProjectorsAsTheRasteriserDoes) {
    const std::string slide = write_slide(m_dir / ".." / "slide_traced.png");
    const std::vector<std::string> scene = {
        "render",      "builtin:stage",
        "--size",      "96x64",
        "--tonemap",   "none",
        "--projector", "spot:" + slide + ",0,0.2,1.5,0,0.2,-2,40",
        "--projector", "omni:builtin:faces,0,0.25,0"};
    auto with = [&](std::vector<std::string> extra) {
        std::vector<std::string> args = scene;
        args.insert(args.end(), extra.begin(), extra.end());
        return args;
    };
    const ProcessResult raster = texel(with({"-o", out("raster.exr")}));
    ASSERT_EQ(raster.exit_code, 0) << raster.err;
    const ProcessResult traced = texel(with({"--env-method", "traced", "-o", out("traced.exr")}));
    ASSERT_EQ(traced.exit_code, 0) << traced.err;
    const ProcessResult dark = texel({"render", "builtin:stage", "--size", "96x64", "--tonemap",
                                      "none", "--env-method", "traced", "-o", out("dark.exr")});
    ASSERT_EQ(dark.exit_code, 0) << dark.err;
    auto a = texel::image::load_image(out("raster.exr"));
    auto b = texel::image::load_image(out("traced.exr"));
    auto c = texel::image::load_image(out("dark.exr"));
    ASSERT_TRUE(a && b && c);
    double err = 0.0, lit = 0.0;
    for (std::uint32_t y = 0; y < a->height(); ++y) {
        for (std::uint32_t x = 0; x < a->width(); ++x) {
            for (std::uint32_t ch = 0; ch < 3; ++ch) {
                const double d = a->get(x, y, ch) - b->get(x, y, ch);
                err += d * d;
                lit += b->get(x, y, ch) - c->get(x, y, ch);
            }
        }
    }
    const double n = 3.0 * a->width() * a->height();
    // The projectors light the stage (the traced picture is far brighter than without), and
    // the two agree to an RMSE of 0.02 (measured 0.0073: edges of the slide's dots and of the
    // labels, where one ray and one sample fall on different sides).
    EXPECT_GT(lit / n, 0.05);
    EXPECT_LT(std::sqrt(err / n), 0.02);
}

// The slide is filtered with the renderer's default anisotropy, as its documentation says
// (its sampler kept anisotropy 1 whatever --default-anisotropy said: the two renders were
// bit-identical). Raked across the floor, its footprint is stretched.
TEST_F(Cli, ProjectorSlideTakesTheDefaultAnisotropy) {
    const std::string slide = write_slide(m_dir / ".." / "slide_aniso.png");
    auto render = [&](const char* aniso, const std::string& file) {
        return texel({"render", "builtin:stage", "--size", "96x64", "--projector",
                      "spot:" + slide + ",0,0.9,1.6,0,-1,-1.6,40", "--default-anisotropy", aniso,
                      "-o", out(file)});
    };
    const ProcessResult one = render("1", "aniso1.png");
    ASSERT_EQ(one.exit_code, 0) << one.err;
    const ProcessResult sixteen = render("16", "aniso16.png");
    ASSERT_EQ(sixteen.exit_code, 0) << sixteen.err;
    auto a = texel::image::load_image(out("aniso1.png"));
    auto b = texel::image::load_image(out("aniso16.png"));
    ASSERT_TRUE(a && b);
    EXPECT_FALSE(*a == *b) << "--default-anisotropy does not reach the projector's sampler";
}

TEST_F(Cli, BadProjectorsAndHighlightsAreRefusedNamingTheOption) {
    const std::string slide = write_slide(m_dir / ".." / "slide_bad.png");
    expect_failure({"render", "builtin:stage", "--projector",
                    "spot:" + out("missing.png") + ",0,0,1,0,0,0,40", "-o", out("a.png")},
                   "missing.png", 1);
    expect_failure({"render", "builtin:stage", "--projector",
                    "omni:" + out("missing.hdr") + ",0,0,0", "-o", out("a.png")},
                   "missing.hdr", 1);
    expect_failure(
        {"render", "builtin:stage", "--projector", "spot:" + slide + ",0,0,1", "-o", out("a.png")},
        "--projector", 2);
    expect_failure({"render", "builtin:stage", "--projector", "omni:builtin:faces,0,0,0",
                    "--projector", "omni:builtin:sky,0,1,0", "-o", out("a.png")},
                   "one of each kind", 2);
    expect_failure({"render", "builtin:stage", "--highlights", "cube:0", "-o", out("a.png")},
                   "--highlights", 2);
    expect_failure({"render", "builtin:stage", "--highlights", "cube:1024", "--max-memory", "64M",
                    "-o", out("a.png")},
                   "exceeds the memory budget", 2);
    expect_failure({"render", "builtin:stage", "--projector-wrap", "wrap", "-o", out("a.png")},
                   "--projector-wrap", 2);
    // --variant: built-in scenes have none; a file without KHR_materials_variants says so.
    expect_failure({"render", "builtin:stage", "--variant", "blue", "-o", out("a.png")},
                   "built-in scenes have no material variants", 2);
    const std::string gltf = write_scene(m_dir / "..", "metallic_roughness").string();
    expect_failure({"render", gltf, "--variant", "blue", "-o", out("a.png")},
                   "--variant blue: the file has no KHR_materials_variants", 1);
    // The slide is an input: -o naming it is refused and it is left as it was.
    expect_failure({"render", "builtin:stage", "--projector", "spot:" + slide + ",0,0,1,0,0,0,40",
                    "-o", slide},
                   "--projector", 2);
}

}  // namespace
}  // namespace texel::test
