#include "shader/include_resolver.hpp"

#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

namespace texel::shader {
namespace fs = std::filesystem;

Result<SourceFile> IncludeResolver::read(const std::string& name) const {
    std::ifstream in(m_root / name, std::ios::binary);
    if (!in) {
        return make_error(ErrorCode::NotFound,
                          (m_root / name).string() + ": shader source not found");
    }
    std::ostringstream s;
    s << in.rdbuf();
    return SourceFile{name, s.str()};
}

Result<SourceFile> IncludeResolver::resolve(const std::string& requested,
                                            const std::string& includer, bool system) const {
    std::vector<fs::path> candidates;
    if (!system) {
        candidates.push_back(fs::path(includer).parent_path() / requested);
    }
    candidates.push_back(fs::path("include") / requested);
    for (const fs::path& c : candidates) {
        const fs::path rel = c.lexically_normal();
        std::error_code ec;
        if (fs::is_regular_file(m_root / rel, ec)) {
            return read(rel.generic_string());
        }
    }
    return make_error(ErrorCode::NotFound, includer + ": #include \"" + requested +
                                               "\": not found beside it or in " +
                                               (m_root / "include").string());
}

Result<std::map<std::string, std::string>> IncludeResolver::closure(
    const SourceFile& source) const {
    static const std::regex include_line(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
    std::map<std::string, std::string> found;
    std::vector<SourceFile> pending{source};
    while (!pending.empty()) {
        SourceFile file = std::move(pending.back());
        pending.pop_back();
        std::istringstream lines(file.text);
        std::string line;
        while (std::getline(lines, line)) {
            std::smatch m;
            if (!std::regex_search(line, m, include_line)) {
                continue;
            }
            auto inc = resolve(m[2].str(), file.name, m[1].str() == "<");
            TEXEL_TRY(inc);
            if (found.emplace(inc->name, inc->text).second) {
                pending.push_back(*inc);
            }
        }
    }
    return found;
}

}  // namespace texel::shader
