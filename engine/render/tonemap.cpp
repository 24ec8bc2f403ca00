#include "render/tonemap.hpp"

namespace texel::render {

const char* tonemap_name(Tonemap t) {
    switch (t) {
        case Tonemap::None:
            return "none";
        case Tonemap::Aces:
            return "aces";
        case Tonemap::PbrNeutral:
            return "pbr-neutral";
    }
    return "?";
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
    return {"none", "aces", "pbr-neutral"};
}

Result<Tonemap> parse_tonemap(std::string_view name) {
    if (name == "none" || name == "clamp") {
        return Tonemap::None;
    }
    if (name == "aces") {
        return Tonemap::Aces;
    }
    if (name == "pbr-neutral" || name == "neutral") {
        return Tonemap::PbrNeutral;
    }
    return make_error(ErrorCode::InvalidArgument,
                      "unknown tonemap '" + std::string(name) + "' (none, aces, pbr-neutral)");
}

}  // namespace texel::render
