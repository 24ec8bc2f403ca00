#include "shader/shader_compiler.hpp"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <glslang/build_info.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <regex>
#include <sstream>

#include "core/file_io.hpp"
#include "core/hash.hpp"
#include "core/timer.hpp"
#include "shader/include_resolver.hpp"

namespace texel::shader {
namespace fs = std::filesystem;

namespace {

// Bump when anything that changes the produced SPIR-V changes here (options, preamble).
constexpr const char* kTexelCompilerRevision = "texel-glsl-1";
constexpr std::uint32_t kSpirvMagic = 0x07230203u;

EShLanguage glslang_stage(ShaderStage s) {
    switch (s) {
        case ShaderStage::Vertex:
            return EShLangVertex;
        case ShaderStage::Fragment:
            return EShLangFragment;
        case ShaderStage::Compute:
            return EShLangCompute;
        case ShaderStage::Geometry:
            return EShLangGeometry;
        case ShaderStage::TessControl:
            return EShLangTessControl;
        case ShaderStage::TessEvaluation:
            return EShLangTessEvaluation;
    }
    return EShLangVertex;
}

// glslang's Includer over IncludeResolver. Every file it hands out is kept so error
// messages can quote lines from included files too.
class Includer final : public glslang::TShader::Includer {
public:
    Includer(const IncludeResolver& resolver, std::map<std::string, std::string>& seen)
        : m_resolver(resolver), m_seen(seen) {}

    IncludeResult* includeLocal(const char* requested, const char* includer, size_t) override {
        return include(requested, includer, false);
    }
    IncludeResult* includeSystem(const char* requested, const char* includer, size_t) override {
        return include(requested, includer, true);
    }
    void releaseInclude(IncludeResult* result) override {
        if (result) {
            delete static_cast<std::string*>(result->userData);
            delete result;
        }
    }

private:
    IncludeResult* include(const char* requested, const char* includer, bool system) {
        auto file = m_resolver.resolve(requested, includer ? includer : "", system);
        if (!file) {
            // An empty name tells glslang the include failed; the data is its message.
            auto* text = new std::string(file.error().message);
            return new IncludeResult("", text->data(), text->size(), text);
        }
        auto* text = new std::string(file->text);
        m_seen[file->name] = file->text;
        return new IncludeResult(file->name, text->data(), text->size(), text);
    }
    const IncludeResolver& m_resolver;
    std::map<std::string, std::string>& m_seen;
};

std::string source_line(const std::map<std::string, std::string>& files, const std::string& name,
                        int line) {
    auto it = files.find(name);
    if (it == files.end() || line < 1) {
        return {};
    }
    std::istringstream in(it->second);
    std::string text;
    for (int i = 1; std::getline(in, text); ++i) {
        if (i == line) {
            return text;
        }
    }
    return {};
}

// Rewrites glslang's "ERROR: name:12: message" lines as "name:12: error: message" followed
// by the offending source line.
std::string format_log(const std::string& log, const std::map<std::string, std::string>& files) {
    static const std::regex located(R"(^(ERROR|WARNING): ([^:]+):(\d+): (.*)$)");
    std::istringstream in(log);
    std::string line;
    std::string out;
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_match(line, m, located)) {
            const int n = std::stoi(m[3].str());
            out += m[2].str() + ":" + m[3].str() + ": " +
                   (m[1].str() == "ERROR" ? "error" : "warning") + ": " + m[4].str() + "\n";
            const std::string src = source_line(files, m[2].str(), n);
            if (!src.empty()) {
                out += "  " + std::to_string(n) + " | " + src + "\n";
            }
        } else if (!line.empty() && line.find("compilation errors") == std::string::npos) {
            out += line + "\n";
        }
    }
    while (!out.empty() && out.back() == '\n') {
        out.pop_back();
    }
    return out;
}

std::string make_preamble(const Defines& defines) {
    std::string p = "#extension GL_GOOGLE_include_directive : require\n";
    for (const auto& [name, value] : defines) {
        p += "#define " + name + (value.empty() ? "" : " " + value) + "\n";
    }
    return p;
}

// A cache entry is the SPIR-V words, then a trailer: the word count and a 64-bit hash of
// the words. A truncated, corrupted or foreign file fails the check and is compiled again
// (and overwritten), so a damaged cache never reaches vkCreateShaderModule.
struct SpirvTrailer {
    std::uint64_t words;
    std::uint64_t hash;
};
constexpr std::uint64_t kMaxCachedSpirvBytes = 64ull << 20;

std::uint64_t spirv_hash(const std::uint32_t* words, std::size_t count) {
    Hasher h;
    h.string("texel spirv cache");
    h.words(words, count * sizeof(std::uint32_t));
    return h.digest();
}

bool read_cached(const fs::path& file, std::vector<std::uint32_t>& spirv) {
    std::error_code ec;
    if (!fs::exists(file, ec)) {
        return false;
    }
    auto bytes = read_input_file(file, kMaxCachedSpirvBytes);
    if (!bytes || bytes->size() < 20 + sizeof(SpirvTrailer) || bytes->size() % 4 != 0) {
        return false;  // unreadable, truncated or foreign: recompile and overwrite
    }
    SpirvTrailer trailer;
    const std::size_t body = bytes->size() - sizeof trailer;
    std::memcpy(&trailer, bytes->data() + body, sizeof trailer);
    if (trailer.words * 4 != body) {
        return false;
    }
    std::vector<std::uint32_t> words(body / 4);
    std::memcpy(words.data(), bytes->data(), body);
    if (words[0] != kSpirvMagic || trailer.hash != spirv_hash(words.data(), words.size())) {
        return false;  // `spirv` is left as it was for the compiler to fill
    }
    spirv = std::move(words);
    return true;
}

