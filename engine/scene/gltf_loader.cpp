#include "scene/gltf_loader.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/log.hpp"
#include "image/texture_load.hpp"
#include "math/camera.hpp"
#include "scene/tangents.hpp"

namespace texel::scene {
namespace fs = std::filesystem;

namespace {

// Encoded image bytes as tinygltf found them (file, data URI or buffer view), kept by
// image index. They are decoded only when a material uses the image: DamagedHelmet has
// five 2048^2 JPEGs, and decoding the unused ones cost a second.
struct ImageStore {
    std::map<int, std::vector<unsigned char>> encoded;
};

bool keep_image_bytes(tinygltf::Image* img, const int index, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void* user) {
    auto* store = static_cast<ImageStore*>(user);
    store->encoded[index].assign(bytes, bytes + size);
    img->as_is = true;
    return true;
}

Result<image::Image> decode_image(const std::vector<unsigned char>& bytes,
                                  const tinygltf::Image& img, const std::string& where) {
    std::string ext = "png";
    if (img.mimeType == "image/jpeg" ||
        (bytes.size() > 2 && bytes[0] == 0xff && bytes[1] == 0xd8)) {
        ext = "jpg";
    }
    OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
    // glTF colour is straight alpha: without the hint OIIO premultiplies PNGs on read.
    // With a config, OIIO 2.4 takes the proxy from the config's "oiio:ioproxy", not from
    // the third argument.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    OIIO::Filesystem::IOProxy* proxy_ptr = &proxy;
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy_ptr);
    auto in = OIIO::ImageInput::open("memory." + ext, &config, &proxy);
    if (!in) {
        return make_error(ErrorCode::ParseError,
                          where + ": cannot decode image: " + OIIO::geterror());
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels < 1 || spec.nchannels > 4) {
        return make_error(ErrorCode::Unsupported, where + ": unsupported image (" +
                                                      std::to_string(spec.width) + "x" +
                                                      std::to_string(spec.height) + "x" +
                                                      std::to_string(spec.nchannels) + ")");
    }
    const bool sixteen = spec.format == OIIO::TypeDesc::UINT16;
    image::Image out(static_cast<std::uint32_t>(spec.width),
                     static_cast<std::uint32_t>(spec.height),
                     static_cast<std::uint32_t>(spec.nchannels),
                     sixteen ? image::PixelType::U16 : image::PixelType::U8);
    if (!in->read_image(0, 0, 0, spec.nchannels,
                        sixteen ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8, out.data())) {
        return make_error(ErrorCode::ParseError,
                          where + ": cannot decode image: " + in->geterror());
    }
    return out;
}

class Loader {
public:
    Loader(const fs::path& path, const tinygltf::Model& model, ImageStore& store,
           const GltfOptions& options)
        : m_file(path.filename().string()), m_model(model), m_store(store), m_options(options) {}

    Result<Scene> run();

private:
    Error error(const std::string& element, const std::string& what) const {
        return make_error(ErrorCode::ParseError, m_file + ": " + element + ": " + what);
    }

    // Values of an accessor as floats, `components` per element (normalised integers are
    // mapped to [0, 1] or [-1, 1]; plain integers keep their value). Sparse accessors are
    // applied. Every index and byte range is checked.
    Result<std::vector<float>> read_floats(int accessor, int components,
                                           const std::string& element) const;
    Result<std::vector<std::uint32_t>> read_indices(int accessor, const std::string& element) const;
    Status read_view(int view, std::size_t offset, std::size_t count, std::size_t element_size,
                     int stride_override, const std::string& element, const unsigned char** data,
                     std::size_t* stride) const;

    Result<int> texture(int texture_index, image::TextureUsage usage, const std::string& element);
    // A textureInfo: the texture, its coordinate set and KHR_texture_transform.
    Result<int> texture_info(int index, int texcoord, const tinygltf::ExtensionMap& extensions,
                             image::TextureUsage usage, const std::string& element,
                             TexCoordMap* map);
    Result<int> material(int index);
    // Decodes every image the drawn materials use, on all cores.
    Status decode_images();
    Status node(int index, const glm::mat4& parent, int depth);
    Status light(int index, const glm::mat4& world, const std::string& element);
    Status camera(int index, const glm::mat4& world, const std::string& element);
    Result<std::vector<int>> mesh(int index);

