#pragma once
// GLSL -> SPIR-V at run time with glslang, for Vulkan 1.3 / SPIR-V 1.6.
//
// Sources live under one shader root (shaders/ in the tree). `#include "x"` looks beside
// the including file first, then in <root>/include; `#include <x>` only in <root>/include.
// Variants are selected with defines, injected as a preamble after #version.
//
// Compiled SPIR-V is cached on disk under <cache>/spirv/<key>.spv, the key hashing the
// source, every file it includes (transitively, found by scanning include lines), the
// defines, the glslang version and the target. A disabled cache (empty folder) compiles
// every time.
//
// One compiler object per program; not thread-safe.

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/result.hpp"

namespace texel::shader {

enum class ShaderStage : std::uint8_t {
    Vertex,
    Fragment,
    Compute,
    Geometry,
    TessControl,
    TessEvaluation
};

const char* stage_name(ShaderStage stage);
// From the file extension: .vert .frag .comp .geom .tesc .tese
Result<ShaderStage> stage_from_path(const std::filesystem::path& path);

using Defines = std::vector<std::pair<std::string, std::string>>;

struct CompiledShader {
    std::vector<std::uint32_t> spirv;
    ShaderStage stage = ShaderStage::Vertex;
    std::string key;  // cache key, hex
    bool cache_hit = false;
};

struct CompilerStats {
    std::uint32_t compiled = 0;    // glslang runs
    std::uint32_t cache_hits = 0;  // served from disk
    double total_ms = 0.0;         // time in compile(), hits included
};

class ShaderCompiler {
public:
    // `cache_dir` empty disables the SPIR-V cache.
    ShaderCompiler(std::filesystem::path shader_root, std::filesystem::path cache_dir);
    ~ShaderCompiler();
    ShaderCompiler(const ShaderCompiler&) = delete;
    ShaderCompiler& operator=(const ShaderCompiler&) = delete;

    // `path` is relative to the shader root, e.g. "basic/lit.frag"; the stage comes from
    // its extension.
    Result<CompiledShader> compile_file(const std::string& path, const Defines& defines = {});

    // Compiles source text that is not on disk; `name` is used in messages and for
    // resolving includes relative to the root.
    Result<CompiledShader> compile_source(const std::string& name, const std::string& source,
                                          ShaderStage stage, const Defines& defines = {});

    const CompilerStats& stats() const { return m_stats; }
    const std::filesystem::path& root() const { return m_root; }

private:
    std::filesystem::path m_root;
    std::filesystem::path m_cache_dir;
    CompilerStats m_stats;
};

// Version string that goes into cache keys (glslang version + target + texel options).
std::string compiler_identity();

}  // namespace texel::shader
