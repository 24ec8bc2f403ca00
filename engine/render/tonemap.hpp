#pragma once
// Display transforms applied at the end of a render, before sRGB encoding.

#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"

namespace texel::render {

enum class Tonemap : std::uint8_t {
    None,  // clamp to [0, 1]
    Aces,  // ACES filmic, Stephen Hill's fit of the RRT + ODT
};

const char* tonemap_name(Tonemap t);
std::vector<std::string> tonemap_names();
Result<Tonemap> parse_tonemap(std::string_view name);

}  // namespace texel::render
