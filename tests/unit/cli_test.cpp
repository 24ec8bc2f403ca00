#include <gtest/gtest.h>

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "report/registry.hpp"
#include "report/scale.hpp"
#include "texel/cli_options.hpp"
#include "texel/environment_options.hpp"
#include "texel/jobs.hpp"

namespace texel::cli {
namespace {

Command parse(std::vector<const char*> args) {
    args.insert(args.begin(), "texel");
    return parse_command_line(static_cast<int>(args.size()), args.data());
}

TEST(CliSize, AcceptsWidthByHeight) {
    auto s = parse_size("640x360");
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(s->width, 640u);
    EXPECT_EQ(s->height, 360u);
}

TEST(CliSize, RejectsZeroNegativeAndGarbage) {
    for (const char* bad : {"0x0", "0x256", "256x0", "-5x10", "10x-5", "abc", "256", "256x", "x256",
                            "25.5x10", "99999999999x1", "+5x5", "5x5x5"}) {
        auto s = parse_size(bad);
        ASSERT_FALSE(s.ok()) << bad;
        EXPECT_NE(s.error().message.find(std::string("--size ") + bad), std::string::npos)
            << s.error().message;
    }
    EXPECT_NE(parse_size("-5x10").error().message.find("positive"), std::string::npos);
    EXPECT_NE(parse_size("0x10").error().message.find("at least 1"), std::string::npos);
}

TEST(CliCamera, ParsesEveryForm) {
    EXPECT_EQ(parse_camera("default")->kind, CameraSpec::Kind::SceneDefault);
    auto orbit = parse_camera("orbit:30,-10");
    ASSERT_TRUE(orbit.ok());
    EXPECT_EQ(orbit->kind, CameraSpec::Kind::Orbit);
    EXPECT_EQ(orbit->azimuth_deg, 30.0f);
    EXPECT_EQ(orbit->elevation_deg, -10.0f);
    EXPECT_FALSE(orbit->distance.has_value());
    EXPECT_EQ(parse_camera("orbit:0,0,2.5")->distance.value(), 2.5f);
    auto index = parse_camera("1");
    ASSERT_TRUE(index.ok());
    EXPECT_EQ(index->kind, CameraSpec::Kind::Index);
    EXPECT_EQ(index->index, 1);
    auto look = parse_camera("lookat:0,1,5,0,0,0");
    ASSERT_TRUE(look.ok());
    EXPECT_EQ(look->eye[2], 5.0f);
}

TEST(CliCamera, RejectsMalformedSpecs) {
    for (const char* bad : {"orbit", "orbit:1", "orbit:1,2,3,4", "orbit:a,b", "orbit:0,0,-1",
                            "orbit:nan,0", "orbit:inf,0", "lookat:1,2,3", "lookat:1,1,1,1,1,1",
                            "fly:1,2", "", "-1", "1.5", "123456789"}) {
        EXPECT_FALSE(parse_camera(bad).ok()) << bad;
    }
}

TEST(CliScene, BuiltinPrefixAndGltfFiles) {
    EXPECT_EQ(parse_scene("builtin:cube")->builtin, "cube");
    EXPECT_EQ(parse_scene("dir/model.gltf")->file, "dir/model.gltf");
    EXPECT_EQ(parse_scene("MODEL.GLB")->file, "MODEL.GLB");
    auto other = parse_scene("model.obj");
    ASSERT_FALSE(other.ok());
    EXPECT_NE(other.error().message.find("model.obj"), std::string::npos);
}

TEST(CliParse, RenderDefaultsAndOptions) {
    Command c = parse({"render", "-o", "x.png"});
    ASSERT_EQ(c.kind, Command::Kind::Render);
    EXPECT_EQ(c.render.scene, "builtin:sphere");
    EXPECT_EQ(c.render.size, "256x256");
    EXPECT_EQ(c.render.msaa, 1u);
    EXPECT_EQ(c.render.tonemap, "aces");
    c = parse({"-v", "render", "builtin:plane", "-o", "y.exr", "--size", "64x32", "--msaa", "4",
               "--tonemap", "none", "--stats", "--validate", "--no-cache", "--device", "1",
               "--exposure", "-1.5"});
    ASSERT_EQ(c.kind, Command::Kind::Render);
    EXPECT_TRUE(c.verbose);
    EXPECT_EQ(c.render.scene, "builtin:plane");
    EXPECT_EQ(c.render.msaa, 4u);
    EXPECT_TRUE(c.render.stats && c.render.validate && c.render.no_cache);
    EXPECT_EQ(c.render.device, "1");
    EXPECT_EQ(c.render.exposure, -1.5f);
}

TEST(CliParse, UsageErrorsExitWithTwo) {
    EXPECT_EQ(parse({"render"}).exit_code, kExitUsage);  // no -o
    EXPECT_EQ(parse({"render", "-o", "x.png", "--frobnicate"}).exit_code,
              kExitUsage);  // unknown option
    EXPECT_EQ(parse({"render", "-o", "x.png", "--msaa", "3"}).exit_code, kExitUsage);
    EXPECT_EQ(parse({"render", "-o", "x.png", "--msaa", "four"}).exit_code, kExitUsage);
    EXPECT_EQ(parse({"diff", "a.png"}).exit_code, kExitUsage);
    EXPECT_EQ(parse({"diff", "a.png", "b.png", "--max-abs", "2"}).exit_code, kExitUsage);
    EXPECT_EQ(parse({"diff", "a.png", "b.png", "--max-fail-fraction", "-0.1"}).exit_code,
              kExitUsage);
    EXPECT_EQ(parse({}).exit_code, kExitUsage);  // no subcommand
    EXPECT_EQ(parse({"paint"}).exit_code, kExitUsage);
    for (const Command& c : {parse({"render"}), parse({"paint"})}) {
        EXPECT_EQ(c.kind, Command::Kind::Exit);
    }
}

TEST(CliParse, HelpExitsWithZero) {
    EXPECT_EQ(parse({"--help"}).exit_code, kExitOk);
    EXPECT_EQ(parse({"render", "--help"}).exit_code, kExitOk);
    EXPECT_EQ(parse({"diff", "--help"}).exit_code, kExitOk);
    EXPECT_EQ(parse({"--help"}).kind, Command::Kind::Exit);
}

// The report command takes exactly the registry's names (report/registry.hpp): each module
// once, `all` runs every one with a section of index.html, and an unknown name is a usage
// error.
TEST(CliParse, ReportNamesAreTheRegistrysModules) {
    std::set<std::string_view> names;
    std::size_t in_all = 0;
    for (const report::Module& m : report::modules()) {
        EXPECT_TRUE(names.insert(m.name).second) << m.name << " is registered twice";
        EXPECT_FALSE(m.title.empty() || m.help.empty()) << m.name;
        ASSERT_NE(m.run, nullptr) << m.name;
        EXPECT_EQ(report::find_module(m.name), &m);
        const std::string name(m.name);
        const Command c = parse({"report", name.c_str(), "-o", "dir"});
        EXPECT_EQ(c.kind, Command::Kind::Report) << name;
        EXPECT_EQ(c.report.name, name);
        in_all += m.section != nullptr;
    }
    for (const char* expected :
         {"filtering", "uv-distortion", "environment", "surface", "temporal", "ibl", "highlights",
          "materials", "stability", "compressed", "bake-normals", "tess-surface", "scale", "all"}) {
        EXPECT_TRUE(names.count(expected)) << expected;
    }
    EXPECT_EQ(in_all, 12u);  // every report but compressed and all itself
    EXPECT_EQ(report::find_module("nonsense"), nullptr);
    EXPECT_EQ(parse({"report", "nonsense", "-o", "dir"}).exit_code, kExitUsage);
}

// texel report scale's slopes: a power law's exponent, whatever its constant; a fixed
// cost's 0; points without a positive value left out.
TEST(ReportScale, LogLogSlopeIsThePowerLawsExponent) {
    std::vector<std::pair<double, double>> square, fixed;
    for (double x : {1.0, 10.0, 100.0, 1000.0}) {
        square.emplace_back(x, 3.0 * x * x);
        fixed.emplace_back(x, 7.0);
    }
    EXPECT_NEAR(report::log_log_slope(square), 2.0, 1e-12);
    EXPECT_NEAR(report::log_log_slope(fixed), 0.0, 1e-12);
    square.emplace_back(0.0, 5.0);
    square.emplace_back(5.0, -1.0);
    EXPECT_NEAR(report::log_log_slope(square), 2.0, 1e-12);
    EXPECT_EQ(report::log_log_slope({{2.0, 3.0}}), 0.0);
}

TEST(CliParse, DiffOptions) {
    Command c = parse({"diff", "a.png", "b.png", "--max-abs", "0.02", "--max-fail-fraction",
                       "0.001", "-o", "d.png"});
    ASSERT_EQ(c.kind, Command::Kind::Diff);
    EXPECT_EQ(c.diff.a, "a.png");
    EXPECT_EQ(c.diff.b, "b.png");
    EXPECT_FLOAT_EQ(c.diff.max_abs, 0.02f);
    EXPECT_DOUBLE_EQ(c.diff.max_fail_fraction, 0.001);
    EXPECT_EQ(c.diff.output, "d.png");
}

}  // namespace
}  // namespace texel::cli

