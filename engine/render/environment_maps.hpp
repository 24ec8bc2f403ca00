#pragma once
// Environment maps on the GPU, all made by one compute shader (shaders/compute/
// environment.comp) whose every target texel averages stratified samples of the source
// over its own footprint, each sample read at the source level of its footprint:
//   - the environment cube: RGBA16F, face_size^2, every mip level made from the source
//     image directly (equirectangular: u wraps, v clamps; faces: seamless), with the
//     environment's rotation and intensity applied, in world space;
//   - mips of a cube whose level 0 was rendered (probe captures), each level from the one
//     above;
//   - a sphere map of a cube for one view (view-dependent: remade when the view turns);
//   - dual-paraboloid maps of a cube (two layers, view-independent).
// The environment cube and the prefiltered cube are cached across renders: their make_*
// calls run their passes in a submit of their own. A probe's mips and the derived maps are
// made for a render: their append_* calls add passes to the render's frame (render/
// frame.hpp), and their descriptor sets live until start_frame() begins the next one.

#include <glm/glm.hpp>

#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "render/gpu_lab.hpp"
#include "render/ibl.hpp"
#include "render/render_stats.hpp"
#include "scene/scene.hpp"
#include "vk/descriptors.hpp"
#include "vk/handle.hpp"
#include "vk/image.hpp"
#include "vk/pass.hpp"

namespace texel::vk {
class Context;
class SamplerCache;
}  // namespace texel::vk
namespace texel::shader {
class ShaderCompiler;
}

namespace texel::render {

std::uint32_t mip_count(std::uint32_t size);

class EnvironmentMaps {
public:
    EnvironmentMaps(vk::Context& ctx, shader::ShaderCompiler& compiler, vk::SamplerCache& samplers);
    ~EnvironmentMaps();

    // The scene's environment as a world-space cube (scene::Environment::resolved_face_size).
    Result<vk::Image> make_cube(const scene::Environment& env);
    // Drops the descriptor sets of the last frame's passes (which have run or were dropped).
    void start_frame();
    // Levels 1.. of `cube` from its level 0, which an earlier pass of `passes` writes.
    Status append_cube_mips(const vk::Image& cube, std::vector<vk::Pass>& passes);

    // The maps derived from a cube: a sphere map for a view whose world -> eye rotation is
    // `world_to_eye`, or dual-paraboloid maps (layer 0 front +Z, 1 back), `size`^2 each.
    enum class Derived { Sphere, Paraboloid };
    static std::string derived_name(Derived kind, std::uint32_t size);
    Result<vk::Image> create_derived(Derived kind, std::uint32_t size);
    // The passes that fill every level of `map` (made by create_derived) from `cube`.
    Status append_derived(Derived kind, const vk::Image& cube, const glm::mat3& world_to_eye,
                          const vk::Image& map, std::vector<vk::Pass>& passes);

    // The prefiltered specular cube of image-based lighting (render/ibl.hpp) from the
    // environment cube `cube` (every level filled): `size`^2 at level 0, `levels` levels,
    // level k for roughness prefilter_level_roughness(k, levels, spacing), `samples` GGX
    // samples per texel, sample luminance clamped to `clamp_luminance` (0: none).
    Result<vk::Image> make_prefiltered(const vk::Image& cube, std::uint32_t size,
                                       std::uint32_t levels, std::uint32_t samples,
                                       float clamp_luminance,
                                       RoughnessLevels spacing = RoughnessLevels::Resolved);

    // Trilinear, clamped (cubes: seamless unless `seams`, which needs the device feature).
    Result<VkSampler> sampler(bool seams = false);
    // Trilinear for a lat-long source: u repeats (the seam joins the first and last
    // columns), v clamps (the poles).
    Result<VkSampler> equirect_sampler();

    // What the last make_* call cost (printed by --stats).
    const EnvironmentTiming& last_timing() const { return m_last_timing; }
    const std::vector<std::string>& variants() const { return m_variants; }

private:
    struct Program;
    enum class Source { Equirect, Cube };
    enum class Target { Cube, Sphere, Paraboloid, Prefilter };
    Result<Program*> program(Source source, Target target);
    // One pass writing `level` of `target` from `source` (a view over the levels it reads);
    // `tracked_source` is the image it views, read at `source_level` (vk::kAllLevels: every
    // level). Its descriptor set comes from `descriptors`.
    Result<vk::Pass> fill_pass(vk::DescriptorAllocator& descriptors, Source source, Target target,
                               VkImageView source_view, const vk::Image* tracked_source,
                               std::uint32_t source_level, const vk::Image& image,
                               std::uint32_t level, const glm::mat3& turn, float source_texel_angle,
                               float source_levels, float scale, std::uint32_t samples,
                               float extra = 0.0f);
    Status run(std::span<const vk::Pass> passes, const std::string& what);
    // The cube as `src` stores it, every level (EnvironmentImage::stored_mips).
    Result<vk::Image> upload_stored_chain(const image::EnvironmentImage& src, std::uint32_t size);

    vk::Context& m_ctx;
    shader::ShaderCompiler& m_compiler;
    vk::SamplerCache& m_samplers;
    vk::UniqueDescriptorSetLayout m_set_layout;
    vk::UniquePipelineLayout m_layout;
    std::map<int, std::unique_ptr<Program>> m_programs;
    vk::DescriptorAllocator m_descriptors;        // passes of a submit of their own
    vk::DescriptorAllocator m_frame_descriptors;  // passes added to a render's frame
    EnvironmentTiming m_last_timing;
    std::vector<std::string> m_variants;
};

// The radiance jump across the cube's face edges at each mip level: the mean over the 12
// edges (32 points each) of |luminance just inside one face - just inside the other|, read
// through `sampler` (seamless or not) with textureLod at each level.
Result<std::vector<double>> seam_jumps(vk::Context& ctx, shader::ShaderCompiler& compiler,
                                       const vk::Image& cube, VkSampler sampler);

}  // namespace texel::render
