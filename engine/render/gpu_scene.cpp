#include "render/gpu_scene.hpp"

#include "scene/displacement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "core/timer.hpp"
#include "image/bc7.hpp"
#include "image/mip.hpp"
#include "image/pyramid.hpp"
#include "image/ripmap.hpp"
#include "render/material_features.hpp"
#include "vk/context.hpp"
#include "vk/uploads.hpp"

namespace texel::render {

const VertexStream kVertexStreams[kVertexStreamCount] = {
    {kTangentFeatures, 1, 3, sizeof(glm::vec4), VK_FORMAT_R32G32B32A32_SFLOAT,
     "tangent (for its normal-mapped material)",
     [](const scene::Mesh& m) {
         return std::pair<const void*, std::size_t>(m.tangents.data(), m.tangents.size());
     }},
    {kFeatureVertexColor, 2, 4, sizeof(glm::vec4), VK_FORMAT_R32G32B32A32_SFLOAT, "vertex colour",
     [](const scene::Mesh& m) {
         return std::pair<const void*, std::size_t>(m.colors.data(), m.colors.size());
     }},
    {kFeatureUv1, 3, 5, sizeof(glm::vec2), VK_FORMAT_R32G32_SFLOAT, "TEXCOORD_1 coordinate",
     [](const scene::Mesh& m) {
         return std::pair<const void*, std::size_t>(m.uv1.data(), m.uv1.size());
     }},
};

namespace {

image::RipEdge rip_edge(scene::Wrap w) {
    switch (w) {
        case scene::Wrap::Repeat:
            return image::RipEdge::Repeat;
        case scene::Wrap::ClampToBorder:
            return image::RipEdge::Border;
        case scene::Wrap::MirroredRepeat:
        case scene::Wrap::ClampToEdge:
        case scene::Wrap::MirrorClampToEdge:
            return image::RipEdge::Edge;
    }
    return image::RipEdge::Repeat;
}

// The wrap modes of shaders/include/ripmap.glsl (kRip*) are scene::Wrap's values.
static_assert(static_cast<int>(scene::Wrap::Repeat) == 0 &&
              static_cast<int>(scene::Wrap::MirroredRepeat) == 1 &&
              static_cast<int>(scene::Wrap::ClampToEdge) == 2 &&
              static_cast<int>(scene::Wrap::ClampToBorder) == 3 &&
              static_cast<int>(scene::Wrap::MirrorClampToEdge) == 4);
std::int32_t rip_wrap(scene::Wrap w) {
    return static_cast<std::int32_t>(w);
}

glm::vec4 border_color(const scene::Sampler& s) {
    switch (s.border) {
        case scene::Border::TransparentBlack:
            return glm::vec4(0.0f);
        case scene::Border::OpaqueBlack:
            return glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
        case scene::Border::OpaqueWhite:
            return glm::vec4(1.0f);
        case scene::Border::Custom:
            return s.border_color;
    }
    return glm::vec4(0.0f);
}

// The atlas of every kept rip-map level with its wrap gutters (no mip chain: the shader
// picks levels itself), sampled bilinearly with clamping, and its level table.
Result<GpuTexture> upload_ripmap(vk::Uploads& batch, vk::SamplerCache& samplers,
                                 const scene::Texture& t, RipTable* table) {
    vk::Context& ctx = batch.context();
    const std::uint32_t limit = scene::ripmap_ratio_limit(t.sampler.ripmap);
    image::RipEdges edges;
    edges.s = rip_edge(t.sampler.wrap_s);
    edges.t = rip_edge(t.sampler.wrap_t);
    const glm::vec4 border = border_color(t.sampler);
    for (int c = 0; c < 4; ++c) {
        edges.border[c] = border[c];
    }
    const image::RipAtlasExtent extent =
        image::ripmap_atlas_extent(t.pixels.width(), t.pixels.height(), limit);
    const std::uint32_t max_side = ctx.limits().maxImageDimension2D;
    if (extent.width > max_side || extent.height > max_side) {
        return make_error(ErrorCode::Unsupported,
                          "texture \"" + t.name + "\": its rip-map atlas would be " +
                              std::to_string(extent.width) + "x" + std::to_string(extent.height) +
                              ", above the device's maxImageDimension2D of " +
                              std::to_string(max_side));
    }
    const image::RipMap rip = image::build_ripmap(t.pixels, image::is_srgb(t.format), limit, edges);
    if (rip.levels_x > kMaxRipLevels || rip.levels_y > kMaxRipLevels) {
        return make_error(ErrorCode::Unsupported,
                          "texture \"" + t.name + "\": rip-maps hold at most " +
                              std::to_string(kMaxRipLevels) + " levels per axis");
    }
    auto tex =
        vk::upload_texture(batch, rip.atlas, t.format, false, "rip-map atlas \"" + t.name + "\"");
    TEXEL_TRY(tex);
    vk::SamplerKey key;
    key.mag_filter = key.min_filter = VK_FILTER_LINEAR;
    key.mipmap_mode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    key.address_u = key.address_v = key.address_w = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    key.max_lod = 0.0f;
    auto sampler = samplers.get(key);
    TEXEL_TRY(sampler);
    *table = RipTable{};
    table->info[0] = static_cast<std::int32_t>(rip.levels_x);
    table->info[1] = static_cast<std::int32_t>(rip.levels_y);
    table->info[2] = static_cast<std::int32_t>(limit);
    table->wrap[0] = rip_wrap(t.sampler.wrap_s);
    table->wrap[1] = rip_wrap(t.sampler.wrap_t);
    table->sizes[0] = static_cast<float>(rip.atlas.width());
    table->sizes[1] = static_cast<float>(rip.atlas.height());
    table->sizes[2] = static_cast<float>(t.pixels.width());
    table->sizes[3] = static_cast<float>(t.pixels.height());
    for (std::uint32_t j = 0; j < rip.levels_y; ++j) {
        for (std::uint32_t i = 0; i < rip.levels_x; ++i) {
            const image::RipLevel& l = rip.level(i, j);
            float* r = table->rects[j * rip.levels_x + i];
            r[0] = static_cast<float>(l.x);
            r[1] = static_cast<float>(l.y);
            r[2] = static_cast<float>(l.width);
            r[3] = static_cast<float>(l.height);
        }
    }
    return GpuTexture{std::move(*tex), *sampler};
}

}  // namespace

MaterialUniforms material_uniforms(const scene::Material& m,
                                   const std::vector<scene::Texture>& textures,
                                   const std::function<int(int)>& ripmap_table) {
    MaterialUniforms u{};
    for (int i = 0; i < 4; ++i) {
        u.base_color[i] = m.base_color[i];
    }
    for (int i = 0; i < 3; ++i) {
        u.emissive[i] = m.emissive[i];
    }
    u.specular = m.specular;
    u.shininess = m.shininess;
    u.metallic = m.metallic;
    u.roughness = m.roughness;
    u.normal_scale = m.normal_scale;
    u.occlusion_strength = m.occlusion_strength;
    u.alpha_cutoff = m.alpha_cutoff;
    u.chrome = std::clamp(m.chrome, 0.0f, 1.0f);
    for (std::size_t i = 0; i < scene::kMaterialModuleCount; ++i) {
        scene::kMaterialModules[i].params(m, u.modules[i]);
    }
    u.surface[0] = std::isfinite(m.height_scale) ? m.height_scale : 0.0f;
    u.surface[1] = static_cast<float>(std::clamp(m.parallax_min_steps, 1u, 256u));
    u.surface[2] = static_cast<float>(std::clamp(m.parallax_max_steps, 1u, 256u));
    u.surface[3] = static_cast<float>(std::min(m.parallax_refine, 32u));
    if (m.surface == scene::Surface::Displacement) {
        u.surface[1] = std::isfinite(m.tess_pixels) ? std::max(m.tess_pixels, 0.25f) : 8.0f;
        u.surface[2] = static_cast<float>(std::clamp(m.tess_max_level, 1u, 64u));
    }
    for (int slot = 0; slot < scene::kSlotCount; ++slot) {
        const auto rows = m.texcoords[slot].rows();
        for (int r = 0; r < 2; ++r) {
            for (int c = 0; c < 3; ++c) {
                u.uv_transform[2 * slot + r][c] = rows[r][c];
            }
        }
        u.uv_transform[2 * slot][3] = static_cast<float>(m.texcoords[slot].set);
        const int tex = m.texture(static_cast<scene::TextureSlot>(slot));
        u.uv_transform[2 * slot + 1][3] =
            static_cast<float>(tex >= 0 ? std::max(ripmap_table(tex), 0) : 0);
        if (tex >= 0 && static_cast<std::size_t>(tex) < textures.size()) {
            const scene::Sampler& s = textures[tex].sampler;
            if (s.shader_filter == scene::ShaderFilter::Footprint) {
                u.footprint_taps[slot] = static_cast<float>(std::clamp(s.footprint_taps, 1u, 16u));
            }
        }
    }
    return u;
}

std::vector<int> sampled_textures(const scene::Material& m, const ShaderVariant& f) {
    std::vector<int> out;
    if (f.has(kFeatureHeight) && m.height_texture >= 0) {
        out.push_back(m.height_texture);
    }
    for (const scene::TextureSlotInfo& t : scene::kSlots) {
        if (f.has(slot_texture_feature(t.slot)) && m.texture(t.slot) >= 0) {
            out.push_back(m.texture(t.slot));
        }
    }
    return out;
}

namespace {

// BC7 encoding costs CPU time per texel (2048^2 with its chain took 237-562 ms here,
// docs/reports.md) and saves three quarters of the texture's device memory. Up to 4096^2
// texels at level 0 (1-2 s) it pays; a larger texture is uploaded as the decoded RGBA8,
// which the load already claimed against the memory budget, instead of spending half a
// minute (16384^2 with its chain: 33.8 s) before the first frame.
constexpr std::uint64_t kMaxBc7Texels = std::uint64_t{4096} * 4096;

bool bc7_pays(const scene::Texture& t) {
    return std::uint64_t{t.pixels.width()} * t.pixels.height() <= kMaxBc7Texels;
}

// A scene texture's upload: the chain the loader made on the CPU (Texture::mips) or, left
// to the device, blits; from `first_level` on, the levels above it left out (made on the
// CPU here when the loader made none).
Result<std::shared_ptr<vk::Texture>> upload_scene_texture(vk::Uploads& batch,
                                                          const scene::Texture& t, bool mipmapped,
                                                          std::uint32_t first_level,
                                                          double* transcode_ms) {
    const vk::Context& ctx = batch.context();
    const std::string name = "texture \"" + t.name + "\"";
    // A KTX2 file's BC blocks as they are: when the device samples the format, the upload
    // starts at level 0 and the file has every level the sampler may read.
    const VkFormat block_format = vk::vk_format(t.block_format);
    const std::size_t needed =
        mipmapped ? image::mip_level_count(t.pixels.width(), t.pixels.height()) : 1;
    if (!t.blocks.empty() && t.level == 0 && first_level == 0 && t.blocks.size() >= needed &&
        vk::can_sample(ctx, block_format)) {
        return vk::upload_blocks(batch, block_format, t.pixels.width(), t.pixels.height(),
                                 std::span(t.blocks.data(), needed), name);
    }
    // Basis Universal: every level the sampler may read encoded as BC7, where the device
    // samples it and it pays; UASTC levels from the file with each block's structure as
    // the hint.
    const VkFormat bc7 =
        image::is_srgb(t.format) ? VK_FORMAT_BC7_SRGB_BLOCK : VK_FORMAT_BC7_UNORM_BLOCK;
    if (t.transcode_bc7 && t.level == 0 && first_level == 0 && bc7_pays(t) &&
        t.pixels.type() == image::PixelType::U8 && t.pixels.channels() == 4 &&
        vk::can_sample(ctx, bc7)) {
        const Timer timer;
        std::vector<image::Image> chain;
        if (mipmapped && t.mips.size() + 1 < needed) {
            chain = image::build_mips(t.pixels, image::is_srgb(t.format));
        }
        const std::vector<image::Image>& mips = chain.empty() ? t.mips : chain;
        std::vector<std::vector<unsigned char>> levels;
        for (std::size_t l = 0; l < needed; ++l) {
            const image::Image& level = l == 0 ? t.pixels : mips[l - 1];
            levels.push_back(image::encode_bc7(
                reinterpret_cast<const std::uint8_t*>(level.data()), level.width(), level.height(),
                (l == 0 || chain.empty()) && l < t.bc7_hints.size()  // the file's own levels
                    ? std::span<const image::Bc7Hint>(t.bc7_hints[l])
                    : std::span<const image::Bc7Hint>()));
        }
        *transcode_ms = timer.elapsed_ms();
        return vk::upload_blocks(batch, bc7, t.pixels.width(), t.pixels.height(), levels, name);
    }
    if (!mipmapped) {
        return vk::upload_texture(batch, t.pixels, t.format, false, name);
    }
    std::vector<image::Image> made;
    const std::vector<image::Image>* mips = &t.mips;
    if (mips->empty() && first_level > t.level) {
        made = image::build_mips(t.pixels, image::is_srgb(t.format));
        mips = &made;
    }
    if (mips->empty()) {
        return vk::upload_texture(batch, t.pixels, t.format, true, name,
                                  t.device_mips ? vk::MipSource::Blit : vk::MipSource::Auto);
    }
    std::vector<const image::Image*> chain{&t.pixels};
    for (const image::Image& level : *mips) {
        chain.push_back(&level);
    }
    const std::size_t first =
        std::min<std::size_t>(first_level > t.level ? first_level - t.level : 0, chain.size() - 1);
    chain.erase(chain.begin(), chain.begin() + static_cast<std::ptrdiff_t>(first));
    return vk::upload_chain(batch, chain, t.format, name);
}

// What the scene's instances draw: meshes, the textures their variants sample, and the
// optional vertex streams each mesh is drawn with (only those some variant reads).
struct Drawn {
    std::set<int> meshes;
    std::set<int> textures;
    std::map<int, FeatureMask> stream_features;
};
Drawn drawn_parts(const scene::Scene& scene) {
    Drawn d;
    for (const scene::Instance& inst : scene.instances) {
        d.meshes.insert(inst.mesh);
        const ShaderVariant features = instance_features(scene, inst);
        d.stream_features[inst.mesh] |= features.flags & (kVertexFeatures | kFeatureDisplacement);
        for (int tex : sampled_textures(scene.materials[inst.material], features)) {
            d.textures.insert(tex);
        }
    }
    return d;
}

// Texture `i` as a rip-map atlas, its table appended to `tables`, counted in `g`.
Status add_ripmap(vk::Uploads& batch, vk::SamplerCache& samplers, const scene::Texture& t, int i,
                  std::vector<RipTable>& tables, GpuScene& g) {
    RipTable table;
    auto rip = upload_ripmap(batch, samplers, t, &table);
    TEXEL_TRY(rip);
    rip->ripmap_table = static_cast<int>(tables.size());
    tables.push_back(table);
    g.texture_bytes += rip->texture->total_bytes;
    g.texture_base_bytes += t.pixels.size_bytes();
    g.texture_list.push_back({t.name, t.pixels.width(), t.pixels.height(),
                              image::texel_format_name(t.format), rip->texture->total_bytes,
                              t.pixels.size_bytes(), "ripmap (cpu)"});
    g.textures[i] = std::move(*rip);
    ++g.texture_count;
    return ok_status();
}

// Mesh `i` on the GPU: its vertices and indices, and the optional streams `features`
// read; what it uploaded is added to `buffer_bytes`.
Result<GpuMesh> upload_mesh(vk::Uploads& batch, const scene::Mesh& mesh, int i,
                            FeatureMask features, VkDeviceSize& buffer_bytes) {
    if (mesh.vertices.empty() || mesh.indices.empty()) {
        return make_error(
            ErrorCode::InvalidArgument,
            "mesh " + std::to_string(i) + " (\"" + mesh.name + "\"): no vertices or indices");
    }
    GpuMesh gm;
    const VkDeviceSize vbytes = mesh.vertices.size() * sizeof(scene::Vertex);
    const VkDeviceSize ibytes = mesh.indices.size() * sizeof(std::uint32_t);
    auto vb = batch.buffer(mesh.vertices.data(), vbytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                           "mesh \"" + mesh.name + "\" vertices");
    TEXEL_TRY(vb);
    auto ib = batch.buffer(mesh.indices.data(), ibytes, VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                           "mesh \"" + mesh.name + "\" indices");
    TEXEL_TRY(ib);
    gm.vertices = std::move(*vb);
    gm.indices = std::move(*ib);
    // The optional per-vertex streams, each uploaded only when a drawn variant reads it.
    for (std::size_t k = 0; k < kVertexStreamCount; ++k) {
        const VertexStream& stream = kVertexStreams[k];
        if (!(features & stream.feature)) {
            continue;
        }
        const auto [values, count] = stream.values(mesh);
        if (count != mesh.vertices.size()) {
            return make_error(ErrorCode::InvalidArgument, "mesh " + std::to_string(i) + " (\"" +
                                                              mesh.name + "\"): needs one " +
                                                              stream.what + " per vertex");
        }
        const VkDeviceSize bytes = count * stream.stride;
        auto b = batch.buffer(values, bytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                              "mesh \"" + mesh.name + "\" " + stream.what);
        TEXEL_TRY(b);
        gm.streams[k] = std::move(*b);
        buffer_bytes += bytes;
    }
    if (features & kFeatureDisplacement) {
        const std::vector<glm::vec2> weights = scene::displacement_weights(mesh);
        const VkDeviceSize bytes = weights.size() * sizeof(glm::vec2);
        auto b = batch.buffer(weights.data(), bytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                              "mesh \"" + mesh.name + "\" displacement weights");
        TEXEL_TRY(b);
        gm.displacement_weights = std::move(*b);
        buffer_bytes += bytes;
    }
    gm.index_count = static_cast<std::uint32_t>(mesh.indices.size());
    if (features & kFeatureTriplanar) {
        // The box scene::fit_mapping fits: the mesh's bounds (a flat side kept above zero).
        glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (const scene::Vertex& v : mesh.vertices) {
            lo = glm::min(lo, v.position);
            hi = glm::max(hi, v.position);
        }
        gm.box_centre = (lo + hi) * 0.5f;
        gm.box_inverse_half = 1.0f / glm::max((hi - lo) * 0.5f, glm::vec3(1e-6f));
    }
    buffer_bytes += vbytes + ibytes;
    return gm;
}

// How texture `t` is held on the GPU, for --stats: its stored block format, a Basis
// Universal transcode, or its texel format.
std::string stored_format_text(const scene::Texture& t, const vk::Texture& tex,
                               double transcode_ms) {
    const bool as_blocks = t.block_format != image::BlockFormat::None &&
                           tex.image.desc().format == vk::vk_format(t.block_format);
    const VkFormat vk_format = tex.image.desc().format;
    std::string format = as_blocks ? t.block_format_name + " (as stored)"
                                   : std::string(image::texel_format_name(t.format));
    if (t.transcode_bc7 &&
        (vk_format == VK_FORMAT_BC7_SRGB_BLOCK || vk_format == VK_FORMAT_BC7_UNORM_BLOCK)) {
        char buf[96];
        std::snprintf(buf, sizeof buf, " (transcoded from Basis Universal, %.1f ms)", transcode_ms);
        format = std::string(vk_format == VK_FORMAT_BC7_SRGB_BLOCK ? "BC7_SRGB_BLOCK"
                                                                   : "BC7_UNORM_BLOCK") +
                 buf;
    } else if (t.transcode_bc7 && t.level == 0 && tex.image.desc().width == t.pixels.width() &&
               !bc7_pays(t)) {
        format +=
            " (Basis Universal as decoded: BC7 encoding is for textures of up to 4096x4096 "
            "texels)";
    }
    return format;
}

// The material uniform blocks, one per material at the device's offset alignment.
Status upload_materials(vk::Context& ctx, const scene::Scene& scene, GpuScene& g) {
    const VkDeviceSize align =
        std::max<VkDeviceSize>(ctx.limits().minUniformBufferOffsetAlignment, 16);
    g.material_stride = (sizeof(MaterialUniforms) + align - 1) / align * align;
    const VkDeviceSize material_bytes =
        g.material_stride * std::max<std::size_t>(scene.materials.size(), 1);
    auto ubo =
        vk::Buffer::create(ctx, vk::BufferDesc::uniform(material_bytes), "material uniforms");
    TEXEL_TRY(ubo);
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        const MaterialUniforms u = render::material_uniforms(
            scene.materials[i], scene.textures,
            [&](int tex) { return g.textures[tex] ? g.textures[tex]->ripmap_table : -1; });
        ubo->write(&u, sizeof u, i * g.material_stride);
    }
    g.material_uniforms = std::move(*ubo);
    g.buffer_bytes += material_bytes;
    return ok_status();
}

// What the users of each shared image (Texture::shared_key) need of it: mips if any
// samples them, and the finest level any reads.
struct ShareNeeds {
    std::map<std::string, bool> mips;
    std::map<std::string, std::uint32_t> first_level;
};
ShareNeeds share_needs(const scene::Scene& scene, const std::set<int>& used_textures) {
    ShareNeeds needs;
    for (int i : used_textures) {
        const scene::Texture& t = scene.textures[i];
        if (!t.shared_key.empty() && t.sampler.ripmap == scene::RipMap::None) {
            bool& need = needs.mips[t.shared_key];
            need = need || (t.mipmapped && t.sampler.mip != scene::MipFilter::None);
            auto [first, added] = needs.first_level.emplace(t.shared_key, t.first_level);
            first->second = std::min(first->second, t.first_level);
        }
    }
    return needs;
}

// The rip-map tables as one storage buffer (none without rip-maps).
Status upload_rip_tables(vk::Context& ctx, const std::vector<RipTable>& rip_tables, GpuScene& g) {
    if (rip_tables.empty()) {
        return ok_status();
    }
    const VkDeviceSize bytes = rip_tables.size() * sizeof(RipTable);
    auto buffer = vk::Buffer::create(ctx, vk::BufferDesc::storage(bytes, vk::MemoryUse::Upload),
                                     "rip-map tables");
    TEXEL_TRY(buffer);
    buffer->write(rip_tables.data(), bytes);
    g.ripmap_tables = std::move(*buffer);
    g.buffer_bytes += bytes;
    return ok_status();
}

// --stats' line of one uploaded texture.
TextureStats texture_line(const scene::Texture& t, const vk::Texture& tex, double transcode_ms) {
    const std::string format = stored_format_text(t, tex, transcode_ms);
    return {t.name,
            t.full_width ? t.full_width : t.pixels.width(),
            t.full_height ? t.full_height : t.pixels.height(),
            format,
            tex.total_bytes,
            tex.base_bytes,
            vk::mip_path_name(tex.mip_path),
            tex.staging_ms,
            tex.submit_ms,
            t.origin,
            tex.image.desc().width,
            tex.image.desc().height,
            t.levels_note};
}

// A texture's --stats line (at `line` in GpuScene::texture_list), finished once its
// batch ran.
struct PendingLine {
    std::size_t line = 0;
    std::shared_ptr<const vk::Texture> texture;
};

// The textures the draws sample (`used`), each image uploaded once however many samplers
// read it, with the rip-map tables; counted and listed in `g`, their lines in `pending`.
Status upload_textures(vk::Uploads& batch, vk::SamplerCache& samplers, const scene::Scene& scene,
                       const std::set<int>& used_textures, float default_anisotropy, GpuScene& g,
                       std::vector<PendingLine>& pending) {
    const vk::Context& ctx = batch.context();
    std::set<std::string> paths;
    std::map<std::string, std::shared_ptr<const vk::Texture>> shared;
    const ShareNeeds needs = share_needs(scene, used_textures);
    std::vector<RipTable> rip_tables;
    const float device_anisotropy =
        ctx.features().sampler_anisotropy ? ctx.features().max_anisotropy : 1.0f;
    for (int i : used_textures) {
        const scene::Texture& t = scene.textures[i];
        g.sampler_list.push_back(
            "\"" + t.name +
            "\": " + describe_sampler(t.sampler, default_anisotropy, device_anisotropy));
        if (t.pixels.channels() != 4 || t.pixels.type() != image::texel_pixel_type(t.format)) {
            return make_error(ErrorCode::InvalidArgument, "texture " + std::to_string(i) + " (\"" +
                                                              t.name +
                                                              "\"): pixels do not match format " +
                                                              image::texel_format_name(t.format));
        }
        if (t.sampler.ripmap != scene::RipMap::None) {
            TEXEL_TRY(add_ripmap(batch, samplers, t, i, rip_tables, g));
            paths.insert("ripmap (cpu)");
            continue;
        }
        // A sampler that never leaves level 0 needs no chain: leave it out (memory and time).
        const bool mips = t.mipmapped && t.sampler.mip != scene::MipFilter::None;
        auto sampler = samplers.get(sampler_key(t.sampler, default_anisotropy));
        TEXEL_TRY(sampler);
        // One image under several samplers is uploaded once (with mips if any user needs them).
        const std::string& key = t.shared_key;
        const bool need_mips = key.empty() ? mips : needs.mips.at(key);
        if (!key.empty()) {
            if (auto it = shared.find(key); it != shared.end()) {
                g.textures[i] = GpuTexture{it->second, *sampler};
                continue;
            }
        }
        double transcode_ms = 0.0;
        auto tex = upload_scene_texture(batch, t, need_mips,
                                        key.empty() ? t.first_level : needs.first_level.at(key),
                                        &transcode_ms);
        TEXEL_TRY(tex);
        g.texture_bytes += (*tex)->total_bytes;
        g.texture_base_bytes += (*tex)->base_bytes;
        paths.insert(vk::mip_path_name((*tex)->mip_path));
        pending.push_back({g.texture_list.size(), *tex});
        g.texture_list.push_back(texture_line(t, **tex, transcode_ms));
        std::shared_ptr<const vk::Texture> uploaded = std::move(*tex);
        if (!key.empty()) {
            shared[key] = uploaded;
        }
        g.textures[i] = GpuTexture{std::move(uploaded), *sampler};
        ++g.texture_count;
    }
    TEXEL_TRY(upload_rip_tables(batch.context(), rip_tables, g));
    for (const auto& p : paths) {
        g.mip_paths += (g.mip_paths.empty() ? "" : ", ") + p;
    }
    if (g.mip_paths.empty()) {
        g.mip_paths = "none";
    }

    return ok_status();
}

}  // namespace

