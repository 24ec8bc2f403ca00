#pragma once
// glTF 2.0 scenes (.gltf with external files or data URIs, and .glb) into scene::Scene.
//
// Read: the node hierarchy (TRS or matrix) of the default scene or a chosen one; every
// triangle primitive (lists, strips and fans; u8/u16/u32 indices or none) with POSITION,
// NORMAL (flat normals generated when absent, as the spec asks), TANGENT (generated when
// a normal map needs it, scene/tangents.hpp), TEXCOORD_0, TEXCOORD_1 and COLOR_0 (vec3
// or vec4, float or normalised integers); accessors of any component type, normalised
// and sparse; materials (base colour, metallic-roughness, normal with scale, occlusion
// with strength, emissive; alpha mode and cutoff; doubleSided; each texture's texCoord);
// samplers mapped exactly (wrap S/T, mag filter, all six min filters; an undefined filter
// gets the engine default); cameras placed by their nodes; KHR_lights_punctual.
// Extensions read: KHR_texture_transform, KHR_materials_emissive_strength,
// KHR_materials_unlit, KHR_lights_punctual. Another extension listed in
// extensionsRequired is an error, reported before any other check; one only in
// extensionsUsed a warning. The container and the JSON's structure are checked before
// tinygltf parses them (scene/gltf_validate.hpp), and what a scene claims (vertex data,
// decoded textures) is counted against GltfOptions::max_memory before it is allocated.
// Not read: animations, skins, morph targets, points and lines (skipped with a warning),
// texture coordinate sets beyond 1, COLOR_1 and up.
//
// Every error names the file and the element, e.g.
// "box.gltf: meshes[0].primitives[0].indices: index 31 >= vertex count 24".

#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "core/result.hpp"
#include "scene/scene.hpp"

namespace texel::scene {

struct GltfOptions {
    std::optional<int> scene;  // glTF scene index; default: the file's default scene
    // KHR_materials_variants: the variant (by name) whose mappings replace primitives'
    // materials; "": every primitive keeps its default material, as the extension says. An
    // unknown name is an error listing the file's variants.
    std::string variant;
    std::uint32_t max_texture_dimension = 16384;
    // Each texture's mip chain made on the CPU as it is decoded (Texture::mips), on the
    // decoding threads, so the renderer only copies it.
    bool cpu_mips = false;
    // Decoded textures (with their CPU mips) are read from and written to this cache.
    std::optional<std::filesystem::path> texture_cache_dir;
    std::uint64_t texture_cache_limit = 2ull << 30;
    // With cpu_mips: the first level of texture `index` (of the scene being loaded, whose
    // geometry, materials and samplers are there, pixels not yet) worth loading, given its
    // full size; the finer ones are neither kept nor cached (Texture::level). Called from
    // the decoding threads, once per texture, with the size read from the cache entry or
    // the image header. Unset: every level.
    std::function<std::uint32_t(const Scene& scene, int index, std::uint32_t width,
                                std::uint32_t height)>
        pick_level;
    // With texture_cache_dir: the entries of textures decoded now are not written while
    // loading but listed here, for the caller to write (write_texture_cache) while the CPU
    // has time, e.g. while the device compiles shaders.
    std::vector<struct TextureCacheWrite>* defer_cache_writes = nullptr;
    // The most bytes the decoded scene may claim (vertex data as read, textures as RGBA with
    // their mips, from the image headers), checked before each is allocated (--max-memory).
    // 0: no limit.
    std::uint64_t max_memory = 0;
    // Geometry, materials and nodes only: no image is decoded (every Texture's pixels stay
    // empty), for tools that read meshes alone (texel bake-normals). Not for rendering.
    bool geometry_only = false;
};

// A texture-cache entry the loader left to its caller: scene texture `texture` as loaded.
struct TextureCacheWrite {
    int texture = -1;
    std::uint64_t key = 0;
    std::uint32_t source_channels = 0;
};
// Writes the entries from the scene's textures (their pixels and mips, unchanged since
// loading). Failures are warnings: a cache that cannot be written is no error.
void write_texture_cache(const Scene& scene, const std::vector<TextureCacheWrite>& writes,
                         const std::filesystem::path& dir, std::uint64_t limit);

Result<Scene> load_gltf(const std::filesystem::path& path, const GltfOptions& options = {});

}  // namespace texel::scene
