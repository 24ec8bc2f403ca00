// The pass list over views: a cube pass, a compute mip chain, a tessellated patch, the
// barriers derived from declared uses, and pipelines and uploads kept across renders.

#include <gtest/gtest.h>

#include <functional>

#include <cmath>
#include <cstring>

#include "gpu/golden.hpp"
#include "gpu/gpu_fixture.hpp"
#include "math/camera.hpp"
#include "render/compute_mips.hpp"
#include "render/frame.hpp"
#include "render/pipeline.hpp"
#include "render/pipeline_library.hpp"
#include "render/view.hpp"
#include "scene/builtin_scenes.hpp"
#include "vk/buffer.hpp"
#include "vk/check.hpp"
#include "vk/image.hpp"
#include "vk/pass.hpp"
#include "vk/sampler.hpp"
#include "vk/texture.hpp"

namespace texel::test {
namespace {

using vk::Access;
using vk::ImageUse;
using vk::Pass;

// Vulkan's cube face selection (spec, "Cube Map Face Selection"), written out here apart
// from the renderer: the face a direction lands on and its (s, t) in [0, 1].
struct FaceHit {
    int face;
    glm::vec2 st;
};
FaceHit cube_face(glm::vec3 d) {
    const glm::vec3 a = glm::abs(d);
    float ma, sc, tc;
    int face;
    if (a.x >= a.y && a.x >= a.z) {
        face = d.x > 0 ? 0 : 1;
        ma = a.x;
        sc = d.x > 0 ? -d.z : d.z;
        tc = -d.y;
    } else if (a.y >= a.z) {
        face = d.y > 0 ? 2 : 3;
        ma = a.y;
        sc = d.x;
        tc = d.y > 0 ? d.z : -d.z;
    } else {
        face = d.z > 0 ? 4 : 5;
        ma = a.z;
        sc = d.z > 0 ? d.x : -d.x;
        tc = -d.y;
    }
    return {face, glm::vec2((sc / ma + 1.0f) * 0.5f, (tc / ma + 1.0f) * 0.5f)};
}

// A quad facing `normal` (its front face, counter-clockwise seen from where `normal`
// points), spanned by `centre` +- u +- v.
void add_quad(scene::Mesh& mesh, glm::vec3 centre, glm::vec3 u, glm::vec3 v, glm::vec3 normal) {
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    const glm::vec3 corners[4] = {centre - u - v, centre + u - v, centre + u + v, centre - u + v};
    for (int i = 0; i < 4; ++i) {
        mesh.vertices.push_back({corners[i], normal, glm::vec2(i == 1 || i == 2, i >= 2)});
    }
    const bool ccw = glm::dot(glm::cross(u, v), normal) > 0.0f;
    const std::uint32_t order[6] = {0, 1, 2, 0, 2, 3};
    for (int i = 0; i < 6; ++i) {
        // Reversed winding where u x v points away from the normal.
        const std::uint32_t k = ccw ? order[i] : order[(i / 3) * 3 + 2 - i % 3];
        mesh.indices.push_back(base + k);
    }
}

// Walls of the cube [-1, 1]^3 facing inward, one unlit colour each (in face order), and on
// each wall a white label off its centre by (0.5, 0.2) along two of its axes: a face drawn
// flipped, rotated or transposed moves the label.
struct Room {
    scene::Scene scene;
    glm::vec3 colors[6];
    glm::vec3 labels[6];  // label centres
};
Room make_room() {
    Room room;
    scene::Scene& s = room.scene;
    s.name = "cube room";
    s.background = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    const glm::vec3 colors[6] = {{1, 0, 0}, {0, 1, 1}, {0, 1, 0}, {1, 0, 1}, {0, 0, 1}, {1, 1, 0}};
    const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    scene::Material white;
    white.unlit = true;
    white.base_color = glm::vec4(1.0f);
    s.materials.push_back(white);
    for (int f = 0; f < 6; ++f) {
        const glm::vec3 n = axes[f];
        // Two axes in the wall's plane.
        const glm::vec3 u = std::fabs(n.y) > 0.5f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
        const glm::vec3 v = glm::cross(n, u);
        scene::Mesh wall;
        wall.name = "wall";
        add_quad(wall, n, u, v, -n);
        scene::Mesh label;
        label.name = "label";
        room.labels[f] = n * 0.99f + u * 0.5f + v * 0.2f;
        add_quad(label, room.labels[f], u * 0.1f, v * 0.1f, -n);
        scene::Material m;
        m.unlit = true;
        m.base_color = glm::vec4(colors[f], 1.0f);
        room.colors[f] = colors[f];
        s.materials.push_back(m);
        s.meshes.push_back(wall);
        s.instances.push_back({static_cast<int>(s.meshes.size()) - 1,
                               static_cast<int>(s.materials.size()) - 1, glm::mat4(1.0f)});
        s.meshes.push_back(label);
        s.instances.push_back({static_cast<int>(s.meshes.size()) - 1, 0, glm::mat4(1.0f)});
    }
    return room;
}

glm::vec3 rgb_at(const image::Image& img, glm::vec2 st) {
    const auto x = static_cast<std::uint32_t>(std::floor(st.x * static_cast<float>(img.width())));
    const auto y = static_cast<std::uint32_t>(std::floor(st.y * static_cast<float>(img.height())));
    return {img.get(x, y, 0), img.get(x, y, 1), img.get(x, y, 2)};
}

TEST_F(GpuTest, CubePassRendersEveryFaceInVulkanOrderAndOrientation) {
    const Room room = make_room();
    auto prepared = m_renderer->prepare(room.scene);
    ASSERT_TRUE(prepared.ok()) << prepared.error().message;
    render::CubeSettings cube;
    cube.size = 64;
    auto r = m_renderer->render_cube(**prepared, cube);
    ASSERT_TRUE(r.ok()) << r.error().message;
    // Six scene passes and a readback, one submit.
    ASSERT_EQ(r->stats.passes.size(), 7u);
    EXPECT_EQ(r->stats.passes[0].name, "cube +X");
    EXPECT_EQ(r->stats.passes[5].name, "cube -Z");
    for (int f = 0; f < 6; ++f) {
        const image::Image& face = r->faces[f];
        expect_finite(face);
        // The face's centre looks at its own wall.
        const glm::vec3 centre = rgb_at(face, glm::vec2(0.5f));
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(centre[c], room.colors[f][c], 1e-3f) << "face " << f << " channel " << c;
        }
        // The label lands where Vulkan's cube sampling looks for it, and only there.
        const FaceHit hit = cube_face(room.labels[f]);
        ASSERT_EQ(hit.face, f);
        const glm::vec3 label = rgb_at(face, hit.st);
        EXPECT_NEAR(label.r + label.g + label.b, 3.0f, 1e-3f)
            << "face " << f << ": no label at s,t = " << hit.st.x << "," << hit.st.y;
        for (const glm::vec2 wrong :
             {glm::vec2(1.0f - hit.st.x, hit.st.y), glm::vec2(hit.st.x, 1.0f - hit.st.y),
              glm::vec2(hit.st.y, hit.st.x)}) {
            const glm::vec3 c = rgb_at(face, wrong);
            EXPECT_GT(glm::length(c - glm::vec3(1.0f)), 0.5f)
                << "face " << f << ": a label also at the mirrored place " << wrong.x << ","
                << wrong.y;
        }
    }
}

// Cube faces are mirrored in clip space; so is the camera, which draws bottom row first
// (GL's window convention, render::camera_view). Depth along the view grows with distance
// for both.
TEST_F(GpuTest, CubeFacesAndTheCameraAreMirroredAndMeasureDepthAlike) {
    for (const render::View& v : render::cube_face_views(glm::vec3(1, 2, 3), 16, 0.1f, 10.0f)) {
        EXPECT_TRUE(v.mirrored()) << v.name;
    }
    const auto faces = render::cube_face_views(glm::vec3(0.0f), 16, 0.1f, 10.0f);
    EXPECT_FLOAT_EQ(faces[0].depth_of(glm::vec3(2.0f, 0.5f, 0.0f)), 2.0f);   // +X, 2 ahead
    EXPECT_FLOAT_EQ(faces[5].depth_of(glm::vec3(0.0f, 0.5f, -3.0f)), 3.0f);  // -Z, 3 ahead
    scene::Camera cam;
    cam.pose = {{0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    for (auto projection : {scene::Projection::Perspective, scene::Projection::Orthographic}) {
        cam.projection = projection;
        const render::View v = render::camera_view(cam, 64, 32, VK_SAMPLE_COUNT_1_BIT);
        EXPECT_TRUE(v.mirrored());
        EXPECT_FLOAT_EQ(v.depth_of(glm::vec3(0.0f, 1.0f, 1.0f)), 4.0f);
        // The top of the picture is +y in clip space: the framebuffer's last rows.
        const glm::vec4 top = v.view_projection() * glm::vec4(0.0f, 1.0f, 0.0f, 1.0f);
        EXPECT_GT(top.y / top.w, 0.0f);
    }
}

// Fills level 0 of `image` from `pixels` (a pass: the copy's barrier is derived too).
Pass upload_pass(const vk::Image& image, const vk::Buffer& staging) {
    return {"upload",
            {{&image, Access::TransferDst, 0, 1, 0, 1, 0, true}},
            [&image, &staging](VkCommandBuffer cmd) {
                VkBufferImageCopy copy{};
                copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
                copy.imageExtent = {image.desc().width, image.desc().height, 1};
                vkCmdCopyBufferToImage(cmd, staging.handle(), image.handle(),
                                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
            }};
}

TEST_F(GpuTest, ComputeMipChainEqualsTheBlitChain) {
    // 64x40 reaches odd sizes (8x5 -> 4x2) on the way to 1x1.
    const std::uint32_t w = 64, h = 40;
    image::Image pixels(w, h, 4, image::PixelType::F16);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            const float checker = ((x / 4 + y / 4) % 2) ? 1.0f : 0.0f;
            pixels.set(x, y, 0, checker);
            pixels.set(x, y, 1, static_cast<float>(x) / static_cast<float>(w - 1));
            pixels.set(x, y, 2, 0.5f + 0.5f * std::sin(0.3f * static_cast<float>(x + 2 * y)));
            pixels.set(x, y, 3, 1.0f);
        }
    }
    auto blit = vk::upload_texture(*m_ctx, pixels, image::TexelFormat::Rgba16Float, true, "blit",
                                   vk::MipSource::Blit);
    ASSERT_TRUE(blit.ok()) << blit.error().message;
    ASSERT_EQ(blit->mip_path, vk::MipPath::Blit);
    const std::uint32_t levels = blit->image.desc().mip_levels;
    ASSERT_EQ(levels, 7u);

    auto image = vk::Image::create(
        *m_ctx, vk::ImageDesc::storage(w, h, VK_FORMAT_R16G16B16A16_SFLOAT, levels), "compute");
    ASSERT_TRUE(image.ok()) << image.error().message;
    auto staging = vk::Buffer::create(*m_ctx, vk::BufferDesc::staging(pixels.size_bytes()), "in");
    ASSERT_TRUE(staging.ok());
    staging->write(pixels.data(), pixels.size_bytes());
    std::vector<VkBufferImageCopy> regions;
    VkDeviceSize offset = 0;
    for (std::uint32_t l = 0; l < levels; ++l) {
        VkBufferImageCopy c{};
        c.bufferOffset = offset;
        c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, 1};
        c.imageExtent = {std::max(w >> l, 1u), std::max(h >> l, 1u), 1};
        regions.push_back(c);
        offset += static_cast<VkDeviceSize>(c.imageExtent.width) * c.imageExtent.height * 8;
    }
    auto readback = vk::Buffer::create(*m_ctx, vk::BufferDesc::readback(offset), "out");
    ASSERT_TRUE(readback.ok());

    vk::SamplerCache samplers(*m_ctx);
    auto chain = render::ComputeMipChain::create(*m_ctx, *m_compiler, samplers);
    ASSERT_TRUE(chain.ok()) << chain.error().message;
    auto mips = (*chain)->passes(*image);
    ASSERT_TRUE(mips.ok()) << mips.error().message;
    ASSERT_EQ(mips->size(), levels - 1);
    std::vector<Pass> passes = {upload_pass(*image, *staging)};
    passes.insert(passes.end(), mips->begin(), mips->end());
    passes.push_back({"readback", {{&*image, Access::TransferSrc}}, [&](VkCommandBuffer cmd) {
                          vkCmdCopyImageToBuffer(
                              cmd, image->handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                              readback->handle(), static_cast<std::uint32_t>(regions.size()),
                              regions.data());
                      }});
    auto run = vk::run_passes(*m_ctx, passes);
    ASSERT_TRUE(run.ok()) << run.error().message;
    EXPECT_EQ(run->timings.size(), passes.size());
    EXPECT_EQ(run->timings[1].name, "mip 1");

    // Measured on lavapipe: at most 4.9e-4 (2^-11, one half-float step just below 1) on
    // levels 1-3 and 0 below; 1e-3 absolute leaves room for other devices' rounding.
    constexpr float kTolerance = 1e-3f;
    for (std::uint32_t l = 1; l < levels; ++l) {
        auto expected = vk::download_level(*m_ctx, *blit, image::TexelFormat::Rgba16Float, l);
        ASSERT_TRUE(expected.ok()) << expected.error().message;
        image::Image actual(expected->width(), expected->height(), 4, image::PixelType::F16);
        readback->read(actual.data(), actual.size_bytes(), regions[l].bufferOffset);
        float worst = 0.0f;
        for (std::uint32_t y = 0; y < actual.height(); ++y) {
            for (std::uint32_t x = 0; x < actual.width(); ++x) {
                for (std::uint32_t c = 0; c < 4; ++c) {
                    worst =
                        std::max(worst, std::fabs(actual.get(x, y, c) - expected->get(x, y, c)));
                }
            }
        }
        std::printf("compute vs blit, level %u (%ux%u): max abs difference %g\n", l, actual.width(),
                    actual.height(), static_cast<double>(worst));
        EXPECT_LE(worst, kTolerance)
            << "level " << l << " (" << actual.width() << "x" << actual.height() << ")";
    }
}

struct PatchPush {
    glm::mat4 view_proj;
    float level;
    float pad[3];
};

// The wireframe patch pipeline of `stages` (vertex, control, evaluation, fragment).
Result<render::PipelineEntry> make_patch_pipeline(
    vk::Context& ctx, shader::ShaderCompiler& compiler,
    const std::vector<render::ShaderStageSource>& stages) {
    std::vector<vk::UniqueShaderModule> modules;
    for (const auto& s : stages) {
        auto spirv = compiler.compile_file(s.file);
        TEXEL_TRY(spirv);
        modules.push_back(render::create_shader_module(ctx, spirv->spirv));
    }
    render::PipelineEntry e;
    e.layout = render::create_pipeline_layout(
        ctx, {}, sizeof(PatchPush),
        VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT | VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT);
    render::GraphicsPipelineDesc desc;
    desc.vertex = modules[0];
    desc.tess_control = modules[1];
    desc.tess_evaluation = modules[2];
    desc.fragment = modules[3];
    desc.layout = e.layout;
    desc.topology = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
    desc.patch_control_points = 4;
    desc.color_format = VK_FORMAT_R8G8B8A8_SRGB;
    desc.depth_test = false;
    desc.cull = VK_CULL_MODE_NONE;
    desc.polygon_mode = VK_POLYGON_MODE_LINE;
    auto pipeline = render::create_graphics_pipeline(ctx, VK_NULL_HANDLE, desc);
    TEXEL_TRY(pipeline);
    e.pipeline = std::move(*pipeline);
    return e;
}

// One patch of four control points drawn into `target` (cleared to black), its clipping
// invocations counted by `pool`.
void record_patch(VkCommandBuffer cmd, const vk::Image& target, std::uint32_t size,
                  const render::PipelineEntry& pl, const PatchPush& push, VkQueryPool pool) {
    vkCmdResetQueryPool(cmd, pool, 0, 1);
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = target.view();
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.clearValue.color = {{0.0f, 0.0f, 0.0f, 1.0f}};
    VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
    info.renderArea = {{0, 0}, {size, size}};
    info.layerCount = 1;
    info.colorAttachmentCount = 1;
    info.pColorAttachments = &color;
    vkCmdBeginRendering(cmd, &info);
    const VkViewport viewport{0, 0, static_cast<float>(size), static_cast<float>(size), 0, 1};
    const VkRect2D scissor{{0, 0}, {size, size}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
    vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pl.pipeline);
    vkCmdPushConstants(
        cmd, pl.layout,
        VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT | VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, 0,
        sizeof push, &push);
    vkCmdBeginQuery(cmd, pool, 0, 0);
    vkCmdDraw(cmd, 4, 1, 0, 0);
    vkCmdEndQuery(cmd, pool, 0);
    vkCmdEndRendering(cmd);
}

TEST_F(GpuTest, TessellatedPatchAtLevel8DrawsItsTrianglesAndMatchesTheGolden) {
    const vk::EnabledFeatures& f = m_ctx->features();
    if (!f.tessellation_shader || !f.fill_mode_non_solid || !f.pipeline_statistics_query) {
        GTEST_SKIP() << "device without tessellation, wireframe or pipeline statistics";
    }
    const std::uint32_t size = 128;
    const float level = 8.0f;
    scene::Camera cam;
    cam.pose = math::orbit(glm::vec3(0.0f), 20.0f, 35.0f, 3.2f);
    PatchPush push{cam.view_projection(1.0f), level, {}};

    render::PipelineLibrary library;
    const std::vector<render::ShaderStageSource> stages = {{"tess/flat_patch.vert", {}},
                                                           {"tess/flat_patch.tesc", {}},
                                                           {"tess/flat_patch.tese", {}},
                                                           {"tess/flat_patch.frag", {}}};
    render::PipelineKey key;
    key.program = render::program_id(stages);
    key.stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT |
                 VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    key.topology = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
    key.patch_control_points = 4;
    key.color_format = VK_FORMAT_R8G8B8A8_SRGB;
    key.depth_test = 0;
    key.depth_write = 0;
    key.cull = VK_CULL_MODE_NONE;
    key.polygon_mode = VK_POLYGON_MODE_LINE;
    auto entry =
        library.get(key, [&]() { return make_patch_pipeline(*m_ctx, *m_compiler, stages); });
    ASSERT_TRUE(entry.ok()) << entry.error().message;
    // Asked again, the library hands back the same pipeline.
    auto again = library.get(key, []() -> Result<render::PipelineEntry> {
        return make_error(ErrorCode::InvalidArgument, "built twice");
    });
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(*again, *entry);
    EXPECT_EQ(library.built(), 1u);

    auto target = vk::Image::create(
        *m_ctx,
        vk::ImageDesc::attachment(size, size, VK_FORMAT_R8G8B8A8_SRGB, VK_SAMPLE_COUNT_1_BIT),
        "patch target");
    ASSERT_TRUE(target.ok());
    auto readback =
        vk::Buffer::create(*m_ctx, vk::BufferDesc::readback(size * size * 4), "patch readback");
    ASSERT_TRUE(readback.ok());
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
    qi.queryCount = 1;
    qi.pipelineStatistics = VK_QUERY_PIPELINE_STATISTIC_CLIPPING_INVOCATIONS_BIT;
    VkQueryPool pool_handle = VK_NULL_HANDLE;
    VK_CHECK(vkCreateQueryPool(m_ctx->device(), &qi, nullptr, &pool_handle));
    const vk::UniqueQueryPool pool(m_ctx->device(), pool_handle);

    std::vector<Pass> passes;
    passes.push_back(
        {"patch",
         {{&*target, Access::ColorAttachment, 0, 1, 0, 1, 0, true}},
         [&](VkCommandBuffer cmd) { record_patch(cmd, *target, size, **entry, push, pool); }});
    passes.push_back({"readback", {{&*target, Access::TransferSrc}}, [&](VkCommandBuffer cmd) {
                          VkBufferImageCopy copy{};
                          copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
                          copy.imageExtent = {size, size, 1};
                          vkCmdCopyImageToBuffer(cmd, target->handle(),
                                                 VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                                 readback->handle(), 1, &copy);
                      }});
    auto run = vk::run_passes(*m_ctx, passes);
    ASSERT_TRUE(run.ok()) << run.error().message;

    std::uint64_t primitives = 0;
    ASSERT_EQ(
        vkGetQueryPoolResults(m_ctx->device(), pool, 0, 1, sizeof primitives, &primitives,
                              sizeof primitives, VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
        VK_SUCCESS);
    // A quad domain at inner and outer level 8: 8 x 8 cells of two triangles.
    EXPECT_EQ(primitives, 2u * 8u * 8u);

    image::Image picture(size, size, 4, image::PixelType::U8);
    readback->read(picture.data(), picture.size_bytes());
    // Lines are rasterised exactly alike run after run; 1/255 allows another CPU's rounding.
    expect_image_matches(picture, "passes/tess_patch_level8", {1.0f / 255.0f, 0.01});
}

// Records the clear of an 8x8 colour attachment (a pass that writes it and nothing else).
std::function<void(VkCommandBuffer)> clear_8x8(const vk::Image& image) {
    const VkImageView view = image.view();
    return [view](VkCommandBuffer cmd) {
        VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        color.imageView = view;
        color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
        info.renderArea = {{0, 0}, {8, 8}};
        info.layerCount = 1;
        info.colorAttachmentCount = 1;
        info.pColorAttachments = &color;
        vkCmdBeginRendering(cmd, &info);
        vkCmdEndRendering(cmd);
    };
}

TEST_F(GpuTest, BarriersComeFromDeclaredUses) {
    auto image = vk::Image::create(
        *m_ctx, vk::ImageDesc::attachment(8, 8, render::kHdrFormat, VK_SAMPLE_COUNT_1_BIT), "x");
    ASSERT_TRUE(image.ok());
    const auto nothing = [](VkCommandBuffer) {};
    const auto clear = clear_8x8(*image);
    const vk::Image* x = &*image;
    const std::vector<Pass> passes = {
        {"clear", {{x, Access::ColorAttachment, 0, 1, 0, 1, 0, true}}, clear},
        {"read in a fragment shader", {{x, Access::Sampled}}, nothing},
        {"read again in a fragment shader", {{x, Access::Sampled}}, nothing},
        {"read in a compute shader",
         {{x, Access::Sampled, 0, 1, 0, 1, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT}},
         nothing},
        {"copy", {{x, Access::TransferSrc}}, nothing},
        {"draw over it", {{x, Access::ColorAttachment, 0, 1, 0, 1, 0, true}}, clear},
    };
    auto run = vk::run_passes(*m_ctx, passes);
    ASSERT_TRUE(run.ok()) << run.error().message;
    // clear: 1; first read: 1 (layout, after a write); second read: none; compute read: 1
    // (a stage the last barrier did not reach); copy: 1 (layout); draw: 1 (write after reads).
    EXPECT_EQ(run->barriers, 5u);
}

// An image carries its state from one submit to the next: a read in a later pass list waits
// for the write of an earlier one and changes the layout once; a further read needs nothing.
TEST_F(GpuTest, ImageStatesCarryAcrossSubmits) {
    auto image = vk::Image::create(
        *m_ctx, vk::ImageDesc::attachment(8, 8, render::kHdrFormat, VK_SAMPLE_COUNT_1_BIT), "x");
    ASSERT_TRUE(image.ok());
    const vk::Image* x = &*image;
    const auto clear = clear_8x8(*x);
    const Pass write{"clear", {{x, Access::ColorAttachment, 0, 1, 0, 1, 0, true}}, clear};
    const Pass read{"read", {{x, Access::Sampled}}, [](VkCommandBuffer) {}};
    auto first = vk::run_passes(*m_ctx, std::span(&write, 1));
    ASSERT_TRUE(first.ok()) << first.error().message;
    EXPECT_EQ(first->barriers, 1u);
    EXPECT_EQ(x->states()[0].layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    EXPECT_TRUE(x->states()[0].pending_write);
    auto second = vk::run_passes(*m_ctx, std::span(&read, 1));
    ASSERT_TRUE(second.ok()) << second.error().message;
    EXPECT_EQ(second->barriers, 1u);
    EXPECT_EQ(x->states()[0].layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    auto third = vk::run_passes(*m_ctx, std::span(&read, 1));
    ASSERT_TRUE(third.ok()) << third.error().message;
    EXPECT_EQ(third->barriers, 0u);
}

// A frame: its passes in one submit, a read declared by the name a producer published,
// its views at consecutive frame-block indices, and its figures filled in once it ran.
TEST_F(GpuTest, FrameRunsItsPassesInOneSubmitAndReadsByName) {
    auto image = vk::Image::create(
        *m_ctx, vk::ImageDesc::attachment(8, 8, render::kHdrFormat, VK_SAMPLE_COUNT_1_BIT), "x");
    ASSERT_TRUE(image.ok());
    std::vector<std::size_t> done;
    bool undone = false;
    {
        render::Frame frame;
        const std::array<render::View, 6> six{};
        render::View camera;
        camera.name = "camera";
        EXPECT_EQ(frame.add_views(six), 0u);
        EXPECT_EQ(frame.add_views(std::span(&camera, 1)), 6u);
        EXPECT_EQ(frame.view_count(), 7u);
        EXPECT_EQ(frame.view(6).name, "camera");
        frame.publish("x", *image);
        EXPECT_EQ(frame.find("x"), &*image);
        EXPECT_EQ(frame.find("y"), nullptr);
        EXPECT_EQ(frame.add({"clear",
                             {{&*image, Access::ColorAttachment, 0, 1, 0, 1, 0, true}},
                             clear_8x8(*image)}),
                  0u);
        Pass read{"read", {}, [](VkCommandBuffer) {}};
        frame.read(read, "x");
        ASSERT_EQ(read.images.size(), 1u);
        EXPECT_EQ(read.images[0].image, &*image);
        EXPECT_EQ(read.images[0].access, Access::Sampled);
        EXPECT_EQ(frame.add(std::move(read)), 1u);
        frame.on_done([&done](const vk::PassRun& run) { done.push_back(run.timings.size()); });
        frame.on_undo([&undone] { undone = true; });
        auto run = frame.run(*m_ctx);
        ASSERT_TRUE(run.ok()) << run.error().message;
        EXPECT_EQ(run->timings.size(), 2u);
        EXPECT_EQ(run->barriers, 2u) << "to the attachment, then to sampling";
        EXPECT_EQ(done, std::vector<std::size_t>{2});
        if (run->timings[0].gpu_ms && run->timings[1].gpu_ms) {
            EXPECT_DOUBLE_EQ(*render::Frame::gpu_ms(*run, 0, 2),
                             *run->timings[0].gpu_ms + *run->timings[1].gpu_ms);
        }
    }
    EXPECT_FALSE(undone) << "the frame ran";
    EXPECT_EQ(image->states()[0].layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

// A frame dropped before it ran (an error after a producer recorded its passes) undoes
// what the producers registered, latest first, and touches no image.
TEST_F(GpuTest, AFrameThatDoesNotRunUndoesWhatItRecorded) {
    auto image = vk::Image::create(
        *m_ctx, vk::ImageDesc::attachment(8, 8, render::kHdrFormat, VK_SAMPLE_COUNT_1_BIT), "x");
    ASSERT_TRUE(image.ok());
    std::vector<int> undone;
    bool done = false;
    {
        render::Frame frame;
        frame.add({"clear",
                   {{&*image, Access::ColorAttachment, 0, 1, 0, 1, 0, true}},
                   clear_8x8(*image)});
        frame.on_undo([&undone] { undone.push_back(1); });
        frame.on_undo([&undone] { undone.push_back(2); });
        frame.on_done([&done](const vk::PassRun&) { done = true; });
    }
    EXPECT_EQ(undone, (std::vector<int>{2, 1}));
    EXPECT_FALSE(done);
    EXPECT_EQ(image->states()[0].layout, VK_IMAGE_LAYOUT_UNDEFINED);
}

// An upload (its copy and blits, passes with derived barriers) leaves every level ready to
// sample: a later read needs no barrier.
TEST_F(GpuTest, UploadedChainsEndReadyToSample) {
    image::Image pixels(64, 32, 4, image::PixelType::U8);
    auto tex = vk::upload_texture(*m_ctx, pixels, image::TexelFormat::Rgba8Unorm, true, "chain",
                                  vk::MipSource::Blit);
    ASSERT_TRUE(tex.ok()) << tex.error().message;
    ASSERT_EQ(tex->mip_path, vk::MipPath::Blit);
    for (const vk::SubresourceState& s : tex->image.states()) {
        EXPECT_EQ(s.layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
        EXPECT_FALSE(s.pending_write);
    }
    const Pass read{"read", {{&tex->image, Access::Sampled}}, [](VkCommandBuffer) {}};
    auto run = vk::run_passes(*m_ctx, std::span(&read, 1));
    ASSERT_TRUE(run.ok()) << run.error().message;
    EXPECT_EQ(run->barriers, 0u);
}

TEST_F(GpuTest, APreparedSceneRendersAgainWithoutUploadsOrNewPipelines) {
    auto s = scene::make_builtin_scene("sphere");
    ASSERT_TRUE(s.ok());
    auto prepared = m_renderer->prepare(*s);
    ASSERT_TRUE(prepared.ok()) << prepared.error().message;
    const auto first = m_renderer->render(**prepared, settings_256());
    ASSERT_TRUE(first.ok()) << first.error().message;
    EXPECT_EQ(first->stats.pipelines_built, 2u);  // lit + tonemap
    EXPECT_FALSE(first->stats.scene_uploaded);
    const std::uint64_t allocations = m_ctx->allocator().stats().total_allocations;
    const auto second = m_renderer->render(**prepared, settings_256());
    ASSERT_TRUE(second.ok()) << second.error().message;
    EXPECT_EQ(second->stats.pipelines_built, 0u);
    EXPECT_TRUE(second->stats.variants.empty()) << "no shader module made";
    EXPECT_EQ(m_ctx->allocator().stats().total_allocations, allocations)
        << "no buffer or image made: target, readback and uploads are reused";
    EXPECT_EQ(first->ldr, second->ldr);
    EXPECT_EQ(first->hdr, second->hdr);
    // Another camera is another view of the same upload; MSAA 4 needs its own scene
    // pipeline and the tonemap variant that resolves the samples in display space.
    render::RenderSettings other = settings_256();
    other.msaa = 4;
    scene::Camera cam = s->camera;
    cam.pose = math::orbit(glm::vec3(0.0f), 90.0f, 10.0f, 3.0f);
    other.camera = cam;
    const auto third = m_renderer->render(**prepared, other);
    ASSERT_TRUE(third.ok()) << third.error().message;
    EXPECT_EQ(third->stats.pipelines_built, 2u);
    EXPECT_NE(third->ldr, first->ldr);
    // Pass timings name each pass of the list.
    ASSERT_EQ(third->stats.passes.size(), 3u);
    EXPECT_EQ(third->stats.passes[0].name, "scene");
    EXPECT_EQ(third->stats.passes[1].name, "tonemap");
    EXPECT_EQ(third->stats.passes[2].name, "readback");
}

}  // namespace
}  // namespace texel::test
