#pragma once
// glTF input checked before tinygltf reads it, so that a hostile or broken file is refused
// with a message naming the element and what was expected, instead of tinygltf's generic
// "Invalid glTF binary." or a silent wrong picture. The rules follow the glTF 2.0
// specification and what the Khronos glTF-Validator reports; docs/hostile-input.md
// lists them, with the cases that are only warnings (files in the wild do them and
// viewers accept them).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"

namespace texel::scene::gltf {

// What a GLB container holds: its JSON text and its BIN chunk (when present).
struct GlbChunks {
    std::string_view json;
    std::optional<std::span<const unsigned char>> bin;
};

// The 12-byte header and the chunk headers of a .glb file (`file` names it in messages):
// magic, version 2, a total length equal to the file's, a JSON chunk first, an optional
// BIN chunk second, every chunk inside the file. Warnings (an unaligned chunk length,
// unknown chunk types, which the specification says to skip) go to `warnings`.
Result<GlbChunks> check_glb(std::span<const unsigned char> bytes, const std::string& file,
                            std::vector<std::string>* warnings);

// The glTF JSON's structure: asset.version 2.x, extensionsRequired against what texel
// implements (`supported`), every index reference an integer in range, enums, array
// lengths, accessor and buffer-view ranges in overflow-safe arithmetic, attribute formats,
// buffer and image URIs (relative paths and data: URIs; files regular and large enough).
// `base_dir` is the file's folder; `glb` the container's chunks (nullptr for .gltf).
// Where tinygltf could not take the JSON as it is (Draco primitives' indices), the JSON to
// hand it instead goes to `rewritten`; it is left empty otherwise.
Status check_json(std::string_view text, const std::string& file,
                  const std::filesystem::path& base_dir, const GlbChunks* glb,
                  const std::vector<std::string>& supported, std::vector<std::string>* warnings,
                  std::string* rewritten = nullptr);

}  // namespace texel::scene::gltf
