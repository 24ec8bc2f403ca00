#include "core/file_io.hpp"

#include <unistd.h>

#include <fstream>
#include <string>
#include <system_error>

namespace texel {
namespace fs = std::filesystem;

fs::path temporary_path_for(const fs::path& path) {
    std::string name = ".";  // appended piecewise: GCC 12 warns falsely on "." + string
    name += path.stem().string();
    name += ".tmp" + std::to_string(::getpid());
    name += path.extension().string();
    return (path.has_parent_path() ? path.parent_path() : fs::path(".")) / name;
}

Status write_file_atomic(const fs::path& path, std::span<const std::byte> bytes,
                         bool create_parents) {
    std::error_code ec;
    if (create_parents && path.has_parent_path()) {
        fs::create_directories(path.parent_path(), ec);
    }
    const fs::path tmp = temporary_path_for(path);
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
        out.close();
        if (!out) {
            fs::remove(tmp, ec);
            return make_error(ErrorCode::IoError, path.string() + ": cannot write");
        }
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp, ec);
        return make_error(ErrorCode::IoError, path.string() + ": cannot write: " + ec.message());
    }
    return ok_status();
}

Status write_file_atomic(const fs::path& path, std::string_view text, bool create_parents) {
    return write_file_atomic(path, std::as_bytes(std::span(text.data(), text.size())),
                             create_parents);
}

}  // namespace texel
