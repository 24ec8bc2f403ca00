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

fs::path shader_dir() {
    if (fs::path p = env_path("TEXEL_SHADER_DIR"); !p.empty()) {
        return p;
    }
    std::error_code ec;
    const fs::path candidate = executable_dir() / ".." / "share" / "texel" / "shaders";
    if (fs::is_directory(candidate, ec)) {
        return fs::weakly_canonical(candidate, ec);
    }
    return {};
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
