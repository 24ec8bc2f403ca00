#pragma once
// Locations texel reads from and writes to, independent of the current directory.

#include <filesystem>

namespace texel::paths {

// Folder holding the running executable (from /proc/self/exe).
std::filesystem::path executable_dir();

// GLSL sources: $TEXEL_SHADER_DIR if set, else <exe>/../share/texel/shaders (build tree and
// install tree alike). Empty path when none of them exists.
std::filesystem::path shader_dir();

// texel's own on-disk caches (SPIR-V, VkPipelineCache): $TEXEL_CACHE_DIR if set, else
// $XDG_CACHE_HOME/texel, else ~/.cache/texel. Not created here.
std::filesystem::path cache_dir();

}  // namespace texel::paths