    std::string m_file;
    const tinygltf::Model& m_model;
    ImageStore& m_store;
    GltfOptions m_options;
    Scene m_scene;
    std::map<int, std::vector<int>> m_meshes;  // glTF mesh -> scene meshes (one per primitive)
    std::vector<Light> m_file_lights;          // KHR_lights_punctual lights placed by nodes
    std::map<int, int> m_materials;            // glTF material -> scene material
    std::map<std::pair<int, image::TextureUsage>, int>
        m_textures;  // (glTF texture, use) -> scene texture
    std::map<std::string, int>
        m_prepared;  // (image, use) key -> first scene texture holding its pixels
    struct DecodeJob {
        int texture;  // scene texture to fill
        int source;   // glTF image
        image::TextureUsage usage;
        std::string image_name;
    };
    std::vector<DecodeJob> m_jobs;
    std::vector<std::pair<int, int>>
        m_copies;  // (scene texture, scene texture whose pixels it shares)
    std::map<int, int> m_scene_mesh_material;  // scene mesh -> scene material
    int m_default_material = -1;
};

std::size_t component_size(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

float component_value(const unsigned char* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const auto v = static_cast<float>(*reinterpret_cast<const std::int8_t*>(p));
            return normalized ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? *p / 255.0f : *p;
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(v / 32767.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return normalized ? static_cast<float>(v / 4294967295.0) : static_cast<float>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v;
            std::memcpy(&v, p, 4);
            return v;
        }
        default:
            return 0.0f;
    }
}

Status Loader::read_view(int view, std::size_t offset, std::size_t count, std::size_t element_size,
                         int stride_override, const std::string& element,
                         const unsigned char** data, std::size_t* stride) const {
    if (view < 0 || view >= static_cast<int>(m_model.bufferViews.size())) {
        return error(element, "bufferView " + std::to_string(view) + " does not exist");
    }
    const tinygltf::BufferView& bv = m_model.bufferViews[view];
    const std::string view_name = "bufferViews[" + std::to_string(view) + "]";
    if (bv.buffer < 0 || bv.buffer >= static_cast<int>(m_model.buffers.size())) {
        return error(view_name, "buffer " + std::to_string(bv.buffer) + " does not exist");
    }
    const tinygltf::Buffer& buffer = m_model.buffers[bv.buffer];
    if (bv.byteOffset + bv.byteLength > buffer.data.size()) {
        return error(view_name, "bytes " + std::to_string(bv.byteOffset) + ".." +
                                    std::to_string(bv.byteOffset + bv.byteLength) +
                                    " lie beyond buffers[" + std::to_string(bv.buffer) + "] (" +
                                    std::to_string(buffer.data.size()) + " bytes)");
    }
    *stride = stride_override > 0 ? static_cast<std::size_t>(stride_override)
                                  : (bv.byteStride ? bv.byteStride : element_size);
    const std::size_t needed = count == 0 ? 0 : offset + (count - 1) * *stride + element_size;
    if (needed > bv.byteLength) {
        return error(element, "needs " + std::to_string(needed) + " bytes of " + view_name +
                                  ", which has " + std::to_string(bv.byteLength));
    }
    *data = buffer.data.data() + bv.byteOffset + offset;
    return ok_status();
}

Result<std::vector<float>> Loader::read_floats(int index, int components,
                                               const std::string& element) const {
    if (index < 0 || index >= static_cast<int>(m_model.accessors.size())) {
        return error(element, "accessor " + std::to_string(index) +
                                  " does not exist (the file has " +
                                  std::to_string(m_model.accessors.size()) + ")");
    }
    const tinygltf::Accessor& a = m_model.accessors[index];
    const int n = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    const std::size_t csize = component_size(a.componentType);
    if (n != components || csize == 0) {
        return error(element, "accessors[" + std::to_string(index) + "] has " + std::to_string(n) +
                                  " components of type " + std::to_string(a.componentType) +
                                  ", expected " + std::to_string(components));
    }
    std::vector<float> out(a.count * static_cast<std::size_t>(n), 0.0f);
    if (a.bufferView >= 0) {
        const unsigned char* data = nullptr;
        std::size_t stride = 0;
        TEXEL_TRY(read_view(a.bufferView, a.byteOffset, a.count, csize * n, 0,
                            element + " (accessors[" + std::to_string(index) + "])", &data,
                            &stride));
        for (std::size_t i = 0; i < a.count; ++i) {
            for (int c = 0; c < n; ++c) {
                out[i * n + c] =
                    component_value(data + i * stride + c * csize, a.componentType, a.normalized);
            }
        }
    }
    if (a.sparse.isSparse) {
        const auto& sp = a.sparse;
        const std::string sparse_name =
            element + " (accessors[" + std::to_string(index) + "].sparse)";
        const std::size_t isize = component_size(sp.indices.componentType);
        const unsigned char* idx = nullptr;
        const unsigned char* val = nullptr;
        std::size_t istride = 0, vstride = 0;
        TEXEL_TRY(read_view(sp.indices.bufferView, sp.indices.byteOffset, sp.count, isize,
                            static_cast<int>(isize), sparse_name + ".indices", &idx, &istride));
        TEXEL_TRY(read_view(sp.values.bufferView, sp.values.byteOffset, sp.count, csize * n,
                            static_cast<int>(csize * n), sparse_name + ".values", &val, &vstride));
        for (int k = 0; k < sp.count; ++k) {
            const auto target = static_cast<std::size_t>(
                component_value(idx + k * istride, sp.indices.componentType, false));
            if (target >= a.count) {
                return error(sparse_name, "index " + std::to_string(target) + " >= count " +
                                              std::to_string(a.count));
            }
            for (int c = 0; c < n; ++c) {
                out[target * n + c] =
                    component_value(val + k * vstride + c * csize, a.componentType, a.normalized);
            }
        }
    }
    return out;
}

Result<std::vector<std::uint32_t>> Loader::read_indices(int index,
                                                        const std::string& element) const {
    if (index >= 0 && index < static_cast<int>(m_model.accessors.size())) {
        const int type = m_model.accessors[index].componentType;
        if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
            return error(element, "indices must be unsigned integers (component type " +
                                      std::to_string(type) + ")");
        }
    }
    auto values = read_floats(index, 1, element);
    TEXEL_TRY(values);
    std::vector<std::uint32_t> out;
    out.reserve(values->size());
    for (float v : *values) {
        out.push_back(static_cast<std::uint32_t>(
            v));  // u32 indices above 2^24 lose nothing: read exactly below
    }
    const tinygltf::Accessor& a = m_model.accessors[index];
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT && a.bufferView >= 0 &&
        !a.sparse.isSparse) {
        const unsigned char* data = nullptr;
        std::size_t stride = 0;
        TEXEL_TRY(read_view(a.bufferView, a.byteOffset, a.count, 4, 0, element, &data, &stride));
        for (std::size_t i = 0; i < a.count; ++i) {
            std::memcpy(&out[i], data + i * stride, 4);
        }
    }
    return out;
}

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
    switch (g.minFilter) {
        case TINYGLTF_TEXTURE_FILTER_NEAREST:
            s.min = Filter::Nearest;
            s.mip = MipFilter::None;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR:
            s.min = Filter::Linear;
            s.mip = MipFilter::None;
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
            s.min = Filter::Nearest;
            s.mip = MipFilter::Nearest;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
            s.min = Filter::Linear;
            s.mip = MipFilter::Nearest;
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
            s.min = Filter::Nearest;
            s.mip = MipFilter::Linear;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR:
            s.min = Filter::Linear;
            s.mip = MipFilter::Linear;
            break;
        default:
            break;  // undefined: the engine default (trilinear + anisotropy)
    }
    // An explicit filter choice is honoured as written: no anisotropy added to it.
    if (g.minFilter != -1 || g.magFilter != -1) {
        s.default_filter = false;
    }
    return s;
}