namespace texel::cli {
namespace {

TEST(Cli, BackgroundColours) {
    auto t = parse_background("transparent");
    ASSERT_TRUE(t.ok());
    EXPECT_EQ((*t)[3], 0.0f);
    auto l = parse_background("0.5,0.25,0");
    ASSERT_TRUE(l.ok());
    EXPECT_EQ((*l)[0], 0.5f);
    EXPECT_EQ((*l)[3], 1.0f);
    auto a = parse_background("0,0,1,0.5");
    ASSERT_TRUE(a.ok());
    EXPECT_EQ((*a)[3], 0.5f);
    // Hex is sRGB-encoded: #808080 is linear 0.2159; alpha is linear.
    auto h = parse_background("#ff8080");
    ASSERT_TRUE(h.ok());
    EXPECT_FLOAT_EQ((*h)[0], 1.0f);
    EXPECT_NEAR((*h)[1], 0.2159f, 1e-4f);
    auto ha = parse_background("#00000080");
    ASSERT_TRUE(ha.ok());
    EXPECT_NEAR((*ha)[3], 128.0f / 255.0f, 1e-6f);
    for (const char* bad : {"", "red", "#12345", "#gg0000", "1,2,3", "0.5,0.5", "0,0,0,0,0",
                            "nan,0,0", "-0.1,0,0", "1,inf,0"}) {
        auto r = parse_background(bad);
        EXPECT_FALSE(r.ok()) << bad;
        if (!r.ok()) {
            EXPECT_NE(r.error().message.find("--background"), std::string::npos)
                << r.error().message;
        }
    }
}

}  // namespace
}  // namespace texel::cli

