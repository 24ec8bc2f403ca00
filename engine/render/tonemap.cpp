#include "render/tonemap.hpp"

namespace texel::render {

const char* tonemap_name(Tonemap t) {
    switch (t) {
        case Tonemap::None: return "none";
        case Tonemap::Aces: return "aces";
    }
    return "?";
}

std::vector<std::string> tonemap_names() { return {"none", "aces"}; }

Result<Tonemap> parse_tonemap(std::string_view name) {
    if (name == "none" || name == "clamp") {
        return Tonemap::None;
    }
    if (name == "aces") {
        return Tonemap::Aces;
    }
    return make_error(ErrorCode::InvalidArgument,
                      "--tonemap " + std::string(name) + ": unknown tonemap (none, aces)");
}

}  // namespace texel::render