Result<int> Loader::texture(int index, image::TextureUsage usage, const std::string& element) {
    if (auto it = m_textures.find({index, usage}); it != m_textures.end()) {
        return it->second;
    }
    if (index < 0 || index >= static_cast<int>(m_model.textures.size())) {
        return error(element, "texture " + std::to_string(index) + " does not exist");
    }
    const tinygltf::Texture& t = m_model.textures[index];
    const std::string name = "textures[" + std::to_string(index) + "]";
    if (t.source < 0 || t.source >= static_cast<int>(m_model.images.size())) {
        return error(name, "source image " + std::to_string(t.source) + " does not exist");
    }
    const tinygltf::Image& gi = m_model.images[t.source];
    const std::string image_name =
        "images[" + std::to_string(t.source) + "]" + (gi.uri.empty() ? "" : " (" + gi.uri + ")");
    auto bytes = m_store.encoded.find(t.source);
    if (bytes == m_store.encoded.end()) {
        return error(image_name, "could not be read");
    }
    // Each (image, use) is decoded and prepared once; textures that share it under other
    // samplers copy the pixels and share the GPU upload (Texture::shared_key).
    const std::string key = "images[" + std::to_string(t.source) + "]/" +
                            (usage == image::TextureUsage::Color  ? "color"
                             : usage == image::TextureUsage::Data ? "data"
                                                                  : "hdr");
    // The pixels come later, from decode_images() (in parallel).
    Texture tex;
    const int id = static_cast<int>(m_scene.textures.size());
    if (auto done = m_prepared.find(key); done != m_prepared.end()) {
        m_copies.emplace_back(id, done->second);
    } else {
        m_jobs.push_back({id, t.source, usage, image_name});
        m_prepared[key] = id;
    }
    tex.shared_key = key;
    tex.name = gi.uri.empty() ? (gi.name.empty() ? name : gi.name) : gi.uri;
    tex.sampler = map_sampler(m_model, t.sampler);
    m_scene.textures.push_back(std::move(tex));
    m_textures[{index, usage}] = id;
    return id;
}

