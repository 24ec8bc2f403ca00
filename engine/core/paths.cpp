#include "core/paths.hpp"

#include <cstdlib>
#include <system_error>

namespace texel::paths {
namespace fs = std::filesystem;

namespace {
fs::path env_path(const char* name) {
    const char* v = std::getenv(name);
    return (v && *v) ? fs::path(v) : fs::path();
}
}  // namespace

fs::path executable_dir() {
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::current_path() : exe.parent_path();
}

namespace {
// The configured install prefix (CMAKE_INSTALL_PREFIX), unless a program said otherwise.
fs::path& prefix() {
#ifdef TEXEL_INSTALL_PREFIX
    static fs::path p = TEXEL_INSTALL_PREFIX;
#else
    static fs::path p;
#endif
    return p;
}
}  // namespace

void set_install_prefix(const fs::path& path) {
    prefix() = path;
}

fs::path installed(const fs::path& relative) {
    std::error_code ec;
    for (const fs::path& root : {executable_dir() / "..", prefix()}) {
        if (root.empty()) {
            continue;
        }
        if (const fs::path candidate = root / relative; fs::exists(candidate, ec)) {
            return fs::weakly_canonical(candidate, ec);
        }
    }
    return {};
}

fs::path shader_dir() {
    if (fs::path p = env_path("TEXEL_SHADER_DIR"); !p.empty()) {
        return p;
    }
    return installed(fs::path("share") / "texel" / "shaders");
}

fs::path cache_dir() {
    if (fs::path p = env_path("TEXEL_CACHE_DIR"); !p.empty()) {
        return p;
    }
    if (fs::path p = env_path("XDG_CACHE_HOME"); !p.empty()) {
        return p / "texel";
    }
    if (fs::path p = env_path("HOME"); !p.empty()) {
        return p / ".cache" / "texel";
    }
    return fs::temp_directory_path() / "texel-cache";
}

}  // namespace texel::paths
