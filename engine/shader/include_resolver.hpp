#pragma once
// Finding and reading #include files, shared by the glslang includer and the cache-key
// scan so both resolve every name the same way.

#include <filesystem>
#include <map>
#include <string>

#include "core/result.hpp"

namespace texel::shader {

struct SourceFile {
    std::string name;  // relative to the shader root, '/'-separated, as shown in messages
    std::string text;
};

class IncludeResolver {
public:
    explicit IncludeResolver(std::filesystem::path root) : m_root(std::move(root)) {}

    // `includer` is the root-relative name of the file holding the directive.
    Result<SourceFile> resolve(const std::string& requested, const std::string& includer,
                               bool system) const;

    // Every file reachable from `source` through include lines, keyed by name. Directives
    // inside inactive #if blocks are followed too: the key may be too wide, never too narrow.
    Result<std::map<std::string, std::string>> closure(const SourceFile& source) const;

    Result<SourceFile> read(const std::string& name) const;

private:
    std::filesystem::path m_root;
};

}  // namespace texel::shader