Status Loader::decode_images() {
    // Each job decodes and prepares one (image, use) into its scene texture; the
    // vector of textures does not change size meanwhile, so the threads write apart.
    std::vector<std::optional<Error>> errors(m_jobs.size());
    std::atomic<std::size_t> next{0};
    auto work = [&] {
        for (std::size_t j = next++; j < m_jobs.size(); j = next++) {
            const DecodeJob& job = m_jobs[j];
            auto decoded = decode_image(m_store.encoded.at(job.source), m_model.images[job.source],
                                        m_file + ": " + job.image_name);
            if (!decoded) {
                errors[j] = decoded.error();
                continue;
            }
            auto prepared =
                image::prepare_texture(*decoded, job.usage, m_options.max_texture_dimension,
                                       m_file + ": images[" + std::to_string(job.source) + "]");
            if (!prepared) {
                errors[j] = prepared.error();
                continue;
            }
            m_scene.textures[job.texture].pixels = std::move(prepared->pixels);
            m_scene.textures[job.texture].format = prepared->format;
        }
    };
    const std::size_t threads =
        std::min<std::size_t>(m_jobs.size(), std::max(1u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (std::size_t i = 1; i < threads; ++i) {
        pool.emplace_back(work);
    }
    work();
    for (std::thread& t : pool) {
        t.join();
    }
    for (const auto& e : errors) {
        if (e) {
            return *e;  // the first in file order, whichever thread finished first
        }
    }
    for (const auto& [copy, from] : m_copies) {
        m_scene.textures[copy].pixels = m_scene.textures[from].pixels;
        m_scene.textures[copy].format = m_scene.textures[from].format;
    }
    return ok_status();
}

double number(const tinygltf::Value& v, double fallback) {
    return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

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
    if (pbr.baseColorTexture.index >= 0) {
        auto tex = texture_info(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                pbr.baseColorTexture.extensions, image::TextureUsage::Color,
                                mat_name + ".pbrMetallicRoughness.baseColorTexture",
                                &mat.texcoords[kSlotBaseColor]);
        TEXEL_TRY(tex);
        mat.base_color_texture = *tex;
    }
    if (pbr.metallicRoughnessTexture.index >= 0) {
        auto tex =
            texture_info(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                         pbr.metallicRoughnessTexture.extensions, image::TextureUsage::Data,
                         mat_name + ".pbrMetallicRoughness.metallicRoughnessTexture",
                         &mat.texcoords[kSlotMetallicRoughness]);
        TEXEL_TRY(tex);
        mat.metallic_roughness_texture = *tex;
    }
    if (gmat.normalTexture.index >= 0) {
        auto tex = texture_info(gmat.normalTexture.index, gmat.normalTexture.texCoord,
                                gmat.normalTexture.extensions, image::TextureUsage::Data,
                                mat_name + ".normalTexture", &mat.texcoords[kSlotNormal]);
        TEXEL_TRY(tex);
        mat.normal_texture = *tex;
        mat.normal_scale = static_cast<float>(gmat.normalTexture.scale);
    }
    if (gmat.occlusionTexture.index >= 0) {
        auto tex = texture_info(gmat.occlusionTexture.index, gmat.occlusionTexture.texCoord,
                                gmat.occlusionTexture.extensions, image::TextureUsage::Data,
                                mat_name + ".occlusionTexture", &mat.texcoords[kSlotOcclusion]);
        TEXEL_TRY(tex);
        mat.occlusion_texture = *tex;
        mat.occlusion_strength =
            std::clamp(static_cast<float>(gmat.occlusionTexture.strength), 0.0f, 1.0f);
    }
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
    if (gmat.emissiveTexture.index >= 0) {
        auto tex = texture_info(gmat.emissiveTexture.index, gmat.emissiveTexture.texCoord,
                                gmat.emissiveTexture.extensions, image::TextureUsage::Color,
                                mat_name + ".emissiveTexture", &mat.texcoords[kSlotEmissive]);
        TEXEL_TRY(tex);
        mat.emissive_texture = *tex;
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

Result<std::vector<int>> Loader::mesh(int index) {
    if (auto it = m_meshes.find(index); it != m_meshes.end()) {
        return it->second;
    }
    const tinygltf::Mesh& gm = m_model.meshes[index];
    const std::string mesh_name = "meshes[" + std::to_string(index) + "]";
    if (gm.primitives.empty()) {
        return error(mesh_name, "has no primitives");
    }
    std::vector<int> ids;
    for (std::size_t p = 0; p < gm.primitives.size(); ++p) {
        const tinygltf::Primitive& prim = gm.primitives[p];
        const std::string where = mesh_name + ".primitives[" + std::to_string(p) + "]";
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            log::warn(m_file + ": " + where + ": mode " + std::to_string(mode) +
                      " (points or lines) is not drawn");
            continue;
        }
        auto pos_it = prim.attributes.find("POSITION");
        if (pos_it == prim.attributes.end()) {
            return error(where, "has no POSITION");
        }
        auto positions = read_floats(pos_it->second, 3, where + ".attributes.POSITION");
        TEXEL_TRY(positions);
        const std::size_t count = positions->size() / 3;
        for (std::size_t i = 0; i < positions->size(); ++i) {
            if (!std::isfinite((*positions)[i])) {
                return error(where + ".attributes.POSITION",
                             "element " + std::to_string(i / 3) + " is not finite");
            }
        }
        std::vector<float> normals, uvs, tangents;
        if (auto it = prim.attributes.find("TANGENT"); it != prim.attributes.end()) {
            auto t = read_floats(it->second, 4, where + ".attributes.TANGENT");
            TEXEL_TRY(t);
            tangents = std::move(*t);
            if (tangents.size() != count * 4) {
                return error(where + ".attributes.TANGENT",
                             "count differs from POSITION's " + std::to_string(count));
            }
        }
        if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
            auto n = read_floats(it->second, 3, where + ".attributes.NORMAL");
            TEXEL_TRY(n);
            normals = std::move(*n);
        }
        if (auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end()) {
            auto t = read_floats(it->second, 2, where + ".attributes.TEXCOORD_0");
            TEXEL_TRY(t);
            uvs = std::move(*t);
        }
        std::vector<float> uvs1, colors;
        if (auto it = prim.attributes.find("TEXCOORD_1"); it != prim.attributes.end()) {
            auto t = read_floats(it->second, 2, where + ".attributes.TEXCOORD_1");
            TEXEL_TRY(t);
            uvs1 = std::move(*t);
        }
        int color_components = 4;
        if (auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end()) {
            if (it->second >= 0 && it->second < static_cast<int>(m_model.accessors.size()) &&
                m_model.accessors[it->second].type == TINYGLTF_TYPE_VEC3) {
                color_components = 3;
            }
            auto c = read_floats(it->second, color_components, where + ".attributes.COLOR_0");
            TEXEL_TRY(c);
            colors = std::move(*c);
        }
        for (const auto& [name, data, per] :
             {std::tuple{"NORMAL", &normals, std::size_t{3}},
              std::tuple{"TEXCOORD_0", &uvs, std::size_t{2}},
              std::tuple{"TEXCOORD_1", &uvs1, std::size_t{2}},
              std::tuple{"COLOR_0", &colors, static_cast<std::size_t>(color_components)}}) {
            if (!data->empty() && data->size() != count * per) {
                return error(where + ".attributes." + name,
                             "count differs from POSITION's " + std::to_string(count));
            }
        }
        std::vector<std::uint32_t> indices;
        if (prim.indices >= 0) {
            auto idx = read_indices(prim.indices, where + ".indices");
            TEXEL_TRY(idx);
            indices = std::move(*idx);
            for (std::uint32_t i : indices) {
                if (i >= count) {
                    return error(
                        where + ".indices",
                        "index " + std::to_string(i) + " >= vertex count " + std::to_string(count));
                }
            }
        } else {
            for (std::uint32_t i = 0; i < count; ++i) {
                indices.push_back(i);
            }
        }
        // Strips and fans become lists.
        std::vector<std::uint32_t> tris;
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            tris.assign(indices.begin(),
                        indices.end() - static_cast<std::ptrdiff_t>(indices.size() % 3));
        } else {
            for (std::size_t i = 2; i < indices.size(); ++i) {
                if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                    const bool odd = i % 2;
                    tris.insert(tris.end(), {indices[i - 2], indices[odd ? i : i - 1],
                                             indices[odd ? i - 1 : i]});
                } else {
                    tris.insert(tris.end(), {indices[0], indices[i - 1], indices[i]});
                }
            }
        }
        for (float& c : colors) {
            if (!std::isfinite(c)) {
                return error(where + ".attributes.COLOR_0", "a value is not finite");
            }
            c = std::clamp(c, 0.0f, 1.0f);
        }
        Mesh m;
        m.name = gm.name.empty() ? where : gm.name;
        // The optional streams, per vertex like Vertex.
        auto extras = [&](std::uint32_t i) {
            if (!uvs1.empty()) {
                m.uv1.emplace_back(uvs1[i * 2], uvs1[i * 2 + 1]);
            }
            if (!colors.empty()) {
                const float* c = &colors[i * color_components];
                m.colors.emplace_back(c[0], c[1], c[2], color_components == 4 ? c[3] : 1.0f);
            }
        };
        auto vertex = [&](std::uint32_t i) {
            Vertex v{};
            v.position = {(*positions)[i * 3], (*positions)[i * 3 + 1], (*positions)[i * 3 + 2]};
            if (!normals.empty()) {
                const glm::vec3 n{normals[i * 3], normals[i * 3 + 1], normals[i * 3 + 2]};
                const float len = glm::length(n);
                v.normal = std::isfinite(len) && len > 0.0f ? n / len : glm::vec3(0.0f, 1.0f, 0.0f);
            }
            if (!uvs.empty()) {
                v.uv = {uvs[i * 2], uvs[i * 2 + 1]};
            }
            return v;
        };
        if (normals.empty()) {
            // Flat shading (glTF: "When normals are not specified, client implementations
            // MUST calculate flat normals"): one vertex per triangle corner.
            for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
                Vertex a = vertex(tris[t]), b = vertex(tris[t + 1]), c = vertex(tris[t + 2]);
                const glm::vec3 n = glm::cross(b.position - a.position, c.position - a.position);
                const float len = glm::length(n);
                a.normal = b.normal = c.normal = len > 0.0f ? n / len : glm::vec3(0.0f, 1.0f, 0.0f);
                for (const Vertex& v : {a, b, c}) {
                    m.indices.push_back(static_cast<std::uint32_t>(m.vertices.size()));
                    m.vertices.push_back(v);
                }
                for (std::size_t k = 0; k < 3; ++k) {
                    extras(tris[t + k]);
                }
            }
        } else {
            for (std::uint32_t i = 0; i < count; ++i) {
                m.vertices.push_back(vertex(i));
                extras(i);
                if (!tangents.empty()) {
                    m.tangents.emplace_back(tangents[i * 4], tangents[i * 4 + 1],
                                            tangents[i * 4 + 2],
                                            tangents[i * 4 + 3] < 0.0f ? -1.0f : 1.0f);
                }
            }
            m.indices = std::move(tris);
        }
        if (m.indices.empty()) {
            log::warn(m_file + ": " + where + ": no complete triangle; skipped");
            continue;
        }
        // Material.
        int material_id = -1;
        if (prim.material >= 0) {
            if (prim.material >= static_cast<int>(m_model.materials.size())) {
                return error(where + ".material",
                             "material " + std::to_string(prim.material) + " does not exist");
            }
            auto id = material(prim.material);
            TEXEL_TRY(id);
            material_id = *id;
        } else {
            if (m_default_material < 0) {
                Material mat;  // glTF's default: white, metallic 1, roughness 1
                mat.name = "glTF default material";
                mat.shading = Shading::MetallicRoughness;
                m_scene.materials.push_back(mat);
                m_default_material = static_cast<int>(m_scene.materials.size()) - 1;
            }
            material_id = m_default_material;
        }
        // A normal map needs tangents: generated (MikkTSpace-style) when the file has none.
        const Material& used = m_scene.materials[material_id];
        if (uvs1.empty()) {
            for (int slot = 0; slot < kSlotCount; ++slot) {
                if (used.texture(static_cast<TextureSlot>(slot)) >= 0 &&
                    used.texcoords[slot].set == 1) {
                    log::warn(
                        m_file + ": " + where +
                        ": its material reads TEXCOORD_1, which it lacks; TEXCOORD_0 is used");
                    break;
                }
            }
        }
        const int normal_set = used.texcoords[kSlotNormal].set;
        if (used.normal_texture >= 0 && m.tangents.size() != m.vertices.size()) {
            if ((normal_set == 0 && uvs.empty()) || (normal_set == 1 && uvs1.empty())) {
                log::warn(m_file + ": " + where + ": normal map without TEXCOORD_" +
                          std::to_string(normal_set) + "; the map is ignored");
                Material plain = used;
                plain.normal_texture = -1;
                m_scene.materials.push_back(plain);
                material_id = static_cast<int>(m_scene.materials.size()) - 1;
            } else {
                m = generate_tangents(m, nullptr, normal_set);
            }
        }
        m_scene.meshes.push_back(std::move(m));
        ids.push_back(static_cast<int>(m_scene.meshes.size()) - 1);
        m_scene_mesh_material[ids.back()] = material_id;
    }
    m_meshes[index] = ids;
    return ids;
}

