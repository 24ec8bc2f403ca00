#pragma once
// Measurements on the GPU beside renders, for the reports and the stability suites, with no
// Vulkan type in the interface: environment cubes and their prefiltered levels made as the
// renderer makes them, what the shader's cube sampler returns in chosen directions, seams
// between cube faces, and textures through upload and their mip chain, read back.
// session::Device::lab() holds one per device.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.hpp"
#include "image/image.hpp"
#include "image/texture_load.hpp"
#include "render/ibl.hpp"
#include "scene/scene.hpp"

namespace texel::vk {
class Context;
}
namespace texel::shader {
class ShaderCompiler;
}

namespace texel::render {

// A point of a 2D texture probe (render/texture_probe.hpp).
struct ProbePoint {
    glm::vec2 st;
    float lod = 0.0f;  // explicit level of detail (bicubic: the level, rounded down)
};
// A direction of a cube probe: textureLod(cube, direction, lod).
struct CubeProbePoint {
    glm::vec3 direction;
    float lod = 0.0f;
};

// What making an environment map cost (EnvironmentMaps::last_timing).
struct EnvironmentTiming {
    std::string what;
    double wall_ms = 0.0;
    std::optional<double> gpu_ms;
};

// An image on the GPU that a measurement made and keeps; movable, not copyable.
class GpuImage {
public:
    GpuImage();
    ~GpuImage();
    GpuImage(GpuImage&&) noexcept;
    GpuImage& operator=(GpuImage&&) noexcept;

    std::uint32_t width() const;
    std::uint32_t levels() const;

    struct Held;  // the Vulkan image (render/gpu_lab.cpp)
    explicit GpuImage(std::unique_ptr<Held> held);
    const Held& held() const { return *m_held; }

private:
    std::unique_ptr<Held> m_held;
};

// A texture uploaded through the renderer's paths, and what that cost.
struct GpuUpload {
    GpuImage image;
    std::string mip_path;           // "none", "blit" or "cpu" (how its chain was made)
    std::uint64_t total_bytes = 0;  // all levels' texel data
    double staging_ms = 0.0;        // wall time: CPU pyramid, staging buffer, its fill
    double submit_ms = 0.0;         // wall time: copy (+ blits) submitted and waited for
};

// How a cube is read across its face edges.
enum class CubeSampling : std::uint8_t { Seamless, FaceByFace };

class GpuLab {
public:
    GpuLab(vk::Context& ctx, shader::ShaderCompiler& compiler);
    ~GpuLab();
    GpuLab(const GpuLab&) = delete;
    GpuLab& operator=(const GpuLab&) = delete;

    // The environment cube the renderer makes for `env` (every level).
    Result<GpuImage> environment_cube(const scene::Environment& env);
    // The specular IBL map of `cube` (render/ibl.hpp's levels and roughness spacing).
    Result<GpuImage> prefiltered(const GpuImage& cube, std::uint32_t size, std::uint32_t levels,
                                 std::uint32_t samples, float clamp_luminance,
                                 RoughnessLevels spacing = RoughnessLevels::Resolved);
    // What the last environment_cube or prefiltered call cost.
    EnvironmentTiming last_timing() const;

    // textureLod(cube, direction, lod) for each point, through a trilinear sampler.
    Result<std::vector<glm::vec4>> sample_cube(const GpuImage& cube,
                                               std::span<const CubeProbePoint> points,
                                               CubeSampling sampling = CubeSampling::Seamless);
    // Per level, the largest luminance jump across the cube's face edges
    // (EnvironmentMaps' seam_jumps).
    Result<std::vector<double>> seam_jumps(const GpuImage& cube, CubeSampling sampling);

    // Uploads (render's texture paths): `pixels` with its chain made as the device's
    // default (or blitted where `blit` and the format allows), a chain made apart, and
    // BC7 blocks level by level.
    Result<GpuUpload> upload_texture(const image::Image& pixels, image::TexelFormat format,
                                     bool mipmapped, const std::string& name, bool blit = false);
    Result<GpuUpload> upload_chain(std::span<const image::Image* const> levels,
                                   image::TexelFormat format, const std::string& name);
    Result<GpuUpload> upload_blocks(image::BlockFormat format, std::uint32_t width,
                                    std::uint32_t height,
                                    std::span<const std::vector<unsigned char>> levels,
                                    const std::string& name);
    bool can_sample(image::BlockFormat format) const;

    // Every level and layer (level-major), or one level of layer 0, as stored.
    Result<std::vector<image::Image>> download_levels(const GpuImage& image,
                                                      image::TexelFormat format);
    Result<image::Image> download_level(const GpuImage& image, image::TexelFormat format,
                                        std::uint32_t level);

private:
    struct State;
    std::unique_ptr<State> m;
};

}  // namespace texel::render
