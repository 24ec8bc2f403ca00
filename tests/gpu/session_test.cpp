// The engine's session (session/session.hpp) as a program that links texel::session uses it,
// without the CLI: renders that share a scene's load and upload, a view that samples finer
// levels than the first loaded, sources told apart by their adjustment, released scenes and
// a missing file. Sharing must never change a picture: each render equals the one a fresh
// session gives for the same source and view.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "gpu/cli_fixture.hpp"
#include "image/image.hpp"
#include "scene/scene.hpp"
#include "session/device.hpp"
#include "session/session.hpp"

namespace texel::test {
namespace {

namespace fs = std::filesystem;

fs::path session_dir() {
    const fs::path dir = fs::path(TEXEL_TEST_OUTPUT_DIR) / "session";
    fs::create_directories(dir);
    return dir;
}

// A textured quad's file (texel-test-scenes' base_color), written once.
const fs::path& quad_file() {
    static const fs::path file = write_scene(session_dir() / "scenes", "base_color");
    return file;
}

// The automatic camera at `distance` times the framing distance, `side` pixels square.
session::View framed(float distance, std::uint32_t side) {
    session::View view;
    view.width = view.height = side;
    view.camera = [distance](const scene::Scene& scene) -> Result<scene::Camera> {
        scene::AutoCamera spec;
        spec.distance_scale = distance;
        return scene::frame_scene(scene, spec, 1.0f);
    };
    return view;
}

session::SceneSource quad() {
    session::SceneSource source;
    source.file = quad_file();
    return source;
}

image::Image render_alone(const session::SceneSource& source, const session::View& view) {
    session::Session fresh({.validate = true});
    auto frame = fresh.render(source, view, {});
    EXPECT_TRUE(frame.ok()) << (frame.ok() ? "" : frame.error().message);
    return frame.ok() ? frame->ldr : image::Image();
}

bool same_pixels(const image::Image& a, const image::Image& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::ranges::equal(a.bytes(), b.bytes());
}

void expect_no_validation_messages(session::Session& session) {
    auto device = session.device();
    ASSERT_TRUE(device.ok()) << device.error().message;
    const Status checked = (*device)->check_validation();
    EXPECT_TRUE(checked.ok()) << (checked.ok() ? "" : checked.error().message);
}

TEST(Session, RendersOfOneViewShareTheLoadAndTheUpload) {
    session::Session session({.validate = true});
    const session::View view = framed(1.1f, 64);
    auto first = session.render(quad(), view, {});
    ASSERT_TRUE(first.ok()) << first.error().message;
    auto second = session.render(quad(), view, {});
    ASSERT_TRUE(second.ok()) << second.error().message;
    EXPECT_EQ(session.scenes_loaded(), 1u);
    EXPECT_EQ(session.uploads(), 1u);
    EXPECT_TRUE(first->stats.scene_uploaded);
    EXPECT_FALSE(second->stats.scene_uploaded);
    EXPECT_TRUE(same_pixels(first->ldr, second->ldr));
    EXPECT_TRUE(same_pixels(second->ldr, render_alone(quad(), view)));
    expect_no_validation_messages(session);
}

// A far view loads only coarse levels (or this test would prove nothing); a near view after
// it samples finer ones, so the scene is loaded again with every level and uploaded again.
// A view farther than the first reuses the first upload.
TEST(Session, AViewThatSamplesFinerLevelsLoadsTheSceneAgain) {
    session::Session session({.validate = true});
    const session::View far = framed(8.0f, 32);
    const session::View farther = framed(12.0f, 32);
    const session::View near = framed(1.1f, 128);
    double load_ms = 0.0;
    auto loaded = session.load(quad(), far, &load_ms);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    const std::vector<scene::Texture>& textures = (*loaded)->scene.textures;
    ASSERT_FALSE(textures.empty());
    EXPECT_TRUE(std::any_of(textures.begin(), textures.end(), [](const scene::Texture& t) {
        return t.level > 0;
    })) << "the far view left no level out";
    auto far_frame = session.render(quad(), far, {});
    auto farther_frame = session.render(quad(), farther, {});
    auto near_frame = session.render(quad(), near, {});
    ASSERT_TRUE(far_frame.ok() && farther_frame.ok() && near_frame.ok());
    EXPECT_EQ(session.scenes_loaded(), 2u);
    EXPECT_EQ(session.uploads(), 2u);
    EXPECT_TRUE(same_pixels(far_frame->ldr, render_alone(quad(), far)));
    EXPECT_TRUE(same_pixels(farther_frame->ldr, render_alone(quad(), farther)));
    EXPECT_TRUE(same_pixels(near_frame->ldr, render_alone(quad(), near)));
    expect_no_validation_messages(session);
}

// Once every texture is uploaded from its finest level, no later view can want more: those
// views reuse the upload without measuring what they sample, and draw what a session of
// their own draws.
TEST(Session, AnUploadOfEveryLevelServesLaterViewsWithoutMeasuringThem) {
    session::Session session({.validate = true});
    session::View all = framed(1.1f, 64);
    all.levels = session::TextureLevels::All;
    ASSERT_TRUE(session.render(quad(), all, {}).ok());
    const std::uint32_t measures = session.footprint_measures();
    for (float distance : {2.0f, 6.0f}) {
        const session::View view = framed(distance, 48);
        auto frame = session.render(quad(), view, {});
        ASSERT_TRUE(frame.ok()) << frame.error().message;
        EXPECT_FALSE(frame->stats.scene_uploaded);
        EXPECT_TRUE(same_pixels(frame->ldr, render_alone(quad(), view))) << distance;
    }
    EXPECT_EQ(session.footprint_measures(), measures);
    EXPECT_EQ(session.uploads(), 1u);
    EXPECT_EQ(session.scenes_loaded(), 1u);
    expect_no_validation_messages(session);
}

// The adjustment runs once per load, and sources that differ only in it (their key) are
// two scenes; a released scene is loaded again when asked for.
TEST(Session, SourcesWithAnotherAdjustmentAreLoadedApart) {
    session::Session session({.validate = true});
    int adjusted = 0;
    session::SceneSource tinted = quad();
    tinted.key = "tinted";
    tinted.adjust = [&adjusted](scene::Scene& scene, std::vector<scene::TextureCacheWrite>*) {
        ++adjusted;
        for (scene::Material& m : scene.materials) {
            m.base_color = glm::vec4(1.0f, 0.2f, 0.2f, 1.0f);
        }
        return ok_status();
    };
    const session::View view = framed(1.1f, 48);
    auto plain = session.render(quad(), view, {});
    auto red = session.render(tinted, view, {});
    auto red_again = session.render(tinted, view, {});
    ASSERT_TRUE(plain.ok() && red.ok() && red_again.ok());
    EXPECT_EQ(adjusted, 1);
    EXPECT_EQ(session.scenes_loaded(), 2u);
    EXPECT_FALSE(same_pixels(plain->ldr, red->ldr));
    EXPECT_TRUE(same_pixels(red->ldr, red_again->ldr));
    session.release(session::loaded_key(tinted));
    auto reloaded = session.render(tinted, view, {});
    ASSERT_TRUE(reloaded.ok()) << reloaded.error().message;
    EXPECT_EQ(adjusted, 2);
    EXPECT_EQ(session.scenes_loaded(), 3u);
    EXPECT_TRUE(same_pixels(red->ldr, reloaded->ldr));
    expect_no_validation_messages(session);
}

// The scene policy every session applies after the caller's adjustment (session/
// scene_policy.hpp): mirrors alone get builtin:sky, a mirror among walls keeps its room, a
// scene with its own environment keeps it; an environment too big for a quarter of the
// budget is given a smaller face.
TEST(Session, MirrorsAloneGetASkyAndAnEnvironmentFitsTheBudget) {
    session::Session s({.validate = true});
    auto mirrored = [](scene::Scene& scene, std::vector<scene::TextureCacheWrite>*) -> Status {
        for (scene::Material& m : scene.materials) {
            m.chrome = 1.0f;
        }
        return ok_status();
    };
    session::SceneSource sphere;
    sphere.builtin = "sphere";
    sphere.key = "mirror";
    sphere.adjust = mirrored;
    double ms = 0.0;
    auto loaded = s.load(sphere, framed(1.1f, 32), &ms);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    ASSERT_TRUE((*loaded)->scene.environment.image);
    EXPECT_EQ((*loaded)->scene.environment.image->name, "builtin:sky");

    session::SceneSource room;
    room.builtin = "room";  // a mirror sphere and torus among walls that are not mirrors
    auto in_room = s.load(room, framed(1.1f, 32), &ms);
    ASSERT_TRUE(in_room.ok()) << in_room.error().message;
    ASSERT_TRUE((*in_room)->scene.has_reflections());
    EXPECT_FALSE((*in_room)->scene.environment.image);

    session::SceneSource plain;
    plain.builtin = "sphere";  // not a mirror: nothing to reflect, no sky
    auto lit = s.load(plain, framed(1.1f, 32), &ms);
    ASSERT_TRUE(lit.ok()) << lit.error().message;
    EXPECT_FALSE((*lit)->scene.environment.image);

    // The sky's natural cube (64^2 faces with mips) in a budget of 256 KiB: a quarter of it
    // holds a 32^2 face at most (6 * 32^2 * 8 bytes * 4/3 = 65536 bytes).
    session::SceneSource small = sphere;
    small.key = "mirror, small budget";
    small.max_memory = 1u << 18;
    auto fitted = s.load(small, framed(1.1f, 32), &ms);
    ASSERT_TRUE(fitted.ok()) << fitted.error().message;
    const scene::Environment& env = (*fitted)->scene.environment;
    ASSERT_TRUE(env.image);
    EXPECT_GT(env.image->natural_face_size(), 32u) << "the test needs a sky larger than the fit";
    EXPECT_EQ(env.face_size, 32u);
}

TEST(Session, AMissingFileFailsNamingItAndTheSessionRendersOn) {
    session::Session session({.validate = true});
    session::SceneSource missing;
    missing.file = session_dir() / "no_such_scene.gltf";
    auto failed = session.render(missing, framed(1.1f, 32), {});
    ASSERT_FALSE(failed.ok());
    EXPECT_NE(failed.error().message.find("no_such_scene.gltf"), std::string::npos)
        << failed.error().message;
    EXPECT_EQ(session.scenes_loaded(), 0u);
    auto rendered = session.render(quad(), framed(1.1f, 32), {});
    ASSERT_TRUE(rendered.ok()) << rendered.error().message;
    expect_no_validation_messages(session);
}

// A device that cannot be made fails the first request that needs it, after the scene
// loaded, and every later one with the same error; the loaded scene stays shared.
TEST(Session, ADeviceThatCannotBeMadeFailsEveryRequestAlike) {
    session::Session session({.validate = true, .device = "no-such-device-name"});
    auto first = session.render(quad(), framed(1.1f, 32), {});
    ASSERT_FALSE(first.ok());
    EXPECT_NE(first.error().message.find("no-such-device-name"), std::string::npos)
        << first.error().message;
    auto second = session.render(quad(), framed(1.1f, 32), {});
    ASSERT_FALSE(second.ok());
    EXPECT_EQ(second.error().message, first.error().message);
    EXPECT_EQ(session.scenes_loaded(), 1u);
    EXPECT_EQ(session.current_device(), nullptr);
}

}  // namespace
}  // namespace texel::test
