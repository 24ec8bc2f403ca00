#pragma once
// Display transforms applied at the end of a render, before sRGB encoding.

#include <string>
#include <string_view>
#include <vector>

#include "core/names.hpp"
#include "core/result.hpp"

namespace texel::render {

enum class Tonemap : std::uint8_t {
    None,        // clamp to [0, 1]
    Aces,        // ACES filmic, Stephen Hill's fit of the RRT + ODT
    PbrNeutral,  // Khronos PBR Neutral: colours below 0.76 pass unchanged (hue-preserving)
};

// The tonemap shader's define, e.g. "TONEMAP_ACES".
const char* tonemap_define(Tonemap t);

// Its names (--tonemap, job lists, reports); "clamp" and "neutral" are accepted too.
inline constexpr Named<Tonemap> kTonemapNames[] = {
    {"none", Tonemap::None},
    {"clamp", Tonemap::None, true},
    {"aces", Tonemap::Aces},
    {"pbr-neutral", Tonemap::PbrNeutral},
    {"neutral", Tonemap::PbrNeutral, true},
};
const char* tonemap_name(Tonemap t);
std::vector<std::string> tonemap_names();
Result<Tonemap> parse_tonemap(std::string_view name);

}  // namespace texel::render
