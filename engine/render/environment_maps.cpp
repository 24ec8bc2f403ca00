#include "render/environment_maps.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "core/timer.hpp"
#include "render/ibl.hpp"
#include "render/pipeline.hpp"
#include "render/texture_probe.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/context.hpp"
#include "vk/sampler.hpp"
#include "vk/texture.hpp"

namespace texel::render {
namespace {

constexpr const char* kShader = "compute/environment.comp";
constexpr const char* kPrefilterShader = "compute/prefilter.comp";
constexpr std::uint32_t kGroup = 8;  // local_size_x and _y of the shader

const vk::DescriptorBinding kBindings[] = {
    {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT},
    {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
};

// Push constants of shaders/compute/environment.comp (std430).
struct Params {
    glm::mat4 target_to_source;
    glm::ivec4 size;        // side, side, layers, samples per axis
    glm::vec4 source_info;  // texel angle at level 0, levels, scale, unused
};
static_assert(sizeof(Params) == 96);

constexpr double kQuarterTurn = std::numbers::pi / 2.0;

std::uint32_t samples_for(double ratio) {
    return static_cast<std::uint32_t>(std::clamp(std::ceil(ratio), 2.0, 4.0));
}

// A map side within 1..the device's limit for cubes or 2D images.
Status check_side(const vk::Context& ctx, std::uint32_t size, const std::string& what, bool cube) {
    const std::uint32_t limit =
        cube ? ctx.limits().maxImageDimensionCube : ctx.limits().maxImageDimension2D;
    if (size < 1 || size > limit) {
        return make_error(ErrorCode::InvalidArgument,
                          what + ": " + std::to_string(size) + " is outside 1.." +
                              std::to_string(limit) + " (the device's " +
                              (cube ? "cube" : "2D image") + " size limit)");
    }
    return ok_status();
}

}  // namespace

std::uint32_t mip_count(std::uint32_t size) {
    return static_cast<std::uint32_t>(std::bit_width(std::max(size, 1u)));
}

struct EnvironmentMaps::Program {
    vk::UniquePipeline pipeline;
};

EnvironmentMaps::EnvironmentMaps(vk::Context& ctx, shader::ShaderCompiler& compiler,
                                 vk::SamplerCache& samplers)
    : m_ctx(ctx),
      m_compiler(compiler),
      m_samplers(samplers),
      m_descriptors(ctx),
      m_frame_descriptors(ctx) {
    m_set_layout = vk::create_set_layout(ctx, kBindings);
    const VkDescriptorSetLayout sets[] = {m_set_layout};
    m_layout = create_pipeline_layout(ctx, sets, sizeof(Params), VK_SHADER_STAGE_COMPUTE_BIT);
}

EnvironmentMaps::~EnvironmentMaps() = default;

Result<VkSampler> EnvironmentMaps::sampler(bool seams) {
    vk::SamplerKey key;
    key.address_u = key.address_v = key.address_w = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    key.non_seamless_cube = seams ? VK_TRUE : VK_FALSE;
    return m_samplers.get(key);
}

Result<VkSampler> EnvironmentMaps::equirect_sampler() {
    vk::SamplerKey key;
    key.address_u = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    key.address_v = key.address_w = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    return m_samplers.get(key);
}

Result<EnvironmentMaps::Program*> EnvironmentMaps::program(Source source, Target target) {
    const int id = static_cast<int>(source) * 4 + static_cast<int>(target);
    if (auto it = m_programs.find(id); it != m_programs.end()) {
        return it->second.get();
    }
    const char* source_define = source == Source::Equirect ? "SOURCE_EQUIRECT" : "SOURCE_CUBE";
    const char* target_define = target == Target::Cube     ? "TARGET_CUBE"
                                : target == Target::Sphere ? "TARGET_SPHERE"
                                                           : "TARGET_PARABOLOID";
    const bool prefilter = target == Target::Prefilter;
    auto compiled =
        prefilter ? m_compiler.compile_file(kPrefilterShader, {})
                  : m_compiler.compile_file(kShader, {{source_define, "1"}, {target_define, "1"}});
    TEXEL_TRY(compiled);
    m_variants.push_back(prefilter ? std::string(kPrefilterShader)
                                   : std::string(kShader) + "[" + source_define + "," +
                                         target_define + "]");
    const vk::UniqueShaderModule module = create_shader_module(m_ctx, compiled->spirv);
    auto pipeline = create_compute_pipeline(m_ctx, VK_NULL_HANDLE, module, m_layout);
    TEXEL_TRY(pipeline);
    auto p = std::make_unique<Program>();
    p->pipeline = std::move(*pipeline);
    return m_programs.emplace(id, std::move(p)).first->second.get();
}

Result<vk::Pass> EnvironmentMaps::fill_pass(vk::DescriptorAllocator& descriptors, Source source,
                                            Target target, VkImageView source_view,
                                            const vk::Image* tracked_source,
                                            std::uint32_t source_level, const vk::Image& image,
                                            std::uint32_t level, const glm::mat3& turn,
                                            float source_texel_angle, float source_levels,
                                            float scale, std::uint32_t samples, float extra) {
    auto prog = program(source, target);
    TEXEL_TRY(prog);
    auto smp = source == Source::Equirect ? equirect_sampler() : sampler(false);
    TEXEL_TRY(smp);
    const vk::ImageDesc& desc = image.desc();
    const VkDescriptorSet set = descriptors.allocate(m_set_layout);
    vk::DescriptorWriter(set)
        .sampled(0, source_view, *smp)
        .storage_image(1, image.view_of(VK_IMAGE_VIEW_TYPE_2D_ARRAY, level, 1, 0, desc.layers))
        .update(m_ctx.device());
    Params params{};
    params.target_to_source = glm::mat4(turn);
    const auto side = static_cast<std::int32_t>(std::max(desc.width >> level, 1u));
    params.size = glm::ivec4(side, side, static_cast<std::int32_t>(desc.layers),
                             static_cast<std::int32_t>(samples));
    params.source_info = glm::vec4(source_texel_angle, source_levels, scale, extra);
    vk::Pass pass;
    pass.name = std::string("environment ") +
                (target == Target::Cube        ? "cube"
                 : target == Target::Sphere    ? "sphere"
                 : target == Target::Prefilter ? "prefilter"
                                               : "paraboloid") +
                " level " + std::to_string(level);
    if (tracked_source) {
        pass.images.push_back({tracked_source, vk::Access::Sampled,
                               source_level == vk::kAllLevels ? 0 : source_level,
                               source_level == vk::kAllLevels ? vk::kAllLevels : 1, 0,
                               vk::kAllLayers, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT});
    }
    pass.images.push_back({&image, vk::Access::StorageWrite, level, 1, 0, vk::kAllLayers, 0, true});
    const VkPipeline pipeline = (*prog)->pipeline;
    const VkPipelineLayout layout = m_layout;
    pass.record = [pipeline, layout, set, params](VkCommandBuffer cmd) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0,
                                nullptr);
        vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof params, &params);
        const auto groups = (static_cast<std::uint32_t>(params.size.x) + kGroup - 1) / kGroup;
        vkCmdDispatch(cmd, groups, groups, static_cast<std::uint32_t>(params.size.z));
    };
    return pass;
}

