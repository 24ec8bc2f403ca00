// Defects that appear only where two features meet (issue 29): each test runs `texel` as a
// user would, with the pair of options that broke, and checks what the picture must show.

#include <gtest/gtest.h>

#include <cmath>

#include <glm/glm.hpp>

#include "gpu/cli_fixture.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "scenes/ktx2_writer.hpp"

namespace texel::test {
namespace {

const fs::path kAssets = fs::path(TEXEL_SOURCE_DIR) / "tests" / "assets";

// A solid-colour image file, 8 or 16 bits a channel.
std::string write_solid(const fs::path& path, std::uint32_t w, std::uint32_t h, glm::vec3 rgb,
                        image::PixelType type = image::PixelType::U8) {
    image::Image img(w, h, 3, type);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            for (int c = 0; c < 3; ++c) {
                img.set(x, y, c, rgb[c]);
            }
        }
    }
    EXPECT_TRUE(image::save_image(path, img).ok()) << path;
    return path.string();
}

// The mean colour (0..1, sRGB-encoded as written) of the pixels that differ from the
// top-left corner (the background), and how many there are.
struct Coverage {
    glm::dvec3 mean{0.0};
    std::size_t pixels = 0;
};
Coverage drawn(const image::Image& img) {
    Coverage c;
    for (std::uint32_t y = 0; y < img.height(); ++y) {
        for (std::uint32_t x = 0; x < img.width(); ++x) {
            bool differs = false;
            for (int ch = 0; ch < 3; ++ch) {
                differs = differs || std::fabs(img.get(x, y, ch) - img.get(0, 0, ch)) > 0.02f;
            }
            if (differs) {
                c.mean += glm::dvec3(img.get(x, y, 0), img.get(x, y, 1), img.get(x, y, 2));
                ++c.pixels;
            }
        }
    }
    if (c.pixels) {
        c.mean /= static_cast<double>(c.pixels);
    }
    return c;
}

// Everything the model draws is magenta: red and blue alike, no green (the Cesium logo it
// replaces is white and green).
void expect_magenta(const std::string& file, const std::string& what) {
    auto img = image::load_image(file);
    ASSERT_TRUE(img.ok()) << what;
    const Coverage c = drawn(*img);
    ASSERT_GT(c.pixels, img->width() * img->height() / 10) << what;
    EXPECT_LT(c.mean.g, 0.05 * c.mean.r)
        << what << ": mean " << c.mean.r << " " << c.mean.g << " " << c.mean.b;
    EXPECT_NEAR(c.mean.r, c.mean.b, 0.05) << what;
}

// Defect 1: --texture on a glTF file replaced level 0 only and kept the file's coarser
// levels, size and format (the Cesium logo at a distance; other sizes and 16-bit files
// failed), and its cache entry stored the swapped image under the file's key.
TEST_F(Cli, TextureReplacesTheWholeGltfTextureOnEveryPath) {
    const std::string box = (kAssets / "gltf" / "BoxTextured" / "BoxTextured.gltf").string();
    const std::vector<std::string> textures = {
        write_solid(m_dir / ".." / "magenta_300x200.png", 300, 200, {1, 0, 1}),
        write_solid(m_dir / ".." / "magenta_256.png", 256, 256, {1, 0, 1}),
        write_solid(m_dir / ".." / "magenta_16bit.png", 48, 40, {1, 0, 1}, image::PixelType::U16)};
    const std::string cache = "TEXEL_CACHE_DIR='" + out("cache") + "'";
    const std::vector<std::vector<std::string>> paths = {{},
                                                         {"--mips", "blit"},
                                                         {"--texture-levels", "all"},
                                                         {"--filter", "ripmap"},
                                                         {"--filter", "bilinear"},
                                                         {"--no-cache"}};
    int n = 0;
    for (const std::string& tex : textures) {
        for (const auto& extra : paths) {
            // Small enough that the view samples the texture's coarse levels.
            std::vector<std::string> args = {"render", box,     "--texture", tex,
                                             "--size", "64x64", "-o",        out("x.png")};
            args.insert(args.end(), extra.begin(), extra.end());
            std::string line;
            for (const auto& a : args) {
                line += a + " ";
            }
            for (int run = 0; run < 2; ++run) {  // cold, then warm cache
                const ProcessResult r = texel(args, cache);
                ASSERT_EQ(r.exit_code, 0) << line << r.err;
                expect_magenta(out("x.png"), line + (run ? "(warm)" : "(cold)"));
            }
            ++n;
        }
    }
    EXPECT_EQ(n, 18);
    // The file's own texture afterwards, through the cache those renders used, is the
    // file's, exactly as without any cache.
    ASSERT_EQ(texel({"render", box, "--size", "64x64", "-o", out("own.png")}, cache).exit_code, 0);
    ASSERT_EQ(
        texel({"render", box, "--size", "64x64", "--no-cache", "-o", out("plain.png")}).exit_code,
        0);
    EXPECT_TRUE(*image::load_image(out("own.png")) == *image::load_image(out("plain.png")));
    // A Basis Universal (KTX2) source is replaced as well: its BC7 transcoding is not
    // applied to the new image.
    fs::copy_file(fs::path(TEXEL_SOURCE_DIR) / "tests/data/basis/etc1s_detail.ktx2",
                  out("etc1s.ktx2"));
    test_scenes::write_unlit_quad(out("quad.gltf"), "etc1s.ktx2");
    const ProcessResult q = texel({"render", out("quad.gltf"), "--texture", textures[0], "--size",
                                   "64x64", "--stats", "-o", out("quad.png")});
    ASSERT_EQ(q.exit_code, 0) << q.err;
    EXPECT_EQ(q.out.find("BC7"), std::string::npos) << q.out;
    expect_magenta(out("quad.png"), "the ETC1S quad");
}