namespace texel::cli {
namespace {

TEST(CliJobs, OutputPatternsTakeOneIntegerConversion) {
    EXPECT_EQ(*format_output_pattern("out_%03d.png", 7), "out_007.png");
    EXPECT_EQ(*format_output_pattern("%d.exr", 12), "12.exr");
    EXPECT_EQ(*format_output_pattern("a%%b_%2d.png", 3), "a%b_ 3.png");
    EXPECT_EQ(*format_output_pattern("v%05d.png", 123456), "v123456.png");
    EXPECT_FALSE(format_output_pattern("out.png", 0).ok());
    EXPECT_FALSE(format_output_pattern("%d_%d.png", 0).ok());
    EXPECT_FALSE(format_output_pattern("%s.png", 0).ok());
    EXPECT_FALSE(format_output_pattern("%x.png", 0).ok());
    EXPECT_FALSE(format_output_pattern("out_%", 0).ok());
    EXPECT_FALSE(format_output_pattern("%099d.png", 0).ok()) << "absurd widths are refused";
}

TEST(CliJobs, JobListsMapKeysToRenderOptions) {
    auto jobs = parse_jobs(R"([
        {"scene": "a.gltf", "output": "a.png", "size": "64x32", "msaa": 4, "camera": 1,
         "azimuth": 45.5, "distance-scale": 2, "tonemap": "none", "exposure": -1,
         "default-anisotropy": 4, "filter": "ripmap", "uv-map": "box", "uv-method": "centroid",
         "background": "transparent", "texture": "t.png", "gltf-scene": 2},
        {"scene": "b.gltf", "output": "b.png", "device": "0"},
        {"scene": "c.gltf", "output": "c.png", "fov": "wide"}
    ])");
    ASSERT_TRUE(jobs.ok()) << jobs.error().message;
    ASSERT_EQ(jobs->size(), 3u);
    const auto& a = (*jobs)[0].options;
    ASSERT_TRUE(a.ok()) << a.error().message;
    EXPECT_EQ(a->scene, "a.gltf");
    EXPECT_EQ(a->size, "64x32");
    EXPECT_EQ(a->msaa, 4u);
    EXPECT_EQ(a->camera, "1");
    EXPECT_FLOAT_EQ(*a->azimuth, 45.5f);
    EXPECT_FLOAT_EQ(*a->distance_scale, 2.0f);
    EXPECT_EQ(a->tonemap, "none");
    EXPECT_FLOAT_EQ(a->exposure, -1.0f);
    EXPECT_FLOAT_EQ(*a->default_anisotropy, 4.0f);
    EXPECT_EQ(a->filter, "ripmap");
    EXPECT_EQ(a->uv_map, "box");
    EXPECT_TRUE(a->uv_method_given);
    EXPECT_EQ(a->background, "transparent");
    EXPECT_EQ(a->texture, "t.png");
    EXPECT_EQ(a->gltf_scene, 2);
    EXPECT_NE((*jobs)[1].options.error().message.find("job 1: \"device\" applies to the whole"),
              std::string::npos);
    // A key's value goes through texel render's own declaration of the option.
    EXPECT_NE((*jobs)[2].options.error().message.find("job 2: \"fov\": 'wide' is not FLOAT"),
              std::string::npos)
        << (*jobs)[2].options.error().message;
    // An entry that is not an object refuses the whole list, naming it, before any job is
    // built (issue 35).
    auto mixed = parse_jobs(R"([{"scene": "a.gltf", "output": "a.png"}, 3])");
    ASSERT_FALSE(mixed.ok());
    EXPECT_NE(mixed.error().message.find("job 1 is not an object"), std::string::npos);
    EXPECT_FALSE(parse_jobs("[").ok());
    EXPECT_FALSE(parse_jobs("{}").ok());
}

TEST(CliJobs, EnvironmentKeysMapToTheirOptions) {
    auto jobs = parse_jobs(R"([
        {"scene": "builtin:room", "output": "a.png", "environment": "sky.hdr",
         "environment-size": 128, "environment-rotation": 90, "environment-intensity": 2.5,
         "cube-seams": "off", "material": "mirror", "chrome": 0.75, "env-method": "traced",
         "env-proxy": "box:-1,-1,-1,1,1,1", "trace-samples": 3, "ibl": "off",
         "ibl-samples": 64, "ibl-size": 32, "ibl-clamp": 16},
        {"scene": "builtin:room", "output": "b.png", "environment-size": 99999},
        {"scene": "builtin:room", "output": "c.png", "chrome": "shiny"}
    ])");
    ASSERT_TRUE(jobs.ok()) << jobs.error().message;
    const auto& a = (*jobs)[0].options;
    ASSERT_TRUE(a.ok()) << a.error().message;
    EXPECT_EQ(a->environment, "sky.hdr");
    EXPECT_EQ(a->environment_size, 128u);
    EXPECT_FLOAT_EQ(a->environment_rotation, 90.0f);
    EXPECT_FLOAT_EQ(a->environment_intensity, 2.5f);
    EXPECT_EQ(a->cube_seams, "off");
    EXPECT_EQ(a->material, "mirror");
    EXPECT_FLOAT_EQ(*a->chrome, 0.75f);
    EXPECT_EQ(a->env_method, "traced");
    EXPECT_EQ(a->env_proxy, "box:-1,-1,-1,1,1,1");
    EXPECT_EQ(a->trace_samples, 3u);
    EXPECT_EQ(a->ibl, "off");
    EXPECT_EQ(a->ibl_samples, 64u);
    EXPECT_EQ(a->ibl_size, 32u);
    EXPECT_FLOAT_EQ(a->ibl_clamp, 16.0f);
    EXPECT_FALSE((*jobs)[1].options.ok());
    EXPECT_FALSE((*jobs)[2].options.ok());
}