glm::mat4 local_matrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        glm::mat4 m;
        for (int i = 0; i < 16; ++i) {
            glm::value_ptr(m)[i] = static_cast<float>(n.matrix[i]);  // column-major, as glm
        }
        return m;
    }
    glm::mat4 m(1.0f);
    if (n.translation.size() == 3) {
        m = glm::translate(m, glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
    }
    if (n.rotation.size() == 4) {
        // glTF stores (x, y, z, w); glm's constructor takes (w, x, y, z).
        const glm::quat q(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                          static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2]));
        m = m * glm::mat4_cast(glm::normalize(q));
    }
    if (n.scale.size() == 3) {
        m = glm::scale(m, glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
    }
    return m;
}

Status Loader::node(int index, const glm::mat4& parent, int depth) {
    const std::string name = "nodes[" + std::to_string(index) + "]";
    if (index < 0 || index >= static_cast<int>(m_model.nodes.size())) {
        return error(name, "does not exist");
    }
    if (depth > 256) {
        return error(name, "the node hierarchy is deeper than 256 levels (a cycle?)");
    }
    const tinygltf::Node& n = m_model.nodes[index];
    const glm::mat4 world = parent * local_matrix(n);
    for (int c = 0; c < 16; ++c) {
        if (!std::isfinite(glm::value_ptr(world)[c])) {
            return error(name, "its transform is not finite");
        }
    }
    if (n.mesh >= 0) {
        if (n.mesh >= static_cast<int>(m_model.meshes.size())) {
            return error(name + ".mesh", "mesh " + std::to_string(n.mesh) + " does not exist");
        }
        auto ids = mesh(n.mesh);
        TEXEL_TRY(ids);
        for (int id : *ids) {
            m_scene.instances.push_back({id, m_scene_mesh_material.at(id), world});
        }
    }
    if (n.camera >= 0) {
        TEXEL_TRY(camera(n.camera, world, name + ".camera"));
    }
    if (auto it = n.extensions.find("KHR_lights_punctual"); it != n.extensions.end()) {
        const std::string where = name + ".extensions.KHR_lights_punctual.light";
        if (!it->second.Get("light").IsNumber()) {
            return error(where, "missing or not a number");
        }
        TEXEL_TRY(
            light(static_cast<int>(it->second.Get("light").GetNumberAsDouble()), world, where));
    }
    for (int child : n.children) {
        TEXEL_TRY(node(child, world, depth + 1));
    }
    return ok_status();
}