// Defect 2: the traced reference ignored --background (a colour gave the scene's dark
// grey, transparent gave alpha 1). Every form composites as the rasterised methods do.
TEST_F(Cli, TracedReferenceHonoursEveryBackground) {
    for (const char* method : {"cube", "traced"}) {
        const std::string m = method;
        auto render = [&](const std::string& background, const std::string& file) {
            const ProcessResult r =
                texel({"render", "builtin:sphere", "--material", "mirror", "--env-method", m,
                       "--background", background, "--size", "48x48", "-o", out(file)});
            EXPECT_EQ(r.exit_code, 0) << r.err;
        };
        render("#ff8000", m + "_colour.png");
        auto c = image::load_image(out(m + "_colour.png"));
        ASSERT_TRUE(c.ok());
        EXPECT_EQ(c->get(0, 0, 0), 1.0f) << method;
        EXPECT_NEAR(c->get(0, 0, 1), 128.0f / 255.0f, 0.5f / 255.0f) << method;
        EXPECT_EQ(c->get(0, 0, 2), 0.0f) << method;
        render("transparent", m + "_clear.png");
        auto t = image::load_image(out(m + "_clear.png"));
        ASSERT_TRUE(t.ok());
        ASSERT_EQ(t->channels(), 4u) << method;
        EXPECT_EQ(t->get(0, 0, 3), 0.0f) << method;    // nothing drawn: transparent
        EXPECT_EQ(t->get(24, 24, 3), 1.0f) << method;  // the sphere's centre: opaque
    }
}

// IBL against the reference: a colour background blended its silhouette's edge pixels in
// linear light, while the same render over transparent, laid over that colour by any
// viewer, blends in the encoded values (and the WebGL viewers resolve MSAA so). Now the
// two agree pixel by pixel, with and without MSAA; at MSAA 4 an edge pixel is the mean
// of its samples' encoded values.
TEST_F(Cli, ColourBackgroundIsTheTransparentRenderLaidOverIt) {
    const glm::vec3 bg(0.9f, 0.5f, 0.1f);  // #e6801a, encoded
    for (const char* msaa : {"1", "4"}) {
        const std::string m = msaa;
        auto render = [&](const std::string& background, const std::string& file) {
            const ProcessResult r = texel({"render", "builtin:sphere", "--background", background,
                                           "--msaa", m, "--size", "64x64", "-o", out(file)});
            EXPECT_EQ(r.exit_code, 0) << r.err;
            auto img = image::load_image(out(file));
            EXPECT_TRUE(img.ok()) << file;
            return img.ok() ? *img : image::Image();
        };
        const image::Image colour = render("#e6801a", "over_" + m + ".png");
        const image::Image clear = render("transparent", "clear_" + m + ".png");
        ASSERT_EQ(clear.channels(), 4u);
        std::size_t edges = 0;
        float worst = 0.0f;
        for (std::uint32_t y = 0; y < 64; ++y) {
            for (std::uint32_t x = 0; x < 64; ++x) {
                const float a = clear.get(x, y, 3);
                edges += a > 0.05f && a < 0.95f;
                for (int c = 0; c < 3; ++c) {
                    const float want = clear.get(x, y, c) * a + bg[c] * (1.0f - a);
                    worst = std::max(worst, std::fabs(colour.get(x, y, c) - want));
                }
            }
        }
        EXPECT_LE(worst, 1.5f / 255.0f) << "--msaa " << m;
        if (m == "4") {
            EXPECT_GT(edges, 20u) << "the sphere's silhouette has partly covered pixels";
        }
    }
}

