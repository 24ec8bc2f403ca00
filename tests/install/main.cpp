// Renders builtin:sphere with an installed texel: render_builtin OUT.png [SIZE].
// Validation is on; any validation message is a failure.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/paths.hpp"
#include "image/image_io.hpp"
#include "render/renderer.hpp"
#include "scene/builtin_scenes.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/context.hpp"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: render_builtin OUT.png [SIZE]\n");
        return 2;
    }
    using namespace texel;
    paths::set_install_prefix(TEXEL_PREFIX);
    const auto fail = [](const Error& e) {
        std::fprintf(stderr, "render_builtin: %s\n", e.message.c_str());
        return 1;
    };
    vk::ContextDesc desc;
    desc.validation = true;
    if (const char* device = std::getenv("TEXEL_DEVICE")) {
        desc.device = device;
    }
    auto context = vk::Context::create(desc);
    if (!context) {
        return fail(context.error());
    }
    shader::ShaderCompiler compiler(paths::shader_dir(), {});
    render::Renderer renderer(**context, compiler, nullptr);
    auto scene = scene::make_builtin_scene("sphere");
    if (!scene) {
        return fail(scene.error());
    }
    render::RenderSettings settings;
    settings.width = settings.height =
        argc > 2 ? static_cast<std::uint32_t>(std::stoul(argv[2])) : 64;
    auto frame = renderer.render(*scene, settings);
    if (!frame) {
        return fail(frame.error());
    }
    if (const auto counts = (*context)->validation_counts(); counts.total() != 0) {
        std::fprintf(stderr, "render_builtin: %u validation messages\n",
                     static_cast<unsigned>(counts.total()));
        return 1;
    }
    if (auto saved = image::save_image(argv[1], frame->ldr); !saved) {
        return fail(saved.error());
    }
    std::printf("render_builtin: wrote %s with texel from %s\n", argv[1], TEXEL_PREFIX);
    return 0;
}
