// Displacement's curved surfaces (--tess-surface, report/tess_surface.hpp): Phong and PN
// round a coarse mesh's outline towards the surface its normals describe, keep every
// shared edge closed, and look as the golden does; fractional spacing is fractional.

#include <gtest/gtest.h>

#include "gpu/cli_fixture.hpp"
#include "gpu/golden.hpp"
#include "gpu/gpu_fixture.hpp"
#include "image/image_io.hpp"
#include "report/tess_surface.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/primitives.hpp"

namespace texel::test {
namespace {

using scene::TessSurface;

double outline_error(render::Renderer& renderer, TessSurface mode, std::uint32_t level) {
    const scene::Scene s = report::tess_sphere_scene(mode, level);
    render::RenderSettings rs;
    rs.width = rs.height = 128;
    rs.background = glm::vec4(0.0f);
    auto frame = renderer.render(s, rs);
    EXPECT_TRUE(frame.ok()) << (frame.ok() ? "" : frame.error().message);
    return frame.ok() ? report::silhouette_error_px(frame->hdr, s.camera) : 1e9;
}

// The icosahedron inscribed in the unit sphere at 128^2: flat, its outline lies 7 pixels
// inside the sphere's on average at any level. Level 1 adds no vertex, so nothing can
// curve. At level 16 Phong tessellation (shape 3/4) comes within 1 pixel, and PN triangles
// within 2.1: their cubic edges fall short of a 63-degree arc (measured 0.95 and 2.09;
// bounds a fifth and a third of flat's).
TEST_F(GpuTest, CurvedSurfacesRoundTheIcosahedronsOutline) {
    if (!m_ctx->features().tessellation_shader) {
        GTEST_SKIP() << "the device has no tessellation shaders";
    }
    const double flat = outline_error(*m_renderer, TessSurface::Flat, 16);
    EXPECT_GT(flat, 5.0);
    const double untessellated = outline_error(*m_renderer, TessSurface::Flat, 1);
    EXPECT_NEAR(untessellated, flat, 0.05);  // the same triangles, rasterised in pieces
    EXPECT_EQ(outline_error(*m_renderer, TessSurface::Phong, 1), untessellated);
    EXPECT_EQ(outline_error(*m_renderer, TessSurface::Pn, 1), untessellated);
    const double phong = outline_error(*m_renderer, TessSurface::Phong, 16);
    const double pn = outline_error(*m_renderer, TessSurface::Pn, 16);
    std::printf("outline error at level 16: flat %.3f, phong %.3f, pn %.3f px\n", flat, phong, pn);
    EXPECT_LT(phong, flat / 5.0);
    EXPECT_LT(pn, flat / 3.0);
}

// A coarse UV sphere (its seam column and its poles are vertices at one place with other
// coordinates) and the cube (every edge hard): no background shows inside the flat outline
// in any mode, and the cube, curved on no edge, stays the flat cube.
TEST_F(GpuTest, CurvedSurfacesKeepSeamsAndHardEdgesClosed) {
    if (!m_ctx->features().tessellation_shader) {
        GTEST_SKIP() << "the device has no tessellation shaders";
    }
    auto cube = scene::make_builtin_scene("cube");
    ASSERT_TRUE(cube.ok());
    scene::Scene sphere = *cube;
    sphere.meshes[0] = scene::make_uv_sphere(1.0f, 12, 6);
    for (const scene::Scene* s : {&sphere, &*cube}) {
        for (TessSurface mode : {TessSurface::Flat, TessSurface::Phong, TessSurface::Pn}) {
            auto cracks = report::tess_surface_cracks(*m_renderer, *s, mode, 128);
            ASSERT_TRUE(cracks.ok()) << cracks.error().message;
            EXPECT_EQ(*cracks, 0u) << s->meshes[0].name << " " << scene::tess_surface_name(mode);
        }
    }
}

TEST_F(GpuTest, CurvedSurfacesMatchTheirGolden) {
    if (!m_ctx->features().tessellation_shader) {
        GTEST_SKIP() << "the device has no tessellation shaders";
    }
    auto sheet = report::tess_surface_sheet(*m_renderer, 128);
    ASSERT_TRUE(sheet.ok()) << sheet.error().message;
    expect_image_matches(*sheet, "builtin/tess_surface", {2.0f / 255.0f, 0.005});
}

// --tess-spacing fractional is fractional odd spacing: an edge factor of 2.5 gives other
// vertices than equal spacing's 3, so a curved outline moves (the define once went unread
// and both rendered alike).
TEST_F(GpuTest, FractionalSpacingMovesTheVertices) {
    if (!m_ctx->features().tessellation_shader) {
        GTEST_SKIP() << "the device has no tessellation shaders";
    }
    scene::Scene s = report::tess_sphere_scene(TessSurface::Phong, 64);
    render::RenderSettings rs;
    rs.width = rs.height = 128;
    s.materials[0].tess_pixels = 20.0f;
    auto equal = m_renderer->render(s, rs);
    s.materials[0].tess_fractional = true;
    auto fractional = m_renderer->render(s, rs);
    ASSERT_TRUE(equal.ok() && fractional.ok());
    EXPECT_FALSE(equal->ldr == fractional->ldr);
}

// The option: its shader variant, --stats naming it, its refusals, and a job list key.
TEST_F(Cli, TessSurfaceIsAnOptionOfDisplacement) {
    const std::vector<std::string> torus = {"render", "builtin:torus", "--surface", "displacement",
                                            "--size", "64x64",         "--stats"};
    auto with = [&](std::vector<std::string> extra, const std::string& file) {
        std::vector<std::string> args = torus;
        args.insert(args.end(), extra.begin(), extra.end());
        args.insert(args.end(), {"-o", out(file)});
        return texel(args);
    };
    const ProcessResult flat = with({}, "flat.png");
    ASSERT_EQ(flat.exit_code, 0) << flat.err;
    EXPECT_EQ(flat.out.find("TESS_"), std::string::npos) << flat.out;
    const ProcessResult pn = with({"--tess-surface", "pn"}, "pn.png");
    ASSERT_EQ(pn.exit_code, 0) << pn.err;
    EXPECT_NE(
        pn.out.find("tess/displace.tese[HAVE_BASE_COLOR_TEXTURE,HAVE_HEIGHT,HAVE_DISPLACEMENT,"
                    "HAVE_TESS_PN"),
        std::string::npos)
        << pn.out;
    const ProcessResult phong = with({"--tess-surface", "phong"}, "phong.png");
    ASSERT_EQ(phong.exit_code, 0) << phong.err;
    EXPECT_NE(phong.out.find("HAVE_TESS_PHONG"), std::string::npos) << phong.out;
    EXPECT_FALSE(*image::load_image(out("flat.png")) == *image::load_image(out("pn.png")));
    EXPECT_FALSE(*image::load_image(out("pn.png")) == *image::load_image(out("phong.png")));
    fs::remove(out("flat.png"));
    fs::remove(out("pn.png"));
    fs::remove(out("phong.png"));
    expect_render_failure({"--tess-surface", "pn"},
                          "--tess-pixels, --tess-max-level, --tess-spacing and --tess-surface need "
                          "--surface displacement",
                          2);
    expect_render_failure({"--surface", "displacement", "--tess-surface", "bezier"},
                          "--tess-surface", 2);
    const std::string jobs = out("jobs.json");
    std::ofstream(jobs)
        << R"([{"scene": "builtin:torus", "output": ")" << out("job.png")
        << R"(", "size": "64x64", "surface": "displacement", "tess-surface": "pn"}])";
    const ProcessResult batch = texel({"batch", jobs});
    ASSERT_EQ(batch.exit_code, 0) << batch.err;
    EXPECT_EQ(slurp_binary(out("job.png")).size() > 0, true);
}

}  // namespace
}  // namespace texel::test