// A job's keys are texel render's options, declared once: the command line's ranges and
// choices hold in a job list (environment-rotation and env-method were unchecked there),
// true/false set a flag, a list repeats an option, and a command line and a job with the
// same settings give the same options.
// The scene cache's key is every option given that add_scene_options does not declare
// view-only, the same from a job list as from the command line.
TEST(CliJobs, SceneKeyHoldsEveryOptionButTheViewOnlyOnes) {
    auto jobs = parse_jobs(R"([
        {"scene": "builtin:blob", "output": "a.png", "surface": "bump"},
        {"scene": "builtin:blob", "output": "b.png", "surface": "flat"},
        {"scene": "builtin:blob", "output": "c.png", "surface": "flat", "camera": "orbit:10,20",
         "size": "64x64", "exposure": 1, "msaa": 4, "ibl": "off", "highlights": "cube"},
        {"scene": "builtin:blob", "output": "d.png", "surface": "flat", "height-scale": 0.5},
        {"scene": "builtin:blob", "output": "e.png", "surface": "flat", "parallax-depth": true}
    ])");
    ASSERT_TRUE(jobs.ok()) << jobs.error().message;
    std::vector<std::string> keys;
    for (const BatchJob& job : *jobs) {
        ASSERT_TRUE(job.options.ok()) << job.options.error().message;
        keys.push_back(job.options->scene_options);
    }
    EXPECT_EQ(keys[0], "--surface=bump\n");
    EXPECT_NE(keys[0], keys[1]);
    EXPECT_EQ(keys[1], keys[2]) << "the view, samples, display and lighting are view-only";
    EXPECT_NE(keys[1], keys[3]);
    EXPECT_NE(keys[1], keys[4]);
    EXPECT_EQ(parse({"render", "builtin:blob", "-o", "a.png", "--surface", "bump", "--camera",
                     "orbit:1,2"})
                  .render.scene_options,
              keys[0]);
    for (const char* view : {"--camera", "--size", "--msaa", "--exposure", "--tonemap",
                             "--env-method", "--highlights", "--ibl", "--texture-levels"}) {
        EXPECT_TRUE(is_view_option(view)) << view;
    }
    for (const char* scene : {"--surface", "--height", "--texture", "--filter", "--environment",
                              "--normal-filter", "--tess-max-level", "--projector"}) {
        EXPECT_FALSE(is_view_option(scene)) << scene;
    }
}