// A node's frame: position, the -z axis (where cameras look and lights shine) and +y.
struct NodeFrame {
    glm::vec3 position;
    glm::vec3 forward;
    glm::vec3 up;
};

bool node_frame(const glm::mat4& world, NodeFrame* f) {
    f->position = glm::vec3(world[3]);
    const glm::vec3 fwd = -glm::vec3(world[2]);
    const glm::vec3 up = glm::vec3(world[1]);
    if (!(glm::length(fwd) > 1e-12f) || !(glm::length(up) > 1e-12f)) {
        return false;  // a zero scale leaves no direction
    }
    f->forward = glm::normalize(fwd);
    f->up = glm::normalize(up);
    return true;
}

Status Loader::light(int index, const glm::mat4& world, const std::string& element) {
    if (index < 0 || index >= static_cast<int>(m_model.lights.size())) {
        return error(element, "light " + std::to_string(index) + " does not exist (the file has " +
                                  std::to_string(m_model.lights.size()) + ")");
    }
    const tinygltf::Light& gl = m_model.lights[index];
    const std::string name = "extensions.KHR_lights_punctual.lights[" + std::to_string(index) + "]";
    Light l;
    if (gl.type == "directional") {
        l.type = LightType::Directional;
    } else if (gl.type == "point") {
        l.type = LightType::Point;
    } else if (gl.type == "spot") {
        l.type = LightType::Spot;
        l.inner_cone = static_cast<float>(gl.spot.innerConeAngle);
        l.outer_cone = static_cast<float>(gl.spot.outerConeAngle);
        if (!(l.outer_cone > 0.0f && l.outer_cone <= 1.5707964f) ||
            !(l.inner_cone >= 0.0f && l.inner_cone < l.outer_cone)) {
            return error(name + ".spot", "needs 0 <= innerConeAngle < outerConeAngle <= pi/2");
        }
    } else {
        return error(name + ".type", "\"" + gl.type + "\" is not directional, point or spot");
    }
    if (gl.color.size() == 3) {
        l.color = {gl.color[0], gl.color[1], gl.color[2]};
    }
    l.intensity = static_cast<float>(gl.intensity);
    l.range = static_cast<float>(gl.range);
    for (float v : {l.color.r, l.color.g, l.color.b, l.intensity, l.range}) {
        if (!std::isfinite(v) || v < 0.0f) {
            return error(name, "color, intensity and range must be finite and >= 0");
        }
    }
    NodeFrame f;
    if (!node_frame(world, &f)) {
        return error(element, "the node's transform has no direction (zero scale)");
    }
    l.position = f.position;
    l.direction = -f.forward;  // towards the light
    if (m_file_lights.size() >= kMaxLights) {
        log::warn(m_file + ": " + element + ": more than " + std::to_string(kMaxLights) +
                  " lights; this one is dropped");
        return ok_status();
    }
    m_file_lights.push_back(l);
    return ok_status();
}