// The passes' results are left as the passes wrote them: each later use (a draw, a
// fill, a probe, a download) declares its read and gets the barrier it needs.
Status EnvironmentMaps::run(std::span<const vk::Pass> passes, const std::string& what) {
    Timer timer;
    auto ran = vk::run_passes(m_ctx, passes);
    m_descriptors.reset();
    TEXEL_TRY(ran);
    EnvironmentTiming t{what, timer.elapsed_ms(), std::nullopt};
    for (const PassTime& p : ran->timings) {
        if (p.gpu_ms) {
            t.gpu_ms = t.gpu_ms.value_or(0.0) + *p.gpu_ms;
        }
    }
    m_last_timing = t;
    return ok_status();
}

namespace {

// Level 0 of `from`'s six layers into level 0 of `to` (the same size and format).
vk::Pass copy_level0_pass(const vk::Image& from, const vk::Image& to) {
    vk::Pass pass;
    pass.name = "environment cube level 0 (copy)";
    pass.images = {{&from, vk::Access::TransferSrc, 0, 1, 0, 6},
                   {&to, vk::Access::TransferDst, 0, 1, 0, 6, 0, true}};
    const VkImage src = from.handle(), dst = to.handle();
    const std::uint32_t side = to.desc().width;
    pass.record = [src, dst, side](VkCommandBuffer cmd) {
        VkImageCopy region{};
        region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 6};
        region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 6};
        region.extent = {side, side, 1};
        vkCmdCopyImage(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    };
    return pass;
}