TEST(CliJobs, JobKeysTakeExactlyTheCommandLinesValues) {
    auto jobs = parse_jobs(R"([
        {"scene": "builtin:room", "output": "a.png", "environment-rotation": 1e5},
        {"scene": "builtin:room", "output": "b.png", "env-method": "raytraced"},
        {"scene": "builtin:room", "output": "c.png", "surface": "relief", "parallax-depth": true,
         "parallax-shadows": false, "projector": ["spot:s.png,0,1,0,0,0,0,40", "omni:o.hdr,0,1,0"],
         "exposure": -1.5, "tess-max-level": 8},
        {"scene": "builtin:room", "output": "d.png", "parallax-depth": "yes"},
        {"scene": "builtin:room", "output": "e.png", "size": ["8x8", "16x16"]},
        {"scene": "-odd name.gltf", "output": "f.png"}
    ])");
    ASSERT_TRUE(jobs.ok()) << jobs.error().message;
    const auto message = [&](std::size_t i) {
        const auto& o = (*jobs)[i].options;
        return o.ok() ? std::string("(accepted)") : o.error().message;
    };
    EXPECT_NE(message(0).find(
                  "job 0: \"environment-rotation\": Value 100000 not in range [-36000 - 36000]"),
              std::string::npos)
        << message(0);
    EXPECT_NE(message(1).find("job 1: \"env-method\": raytraced not in {cube,sphere"),
              std::string::npos)
        << message(1);
    const auto& c = (*jobs)[2].options;
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c->surface, "relief");
    EXPECT_TRUE(c->parallax_depth);
    EXPECT_FALSE(c->parallax_shadows);
    ASSERT_EQ(c->projectors.size(), 2u);
    EXPECT_EQ(c->projectors[1], "omni:o.hdr,0,1,0");
    EXPECT_FLOAT_EQ(c->exposure, -1.5f);
    EXPECT_EQ(c->tess_max_level, 8u);
    EXPECT_NE(message(3).find("job 3: \"parallax-depth\" must be true or false"), std::string::npos)
        << message(3);
    EXPECT_NE(message(4).find("job 4: \"size\" takes one value"), std::string::npos) << message(4);
    ASSERT_TRUE((*jobs)[5].options.ok()) << message(5);
    EXPECT_EQ((*jobs)[5].options->scene, "-odd name.gltf") << "a scene is never read as an option";

    const char* argv[] = {"texel",
                          "render",
                          "builtin:room",
                          "-o",
                          "c.png",
                          "--surface",
                          "relief",
                          "--parallax-depth",
                          "--projector",
                          "spot:s.png,0,1,0,0,0,0,40",
                          "--projector",
                          "omni:o.hdr,0,1,0",
                          "--exposure",
                          "-1.5",
                          "--tess-max-level",
                          "8"};
    const Command cmd = parse_command_line(static_cast<int>(std::size(argv)), argv);
    ASSERT_EQ(cmd.kind, Command::Kind::Render);
    EXPECT_EQ(cmd.render.projectors, c->projectors);
    EXPECT_EQ(cmd.render.parallax_depth, c->parallax_depth);
    EXPECT_EQ(cmd.render.exposure, c->exposure);
    EXPECT_EQ(cmd.render.tess_max_level, c->tess_max_level);
}

}  // namespace
}  // namespace texel::cli