Status Loader::camera(int index, const glm::mat4& world, const std::string& element) {
    if (index < 0 || index >= static_cast<int>(m_model.cameras.size())) {
        return error(element, "camera " + std::to_string(index) + " does not exist (the file has " +
                                  std::to_string(m_model.cameras.size()) + ")");
    }
    Camera& c = m_scene.cameras[index];
    if (c.placed) {
        return ok_status();  // the first node that uses a camera places it
    }
    const tinygltf::Camera& gc = m_model.cameras[index];
    const std::string name = "cameras[" + std::to_string(index) + "]";
    c.name = gc.name.empty() ? name : gc.name;
    if (gc.type == "perspective") {
        const auto& p = gc.perspective;
        if (!(p.yfov > 0.0 && p.yfov < 3.14159) || !(p.znear > 0.0) ||
            !(p.zfar == 0.0 || p.zfar > p.znear)) {
            return error(name + ".perspective",
                         "needs 0 < yfov < pi, znear > 0 and zfar > znear (or no zfar)");
        }
        c.projection = Projection::Perspective;
        c.fov_y_deg = static_cast<float>(glm::degrees(p.yfov));
        c.near_plane = static_cast<float>(p.znear);
        c.far_plane = static_cast<float>(p.zfar);  // 0: set from the scene's bounds in run()
    } else if (gc.type == "orthographic") {
        const auto& o = gc.orthographic;
        if (!(o.ymag != 0.0 && std::isfinite(o.ymag)) || !(o.znear >= 0.0) || !(o.zfar > o.znear)) {
            return error(name + ".orthographic", "needs ymag != 0, znear >= 0 and zfar > znear");
        }
        c.projection = Projection::Orthographic;
        c.ortho_ymag = static_cast<float>(std::fabs(o.ymag));
        c.near_plane = static_cast<float>(o.znear);
        c.far_plane = static_cast<float>(o.zfar);
    } else {
        return error(name + ".type", "\"" + gc.type + "\" is not perspective or orthographic");
    }
    NodeFrame f;
    if (!node_frame(world, &f)) {
        return error(element, "the node's transform has no direction (zero scale)");
    }
    c.pose = {f.position, f.position + f.forward, f.up};
    c.placed = true;
    return ok_status();
}

Result<Scene> Loader::run() {
    static const std::set<std::string> kSupported = {"KHR_texture_transform",
                                                     "KHR_materials_emissive_strength",
                                                     "KHR_materials_unlit", "KHR_lights_punctual"};
    for (const std::string& ext : m_model.extensionsRequired) {
        if (!kSupported.count(ext)) {
            return make_error(ErrorCode::Unsupported, m_file + ": extensionsRequired lists " + ext +
                                                          ", which texel does not support");
        }
    }
    for (const std::string& ext : m_model.extensionsUsed) {
        if (!kSupported.count(ext)) {
            log::warn(m_file + ": extension " + ext + " is used but not supported; it is ignored");
        }
    }
    if (m_model.scenes.empty()) {
        return make_error(ErrorCode::ParseError, m_file + ": the file has no scenes");
    }
    const int scene_index =
        m_options.scene.value_or(m_model.defaultScene >= 0 ? m_model.defaultScene : 0);
    if (scene_index < 0 || scene_index >= static_cast<int>(m_model.scenes.size())) {
        return make_error(ErrorCode::NotFound, m_file + ": scenes[" + std::to_string(scene_index) +
                                                   "] does not exist: the file has scenes 0.." +
                                                   std::to_string(m_model.scenes.size() - 1));
    }
    m_scene.name = m_file;
    m_scene.cameras.resize(m_model.cameras.size());
    for (Camera& c : m_scene.cameras) {
        c.placed = false;
    }
    for (int root : m_model.scenes[scene_index].nodes) {
        TEXEL_TRY(node(root, glm::mat4(1.0f), 0));
    }
    if (m_scene.instances.empty()) {
        return make_error(
            ErrorCode::ParseError,
            m_file + ": scenes[" + std::to_string(scene_index) + "] has no triangles to draw");
    }
    TEXEL_TRY(decode_images());
    // The file's punctual lights, or the default rig when it has none: a key directional
    // light whose intensity is close to pi, so a white Lambert surface facing it comes
    // out near 1. Ambient (standing in for image-based lighting) is there in both cases.
    m_scene.ambient = glm::vec3(0.08f);
    if (!m_file_lights.empty()) {
        m_scene.lights = m_file_lights;
    } else {
        Light key;
        key.direction = {0.4f, 0.8f, 0.45f};
        key.intensity = 3.0f;
        m_scene.lights = {key};
    }
    // The automatic camera (the CLI frames again for the image's aspect); cameras without
    // a far plane get one just behind the scene.
    const Bounds b = m_scene.bounds();
    m_scene.camera = frame_scene(m_scene, AutoCamera{}, 1.0f);
    for (Camera& c : m_scene.cameras) {
        if (c.placed && c.far_plane == 0.0f) {
            c.far_plane = std::max(glm::length(c.pose.eye - b.center()) + 2.0f * b.radius(),
                                   c.near_plane * 2.0f);
        }
    }
    return std::move(m_scene);
}

