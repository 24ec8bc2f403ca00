#include "scene/gltf_loader.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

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

Result<image::Image> decode_image(const std::vector<unsigned char>& bytes, const tinygltf::Image& img,
                                  const std::string& where) {
    std::string ext = "png";
    if (img.mimeType == "image/jpeg" || (bytes.size() > 2 && bytes[0] == 0xff && bytes[1] == 0xd8)) {
        ext = "jpg";
    }
    OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::open("memory." + ext, nullptr, &proxy);
    if (!in) {
        return make_error(ErrorCode::ParseError, where + ": cannot decode image: " + OIIO::geterror());
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels < 1 || spec.nchannels > 4) {
        return make_error(ErrorCode::Unsupported, where + ": unsupported image (" + std::to_string(spec.width) + "x" +
                                                      std::to_string(spec.height) + "x" +
                                                      std::to_string(spec.nchannels) + ")");
    }
    const bool sixteen = spec.format == OIIO::TypeDesc::UINT16;
    image::Image out(static_cast<std::uint32_t>(spec.width), static_cast<std::uint32_t>(spec.height),
                     static_cast<std::uint32_t>(spec.nchannels), sixteen ? image::PixelType::U16 : image::PixelType::U8);
    if (!in->read_image(0, 0, 0, spec.nchannels, sixteen ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8,
                        out.data())) {
        return make_error(ErrorCode::ParseError, where + ": cannot decode image: " + in->geterror());
    }
    return out;
}

class Loader {
public:
    Loader(const fs::path& path, const tinygltf::Model& model, ImageStore& store, const GltfOptions& options)
        : m_file(path.filename().string()), m_model(model), m_store(store), m_options(options) {}

    Result<Scene> run();

private:
    Error error(const std::string& element, const std::string& what) const {
        return make_error(ErrorCode::ParseError, m_file + ": " + element + ": " + what);
    }

    // Values of an accessor as floats, `components` per element (normalised integers are
    // mapped to [0, 1] or [-1, 1]; plain integers keep their value). Sparse accessors are
    // applied. Every index and byte range is checked.
    Result<std::vector<float>> read_floats(int accessor, int components, const std::string& element) const;
    Result<std::vector<std::uint32_t>> read_indices(int accessor, const std::string& element) const;
    Status read_view(int view, std::size_t offset, std::size_t count, std::size_t element_size, int stride_override,
                     const std::string& element, const unsigned char** data, std::size_t* stride) const;

    Result<int> texture(int texture_index, image::TextureUsage usage, const std::string& element);
    Status node(int index, const glm::mat4& parent, int depth);
    Result<std::vector<int>> mesh(int index);

    std::string m_file;
    const tinygltf::Model& m_model;
    ImageStore& m_store;
    GltfOptions m_options;
    Scene m_scene;
    std::map<int, std::vector<int>> m_meshes;  // glTF mesh -> scene meshes (one per primitive)
    std::map<int, int> m_materials;            // glTF material -> scene material
    std::map<std::pair<int, image::TextureUsage>, int> m_textures;  // (glTF texture, use) -> scene texture
    std::map<int, int> m_scene_mesh_material;  // scene mesh -> scene material
    int m_default_material = -1;
};

std::size_t component_size(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

float component_value(const unsigned char* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const auto v = static_cast<float>(*reinterpret_cast<const std::int8_t*>(p));
            return normalized ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0f : *p;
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
        default: return 0.0f;
    }
}

Status Loader::read_view(int view, std::size_t offset, std::size_t count, std::size_t element_size,
                         int stride_override, const std::string& element, const unsigned char** data,
                         std::size_t* stride) const {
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
                                    std::to_string(bv.byteOffset + bv.byteLength) + " lie beyond buffers[" +
                                    std::to_string(bv.buffer) + "] (" + std::to_string(buffer.data.size()) + " bytes)");
    }
    *stride = stride_override > 0 ? static_cast<std::size_t>(stride_override)
                                  : (bv.byteStride ? bv.byteStride : element_size);
    const std::size_t needed = count == 0 ? 0 : offset + (count - 1) * *stride + element_size;
    if (needed > bv.byteLength) {
        return error(element, "needs " + std::to_string(needed) + " bytes of " + view_name + ", which has " +
                                  std::to_string(bv.byteLength));
    }
    *data = buffer.data.data() + bv.byteOffset + offset;
    return ok_status();
}

