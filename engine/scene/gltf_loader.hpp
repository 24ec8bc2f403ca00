#pragma once
// glTF 2.0 scenes (.gltf with external files or data URIs, and .glb) into scene::Scene.
//
// Read so far: the node hierarchy (TRS or matrix) of the default scene or a chosen one;
// every triangle primitive (lists, strips and fans; u8/u16/u32 indices or none) with
// POSITION, NORMAL (flat normals generated when absent, as the spec asks) and TEXCOORD_0;
// accessors of any component type, normalised integers and sparse accessors; materials'
// baseColorFactor, baseColorTexture and doubleSided; samplers mapped exactly (wrap S/T,
// mag filter, all six min filters; an undefined filter gets the engine default).
// Not read yet (a later part of the glTF issue): metallic-roughness, normal, occlusion and
// emissive textures, TEXCOORD_1, COLOR_0, TANGENT, alpha modes, cameras, lights and every
// extension: an extension listed in extensionsRequired is an error, one only in
// extensionsUsed a warning.
//
// Every error names the file and the element, e.g.
// "box.gltf: meshes[0].primitives[0].indices: index 31 >= vertex count 24".

#include <filesystem>
#include <optional>

#include "core/result.hpp"
#include "scene/scene.hpp"

namespace texel::scene {

struct GltfOptions {
    std::optional<int> scene;            // glTF scene index; default: the file's default scene
    std::uint32_t max_texture_dimension = 16384;
    float default_anisotropy = 16.0f;    // for samplers whose filters are undefined (clamped by the device)
};

Result<Scene> load_gltf(const std::filesystem::path& path, const GltfOptions& options = {});

}  // namespace texel::scene