// tinygltf checks some references itself and then reports them without saying where
// ("primitive indices accessor out of bounds"). When it fails on a text .gltf, the JSON
// is read again here to name the element that is wrong, if it is one of these.
std::string locate_bad_reference(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
        return {};
    }
    auto count = [&](const char* key) {
        return j.contains(key) && j[key].is_array() ? j[key].size() : std::size_t{0};
    };
    auto check = [&](const nlohmann::json& ref, const char* kind,
                     const std::string& where) -> std::string {
        if (!ref.is_number_integer()) {
            return {};
        }
        const auto i = ref.get<long long>();
        const std::size_t n = count(kind);
        if (i < 0 || static_cast<std::size_t>(i) >= n) {
            return where + ": " + std::string(kind).substr(0, std::strlen(kind) - 1) + " " +
                   std::to_string(i) + " does not exist (the file has " + std::to_string(n) + ")";
        }
        return {};
    };
    if (j.contains("meshes") && j["meshes"].is_array()) {
        for (std::size_t m = 0; m < j["meshes"].size(); ++m) {
            const auto& mesh = j["meshes"][m];
            if (!mesh.is_object() || !mesh.contains("primitives") ||
                !mesh["primitives"].is_array()) {
                continue;
            }
            for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
                const auto& prim = mesh["primitives"][p];
                const std::string where =
                    "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) + "]";
                if (!prim.is_object()) {
                    continue;
                }
                if (prim.contains("indices")) {
                    if (auto e = check(prim["indices"], "accessors", where + ".indices");
                        !e.empty()) {
                        return e;
                    }
                }
                if (prim.contains("attributes") && prim["attributes"].is_object()) {
                    for (const auto& [name, ref] : prim["attributes"].items()) {
                        if (auto e = check(ref, "accessors", where + ".attributes." + name);
                            !e.empty()) {
                            return e;
                        }
                    }
                }
            }
        }
    }
    if (j.contains("accessors") && j["accessors"].is_array()) {
        for (std::size_t a = 0; a < j["accessors"].size(); ++a) {
            const auto& acc = j["accessors"][a];
            if (acc.is_object() && acc.contains("bufferView")) {
                if (auto e = check(acc["bufferView"], "bufferViews",
                                   "accessors[" + std::to_string(a) + "].bufferView");
                    !e.empty()) {
                    return e;
                }
            }
        }
    }
    return {};
}

}  // namespace

Result<Scene> load_gltf(const fs::path& path, const GltfOptions& options) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        return make_error(ErrorCode::NotFound, path.string() + ": file not found");
    }
    ImageStore store;
    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(keep_image_bytes, &store);
    // Every file tinygltf reads (buffers, images) is recorded: the scene's inputs, which a
    // caller must never overwrite.
    std::vector<fs::path> read_files{path};
    tinygltf::FsCallbacks fs_callbacks{
        &tinygltf::FileExists, &tinygltf::ExpandFilePath,
        [](std::vector<unsigned char>* out, std::string* err, const std::string& file, void* user) {
            static_cast<std::vector<fs::path>*>(user)->push_back(file);
            return tinygltf::ReadWholeFile(out, err, file, nullptr);
        },
        &tinygltf::WriteWholeFile, &read_files};
    gltf.SetFsCallbacks(fs_callbacks);
    tinygltf::Model model;
    std::string err, warn;
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const bool ok = ext == ".glb" ? gltf.LoadBinaryFromFile(&model, &err, &warn, path.string())
                                  : gltf.LoadASCIIFromFile(&model, &err, &warn, path.string());
    if (!warn.empty()) {
        log::warn(path.string() + ": " + warn);
    }
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) {
            err.pop_back();
        }
        if (ext != ".glb") {
            if (const std::string where = locate_bad_reference(path); !where.empty()) {
                return make_error(ErrorCode::ParseError, path.string() + ": " + where);
            }
        }
        return make_error(ErrorCode::ParseError, path.string() + ": cannot load glTF: " + err);
    }
    Loader loader(path, model, store, options);
    auto scene = loader.run();
    if (!scene) {
        // Messages name the file by its name; give the whole path once.
        return make_error(scene.error().code, scene.error().message + " (" + path.string() + ")");
    }
    scene->source_files = std::move(read_files);
    return scene;
}

}  // namespace texel::scene
