#pragma once
// The surface-detail technique's displacement (scene::Surface::Displacement): its
// tessellation stages in a scene pipeline and its draws, split so that no draw tessellates
// into more vertices than lavapipe draws correctly (../shared/LAVAPIPE.md). Bump, normal,
// parallax and relief mapping are fragment work of lit.frag and need nothing here.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <optional>

#include "core/result.hpp"
#include "render/pipeline.hpp"
#include "render/pipeline_library.hpp"
#include "render/renderer.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/handle.hpp"

namespace texel::vk {
class Context;
}
namespace texel::scene {
struct Material;
}

namespace texel::render {

struct GpuMesh;

// Triangles per displaced draw: a triangle at tessellation level L makes at most
// (L + 1)(L + 2) / 2 vertices (plus 3 L for odd fractional rings), and one draw must stay
// within 65,536 of them (lavapipe's limit).
constexpr std::uint32_t displacement_triangles_per_draw(std::uint32_t max_level) {
    const std::uint32_t l = max_level < 1 ? 1 : (max_level > 64 ? 64 : max_level);
    const std::uint32_t per_triangle = (l + 1) * (l + 2) / 2 + 3 * l;
    const std::uint32_t n = 65536 / per_triangle;
    return n < 1 ? 1 : n;
}

namespace displacement {

// Its vertex stage (which replaces basic/lit.vert) and tessellation stages.
inline constexpr const char* kVertex = "tess/displace.vert";
inline constexpr const char* kControl = "tess/displace.tesc";
inline constexpr const char* kEvaluation = "tess/displace.tese";

// Fails, naming the device, when it has no tessellation shaders.
Status check_device(const vk::Context& ctx);
// The program and stage fields of a displaced pipeline's key: every stage compiled with
// `defines` (the fragment's: the stages read the material block and the height texture).
void key_stages(PipelineKey& key, const shader::Defines& defines,
                const shader::Defines& fragment_defines, const char* fragment_file);
// Adds the compiled tessellation stages, the patch topology and the displacement-weight
// stream to `desc`.
void add_stages(GraphicsPipelineDesc& desc, VkShaderModule control, VkShaderModule evaluation);
// The displaced draws of `mesh` with `material`, its weight stream bound.
void record_draws(VkCommandBuffer cmd, const GpuMesh& mesh, const scene::Material& material);

}  // namespace displacement
}  // namespace texel::render