// Defect 6: --fov was refused with orbit: and lookat: cameras. It sets their field of
// view; a glTF camera keeps its own.
TEST_F(Cli, FovSetsTheFieldOfViewOfOrbitAndLookatCameras) {
    for (const char* camera : {"lookat:0,0.3,8,0,0,0", "orbit:30,20,8"}) {
        const std::string c = camera;
        ASSERT_EQ(texel({"render", "builtin:cube", "--camera", c, "--size", "48x48", "-o",
                         out("wide.png"), "--fov", "80"})
                      .exit_code,
                  0)
            << c;
        ASSERT_EQ(texel({"render", "builtin:cube", "--camera", c, "--size", "48x48", "-o",
                         out("narrow.png"), "--fov", "20"})
                      .exit_code,
                  0)
            << c;
        // A narrower view magnifies the cube: it covers more of the picture.
        const Coverage wide = drawn(*image::load_image(out("wide.png")));
        const Coverage narrow = drawn(*image::load_image(out("narrow.png")));
        EXPECT_GT(narrow.pixels, 2 * wide.pixels) << c;
    }
    const std::string gltf = write_scene(m_dir, "cameras").string();
    expect_render_failure({gltf, "--camera", "1", "--fov", "30"},
                          "cannot be combined with --camera 1", 2);
    expect_render_failure({"builtin:cube", "--camera", "orbit:30,20", "--azimuth", "10"},
                          "cannot be combined with --camera orbit:30,20", 2);
}

// Defect 7: a dynamic probe on a scene with nothing to reflect into was accepted silently.
TEST_F(Cli, DynamicProbesWarnWithoutMirrorsAndNameTheirMaterials) {
    const ProcessResult none =
        texel({"render", "builtin:cube", "--env-method", "dynamic", "--environment", "builtin:sky",
               "--size", "32x32", "--stats", "-o", out("none.png")});
    ASSERT_EQ(none.exit_code, 0) << none.err;
    EXPECT_NE(none.err.find("--env-method dynamic: cube has no mirror material"), std::string::npos)
        << none.err;
    const ProcessResult room = texel({"render", "builtin:room", "--env-method", "dynamic", "--size",
                                      "32x32", "--stats", "-o", out("room.png")});
    ASSERT_EQ(room.exit_code, 0) << room.err;
    EXPECT_EQ(room.err.find("no mirror material"), std::string::npos) << room.err;
    EXPECT_NE(room.out.find("dynamic probes for the mirror materials"), std::string::npos)
        << room.out;
}

// Defect 3: six face images (a folder, a %s pattern, a cross) showed mirrored from inside.
// They read as three.js's CubeTextureLoader reads them: the view from the centre towards
// +X shows image nx with its top-left marker top-left (three.js, measured with
// ../shared/peers/render.sh three --env-cube, draws exactly this), towards +Z image pz.
TEST_F(Cli, CubeFaceImagesReadAsThreeJsShowsThem) {
    const char* names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
    const glm::vec3 colours[6] = {{1, 0, 0},    {0.4f, 0, 0}, {0, 1, 0},
                                  {0, 0.4f, 0}, {0, 0, 1},    {0, 0, 0.4f}};
    fs::create_directories(m_dir / ".." / "faces");
    for (int f = 0; f < 6; ++f) {
        image::Image img(64, 64, 3, image::PixelType::U8);
        for (std::uint32_t y = 0; y < 64; ++y) {
            for (std::uint32_t x = 0; x < 64; ++x) {
                const bool marker = x >= 4 && x < 20 && y >= 4 && y < 20;
                for (int c = 0; c < 3; ++c) {
                    img.set(x, y, c, marker ? 1.0f : colours[f][c]);
                }
            }
        }
        ASSERT_TRUE(
            image::save_image(m_dir / ".." / "faces" / (std::string(names[f]) + ".png"), img).ok());
    }
    const std::string folder = (m_dir / ".." / "faces").string();
    struct View {
        const char* target;
        int image;
    };
    for (const std::string& spec : {folder, folder + "/%s.png"}) {
        for (const View& v : {View{"1,0,0", 1}, View{"-1,0,0", 0}, View{"0,0,1", 4}}) {
            const std::string camera = std::string("lookat:0,0,0,") + v.target;
            // builtin:cube is closed around the centre; its back faces are culled.
            const ProcessResult r =
                texel({"render", "builtin:cube", "--environment", spec, "--background",
                       "environment", "--camera", camera, "--fov", "60", "--tonemap", "none",
                       "--size", "64x64", "-o", out("view.png")});
            ASSERT_EQ(r.exit_code, 0) << r.err;
            auto img = image::load_image(out("view.png"));
            ASSERT_TRUE(img.ok());
            const std::string what = spec + " " + camera;
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(img->get(4, 4, c), 1.0f, 0.02f) << what;  // marker top-left
                EXPECT_NEAR(img->get(59, 4, c), colours[v.image][c], 0.02f) << what;  // no marker
                EXPECT_NEAR(img->get(59, 59, c), colours[v.image][c], 0.02f) << what;
            }
        }
    }
}

