// The draws of a view: material descriptor sets, the draw list (opaque, skybox, blended
// back to front) and the recording of a scene pass.
#include <algorithm>
#include <cstring>
#include <set>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "render/displacement_module.hpp"
#include "render/renderer_impl.hpp"
#include "vk/context.hpp"

namespace texel::render {

Result<VkDescriptorSet> Renderer::Impl::material_set(PreparedScene& p, int material,
                                                     const ShaderVariant& features,
                                                     const PipelineEntry& pipeline) {
    VkDescriptorSet& set = p.material_sets[{material, features}];
    if (set != VK_NULL_HANDLE) {
        return set;  // every pipeline with these features has a compatible set 1 layout
    }
    const scene::Material& m = p.scene->materials[material];
    set = p.descriptors.allocate(pipeline.set_layouts[0]);
    vk::DescriptorWriter w(set);
    w.uniform(kMaterialUniformBinding, p.gpu.material_uniforms.handle(),
              material * p.gpu.material_stride, sizeof(MaterialUniforms));
    if (features.has(kFeatureRipmap)) {
        w.storage_buffer(kRipmapTableBinding, p.gpu.ripmap_tables->handle());
    }
    for (const scene::TextureSlotInfo& mt : scene::kSlots) {
        if (features.has(slot_texture_feature(mt.slot))) {
            const int index = m.texture(mt.slot);
            if (index < 0 || !p.gpu.textures[index]) {
                return make_error(ErrorCode::InvalidArgument,
                                  "scene " + p.scene->name + ": material " +
                                      std::to_string(material) + " samples " + mt.name +
                                      " from a texture that was not uploaded");
            }
            const GpuTexture& t = *p.gpu.textures[index];
            w.sampled(mt.binding, t.texture->image.view(), t.sampler);
        }
    }
    if (features.has(kFeatureHeight)) {
        const int index = m.height_texture;
        if (index < 0 || !p.gpu.textures[index]) {
            return make_error(ErrorCode::InvalidArgument,
                              "scene " + p.scene->name + ": material " + std::to_string(material) +
                                  " reads a height texture that was not uploaded");
        }
        const GpuTexture& t = *p.gpu.textures[index];
        w.sampled(kHeightBinding, t.texture->image.view(), t.sampler);
    }
    w.update(ctx.device());
    return set;
}

namespace {
// Each run of consecutive sets in one bind: the view's frame set (set 0, the only one with a
// dynamic offset) leads the first, so a draw binds as few times as its set numbers allow.
void bind_draw_sets(VkCommandBuffer cmd, VkPipelineLayout layout, VkDescriptorSet frame_set,
                    std::uint32_t frame_offset, std::array<VkDescriptorSet, kDrawSetCount> sets) {
    sets[kFrameSet] = frame_set;
    for (std::uint32_t first = kFrameSet; first < kDrawSetCount;) {
        if (!sets[first]) {
            ++first;
            continue;
        }
        std::uint32_t end = first;
        while (end < kDrawSetCount && sets[end]) {
            ++end;
        }
        const bool with_frame = first == kFrameSet;
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, first, end - first,
                                &sets[first], with_frame ? 1 : 0,
                                with_frame ? &frame_offset : nullptr);
        first = end;
    }
}
}  // namespace