Result<GpuScene> GpuScene::upload(vk::Context& ctx, vk::SamplerCache& samplers,
                                  const scene::Scene& scene, float default_anisotropy) {
    GpuScene g;
    g.meshes.resize(scene.meshes.size());
    g.textures.resize(scene.textures.size());

    const Drawn drawn = drawn_parts(scene);

    // Every upload in one batch: one submit where the staging bound allows.
    vk::Uploads batch(ctx);
    Timer timer;
    for (int i : drawn.meshes) {
        auto mesh =
            upload_mesh(batch, scene.meshes[i], i, drawn.stream_features.at(i), g.buffer_bytes);
        TEXEL_TRY(mesh);
        g.meshes[i] = std::move(*mesh);
    }
    g.mesh_upload_ms = timer.elapsed_ms();
    timer.reset();
    std::vector<PendingLine> pending;
    TEXEL_TRY(
        upload_textures(batch, samplers, scene, drawn.textures, default_anisotropy, g, pending));
    g.texture_upload_ms = timer.elapsed_ms();
    TEXEL_TRY(batch.submit());
    g.upload_submits = batch.submits();
    g.upload_submit_ms = batch.submit_ms();
    for (const PendingLine& p : pending) {
        g.texture_list[p.line].submit_ms = p.texture->submit_ms;
        g.mip_gpu_ms += p.texture->mip_gpu_ms.value_or(0.0);
    }
    TEXEL_TRY(upload_materials(ctx, scene, g));
    return g;
}

}  // namespace texel::render