// Defect 4: --highlights cube on a material with a roughness texture was silently far off
// (one lobe, the roughness factor's; RMSE 0.035 against --highlights direct on this scene,
// 0.161 on DamagedHelmet). Such a material gets a chain of lobes read at the pixel's
// roughness: 0.017 (0.110 on DamagedHelmet), and --stats says so.
TEST_F(Cli, LightCubeHighlightsFollowARoughnessTexture) {
    const std::string gltf = write_scene(m_dir, "metallic_roughness").string();
    auto render = [&](const std::string& highlights, const std::string& file) {
        const ProcessResult r =
            texel({"render", gltf, "--highlights", highlights, "--ibl", "off", "--tonemap", "none",
                   "--size", "128x128", "--stats", "-o", out(file)});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return r;
    };
    const ProcessResult cube = render("cube:128", "cube.exr");
    EXPECT_NE(cube.out.find("GGX roughness 0 ... 1 in 6 levels, for material textured's "
                            "roughness texture"),
              std::string::npos)
        << cube.out;
    render("direct", "direct.exr");
    auto a = image::load_image(out("cube.exr"));
    auto b = image::load_image(out("direct.exr"));
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_LT(image::rmse_rgb(*a, *b), 0.022);
}

// Defect 8: a 1024x512 lat-long map became a 256^2 cube (a quarter of its width), coarser
// than the source at every face's centre. The default follows the source (width / pi,
// rounded up to a power of two: 512^2), says so in --stats, and halves with a warning
// where a quarter of the memory budget cannot hold it.
TEST_F(Cli, EnvironmentCubeKeepsTheSourcesDetail) {
    image::Image eq(1024, 512, 3, image::PixelType::F32);
    for (std::uint32_t y = 0; y < 512; ++y) {
        for (std::uint32_t x = 0; x < 1024; ++x) {
            eq.set(x, y, 0, static_cast<float>(x % 2));
            eq.set(x, y, 1, static_cast<float>(y) / 512.0f);
            eq.set(x, y, 2, 0.5f);
        }
    }
    ASSERT_TRUE(image::save_image(out("sky.exr"), eq).ok());
    const std::vector<std::string> args = {
        "render", "builtin:sphere", "--material", "mirror", "--environment", out("sky.exr"),
        "--size", "32x32",          "--stats",    "-o",     out("m.png")};
    const ProcessResult r = texel(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("environment cube 512^2 from equirectangular 1024x512 (face size from "
                         "the source's resolution)"),
              std::string::npos)
        << r.out;
    std::vector<std::string> small = args;
    small.insert(small.end(), {"--max-memory", "40M"});
    const ProcessResult s = texel(small);
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_NE(s.err.find("256^2 fits a quarter of the memory budget"), std::string::npos) << s.err;
    EXPECT_NE(s.out.find("environment cube 256^2"), std::string::npos) << s.out;
}

// Defect 5: displacement aliased at its defaults (8 pixels a segment, level 0 read at
// every vertex): sawtooth grooves, RMSE 0.068 against the dense surface. The height is
// read prefiltered for the vertex spacing and the default spacing is 4 pixels (the surface
// report's knee): 0.058.
TEST_F(Cli, DisplacementAtItsDefaultsIsCloseToTheDenseSurface) {
    const std::vector<std::string> torus = {"render",       "builtin:torus",  "--surface",
                                            "displacement", "--height-scale", "0.1",
                                            "--size",       "256x256"};
    auto with = [&](std::vector<std::string> extra, const std::string& file) {
        std::vector<std::string> args = torus;
        args.insert(args.end(), extra.begin(), extra.end());
        args.insert(args.end(), {"-o", out(file)});
        return texel(args);
    };
    ASSERT_EQ(with({}, "default.png").exit_code, 0);
    ASSERT_EQ(with({"--tess-pixels", "0.5", "--msaa", "4"}, "dense.png").exit_code, 0);
    auto a = image::load_image(out("default.png"));
    auto b = image::load_image(out("dense.png"));
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_LT(image::rmse_rgb(*a, *b), 0.062);
}

}  // namespace
}  // namespace texel::test
