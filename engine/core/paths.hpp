#pragma once
// Locations texel reads from and writes to, independent of the current directory.

#include <filesystem>

namespace texel::paths {

// Folder holding the running executable (from /proc/self/exe).
std::filesystem::path executable_dir();

// A file or folder texel installs (`relative` to the prefix, e.g. share/texel/shaders):
// <exe>/../relative (the build tree and the install tree alike), else under the install
// prefix (CMAKE_INSTALL_PREFIX when texel was configured, or set_install_prefix). Empty
// when neither exists.
std::filesystem::path installed(const std::filesystem::path& relative);
// For programs built against an installed texel that do not live in its prefix and whose
// texel was installed elsewhere than configured (texelConfig.cmake gives the prefix as
// texel_INSTALL_PREFIX).
void set_install_prefix(const std::filesystem::path& prefix);

// GLSL sources: $TEXEL_SHADER_DIR if set, else installed("share/texel/shaders").
std::filesystem::path shader_dir();

// texel's own on-disk caches (SPIR-V, VkPipelineCache): $TEXEL_CACHE_DIR if set, else
// $XDG_CACHE_HOME/texel, else ~/.cache/texel. Not created here.
std::filesystem::path cache_dir();

}  // namespace texel::paths