TEST(CliOptions, HighlightsParseTheirModeAndSize) {
    using texel::render::Highlights;
    auto d = texel::cli::parse_highlights("direct");
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d->first, Highlights::Direct);
    auto c = texel::cli::parse_highlights("cube");
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c->first, Highlights::Cube);
    EXPECT_EQ(c->second, 128u);
    auto s = texel::cli::parse_highlights("cube:512");
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(s->second, 512u);
    for (const char* bad :
         {"cube:0", "cube:", "cube:1025", "cube:4096", "cube:-3", "cube:1e3", "cubes", ""}) {
        auto r = texel::cli::parse_highlights(bad);
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_NE(r.error().message.find("--highlights"), std::string::npos);
    }
}

TEST(CliOptions, ProjectorsParseFromTheEndSoFileNamesMayHoldCommas) {
    auto spot = texel::cli::parse_projector("spot:slides/a,b.png,0,1,2,0,0,-2,40");
    ASSERT_TRUE(spot.ok()) << spot.error().message;
    EXPECT_EQ(spot->kind, texel::scene::ProjectorKind::Spot);
    EXPECT_EQ(spot->file, "slides/a,b.png");
    EXPECT_EQ(spot->position, glm::vec3(0, 1, 2));
    EXPECT_EQ(spot->target, glm::vec3(0, 0, -2));
    EXPECT_EQ(spot->fov_deg, 40.0f);
    EXPECT_EQ(spot->intensity, 0.0f);
    auto bright = texel::cli::parse_projector("spot:s.png,0,1,2,0,0,-2,40,9");
    ASSERT_TRUE(bright.ok());
    EXPECT_EQ(bright->intensity, 9.0f);
    auto omni = texel::cli::parse_projector("omni:builtin:faces,0,0.5,0");
    ASSERT_TRUE(omni.ok());
    EXPECT_EQ(omni->kind, texel::scene::ProjectorKind::Omni);
    EXPECT_EQ(omni->file, "builtin:faces");
    EXPECT_EQ(omni->position, glm::vec3(0, 0.5, 0));
    for (const char* bad :
         {"spot:s.png,0,0,0,0,0,-1", "spot:s.png,0,0,0,0,0,0,40", "spot:s.png,0,0,0,0,0,-1,0",
          "spot:s.png,0,0,0,0,0,-1,180", "omni:,1,2,3", "omni:c.hdr,1,2,nan", "omni:c.hdr,1,2,3,-1",
          "disco:c.hdr,1,2,3", "spot:1,2,3,4,5,6,7"}) {
        auto r = texel::cli::parse_projector(bad);
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_NE(r.error().message.find("--projector"), std::string::npos);
    }
}

TEST(CliOptions, OneProjectorOfEachKind) {
    texel::cli::RenderOptions o;
    o.projectors = {"omni:a.hdr,0,0,0", "omni:b.hdr,1,1,1"};
    auto plan = texel::cli::plan_environment(o);
    ASSERT_FALSE(plan.ok());
    EXPECT_NE(plan.error().message.find("one of each kind"), std::string::npos);
    o.projectors = {"omni:a.hdr,0,0,0", "spot:b.png,0,0,1,0,0,0,30"};
    o.projector_wrap = "repeat";
    auto two = texel::cli::plan_environment(o);
    ASSERT_TRUE(two.ok()) << two.error().message;
    ASSERT_EQ(two->projectors.size(), 2u);
    EXPECT_EQ(two->projectors[1].wrap, texel::scene::Wrap::Repeat);
}
