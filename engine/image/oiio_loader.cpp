// Engine side of the OpenImageIO plugin (image/oiio_api.hpp): loads it once, and the
// public drawing functions that forward to it.
#include <dlfcn.h>

#include <cstdlib>
#include <mutex>

#include "core/paths.hpp"
#include "image/oiio_api.hpp"

namespace texel::image {
namespace oiio {

Result<const Api*> api() {
    static std::once_flag once;
    static const Api* table = nullptr;
    static std::string failure;
    std::call_once(once, [] {
        const char* env = std::getenv("TEXEL_OIIO_PLUGIN");
        const std::filesystem::path relative = "lib/texel/libtexel_oiio.so";
        std::filesystem::path path =
            env && *env ? std::filesystem::path(env) : paths::installed(relative);
        if (path.empty()) {
            path = paths::executable_dir() / ".." / relative;  // named in the error below
        }
        void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* why = ::dlerror();
            failure = "cannot load the OpenImageIO plugin " + path.string() + ": " +
                      (why ? why : "unknown error");
            return;
        }
        using Entry = const Api* (*)();
        auto entry = reinterpret_cast<Entry>(::dlsym(handle, "texel_oiio_api"));
        const Api* t = entry ? entry() : nullptr;
        if (!t || t->version != kApiVersion) {
            failure = path.string() + " is not a texel OpenImageIO plugin of this version";
            return;
        }
        table = t;  // the handle stays open for the life of the process
    });
    if (!table) {
        return make_error(ErrorCode::Unsupported, failure);
    }
    return table;
}

}  // namespace oiio

Result<Image> scatter_plot(const PlotSpec& spec) {
    auto a = oiio::api();
    TEXEL_TRY(a);
    return (*a)->scatter_plot(spec);
}

Result<Image> make_contact_sheet(const std::vector<SheetCell>& cells, const SheetLayout& layout) {
    auto a = oiio::api();
    TEXEL_TRY(a);
    return (*a)->contact_sheet(cells, layout);
}

}  // namespace texel::image