Result<std::vector<Draw>> Renderer::Impl::draw_list(PreparedScene& p, const View& view,
                                                    DebugView debug_view,
                                                    const EnvironmentBinding* env,
                                                    RenderStats& stats) {
    const scene::Scene& scene = *p.scene;
    // Opaque and masked instances as the scene lists them, then blended ones from the
    // farthest to the nearest (view depth of their bounds' centre; ties keep the scene
    // order, so the order is deterministic).
    std::vector<Draw> draws;
    std::vector<std::pair<float, Draw>> blended;
    std::set<std::string> used;
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        if (env && i < env->skip.size() && env->skip[i]) {
            continue;
        }
        const scene::Instance& inst = scene.instances[i];
        ShaderVariant features = instance_features(scene, inst, debug_view);
        auto technique_sets = techniques->bind_draw(p, env, i, features, stats);
        TEXEL_TRY(technique_sets);
        const char* env_define = technique_sets->env_define;
        auto pipeline = scene_pipeline(features, env_define, view, stats);
        TEXEL_TRY(pipeline);
        auto set = material_set(p, inst.material, features, **pipeline);
        TEXEL_TRY(set);
        const std::string label =
            feature_label(features) + (*env_define ? std::string("+") + env_define : "");
        if (used.insert(label).second) {
            stats.pipeline_features.push_back(label);
        }
        Draw draw{i, *pipeline, features};
        draw.sets[kMaterialSet] = *set;
        draw.sets[kEnvironmentSet] = technique_sets->environment;
        draw.sets[kIblSet] = technique_sets->ibl;
        draw.sets[kLightsSet] = technique_sets->lights;
        if (!features.has(kFeatureAlphaBlend)) {
            draws.push_back(draw);
            continue;
        }
        const glm::vec3 centre = inst.transform * glm::vec4(p.mesh_centres[inst.mesh], 1.0f);
        blended.emplace_back(-view.depth_of(centre), draw);  // farther first
    }
    std::stable_sort(blended.begin(), blended.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    // The skybox fills what the opaque draws left at the far plane; blended surfaces go
    // over it.
    if (env && env->skybox_set) {
        auto sky = techniques->environment.skybox_pipeline(view, stats);
        TEXEL_TRY(sky);
        Draw sky_draw{kSkyboxDraw, *sky, ShaderVariant{}};
        sky_draw.sets[kMaterialSet] = env->skybox_set;
        draws.push_back(sky_draw);
    }
    for (const auto& [depth, draw] : blended) {
        draws.push_back(draw);
    }
    stats.pipelines = static_cast<std::uint32_t>(used.size());
    stats.draws = static_cast<std::uint32_t>(draws.size()) - (env && env->skybox_set ? 1 : 0);
    stats.blended_draws = static_cast<std::uint32_t>(blended.size());
    return draws;
}

namespace {

// The model matrix and its inverse transpose, whose unused corner carries the mirroring
// sign (a mirrored instance reverses the tangent frame's handedness: shaders/basic/lit.vert)
// and, for triplanar draws, whose last column and row carry the mesh's box, which no mat3
// of it reads.
DrawPush draw_push(const scene::Instance& inst, bool mirrored, bool triplanar,
                   const GpuMesh& mesh) {
    DrawPush push{inst.transform, glm::mat4(glm::inverseTranspose(glm::mat3(inst.transform)))};
    push.normal_matrix[3][3] = mirrored ? -1.0f : 1.0f;
    if (triplanar) {
        for (int i = 0; i < 3; ++i) {
            push.normal_matrix[3][i] = mesh.box_centre[i];
            push.normal_matrix[i][3] = mesh.box_inverse_half[i];
        }
    }
    return push;
}

}  // namespace