// A cube that came with its whole chain (a KTX2 file `texel cube` wrote) is the
// environment cube as stored where making it would change nothing it holds: the same face
// size, no turn, intensity 1.
bool stored_chain_fits(const scene::Environment& env, std::uint32_t size) {
    const image::EnvironmentImage& src = *env.image;
    return !src.stored_mips.empty() && src.layout != image::EnvironmentLayout::Equirect &&
           size == src.faces[0].width() && src.stored_mips.size() + 1 == mip_count(size) &&
           env.rotation_deg == 0.0f && env.intensity == 1.0f;
}

}  // namespace

Result<vk::Image> EnvironmentMaps::upload_stored_chain(const image::EnvironmentImage& src,
                                                       std::uint32_t size) {
    const Timer timer;
    std::vector<image::Image> levels;
    for (const image::Image& face : src.faces) {
        levels.push_back(face.converted(image::PixelType::F16, 4));
    }
    for (const auto& level : src.stored_mips) {
        for (const image::Image& face : level) {
            levels.push_back(face.converted(image::PixelType::F16, 4));
        }
    }
    auto stored = vk::upload_levels(m_ctx, levels, mip_count(size), 6,
                                    image::TexelFormat::Rgba16Float, true, src.name);
    TEXEL_TRY(stored);
    m_last_timing = {"environment cube " + std::to_string(size) + "^2 as " + src.name +
                         " stores it (every level)",
                     timer.elapsed_ms(), std::nullopt};
    return std::move(stored->image);
}

Result<vk::Image> EnvironmentMaps::make_cube(const scene::Environment& env) {
    if (!env.image) {
        return make_error(ErrorCode::InvalidArgument, "environment: no image");
    }
    const image::EnvironmentImage& src = *env.image;
    const std::uint32_t size = env.resolved_face_size();
    TEXEL_TRY(check_side(m_ctx, size, src.name + ": environment face size", true));
    if (stored_chain_fits(env, size)) {
        return upload_stored_chain(src, size);
    }
    // The rotation turns the environment; a world direction reads the source turned back.
    const float a = glm::radians(-env.rotation_deg);
    const glm::mat3 turn(glm::vec3(std::cos(a), 0.0f, -std::sin(a)), glm::vec3(0.0f, 1.0f, 0.0f),
                         glm::vec3(std::sin(a), 0.0f, std::cos(a)));
    const bool turned = env.rotation_deg != 0.0f;
    std::optional<vk::Texture> upload;
    Source source;
    double texel_angle;
    std::uint32_t source_side;
    if (src.layout == image::EnvironmentLayout::Equirect) {
        auto t = vk::upload_texture(m_ctx, src.equirect.converted(image::PixelType::F16, 4),
                                    image::TexelFormat::Rgba16Float, true, src.name);
        TEXEL_TRY(t);
        upload = std::move(*t);
        source = Source::Equirect;
        texel_angle = 2.0 * std::numbers::pi / src.equirect.width();
        source_side = src.equirect.width() / 4;
    } else {
        std::array<image::Image, 6> faces;
        for (std::uint32_t f = 0; f < 6; ++f) {
            faces[f] = src.faces[f].converted(image::PixelType::F16, 4);
        }
        auto t = vk::upload_cube(m_ctx, faces, image::TexelFormat::Rgba16Float, true, src.name);
        TEXEL_TRY(t);
        upload = std::move(*t);
        source = Source::Cube;
        texel_angle = kQuarterTurn / src.faces[0].width();
        source_side = src.faces[0].width();
    }
    const VkImageView source_view =
        source == Source::Equirect ? upload->image.view() : upload->image.cube_view();
    const auto source_levels = static_cast<float>(upload->image.desc().mip_levels);

    auto cube = vk::Image::create(
        m_ctx,
        vk::ImageDesc::environment(size, VK_FORMAT_R16G16B16A16_SFLOAT, mip_count(size), 6, true),
        "environment cube");
    TEXEL_TRY(cube);
    std::vector<vk::Pass> passes;
    for (std::uint32_t level = 0; level < cube->desc().mip_levels; ++level) {
        const std::uint32_t side = std::max(size >> level, 1u);
        // Faces at their own size and orientation, unscaled, are copied as they are: a
        // bilinear tap at each texel's centre direction lands a little off the centre on
        // lavapipe and takes some of the neighbours (an ulp in smooth regions, up to 10/255
        // of a rendered checker's edge), so a cube written out and read back drifted;
        // everything else takes several taps, at the level of each sample's footprint.
        if (source == Source::Cube && side == source_side && !turned && env.intensity == 1.0f) {
            passes.push_back(copy_level0_pass(upload->image, *cube));
            continue;
        }
        const bool copy = source == Source::Cube && side == source_side && !turned;
        const std::uint32_t samples =
            copy ? 1 : samples_for(static_cast<double>(source_side) / side);
        auto pass = fill_pass(m_descriptors, source, Target::Cube, source_view, &upload->image,
                              vk::kAllLevels, *cube, level, turn, static_cast<float>(texel_angle),
                              source_levels, env.intensity, samples);
        TEXEL_TRY(pass);
        passes.push_back(std::move(*pass));
    }
    TEXEL_TRY(run(passes, "environment cube " + std::to_string(size) + "^2 from " + src.describe() +
                              (env.face_size ? " (face size given)"
                                             : " (face size from the source's resolution)")));
    return std::move(*cube);
}

