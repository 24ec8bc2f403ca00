// Renders a glTF file through the engine's session with an installed texel:
// render_gltf FILE.gltf OUT.png [SIZE]. The scene is framed by the automatic camera and
// loaded with only the texture levels the view samples; validation is on, and any
// validation message is a failure. It renders twice to show the second render shares the
// first's load and upload.
#include <cstdio>
#include <optional>
#include <string>
#include <utility>

#include "core/paths.hpp"
#include "image/image_io.hpp"
#include "scene/scene.hpp"
#include "session/device.hpp"
#include "session/session.hpp"

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: render_gltf FILE.gltf OUT.png [SIZE]\n");
        return 2;
    }
    using namespace texel;
    paths::set_install_prefix(TEXEL_PREFIX);
    const auto fail = [](const Error& e) {
        std::fprintf(stderr, "render_gltf: %s\n", e.message.c_str());
        return 1;
    };
    session::Session session({.validate = true});
    session::SceneSource source;
    source.file = argv[1];
    session::View view;
    view.width = view.height = argc > 3 ? static_cast<std::uint32_t>(std::stoul(argv[3])) : 64;
    view.camera = [&view](const scene::Scene& scene) -> Result<scene::Camera> {
        return scene::frame_scene(scene, {}, static_cast<float>(view.width) / view.height);
    };
    std::optional<render::RenderResult> frame;
    for (int i = 0; i < 2; ++i) {
        auto rendered = session.render(source, view, {});
        if (!rendered) {
            return fail(rendered.error());
        }
        frame = std::move(*rendered);
    }
    if (auto checked = (*session.device())->check_validation(); !checked) {
        return fail(checked.error());
    }
    if (session.scenes_loaded() != 1 || session.uploads() != 1) {
        std::fprintf(stderr, "render_gltf: %zu loads and %u uploads for two renders of one view\n",
                     session.scenes_loaded(), session.uploads());
        return 1;
    }
    if (auto saved = image::save_image(argv[2], frame->ldr); !saved) {
        return fail(saved.error());
    }
    std::printf("render_gltf: wrote %s through texel::session from %s\n", argv[2], TEXEL_PREFIX);
    return 0;
}