Result<std::vector<float>> Loader::read_floats(int index, int components, const std::string& element) const {
    if (index < 0 || index >= static_cast<int>(m_model.accessors.size())) {
        return error(element, "accessor " + std::to_string(index) + " does not exist (the file has " +
                                  std::to_string(m_model.accessors.size()) + ")");
    }
    const tinygltf::Accessor& a = m_model.accessors[index];
    const int n = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    const std::size_t csize = component_size(a.componentType);
    if (n != components || csize == 0) {
        return error(element, "accessors[" + std::to_string(index) + "] has " + std::to_string(n) +
                                  " components of type " + std::to_string(a.componentType) + ", expected " +
                                  std::to_string(components));
    }
    std::vector<float> out(a.count * static_cast<std::size_t>(n), 0.0f);
    if (a.bufferView >= 0) {
        const unsigned char* data = nullptr;
        std::size_t stride = 0;
        TEXEL_TRY(read_view(a.bufferView, a.byteOffset, a.count, csize * n, 0,
                            element + " (accessors[" + std::to_string(index) + "])", &data, &stride));
        for (std::size_t i = 0; i < a.count; ++i) {
            for (int c = 0; c < n; ++c) {
                out[i * n + c] = component_value(data + i * stride + c * csize, a.componentType, a.normalized);
            }
        }
    }
    if (a.sparse.isSparse) {
        const auto& sp = a.sparse;
        const std::string sparse_name = element + " (accessors[" + std::to_string(index) + "].sparse)";
        const std::size_t isize = component_size(sp.indices.componentType);
        const unsigned char* idx = nullptr;
        const unsigned char* val = nullptr;
        std::size_t istride = 0, vstride = 0;
        TEXEL_TRY(read_view(sp.indices.bufferView, sp.indices.byteOffset, sp.count, isize, static_cast<int>(isize),
                            sparse_name + ".indices", &idx, &istride));
        TEXEL_TRY(read_view(sp.values.bufferView, sp.values.byteOffset, sp.count, csize * n,
                            static_cast<int>(csize * n), sparse_name + ".values", &val, &vstride));
        for (int k = 0; k < sp.count; ++k) {
            const auto target = static_cast<std::size_t>(component_value(idx + k * istride, sp.indices.componentType, false));
            if (target >= a.count) {
                return error(sparse_name, "index " + std::to_string(target) + " >= count " + std::to_string(a.count));
            }
            for (int c = 0; c < n; ++c) {
                out[target * n + c] = component_value(val + k * vstride + c * csize, a.componentType, a.normalized);
            }
        }
    }
    return out;
}

Result<std::vector<std::uint32_t>> Loader::read_indices(int index, const std::string& element) const {
    if (index >= 0 && index < static_cast<int>(m_model.accessors.size())) {
        const int type = m_model.accessors[index].componentType;
        if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
            return error(element, "indices must be unsigned integers (component type " + std::to_string(type) + ")");
        }
    }
    auto values = read_floats(index, 1, element);
    TEXEL_TRY(values);
    std::vector<std::uint32_t> out;
    out.reserve(values->size());
    for (float v : *values) {
        out.push_back(static_cast<std::uint32_t>(v));  // u32 indices above 2^24 lose nothing: read exactly below
    }
    const tinygltf::Accessor& a = m_model.accessors[index];
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT && a.bufferView >= 0 && !a.sparse.isSparse) {
        const unsigned char* data = nullptr;
        std::size_t stride = 0;
        TEXEL_TRY(read_view(a.bufferView, a.byteOffset, a.count, 4, 0, element, &data, &stride));
        for (std::size_t i = 0; i < a.count; ++i) {
            std::memcpy(&out[i], data + i * stride, 4);
        }
    }
    return out;
}

