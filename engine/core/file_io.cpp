#include "core/file_io.hpp"

#include <unistd.h>

#include <algorithm>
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

Status write_file_atomic(const fs::path& path, const std::function<void(std::ostream&)>& write,
                         bool create_parents) {
    std::error_code ec;
    if (create_parents && path.has_parent_path()) {
        fs::create_directories(path.parent_path(), ec);
    }
    const fs::path tmp = temporary_path_for(path);
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        write(out);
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

Status write_file_atomic(const fs::path& path, std::span<const std::byte> bytes,
                         bool create_parents) {
    return write_file_atomic(
        path,
        [&](std::ostream& out) {
            out.write(reinterpret_cast<const char*>(bytes.data()),
                      static_cast<std::streamsize>(bytes.size()));
        },
        create_parents);
}

Status write_file_atomic(const fs::path& path, std::string_view text, bool create_parents) {
    return write_file_atomic(path, std::as_bytes(std::span(text.data(), text.size())),
                             create_parents);
}

Status check_input_file(const fs::path& path, std::uint64_t max_bytes) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st)) {
        return make_error(ErrorCode::NotFound, path.string() + ": file not found");
    }
    const char* kind = nullptr;
    switch (st.type()) {
        case fs::file_type::regular:
            break;
        case fs::file_type::directory:
            kind = "a directory";
            break;
        case fs::file_type::fifo:
            kind = "a FIFO";
            break;
        case fs::file_type::character:
            kind = "a character device";
            break;
        case fs::file_type::block:
            kind = "a block device";
            break;
        case fs::file_type::socket:
            kind = "a socket";
            break;
        default:
            kind = "not a regular file";
            break;
    }
    if (kind) {
        return make_error(ErrorCode::InvalidArgument, path.string() + ": " + kind +
                                                          ", not a regular file; texel reads only "
                                                          "regular files");
    }
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) {
        return make_error(ErrorCode::IoError, path.string() + ": " + ec.message());
    }
    if (size > max_bytes) {
        return make_error(ErrorCode::InvalidArgument, path.string() + ": " + std::to_string(size) +
                                                          " bytes, above the limit of " +
                                                          std::to_string(max_bytes));
    }
    return ok_status();
}

Result<std::vector<unsigned char>> read_input_file(const fs::path& path, std::uint64_t max_bytes) {
    TEXEL_TRY(check_input_file(path, max_bytes));
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(path, ec);
    std::ifstream in(path, std::ios::binary);
    std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
    if (!in ||
        !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
        return make_error(ErrorCode::IoError, path.string() + ": cannot read the file");
    }
    return bytes;
}

std::size_t json_nesting_depth(std::string_view text) {
    std::size_t depth = 0, deepest = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\') {
                ++i;  // the escaped character
            } else if (c == '"') {
                in_string = false;
            }
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return deepest;
}

}  // namespace texel
