#pragma once
// Internals of the glTF loader (scene/gltf_loader.hpp), shared by its source files:
//   gltf_loader.cpp     load_gltf, Loader::run
//   gltf_validate.cpp   the checks before tinygltf (gltf_validate.hpp)
//   gltf_accessors.cpp  accessors and buffer views, every range checked
//   gltf_materials.cpp  materials, textures, samplers, image decoding (in parallel)
//   gltf_meshes.cpp     primitives -> meshes (attributes, triangle lists, tangents)
//   gltf_nodes.cpp      the node hierarchy, KHR_lights_punctual, cameras
//   gltf_extension_reader.cpp  material modules' extension objects (ExtensionReader)
// Not part of the engine's interface: only these files include it.

#include <tiny_gltf.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "image/texture_cache.hpp"
#include "image/texture_load.hpp"
#include "scene/gltf_loader.hpp"

namespace texel::scene::gltf {

// The deepest JSON nesting texel hands to tinygltf (real files nest about 10 deep; extras
// may go further).
inline constexpr std::size_t kMaxJsonDepth = 256;
namespace fs = std::filesystem;

// Encoded image bytes as tinygltf found them (file, data URI or buffer view), kept by
// image index. They are decoded only when a material uses the image: DamagedHelmet has
// five 2048^2 JPEGs, and decoding the unused ones cost a second.
struct ImageStore {
    std::map<int, std::vector<unsigned char>> encoded;
};

// A primitive's vertex attributes as read, each checked against POSITION's count.
struct PrimitiveData {
    std::vector<float> positions, normals, uvs, uvs1, colors, tangents;
    int color_components = 4;
    std::size_t count = 0;  // vertices
};

class Loader {
public:
    Loader(const fs::path& path, const tinygltf::Model& model, ImageStore& store,
           const GltfOptions& options)
        : m_file(path.filename().string()), m_model(model), m_store(store), m_options(options) {}

    Result<Scene> run();

private:
    friend class ExtensionReader;  // material modules read their textures through texture_info
    Error error(const std::string& element, const std::string& what) const {
        return make_error(ErrorCode::ParseError, m_file + ": " + element + ": " + what);
    }
    // Counts `bytes` against GltfOptions::max_memory before they are allocated for
    // `element` (`what` says what they hold).
    Status claim(std::uint64_t bytes, const std::string& element, const std::string& what) const;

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
    // The material's core texture slots (called by material()).
    Status material_textures(const tinygltf::Material& gmat, const std::string& mat_name,
                             Material& mat);
    // The material modules' extensions (scene/material_modules.hpp) the material has.
    Status material_modules(const tinygltf::Material& gmat, const std::string& mat_name,
                            Material& mat);
    // Decodes every image the drawn materials use, on all cores.
    Status decode_images();
    // The parts of decode_images(), in gltf_materials.cpp.
    struct DecodeJob;
    // What the images take decoded, from their headers, claimed before any is decoded.
    Status claim_decoded_images() const;
    // One (image, use) into its scene texture: from the texture cache, or decoded.
    Status decode_job(const DecodeJob& job, image::TextureCache* cache,
                      std::optional<TextureCacheWrite>& deferred);
    // KTX2: the file's colour space and its own mip levels when it has them (kept on `tex`;
    // nothing returned), else its base level to make the chain from.
    Result<std::optional<image::TextureImage>> ktx2_base(const DecodeJob& job,
                                                         const std::vector<unsigned char>& bytes,
                                                         Texture& tex, std::string& origin);
    // The level the view needs first (GltfOptions::pick_level), 0 without level picking.
    std::uint32_t first_level(const DecodeJob& job, std::uint32_t w, std::uint32_t h) const;
    // `base` and its CPU chain from first_level on (or `base` alone without CPU mips).
    image::TextureLevels chain_levels(const DecodeJob& job, image::TextureImage& base) const;
    Status node(int index, const glm::mat4& parent, int depth);
    Status light(int index, const glm::mat4& world, const std::string& element);
    Status camera(int index, const glm::mat4& world, const std::string& element);
    Result<std::vector<int>> mesh(int index);
    // The parts of mesh(): attributes, the triangle list (strips and fans unrolled), the
    // scene mesh, and the material (with tangents generated for a normal map).
    Result<PrimitiveData> read_attributes(const tinygltf::Primitive& prim,
                                          const std::string& where) const;
    // `given`: indices already read (a Draco primitive's), else the primitive's accessor.
    Result<std::vector<std::uint32_t>> triangle_list(
        const tinygltf::Primitive& prim, int mode, std::size_t count, const std::string& where,
        std::optional<std::vector<std::uint32_t>> given = std::nullopt) const;
    // Positions finite, colours finite and clamped to [0, 1].
    Status check_values(PrimitiveData& d, const std::string& where) const;
    // EXT_meshopt_compression: every compressed buffer view decoded (and filtered) into
    // m_decoded_views, which read_view then reads instead of the (fallback) buffer.
    Status decode_meshopt();
    // KHR_draco_mesh_compression: the attributes the Draco data holds (the others from
    // their accessors) and its triangles (gltf_compression.cpp).
    Result<PrimitiveData> read_draco(const tinygltf::Primitive& prim, const std::string& where,
                                     std::vector<std::uint32_t>* indices) const;
    Result<int> primitive_material(const tinygltf::Primitive& prim, const std::string& where,
                                   const PrimitiveData& data, Mesh& mesh);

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
    std::map<int, int> m_scene_mesh_material;                   // scene mesh -> scene material
    std::map<int, std::vector<unsigned char>> m_decoded_views;  // EXT_meshopt_compression
    mutable std::uint64_t m_claimed = 0;                        // bytes counted by claim()
    int m_default_material = -1;
    int m_variant = -1;  // KHR_materials_variants index of GltfOptions::variant, -1 none
};

// True when the primitive is KHR_draco_mesh_compression'ed (gltf_compression.cpp).
bool is_draco(const tinygltf::Primitive& prim);
// A .glb around `json` and the BIN chunk of the original (check_json rewrote the JSON).
std::vector<unsigned char> rebuild_glb(const std::string& json,
                                       std::optional<std::span<const unsigned char>> bin);

// The extensions texel implements (gltf_loader.cpp).
const std::vector<std::string>& supported_extensions();

// Component helpers (gltf_accessors.cpp).
std::size_t component_size(int type);
float component_value(const unsigned char* p, int type, bool normalized);

// tinygltf's image callback: keeps the encoded bytes in the ImageStore (`user`).
bool keep_image_bytes(tinygltf::Image* img, int index, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void* user);

}  // namespace texel::scene::gltf
