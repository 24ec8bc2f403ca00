#include "render/tonemap.hpp"

namespace texel::render {

const char* tonemap_name(Tonemap t) {
    return name_of(kTonemapNames, t).data();  // the names are literals: NUL-terminated
}

const char* tonemap_define(Tonemap t) {
    switch (t) {
        case Tonemap::None:
            return "TONEMAP_NONE";
        case Tonemap::Aces:
            return "TONEMAP_ACES";
        case Tonemap::PbrNeutral:
            return "TONEMAP_PBR_NEUTRAL";
    }
    return "TONEMAP_NONE";
}

std::vector<std::string> tonemap_names() {
    return names_of(kTonemapNames);
}

Result<Tonemap> parse_tonemap(std::string_view name) {
    if (auto t = from_name(kTonemapNames, name)) {
        return *t;
    }
    return make_error(ErrorCode::InvalidArgument, "unknown tonemap '" + std::string(name) + "' (" +
                                                      names_list(kTonemapNames, ", ") + ")");
}

}  // namespace texel::render