Status EnvironmentMaps::append_cube_mips(const vk::Image& cube, std::vector<vk::Pass>& passes) {
    const std::uint32_t size = cube.desc().width;
    for (std::uint32_t level = 1; level < cube.desc().mip_levels; ++level) {
        const std::uint32_t above = std::max(size >> (level - 1), 1u);
        auto pass = fill_pass(m_frame_descriptors, Source::Cube, Target::Cube,
                              cube.view_of(VK_IMAGE_VIEW_TYPE_CUBE, level - 1, 1, 0, 6), &cube,
                              level - 1, cube, level, glm::mat3(1.0f),
                              static_cast<float>(kQuarterTurn / above), 1.0f, 1.0f, 1);
        TEXEL_TRY(pass);
        passes.push_back(std::move(*pass));
    }
    return ok_status();
}

void EnvironmentMaps::start_frame() {
    m_frame_descriptors.reset();
}

std::string EnvironmentMaps::derived_name(Derived kind, std::uint32_t size) {
    return (kind == Derived::Sphere ? "sphere map " : "paraboloid maps 2x") + std::to_string(size) +
           "^2";
}

Result<vk::Image> EnvironmentMaps::create_derived(Derived kind, std::uint32_t size) {
    const char* what = kind == Derived::Sphere ? "sphere map" : "paraboloid maps";
    TEXEL_TRY(check_side(m_ctx, size, std::string(what) + " size", false));
    const std::uint32_t layers = kind == Derived::Sphere ? 1 : 2;
    return vk::Image::create(m_ctx,
                             vk::ImageDesc::environment(size, VK_FORMAT_R16G16B16A16_SFLOAT,
                                                        mip_count(size), layers, false),
                             what);
}

Status EnvironmentMaps::append_derived(Derived kind, const vk::Image& cube,
                                       const glm::mat3& world_to_eye, const vk::Image& map,
                                       std::vector<vk::Pass>& passes) {
    // Every level from the cube directly, each texel over its own footprint; a sphere map's
    // target directions are turned from the eye's frame into the world's.
    const Target target = kind == Derived::Sphere ? Target::Sphere : Target::Paraboloid;
    const glm::mat3 turn = kind == Derived::Sphere ? glm::transpose(world_to_eye) : glm::mat3(1.0f);
    const auto angle = static_cast<float>(kQuarterTurn / cube.desc().width);
    for (std::uint32_t level = 0; level < map.desc().mip_levels; ++level) {
        auto pass = fill_pass(m_frame_descriptors, Source::Cube, target, cube.cube_view(), &cube,
                              vk::kAllLevels, map, level, turn, angle,
                              static_cast<float>(cube.desc().mip_levels), 1.0f, 2);
        TEXEL_TRY(pass);
        passes.push_back(std::move(*pass));
    }
    return ok_status();
}

