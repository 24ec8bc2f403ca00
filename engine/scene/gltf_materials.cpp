// glTF materials, textures and samplers; images decoded on all cores.
#include "scene/gltf_loader_internal.hpp"

#include <algorithm>
#include <cmath>

#include "core/log.hpp"
#include "core/parallel.hpp"
#include "image/codecs.hpp"
#include "image/image_io.hpp"
#include "image/ktx2.hpp"
#include "image/pyramid.hpp"
#include "image/texture_cache.hpp"

namespace texel::scene::gltf {
namespace {

Result<image::Image> decode_image(const std::vector<unsigned char>& bytes,
                                  const tinygltf::Image& img, std::uint32_t max_dimension,
                                  const std::string& where) {
    // PNG and JPEG are found by their signatures; anything else (glTF 2.0 allows only
    // those two, but files in the wild carry others) is handed to OpenImageIO by the
    // file's extension, else by the mime type.
    std::string ext = img.mimeType == "image/jpeg" ? ".jpg" : ".png";
    if (const std::string u = img.uri; !u.empty() && u.rfind("data:", 0) != 0) {
        const std::string e = std::filesystem::path(u).extension().string();
        if (!e.empty()) {
            ext = e;
        }
    }
    auto decoded = image::decode_image(bytes, ext, max_dimension, where, true);
    // A format texel does not read is already said so (Unsupported); a reader's failure on
    // a format glTF does not allow is told why the file may be at fault.
    if (!decoded && decoded.error().code != ErrorCode::InvalidArgument &&
        decoded.error().code != ErrorCode::Unsupported && !image::codecs::is_png(bytes) &&
        !image::codecs::is_jpeg(bytes)) {
        return make_error(
            decoded.error().code,
            decoded.error().message + " (it is neither PNG nor JPEG, the formats glTF 2.0 allows)");
    }
    return decoded;
}

}  // namespace

namespace {

Sampler map_sampler(const tinygltf::Model& model, int index) {
    Sampler s;
    s.default_filter = true;  // engine default: trilinear + the renderer's default anisotropy
    if (index < 0 || index >= static_cast<int>(model.samplers.size())) {
        return s;
    }
    const tinygltf::Sampler& g = model.samplers[index];
    auto wrap = [](int w) {
        switch (w) {
            case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
                return Wrap::ClampToEdge;
            case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
                return Wrap::MirroredRepeat;
            default:
                return Wrap::Repeat;
        }
    };
    s.wrap_s = wrap(g.wrapS);
    s.wrap_t = wrap(g.wrapT);
    if (g.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) {
        s.mag = Filter::Nearest;
    }
    // glTF's minFilter values; undefined keeps the engine default (trilinear + anisotropy).
    struct MinFilter {
        int gl;
        Filter min;
        MipFilter mip;
    };
    constexpr MinFilter kMinFilters[] = {
        {TINYGLTF_TEXTURE_FILTER_NEAREST, Filter::Nearest, MipFilter::None},
        {TINYGLTF_TEXTURE_FILTER_LINEAR, Filter::Linear, MipFilter::None},
        {TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST, Filter::Nearest, MipFilter::Nearest},
        {TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST, Filter::Linear, MipFilter::Nearest},
        {TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR, Filter::Nearest, MipFilter::Linear},
        {TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR, Filter::Linear, MipFilter::Linear},
    };
    for (const MinFilter& m : kMinFilters) {
        if (g.minFilter == m.gl) {
            s.min = m.min;
            s.mip = m.mip;
        }
    }
    // An explicit filter choice is honoured as written: no anisotropy added to it.
    if (g.minFilter != -1 || g.magFilter != -1) {
        s.default_filter = false;
    }
    return s;
}

}  // namespace

Result<int> Loader::texture(int index, image::TextureUsage usage, const std::string& element) {
    if (auto it = m_textures.find({index, usage}); it != m_textures.end()) {
        return it->second;
    }
    if (index < 0 || index >= static_cast<int>(m_model.textures.size())) {
        return error(element, "texture " + std::to_string(index) + " does not exist");
    }
    const tinygltf::Texture& t = m_model.textures[index];
    const std::string name = "textures[" + std::to_string(index) + "]";
    // EXT_texture_webp's image when the texture has one (texel reads WebP); `source` is
    // then only the fallback of viewers that do not.
    int source = t.source;
    if (auto webp = t.extensions.find("EXT_texture_webp");
        webp != t.extensions.end() && webp->second.Get("source").IsNumber()) {
        source = webp->second.Get("source").GetNumberAsInt();
    }
    // KHR_texture_basisu's KTX2 image likewise, unless texel cannot read it (a format or
    // scheme it refuses): then the plain source, when there is one, with a warning.
    if (auto basisu = t.extensions.find("KHR_texture_basisu");
        basisu != t.extensions.end() && basisu->second.Get("source").IsNumber()) {
        const int ktx = basisu->second.Get("source").GetNumberAsInt();
        const auto bytes = m_store.encoded.find(ktx);
        const std::string ktx_name = "images[" + std::to_string(ktx) + "]";
        const auto info = bytes == m_store.encoded.end()
                              ? Result<image::Ktx2Info>(make_error(ErrorCode::NotFound, ""))
                              : image::peek_ktx2(bytes->second, ktx_name);
        if (!info && info.error().code == ErrorCode::Unsupported && t.source >= 0) {
            log::warn(m_file + ": " + name +
                      ": texel does not read its KHR_texture_basisu image (" +
                      info.error().message + "); the fallback images[" + std::to_string(t.source) +
                      "] is used");
        } else {
            source = ktx;
        }
    }
    if (source < 0 || source >= static_cast<int>(m_model.images.size())) {
        return error(name, "source image " + std::to_string(source) + " does not exist");
    }
    const tinygltf::Image& gi = m_model.images[source];
    const std::string image_name =
        "images[" + std::to_string(source) + "]" + (gi.uri.empty() ? "" : " (" + gi.uri + ")");
    auto bytes = m_store.encoded.find(source);
    if (bytes == m_store.encoded.end()) {
        return error(image_name, "could not be read");
    }
    // Each (image, use) is decoded and prepared once; textures that share it under other
    // samplers copy the pixels and share the GPU upload (Texture::shared_key).
    const std::string key = "images[" + std::to_string(source) + "]/" +
                            (usage == image::TextureUsage::Color  ? "color"
                             : usage == image::TextureUsage::Data ? "data"
                                                                  : "hdr");
    // The pixels come later, from decode_images() (in parallel).
    Texture tex;
    const int id = static_cast<int>(m_scene.textures.size());
    if (auto done = m_prepared.find(key); done != m_prepared.end()) {
        m_copies.emplace_back(id, done->second);
    } else {
        m_jobs.push_back({id, source, usage, image_name});
        m_prepared[key] = id;
    }
    tex.shared_key = key;
    tex.name = gi.uri.empty() ? (gi.name.empty() ? name : gi.name) : gi.uri;
    tex.sampler = map_sampler(m_model, t.sampler);
    m_scene.textures.push_back(std::move(tex));
    m_textures[{index, usage}] = id;
    return id;
}

namespace {

// A scene texture given its levels (the first of them its pixels) and where they came from.
void keep_levels(Texture& tex, image::TextureLevels&& levels, const std::string& origin) {
    tex.format = levels.format;
    tex.level = levels.first_level;
    tex.full_width = levels.full_width;
    tex.full_height = levels.full_height;
    tex.pixels = std::move(levels.levels[0]);
    tex.mips.assign(std::make_move_iterator(levels.levels.begin() + 1),
                    std::make_move_iterator(levels.levels.end()));
    tex.origin = origin;
}

// A KTX2 file's blocks as stored (sampled as they are where the device can) and its BC7
// transcoding hints.
void keep_blocks(Texture& tex, image::PreparedLevels& ktx) {
    tex.blocks = std::move(ktx.blocks);
    tex.block_format = ktx.block_format;
    tex.block_format_name = ktx.block_format_name;
    tex.bc7_hints = std::move(ktx.bc7_hints);
}

// Everything a texture's pixels decide, from the one it shares them with.
void share_pixels(Texture& copy, const Texture& from) {
    copy.pixels = from.pixels;
    copy.mips = from.mips;
    copy.blocks = from.blocks;
    copy.block_format = from.block_format;
    copy.block_format_name = from.block_format_name;
    copy.transcode_bc7 = from.transcode_bc7;
    copy.bc7_hints = from.bc7_hints;
    copy.format = from.format;
    copy.origin = from.origin;
    copy.level = from.level;
    copy.full_width = from.full_width;
    copy.full_height = from.full_height;
}

}  // namespace

Status Loader::claim_decoded_images() const {
    for (const DecodeJob& job : m_jobs) {
        const auto size = image::codecs::peek_size(m_store.encoded.at(job.source));
        if (!size) {
            continue;  // not PNG, JPEG or WebP: the decoder checks its sides
        }
        // KTX2: every layer and face of its levels is decompressed when the file is read.
        TEXEL_TRY(
            claim(image::codecs::decoded_claim(*size, m_options.cpu_mips), job.image_name,
                  "its " + std::to_string(size->width) + "x" + std::to_string(size->height) +
                      " texels decoded" +
                      (size->images > 1 ? " (" + std::to_string(size->images) + " layers and faces)"
                                        : std::string())));
    }
    return ok_status();
}

std::uint32_t Loader::first_level(const DecodeJob& job, std::uint32_t w, std::uint32_t h) const {
    return m_options.cpu_mips && m_options.pick_level
               ? m_options.pick_level(m_scene, job.texture, w, h)
               : 0u;
}

Result<std::optional<image::TextureImage>> Loader::ktx2_base(
    const DecodeJob& job, const std::vector<unsigned char>& bytes, Texture& tex,
    std::string& origin) {
    const std::string name = m_file + ": " + job.image_name;
    // A file with levels: only those the view samples are decoded (its header says the
    // size the pick needs). A file with one level gets a chain made from it (chain_levels).
    auto header = image::peek_ktx2(bytes, name);
    TEXEL_TRY(header);
    const std::uint32_t first =
        header->levels > 1
            ? std::min(first_level(job, header->width, header->height), header->levels - 1)
            : 0;
    auto ktx =
        image::prepare_ktx2(bytes, job.usage, m_options.max_texture_dimension, name, 0, 0, {first});
    TEXEL_TRY(ktx);
    tex.transcode_bc7 = ktx->basis;
    if (header->levels > 1) {
        image::TextureLevels levels;
        levels.format = ktx->format;
        levels.source_channels = ktx->source_channels;
        levels.full_width = header->width;
        levels.full_height = header->height;
        levels.first_level = first;
        levels.levels = std::move(ktx->levels);
        keep_levels(tex, std::move(levels), ktx->origin + " (the file's levels)");
        if (first == 0) {
            keep_blocks(tex, *ktx);
        }
        return std::optional<image::TextureImage>();
    }
    origin = ktx->origin;
    keep_blocks(tex, *ktx);
    return std::optional<image::TextureImage>(
        image::TextureImage{std::move(ktx->levels[0]), ktx->format, ktx->source_channels});
}

image::TextureLevels Loader::chain_levels(const DecodeJob& job, image::TextureImage& base) const {
    image::TextureLevels levels;
    levels.format = base.format;
    levels.source_channels = base.source_channels;
    levels.full_width = base.pixels.width();
    levels.full_height = base.pixels.height();
    if (!m_options.cpu_mips) {
        levels.levels.push_back(std::move(base.pixels));
        return levels;
    }
    std::vector<image::Image> mips = image::build_mips(base.pixels, image::is_srgb(base.format));
    const std::uint32_t first =
        std::min<std::uint32_t>(first_level(job, levels.full_width, levels.full_height),
                                static_cast<std::uint32_t>(mips.size()));
    levels.first_level = first;
    if (first == 0) {
        levels.levels.push_back(std::move(base.pixels));
    }
    for (std::uint32_t i = std::max(first, 1u); i <= mips.size(); ++i) {
        levels.levels.push_back(std::move(mips[i - 1]));
    }
    return levels;
}

Status Loader::decode_job(const DecodeJob& job, image::TextureCache* cache,
                          std::optional<TextureCacheWrite>& deferred) {
    Texture& tex = m_scene.textures[job.texture];
    const std::vector<unsigned char>& bytes = m_store.encoded.at(job.source);
    const std::uint64_t key = image::texture_cache_key(bytes, job.usage, m_options.cpu_mips);
    // KTX2 files are not cached: they load about as fast as the cache would, and a BC
    // file's blocks (sampled as they are) must come with every load, not only the first.
    const bool ktx2 = image::is_ktx2(bytes);
    if (cache && !ktx2) {
        auto pick = [&](std::uint32_t w, std::uint32_t h) { return first_level(job, w, h); };
        if (auto hit = cache->load(key, pick);
            hit && hit->full_width <= m_options.max_texture_dimension &&
            hit->full_height <= m_options.max_texture_dimension) {
            keep_levels(tex, std::move(*hit), "texture cache");
            return ok_status();
        }
    }
    std::optional<image::TextureImage> base;
    std::string origin = "decoded";
    if (ktx2) {
        auto from_file = ktx2_base(job, bytes, tex, origin);
        TEXEL_TRY(from_file);
        if (!*from_file) {
            return ok_status();  // the file's own levels, kept
        }
        base = std::move(**from_file);
    } else {
        auto decoded =
            decode_image(bytes, m_model.images[job.source], m_options.max_texture_dimension,
                         m_file + ": " + job.image_name);
        TEXEL_TRY(decoded);
        auto prepared =
            image::prepare_texture(std::move(*decoded), job.usage, m_options.max_texture_dimension,
                                   m_file + ": images[" + std::to_string(job.source) + "]");
        TEXEL_TRY(prepared);
        base = std::move(*prepared);
    }
    image::TextureLevels levels = chain_levels(job, *base);
    if (cache && !ktx2 && !m_options.defer_cache_writes) {
        if (auto stored = cache->store(key, levels); !stored) {
            log::warn(m_file + ": " + job.image_name +
                      ": not kept in the texture cache: " + stored.error().message);
        }
    }
    if (!ktx2) {
        deferred = TextureCacheWrite{job.texture, key, levels.source_channels};
    }
    keep_levels(tex, std::move(levels), origin);
    return ok_status();
}

Status Loader::decode_images() {
    // What the images will take decoded (RGBA, with mips), from their headers, counted
    // against the budget before any is decoded.
    TEXEL_TRY(claim_decoded_images());
    // Each job decodes and prepares one (image, use) into its scene texture; the
    // vector of textures does not change size meanwhile, so the threads write apart.
    std::vector<std::optional<Error>> errors(m_jobs.size());
    std::optional<image::TextureCache> cache;
    if (m_options.texture_cache_dir) {
        cache.emplace(*m_options.texture_cache_dir, m_options.texture_cache_limit);
    }
    std::vector<std::optional<TextureCacheWrite>> deferred(m_jobs.size());
    parallel_for(m_jobs.size(), [&](std::size_t j) {
        try {  // nothing a decoder throws escapes a worker thread
            if (auto done = decode_job(m_jobs[j], cache ? &*cache : nullptr, deferred[j]); !done) {
                errors[j] = done.error();
            }
        } catch (const std::exception& e) {
            errors[j] = make_error(ErrorCode::ParseError, m_file + ": " + m_jobs[j].image_name +
                                                              ": cannot decode image: " + e.what());
        }
    });
    for (const auto& e : errors) {
        if (e) {
            return *e;  // the first in file order, whichever thread finished first
        }
    }
    if (cache && m_options.defer_cache_writes) {
        for (const auto& w : deferred) {
            if (w) {
                m_options.defer_cache_writes->push_back(*w);
            }
        }
    }
    for (const auto& [copy, from] : m_copies) {
        share_pixels(m_scene.textures[copy], m_scene.textures[from]);
    }
    return ok_status();
}

namespace {

double number(const tinygltf::Value& v, double fallback) {
    return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

}  // namespace

Result<int> Loader::texture_info(int index, int texcoord, const tinygltf::ExtensionMap& extensions,
                                 image::TextureUsage usage, const std::string& element,
                                 TexCoordMap* map) {
    auto tex = texture(index, usage, element);
    TEXEL_TRY(tex);
    map->set = texcoord;
    if (auto it = extensions.find("KHR_texture_transform"); it != extensions.end()) {
        const tinygltf::Value& t = it->second;
        const std::string where = element + ".extensions.KHR_texture_transform";
        if (t.Has("offset")) {
            const tinygltf::Value& o = t.Get("offset");
            if (!o.IsArray() || o.ArrayLen() != 2) {
                return error(where + ".offset", "must be an array of 2 numbers");
            }
            map->offset = {number(o.Get(0), 0.0), number(o.Get(1), 0.0)};
        }
        if (t.Has("scale")) {
            const tinygltf::Value& sc = t.Get("scale");
            if (!sc.IsArray() || sc.ArrayLen() != 2) {
                return error(where + ".scale", "must be an array of 2 numbers");
            }
            map->scale = {number(sc.Get(0), 1.0), number(sc.Get(1), 1.0)};
        }
        map->rotation = static_cast<float>(number(t.Get("rotation"), 0.0));
        if (t.Has("texCoord")) {
            map->set = static_cast<int>(number(t.Get("texCoord"), texcoord));
        }
        if (!std::isfinite(map->offset.x) || !std::isfinite(map->offset.y) ||
            !std::isfinite(map->scale.x) || !std::isfinite(map->scale.y) ||
            !std::isfinite(map->rotation)) {
            return error(where, "values must be finite");
        }
    }
    if (map->set < 0 || map->set > 1) {
        log::warn(m_file + ": " + element + ": texCoord " + std::to_string(map->set) +
                  " is not supported (TEXCOORD_0 and _1 are); TEXCOORD_0 is used");
        map->set = 0;
    }
    return tex;
}

namespace {
// Where glTF keeps a slot's textureInfo (every kind has index, texCoord and extensions).
struct GltfTextureInfo {
    int index;
    int tex_coord;
    const tinygltf::ExtensionMap* extensions;
};
template <class Info>
GltfTextureInfo info_of(const Info& info) {
    return {info.index, info.texCoord, &info.extensions};
}
GltfTextureInfo gltf_slot(const tinygltf::Material& gmat, TextureSlot slot) {
    switch (slot) {
        case kSlotBaseColor:
            return info_of(gmat.pbrMetallicRoughness.baseColorTexture);
        case kSlotMetallicRoughness:
            return info_of(gmat.pbrMetallicRoughness.metallicRoughnessTexture);
        case kSlotNormal:
            return info_of(gmat.normalTexture);
        case kSlotOcclusion:
            return info_of(gmat.occlusionTexture);
        case kSlotEmissive:
            return info_of(gmat.emissiveTexture);
        case kSlotClearcoat:
        case kSlotClearcoatRoughness:
        case kSlotClearcoatNormal:
        case kSlotSpecular:
        case kSlotSpecularColor:
        case kSlotAnisotropy:
        case kSlotIridescence:
        case kSlotIridescenceThickness:
        case kSlotCount:
            break;  // the material modules' slots: read with their extension (material_modules)
    }
    return {-1, 0, nullptr};
}
}  // namespace

Status Loader::material_textures(const tinygltf::Material& gmat, const std::string& mat_name,
                                 Material& mat) {
    for (const TextureSlotInfo& s : kSlots) {
        const GltfTextureInfo info = gltf_slot(gmat, s.slot);
        if (info.index < 0) {
            continue;
        }
        auto tex = texture_info(info.index, info.tex_coord, *info.extensions, s.usage,
                                mat_name + "." + s.gltf, &mat.texcoords[s.slot]);
        TEXEL_TRY(tex);
        mat.*s.texture = *tex;
    }
    if (gmat.normalTexture.index >= 0) {
        mat.normal_scale = static_cast<float>(gmat.normalTexture.scale);
    }
    if (gmat.occlusionTexture.index >= 0) {
        mat.occlusion_strength =
            std::clamp(static_cast<float>(gmat.occlusionTexture.strength), 0.0f, 1.0f);
    }
    return ok_status();
}

Result<int> Loader::material(int index) {
    if (auto it = m_materials.find(index); it != m_materials.end()) {
        return it->second;
    }
    const tinygltf::Material& gmat = m_model.materials[index];
    const std::string mat_name = "materials[" + std::to_string(index) + "]";
    Material mat;
    mat.name = gmat.name.empty() ? mat_name : gmat.name;
    mat.shading = Shading::MetallicRoughness;
    const auto& pbr = gmat.pbrMetallicRoughness;
    const auto& f = pbr.baseColorFactor;
    if (f.size() == 4) {
        mat.base_color = {f[0], f[1], f[2], f[3]};
    }
    mat.metallic = static_cast<float>(pbr.metallicFactor);
    mat.roughness = static_cast<float>(pbr.roughnessFactor);
    mat.double_sided = gmat.doubleSided;
    TEXEL_TRY(material_textures(gmat, mat_name, mat));
    TEXEL_TRY(material_modules(gmat, mat_name, mat));
    if (gmat.emissiveFactor.size() == 3) {
        mat.emissive = {gmat.emissiveFactor[0], gmat.emissiveFactor[1], gmat.emissiveFactor[2]};
    }
    if (auto it = gmat.extensions.find("KHR_materials_emissive_strength");
        it != gmat.extensions.end()) {
        const float strength = static_cast<float>(number(it->second.Get("emissiveStrength"), 1.0));
        if (!std::isfinite(strength) || strength < 0.0f) {
            return error(mat_name + ".extensions.KHR_materials_emissive_strength.emissiveStrength",
                         "must be a finite number >= 0");
        }
        mat.emissive *= strength;
    }
    if (gmat.alphaMode == "MASK") {
        mat.alpha_mode = AlphaMode::Mask;
    } else if (gmat.alphaMode == "BLEND") {
        mat.alpha_mode = AlphaMode::Blend;
    } else if (gmat.alphaMode != "OPAQUE" && !gmat.alphaMode.empty()) {
        return error(mat_name + ".alphaMode",
                     "\"" + gmat.alphaMode + "\" is not OPAQUE, MASK or BLEND");
    }
    mat.alpha_cutoff = static_cast<float>(gmat.alphaCutoff);
    if (!std::isfinite(mat.alpha_cutoff) || mat.alpha_cutoff < 0.0f) {
        return error(mat_name + ".alphaCutoff", "must be a finite number >= 0");
    }
    mat.unlit = gmat.extensions.count("KHR_materials_unlit") > 0;
    for (float v :
         {mat.base_color.r, mat.base_color.g, mat.base_color.b, mat.base_color.a, mat.metallic,
          mat.roughness, mat.normal_scale, mat.emissive.r, mat.emissive.g, mat.emissive.b}) {
        if (!std::isfinite(v)) {
            return error(mat_name, "a factor is not finite");
        }
    }
    m_scene.materials.push_back(mat);
    const int id = static_cast<int>(m_scene.materials.size()) - 1;
    m_materials[index] = id;
    return id;
}

}  // namespace texel::scene::gltf

namespace texel::scene {

void write_texture_cache(const Scene& scene, const std::vector<TextureCacheWrite>& writes,
                         const std::filesystem::path& dir, std::uint64_t limit) {
    const image::TextureCache cache(dir, limit);
    for (const TextureCacheWrite& w : writes) {
        if (w.texture < 0 || static_cast<std::size_t>(w.texture) >= scene.textures.size()) {
            continue;
        }
        const Texture& t = scene.textures[w.texture];
        image::TextureLevelsView view;
        view.format = t.format;
        view.source_channels = w.source_channels;
        view.full_width = t.full_width ? t.full_width : t.pixels.width();
        view.full_height = t.full_height ? t.full_height : t.pixels.height();
        view.first_level = t.level;
        view.levels.push_back(&t.pixels);
        for (const image::Image& m : t.mips) {
            view.levels.push_back(&m);
        }
        if (auto stored = cache.store(w.key, view); !stored) {
            log::warn(t.name + ": not kept in the texture cache: " + stored.error().message);
        }
    }
}

}  // namespace texel::scene