void write_cached(const fs::path& file, const std::vector<std::uint32_t>& spirv) {
    const SpirvTrailer trailer{spirv.size(), spirv_hash(spirv.data(), spirv.size())};
    std::vector<std::byte> bytes(spirv.size() * 4 + sizeof trailer);
    std::memcpy(bytes.data(), spirv.data(), spirv.size() * 4);
    std::memcpy(bytes.data() + spirv.size() * 4, &trailer, sizeof trailer);
    // A cache that cannot be written only costs time: the error is dropped.
    (void)write_file_atomic(file, bytes, true);
}

}  // namespace

const char* stage_name(ShaderStage stage) {
    switch (stage) {
        case ShaderStage::Vertex:
            return "vertex";
        case ShaderStage::Fragment:
            return "fragment";
        case ShaderStage::Compute:
            return "compute";
        case ShaderStage::Geometry:
            return "geometry";
        case ShaderStage::TessControl:
            return "tessellation control";
        case ShaderStage::TessEvaluation:
            return "tessellation evaluation";
    }
    return "?";
}

Result<ShaderStage> stage_from_path(const fs::path& path) {
    const std::string ext = path.extension().string();
    if (ext == ".vert")
        return ShaderStage::Vertex;
    if (ext == ".frag")
        return ShaderStage::Fragment;
    if (ext == ".comp")
        return ShaderStage::Compute;
    if (ext == ".geom")
        return ShaderStage::Geometry;
    if (ext == ".tesc")
        return ShaderStage::TessControl;
    if (ext == ".tese")
        return ShaderStage::TessEvaluation;
    return make_error(ErrorCode::InvalidArgument,
                      path.string() + ": unknown shader stage for extension '" + ext + "'");
}

std::string compiler_identity() {
    return std::string("glslang ") + std::to_string(GLSLANG_VERSION_MAJOR) + "." +
           std::to_string(GLSLANG_VERSION_MINOR) + "." + std::to_string(GLSLANG_VERSION_PATCH) +
           GLSLANG_VERSION_FLAVOR + "; vulkan1.3/spirv1.6; " + kTexelCompilerRevision;
}

ShaderCompiler::ShaderCompiler(fs::path shader_root, fs::path cache_dir)
    : m_root(std::move(shader_root)), m_cache_dir(std::move(cache_dir)) {
    glslang::InitializeProcess();  // reference-counted inside glslang
}

ShaderCompiler::~ShaderCompiler() {
    glslang::FinalizeProcess();
}

Result<CompiledShader> ShaderCompiler::compile_file(const std::string& path,
                                                    const Defines& defines) {
    auto stage = stage_from_path(path);
    TEXEL_TRY(stage);
    auto file = IncludeResolver(m_root).read(path);
    TEXEL_TRY(file);
    return compile_source(path, file->text, *stage, defines);
}

Result<CompiledShader> ShaderCompiler::compile_source(const std::string& name,
                                                      const std::string& source, ShaderStage stage,
                                                      const Defines& defines) {
    Timer timer;
    const IncludeResolver resolver(m_root);
    std::map<std::string, std::string> files;
    files[name] = source;

    CompiledShader out;
    out.stage = stage;
    const std::string preamble = make_preamble(defines);

    // Cache key. An include that cannot be found is reported by glslang below, with a line.
    auto includes = resolver.closure({name, source});
    const bool cacheable = !m_cache_dir.empty() && includes.ok();
    if (cacheable) {
        Hasher h;
        h.string(compiler_identity());
        h.value(static_cast<std::uint32_t>(stage));
        h.string(name);
        h.string(source);
        h.string(preamble);
        for (const auto& [inc_name, text] : *includes) {
            h.string(inc_name);
            h.string(text);
        }
        out.key = h.hex();
        if (read_cached(m_cache_dir / "spirv" / (out.key + ".spv"), out.spirv)) {
            out.cache_hit = true;
            ++m_stats.cache_hits;
            m_stats.total_ms += timer.elapsed_ms();
            return out;
        }
    }

    const EShLanguage lang = glslang_stage(stage);
    glslang::TShader shader(lang);
    const char* text = source.c_str();
    const int length = static_cast<int>(source.size());
    const char* names = name.c_str();
    shader.setStringsWithLengthsAndNames(&text, &length, &names, 1);
    shader.setPreamble(preamble.c_str());
    shader.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientVulkan, 100);
    shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
    shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);
    const auto messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
    Includer includer(resolver, files);
    if (!shader.parse(GetDefaultResources(), 460, false, messages, includer)) {
        return make_error(ErrorCode::CompileError, "shader " + name + " (" + stage_name(stage) +
                                                       ") failed to compile:\n" +
                                                       format_log(shader.getInfoLog(), files));
    }
    glslang::TProgram program;
    program.addShader(&shader);
    if (!program.link(messages)) {
        return make_error(ErrorCode::CompileError, "shader " + name + " failed to link:\n" +
                                                       format_log(program.getInfoLog(), files));
    }
    glslang::SpvOptions options;
    options.generateDebugInfo = false;
    options.disableOptimizer = true;
    options.validate = false;
    spv::SpvBuildLogger logger;
    glslang::GlslangToSpv(*program.getIntermediate(lang), out.spirv, &logger, &options);
    if (out.spirv.empty()) {
        return make_error(
            ErrorCode::CompileError,
            "shader " + name + ": SPIR-V generation failed: " + logger.getAllMessages());
    }
    ++m_stats.compiled;
    if (cacheable) {
        write_cached(m_cache_dir / "spirv" / (out.key + ".spv"), out.spirv);
    }
    m_stats.total_ms += timer.elapsed_ms();
    return out;
}

}  // namespace texel::shader