void Renderer::Impl::record_scene_pass(VkCommandBuffer cmd, const PreparedScene& p,
                                       const View& view, std::uint32_t view_index,
                                       const SceneTarget& target,
                                       const std::vector<Draw>& draws) const {
    const scene::Scene& scene = *p.scene;
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = target.color;
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    color.storeOp = target.resolve && !target.keep_samples ? VK_ATTACHMENT_STORE_OP_DONT_CARE
                                                           : VK_ATTACHMENT_STORE_OP_STORE;
    std::memcpy(color.clearValue.color.float32, glm::value_ptr(target.clear), sizeof(float) * 4);
    if (target.resolve) {
        color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
        color.resolveImageView = target.resolve;
        color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    }
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = target.depth;
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    depth.clearValue.depthStencil = {1.0f, 0};
    const VkRect2D scissor{{0, 0}, view.extent};
    VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = scissor;
    rendering.layerCount = 1;
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachments = &color;
    rendering.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &rendering);
    const VkViewport viewport = full_viewport(view.extent);
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    const auto frame_offset = static_cast<std::uint32_t>(view_index * frame_stride);
    const bool view_mirrored = view.mirrored();
    for (const Draw& d : draws) {
        const PipelineEntry& pl = *d.pipeline;
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pl.pipeline);
        bind_draw_sets(cmd, pl.layout, frame_set, frame_offset, d.sets);
        if (d.instance == kSkyboxDraw) {
            vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
            vkCmdDraw(cmd, 3, 1, 0, 0);
            continue;
        }
        const scene::Instance& inst = scene.instances[d.instance];
        const GpuMesh& mesh = *p.gpu.meshes[inst.mesh];
        // A mirroring transform reverses the winding of every triangle; so does a mirrored
        // view.
        const bool mirrored = glm::determinant(glm::mat3(inst.transform)) < 0.0f;
        vkCmdSetFrontFace(cmd, mirrored != view_mirrored ? VK_FRONT_FACE_CLOCKWISE
                                                         : VK_FRONT_FACE_COUNTER_CLOCKWISE);
        vkCmdSetCullMode(cmd, scene.materials[inst.material].double_sided ? VK_CULL_MODE_NONE
                                                                          : VK_CULL_MODE_BACK_BIT);
        const DrawPush push = draw_push(inst, mirrored, d.features.has(kFeatureTriplanar), mesh);
        vkCmdPushConstants(cmd, pl.layout,
                           VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof push, &push);
        const VkDeviceSize offset = 0;
        const VkBuffer vb = mesh.vertices.handle();
        vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
        for (std::size_t k = 0; k < kVertexStreamCount; ++k) {
            const VertexStream& v = kVertexStreams[k];
            if (d.features.has(v.feature) && mesh.streams[k]) {
                const VkBuffer b = mesh.streams[k]->handle();
                vkCmdBindVertexBuffers(cmd, v.binding, 1, &b, &offset);
            }
        }
        vkCmdBindIndexBuffer(cmd, mesh.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
        if (d.features.has(kFeatureDisplacement) && mesh.displacement_weights) {
            displacement::record_draws(cmd, mesh, scene.materials[inst.material]);
            continue;
        }
        vkCmdDrawIndexed(cmd, mesh.index_count, 1, 0, 0, 0);
    }
    vkCmdEndRendering(cmd);
}

Status Renderer::Impl::cube_view_passes(Frame& frame, PreparedScene& p,
                                        const std::array<View, 6>& views, DebugView debug_view,
                                        const EnvironmentBinding* env, const vk::Image& color,
                                        const vk::Image& depth, std::string_view name,
                                        RenderStats& stats) {
    auto& draws = frame.keep(std::array<std::vector<Draw>, 6>{});
    for (std::uint32_t f = 0; f < 6; ++f) {
        auto list = draw_list(p, views[f], debug_view, env, stats);
        TEXEL_TRY(list);
        draws[f] = std::move(*list);
    }
    const std::uint32_t first_view = frame.add_views(views);
    for (std::uint32_t f = 0; f < 6; ++f) {
        SceneTarget t;
        t.color = color.level_view(0, f);
        t.depth = depth.level_view(0, f);
        t.clear = p.scene->background;
        vk::Pass pass{std::string(name) + " " + cube_face_name(f),
                      {{&color, vk::Access::ColorAttachment, 0, 1, f, 1},
                       {&depth, vk::Access::DepthAttachment, 0, 1, f, 1}},
                      [this, &p, &frame, &draws, first_view, f, t](VkCommandBuffer cmd) {
                          record_scene_pass(cmd, p, frame.view(first_view + f), first_view + f, t,
                                            draws[f]);
                      }};
        for (vk::ImageUse& use : pass.images) {
            use.discard = true;  // cleared by the pass
        }
        techniques->declare_reads(frame, p, env, pass);
        frame.add(std::move(pass));
    }
    return ok_status();
}

}  // namespace texel::render