Result<vk::Image> EnvironmentMaps::make_prefiltered(const vk::Image& cube, std::uint32_t size,
                                                    std::uint32_t levels, std::uint32_t samples,
                                                    float clamp_luminance,
                                                    RoughnessLevels spacing) {
    TEXEL_TRY(check_side(m_ctx, size, "prefiltered cube size", true));
    auto map = vk::Image::create(
        m_ctx, vk::ImageDesc::environment(size, VK_FORMAT_R16G16B16A16_SFLOAT, levels, 6, true),
        "prefiltered cube");
    TEXEL_TRY(map);
    // Push constants as the prefilter reads them: x = one source texel's solid angle at
    // level 0 (at a face centre), y = source levels, z = roughness, w = clamp.
    const double side = cube.desc().width;
    const auto texel_omega = static_cast<float>(4.0 / (side * side));
    const float clamp = clamp_luminance > 0.0f ? clamp_luminance : 3.4e38f;
    std::vector<vk::Pass> passes;
    for (std::uint32_t level = 0; level < levels; ++level) {
        const float roughness = prefilter_level_roughness(level, levels, spacing);
        // The mirror level is one tap per texel at the texel's own footprint.
        auto pass = fill_pass(m_descriptors, Source::Cube, Target::Prefilter, cube.cube_view(),
                              &cube, vk::kAllLevels, *map, level, glm::mat3(1.0f), texel_omega,
                              static_cast<float>(cube.desc().mip_levels), roughness,
                              roughness == 0.0f ? 1u : samples, clamp);
        TEXEL_TRY(pass);
        passes.push_back(std::move(*pass));
    }
    TEXEL_TRY(run(passes, "prefilter " + std::to_string(size) + "^2, " + std::to_string(levels) +
                              " levels, " + std::to_string(samples) + " samples"));
    return std::move(*map);
}

Result<std::vector<double>> seam_jumps(vk::Context& ctx, shader::ShaderCompiler& compiler,
                                       const vk::Image& cube, VkSampler sampler) {
    constexpr int kPoints = 32;
    // Half a texel of the finest level inside each face: both sides of the edge are read
    // where a face-by-face filter clamps and a seamless one blends.
    const float inside = 1.0f - 0.5f / static_cast<float>(cube.desc().width);
    std::vector<CubeProbePoint> points;
    const std::uint32_t levels = cube.desc().mip_levels;
    for (std::uint32_t level = 0; level < levels; ++level) {
        for (int a = 0; a < 3; ++a) {
            const int b = (a + 1) % 3, c = (a + 2) % 3;  // the edge runs along axis c
            for (int sa = -1; sa <= 1; sa += 2) {
                for (int sb = -1; sb <= 1; sb += 2) {
                    for (int k = 0; k < kPoints; ++k) {
                        glm::vec3 on_a(0.0f), on_b(0.0f);
                        const float along = -1.0f + (k + 0.5f) * 2.0f / kPoints;
                        on_a[a] = static_cast<float>(sa);
                        on_a[b] = sb * inside;
                        on_a[c] = along;
                        on_b[a] = sa * inside;
                        on_b[b] = static_cast<float>(sb);
                        on_b[c] = along;
                        points.push_back({on_a, static_cast<float>(level)});
                        points.push_back({on_b, static_cast<float>(level)});
                    }
                }
            }
        }
    }
    auto values = probe_cube(ctx, compiler, cube, sampler, points);
    TEXEL_TRY(values);
    auto luminance = [](const glm::vec4& v) { return 0.2126 * v.r + 0.7152 * v.g + 0.0722 * v.b; };
    std::vector<double> jumps(levels, 0.0);
    const std::size_t per_level = 12 * kPoints;
    for (std::uint32_t level = 0; level < levels; ++level) {
        double sum = 0.0;
        for (std::size_t i = 0; i < per_level; ++i) {
            const std::size_t at = (level * per_level + i) * 2;
            sum += std::fabs(luminance((*values)[at]) - luminance((*values)[at + 1]));
        }
        jumps[level] = sum / per_level;
    }
    return jumps;
}

}  // namespace texel::render