Sampler map_sampler(const tinygltf::Model& model, int index, float default_anisotropy) {
    Sampler s;
    s.max_anisotropy = default_anisotropy;  // engine default: trilinear + anisotropy
    if (index < 0 || index >= static_cast<int>(model.samplers.size())) {
        return s;
    }
    const tinygltf::Sampler& g = model.samplers[index];
    auto wrap = [](int w) {
        switch (w) {
            case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Wrap::ClampToEdge;
            case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Wrap::MirroredRepeat;
            default: return Wrap::Repeat;
        }
    };
    s.wrap_s = wrap(g.wrapS);
    s.wrap_t = wrap(g.wrapT);
    if (g.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) {
        s.mag = Filter::Nearest;
    }
    switch (g.minFilter) {
        case TINYGLTF_TEXTURE_FILTER_NEAREST: s.min = Filter::Nearest; s.mip = MipFilter::None; break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR: s.min = Filter::Linear; s.mip = MipFilter::None; break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST: s.min = Filter::Nearest; s.mip = MipFilter::Nearest; break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST: s.min = Filter::Linear; s.mip = MipFilter::Nearest; break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR: s.min = Filter::Nearest; s.mip = MipFilter::Linear; break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR: s.min = Filter::Linear; s.mip = MipFilter::Linear; break;
        default: break;  // undefined: the engine default (trilinear + anisotropy)
    }
    // An explicit filter choice is honoured as written: no anisotropy added to it.
    if (g.minFilter != -1 || g.magFilter != -1) {
        s.max_anisotropy = 1.0f;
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
    const std::string image_name = "images[" + std::to_string(t.source) + "]" + (gi.uri.empty() ? "" : " (" + gi.uri + ")");
    auto bytes = m_store.encoded.find(t.source);
    if (bytes == m_store.encoded.end()) {
        return error(image_name, "could not be read");
    }
    auto decoded = decode_image(bytes->second, gi, m_file + ": " + image_name);
    TEXEL_TRY(decoded);
    auto prepared = image::prepare_texture(*decoded, usage,
                                           m_options.max_texture_dimension,
                                           m_file + ": images[" + std::to_string(t.source) + "]");
    TEXEL_TRY(prepared);
    Texture tex;
    tex.name = gi.uri.empty() ? (gi.name.empty() ? name : gi.name) : gi.uri;
    tex.pixels = std::move(prepared->pixels);
    tex.format = prepared->format;
    tex.sampler = map_sampler(m_model, t.sampler, m_options.default_anisotropy);
    m_scene.textures.push_back(std::move(tex));
    const int id = static_cast<int>(m_scene.textures.size()) - 1;
    m_textures[{index, usage}] = id;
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
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            log::warn(m_file + ": " + where + ": mode " + std::to_string(mode) + " (points or lines) is not drawn");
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
                return error(where + ".attributes.POSITION", "element " + std::to_string(i / 3) + " is not finite");
            }
        }
        std::vector<float> normals, uvs, tangents;
        if (auto it = prim.attributes.find("TANGENT"); it != prim.attributes.end()) {
            auto t = read_floats(it->second, 4, where + ".attributes.TANGENT");
            TEXEL_TRY(t);
            tangents = std::move(*t);
            if (tangents.size() != count * 4) {
                return error(where + ".attributes.TANGENT", "count differs from POSITION's " + std::to_string(count));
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
        for (const auto& [name, data] : {std::pair{"NORMAL", &normals}, std::pair{"TEXCOORD_0", &uvs}}) {
            const std::size_t per = std::string(name) == "NORMAL" ? 3 : 2;
            if (!data->empty() && data->size() != count * per) {
                return error(where + ".attributes." + name, "count differs from POSITION's " + std::to_string(count));
            }
        }
        std::vector<std::uint32_t> indices;
        if (prim.indices >= 0) {
            auto idx = read_indices(prim.indices, where + ".indices");
            TEXEL_TRY(idx);
            indices = std::move(*idx);
            for (std::uint32_t i : indices) {
                if (i >= count) {
                    return error(where + ".indices",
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
            tris.assign(indices.begin(), indices.end() - static_cast<std::ptrdiff_t>(indices.size() % 3));
        } else {
            for (std::size_t i = 2; i < indices.size(); ++i) {
                if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                    const bool odd = i % 2;
                    tris.insert(tris.end(), {indices[i - 2], indices[odd ? i : i - 1], indices[odd ? i - 1 : i]});
                } else {
                    tris.insert(tris.end(), {indices[0], indices[i - 1], indices[i]});
                }
            }
        }
        Mesh m;
        m.name = gm.name.empty() ? where : gm.name;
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
            }
        } else {
            for (std::uint32_t i = 0; i < count; ++i) {
                m.vertices.push_back(vertex(i));
                if (!tangents.empty()) {
                    m.tangents.emplace_back(tangents[i * 4], tangents[i * 4 + 1], tangents[i * 4 + 2],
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
        int material = -1;
        if (prim.material >= 0) {
            if (prim.material >= static_cast<int>(m_model.materials.size())) {
                return error(where + ".material", "material " + std::to_string(prim.material) + " does not exist");
            }
            if (auto it = m_materials.find(prim.material); it != m_materials.end()) {
                material = it->second;
            } else {
                const tinygltf::Material& gmat = m_model.materials[prim.material];
                const std::string mat_name = "materials[" + std::to_string(prim.material) + "]";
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
                    auto tex = texture(pbr.baseColorTexture.index, image::TextureUsage::Color,
                                       mat_name + ".pbrMetallicRoughness.baseColorTexture");
                    TEXEL_TRY(tex);
                    mat.base_color_texture = *tex;
                }
                if (gmat.normalTexture.index >= 0) {
                    auto tex = texture(gmat.normalTexture.index, image::TextureUsage::Data, mat_name + ".normalTexture");
                    TEXEL_TRY(tex);
                    mat.normal_texture = *tex;
                    mat.normal_scale = static_cast<float>(gmat.normalTexture.scale);
                }
                if (pbr.metallicRoughnessTexture.index >= 0) {
                    auto tex = texture(pbr.metallicRoughnessTexture.index, image::TextureUsage::Data,
                                       mat_name + ".pbrMetallicRoughness.metallicRoughnessTexture");
                    TEXEL_TRY(tex);
                    mat.metallic_roughness_texture = *tex;
                }
                m_scene.materials.push_back(mat);
                material = static_cast<int>(m_scene.materials.size()) - 1;
                m_materials[prim.material] = material;
            }
        } else {
            if (m_default_material < 0) {
                Material mat;  // glTF's default: white, metallic 1, roughness 1
                mat.name = "glTF default material";
                mat.shading = Shading::MetallicRoughness;
                m_scene.materials.push_back(mat);
                m_default_material = static_cast<int>(m_scene.materials.size()) - 1;
            }
            material = m_default_material;
        }
        // A normal map needs tangents: generated (MikkTSpace-style) when the file has none.
        if (m_scene.materials[material].normal_texture >= 0 && m.tangents.size() != m.vertices.size()) {
            if (uvs.empty()) {
                log::warn(m_file + ": " + where + ": normal map without TEXCOORD_0; the map is ignored");
                Material plain = m_scene.materials[material];
                plain.normal_texture = -1;
                m_scene.materials.push_back(plain);
                material = static_cast<int>(m_scene.materials.size()) - 1;
            } else {
                m = generate_tangents(m);
            }
        }
        m_scene.meshes.push_back(std::move(m));
        ids.push_back(static_cast<int>(m_scene.meshes.size()) - 1);
        m_scene_mesh_material[ids.back()] = material;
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
    for (int child : n.children) {
        TEXEL_TRY(node(child, world, depth + 1));
    }
    return ok_status();
}

Result<Scene> Loader::run() {
    static const std::set<std::string> kSupported = {};
    for (const std::string& ext : m_model.extensionsRequired) {
        if (!kSupported.count(ext)) {
            return make_error(ErrorCode::Unsupported,
                              m_file + ": extensionsRequired lists " + ext + ", which texel does not support");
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
    const int scene_index = m_options.scene.value_or(m_model.defaultScene >= 0 ? m_model.defaultScene : 0);
    if (scene_index < 0 || scene_index >= static_cast<int>(m_model.scenes.size())) {
        return make_error(ErrorCode::NotFound, m_file + ": --scene " + std::to_string(scene_index) +
                                                   ": the file has scenes 0.." +
                                                   std::to_string(m_model.scenes.size() - 1));
    }
    m_scene.name = m_file;
    for (int root : m_model.scenes[scene_index].nodes) {
        TEXEL_TRY(node(root, glm::mat4(1.0f), 0));
    }
    if (m_scene.instances.empty()) {
        return make_error(ErrorCode::ParseError,
                          m_file + ": scenes[" + std::to_string(scene_index) + "] has no triangles to draw");
    }
    // No lights are read yet: the default rig, a key directional light and ambient. The
    // key's intensity is close to pi so a white Lambert surface facing it comes out near 1.
    m_scene.light.direction = {0.4f, 0.8f, 0.45f};
    m_scene.light.intensity = 3.0f;
    m_scene.light.ambient = glm::vec3(0.08f);
    // Camera framing the bounding sphere.
    const Bounds b = m_scene.bounds();
    const float radius = std::max(b.radius(), 1e-4f);
    m_scene.camera.fov_y_deg = 45.0f;
    m_scene.camera.pose = math::orbit(b.center(), 30.0f, 20.0f, 1.1f * math::framing_distance(radius, 45.0f, 1.0f));
    m_scene.camera.near_plane = radius * 0.01f;
    m_scene.camera.far_plane = radius * 20.0f;
    return std::move(m_scene);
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
    tinygltf::Model model;
    std::string err, warn;
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const bool ok = ext == ".glb" ? gltf.LoadBinaryFromFile(&model, &err, &warn, path.string())
                                  : gltf.LoadASCIIFromFile(&model, &err, &warn, path.string());
    if (!warn.empty()) {
        log::warn(path.string() + ": " + warn);
    }
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) {
            err.pop_back();
        }
        return make_error(ErrorCode::ParseError, path.string() + ": cannot load glTF: " + err);
    }
    Loader loader(path, model, store, options);
    auto scene = loader.run();
    if (!scene) {
        // Messages name the file by its name; give the whole path once.
        return make_error(scene.error().code, scene.error().message + " (" + path.string() + ")");
    }
    return scene;
}

}  // namespace texel::scene
