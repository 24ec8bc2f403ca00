#pragma once
// Reads what a sampler returns at chosen texture coordinates: a compute shader samples the
// texture with textureLod (or the shader-side bicubic filters) and the results come back
// to the CPU. The ground truth for filtering tests: texel centres, wrap modes, borders,
// mip selection, bicubic weights.

#include <vulkan/vulkan.h>

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.hpp"
#include "render/gpu_lab.hpp"
#include "scene/scene.hpp"

namespace texel::vk {
class Context;
class Image;
}  // namespace texel::vk
namespace texel::shader {
class ShaderCompiler;
}

namespace texel::render {

// `image` through its whole view (every level and layer), in whatever state the commands
// before left it (the probe declares its read); `sampler` any sampler valid for it.
Result<std::vector<glm::vec4>> probe_texture(
    vk::Context& ctx, shader::ShaderCompiler& compiler, const vk::Image& image, VkSampler sampler,
    std::span<const ProbePoint> points, scene::ShaderFilter filter = scene::ShaderFilter::None);

// The same for a cube-compatible image seen as a cube: textureLod(cube, direction, lod).
Result<std::vector<glm::vec4>> probe_cube(vk::Context& ctx, shader::ShaderCompiler& compiler,
                                          const vk::Image& cube, VkSampler sampler,
                                          std::span<const CubeProbePoint> points);

}  // namespace texel::render
