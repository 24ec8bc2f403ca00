#include "render/gpu_lab.hpp"

#include "render/environment_maps.hpp"
#include "render/texture_probe.hpp"
#include "vk/context.hpp"
#include "vk/sampler.hpp"
#include "vk/texture.hpp"

namespace texel::render {

struct GpuImage::Held {
    vk::Texture texture;
};

GpuImage::GpuImage() = default;
GpuImage::~GpuImage() = default;
GpuImage::GpuImage(GpuImage&&) noexcept = default;
GpuImage& GpuImage::operator=(GpuImage&&) noexcept = default;
GpuImage::GpuImage(std::unique_ptr<Held> held) : m_held(std::move(held)) {}

std::uint32_t GpuImage::width() const {
    return m_held ? m_held->texture.image.desc().width : 0;
}
std::uint32_t GpuImage::levels() const {
    return m_held ? m_held->texture.image.desc().mip_levels : 0;
}

namespace {

GpuImage hold(vk::Texture texture) {
    return GpuImage(std::make_unique<GpuImage::Held>(GpuImage::Held{std::move(texture)}));
}
GpuImage hold(vk::Image image) {
    vk::Texture texture;
    texture.image = std::move(image);
    return hold(std::move(texture));
}

Result<GpuUpload> upload_of(Result<vk::Texture> texture) {
    TEXEL_TRY(texture);
    GpuUpload up;
    up.mip_path = vk::mip_path_name(texture->mip_path);
    up.total_bytes = texture->total_bytes;
    up.staging_ms = texture->staging_ms;
    up.submit_ms = texture->submit_ms;
    up.image = hold(std::move(*texture));
    return up;
}

}  // namespace

struct GpuLab::State {
    State(vk::Context& c, shader::ShaderCompiler& sc)
        : ctx(c), compiler(sc), samplers(c), maps(c, sc, samplers) {}
    vk::Context& ctx;
    shader::ShaderCompiler& compiler;
    vk::SamplerCache samplers;
    EnvironmentMaps maps;
};

GpuLab::GpuLab(vk::Context& ctx, shader::ShaderCompiler& compiler)
    : m(std::make_unique<State>(ctx, compiler)) {}
GpuLab::~GpuLab() = default;

Result<GpuImage> GpuLab::environment_cube(const scene::Environment& env) {
    auto cube = m->maps.make_cube(env);
    TEXEL_TRY(cube);
    return hold(std::move(*cube));
}

Result<GpuImage> GpuLab::prefiltered(const GpuImage& cube, std::uint32_t size, std::uint32_t levels,
                                     std::uint32_t samples, float clamp_luminance,
                                     RoughnessLevels spacing) {
    auto map = m->maps.make_prefiltered(cube.held().texture.image, size, levels, samples,
                                        clamp_luminance, spacing);
    TEXEL_TRY(map);
    return hold(std::move(*map));
}

EnvironmentTiming GpuLab::last_timing() const {
    return m->maps.last_timing();
}

Result<std::vector<glm::vec4>> GpuLab::sample_cube(const GpuImage& cube,
                                                   std::span<const CubeProbePoint> points,
                                                   CubeSampling sampling) {
    auto sampler = m->maps.sampler(sampling == CubeSampling::FaceByFace);
    TEXEL_TRY(sampler);
    return probe_cube(m->ctx, m->compiler, cube.held().texture.image, *sampler, points);
}

Result<std::vector<double>> GpuLab::seam_jumps(const GpuImage& cube, CubeSampling sampling) {
    auto sampler = m->maps.sampler(sampling == CubeSampling::FaceByFace);
    TEXEL_TRY(sampler);
    return render::seam_jumps(m->ctx, m->compiler, cube.held().texture.image, *sampler);
}

Result<GpuUpload> GpuLab::upload_texture(const image::Image& pixels, image::TexelFormat format,
                                         bool mipmapped, const std::string& name, bool blit) {
    return upload_of(vk::upload_texture(m->ctx, pixels, format, mipmapped, name,
                                        blit ? vk::MipSource::Blit : vk::MipSource::Auto));
}

Result<GpuUpload> GpuLab::upload_chain(std::span<const image::Image* const> levels,
                                       image::TexelFormat format, const std::string& name) {
    return upload_of(vk::upload_chain(m->ctx, levels, format, name));
}

Result<GpuUpload> GpuLab::upload_blocks(image::BlockFormat format, std::uint32_t width,
                                        std::uint32_t height,
                                        std::span<const std::vector<unsigned char>> levels,
                                        const std::string& name) {
    return upload_of(vk::upload_blocks(m->ctx, vk::vk_format(format), width, height, levels, name));
}

bool GpuLab::can_sample(image::BlockFormat format) const {
    return format != image::BlockFormat::None && vk::can_sample(m->ctx, vk::vk_format(format));
}

Result<std::vector<image::Image>> GpuLab::download_levels(const GpuImage& image,
                                                          image::TexelFormat format) {
    return vk::download_levels(m->ctx, image.held().texture.image, format);
}

Result<image::Image> GpuLab::download_level(const GpuImage& image, image::TexelFormat format,
                                            std::uint32_t level) {
    return vk::download_level(m->ctx, image.held().texture, format, level);
}

}  // namespace texel::render
