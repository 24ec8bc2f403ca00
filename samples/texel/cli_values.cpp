// The values of texel's options that are more than a number: sizes, cameras, background
// colours and scene references (declared in texel/cli_options.hpp).
#include "texel/cli_options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace texel::cli {
namespace {

Result<std::vector<float>> parse_floats(const std::string& text, const std::string& what) {
    std::vector<float> out;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const std::size_t comma = text.find(',', pos);
        const std::string part =
            text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
        char* end = nullptr;
        const float v = std::strtof(part.c_str(), &end);
        if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(v)) {
            return make_error(ErrorCode::InvalidArgument,
                              what + ": '" + part + "' is not a finite number");
        }
        out.push_back(v);
        if (comma == std::string::npos) {
            break;
        }
        pos = comma + 1;
    }
    return out;
}

// CLI::Range lets NaN through (every comparison with NaN is false): this one does not.
}  // namespace

Result<Size> parse_size(const std::string& text) {
    const auto bad = [&](const std::string& why) {
        return make_error(ErrorCode::InvalidArgument, "--size " + text + ": " + why);
    };
    const std::size_t x = text.find('x');
    if (x == std::string::npos) {
        return bad("expected WIDTHxHEIGHT, e.g. 256x256");
    }
    Size s;
    const auto parse_side = [](const std::string& part, std::uint32_t& v) {
        if (part.empty() || part[0] == '-' || part[0] == '+') {
            return false;
        }
        const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
        return ec == std::errc() && end == part.data() + part.size();
    };
    const std::string w = text.substr(0, x);
    const std::string h = text.substr(x + 1);
    if ((!w.empty() && w[0] == '-') || (!h.empty() && h[0] == '-')) {
        return bad("width and height must be positive");
    }
    if (!parse_side(w, s.width) || !parse_side(h, s.height)) {
        return bad("expected WIDTHxHEIGHT with whole numbers, e.g. 256x256");
    }
    if (s.width == 0 || s.height == 0) {
        return bad("width and height must be at least 1");
    }
    return s;
}

Result<CameraSpec> parse_camera(const std::string& text) {
    CameraSpec c;
    if (text == "default") {
        return c;
    }
    if (!text.empty() && text.size() < 8 &&
        std::all_of(text.begin(), text.end(), [](unsigned char ch) { return std::isdigit(ch); })) {
        c.kind = CameraSpec::Kind::Index;
        c.index = std::stoi(text);
        return c;
    }
    const std::size_t colon = text.find(':');
    const std::string kind = text.substr(0, colon);
    const std::string args = colon == std::string::npos ? "" : text.substr(colon + 1);
    if (kind == "orbit") {
        auto v = parse_floats(args, "--camera " + text);
        TEXEL_TRY(v);
        if (v->size() < 2 || v->size() > 3) {
            return make_error(ErrorCode::InvalidArgument,
                              "--camera " + text + ": orbit takes AZIMUTH,ELEVATION[,DISTANCE]");
        }
        c.kind = CameraSpec::Kind::Orbit;
        c.azimuth_deg = (*v)[0];
        c.elevation_deg = (*v)[1];
        if (v->size() == 3) {
            if ((*v)[2] <= 0.0f) {
                return make_error(ErrorCode::InvalidArgument,
                                  "--camera " + text + ": distance must be positive");
            }
            c.distance = (*v)[2];
        }
        return c;
    }
    if (kind == "lookat") {
        auto v = parse_floats(args, "--camera " + text);
        TEXEL_TRY(v);
        if (v->size() != 6) {
            return make_error(ErrorCode::InvalidArgument,
                              "--camera " + text + ": lookat takes EX,EY,EZ,TX,TY,TZ");
        }
        c.kind = CameraSpec::Kind::LookAt;
        for (int i = 0; i < 3; ++i) {
            c.eye[i] = (*v)[i];
            c.target[i] = (*v)[i + 3];
        }
        if (c.eye[0] == c.target[0] && c.eye[1] == c.target[1] && c.eye[2] == c.target[2]) {
            return make_error(ErrorCode::InvalidArgument,
                              "--camera " + text + ": eye and target coincide");
        }
        return c;
    }
    return make_error(ErrorCode::InvalidArgument,
                      "--camera " + text +
                          ": expected default, N (a glTF camera), orbit:AZ,EL[,DIST] or "
                          "lookat:EX,EY,EZ,TX,TY,TZ");
}

Result<std::array<float, 4>> parse_background(const std::string& text) {
    auto bad = [&](const std::string& why) {
        return make_error(ErrorCode::InvalidArgument,
                          "--background " + text + ": " + why +
                              " (expected R,G,B[,A] in 0..1 linear, #rrggbb[aa], or transparent)");
    };
    if (text == "transparent") {
        return std::array<float, 4>{0.0f, 0.0f, 0.0f, 0.0f};
    }
    std::array<float, 4> c{0.0f, 0.0f, 0.0f, 1.0f};
    if (!text.empty() && text[0] == '#') {
        const std::string hex = text.substr(1);
        if ((hex.size() != 6 && hex.size() != 8) ||
            !std::all_of(hex.begin(), hex.end(),
                         [](unsigned char ch) { return std::isxdigit(ch); })) {
            return bad("not a hex colour");
        }
        for (std::size_t i = 0; i < hex.size() / 2; ++i) {
            const float v =
                static_cast<float>(std::stoi(hex.substr(2 * i, 2), nullptr, 16)) / 255.0f;
            // sRGB-encoded like every hex colour; alpha is linear.
            c[i] = i < 3 ? (v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f)) : v;
        }
        return c;
    }
    auto v = parse_floats(text, "--background " + text);
    TEXEL_TRY(v);
    if (v->size() != 3 && v->size() != 4) {
        return bad("give 3 or 4 numbers");
    }
    for (std::size_t i = 0; i < v->size(); ++i) {
        if (!((*v)[i] >= 0.0f && (*v)[i] <= 1.0f)) {
            return bad("each value must lie in 0..1");
        }
        c[i] = (*v)[i];
    }
    return c;
}

// --uv-method triplanar[:SHARPNESS]: the box's three projections blended, sharpness 1..64
// (default 4).
Result<UvMapSpec> parse_triplanar(math::Intermediate intermediate, const std::string& method) {
    if (intermediate != math::Intermediate::Box) {
        return make_error(ErrorCode::InvalidArgument,
                          "--uv-method " + method +
                              ": triplanar blends the box's three axis projections; use "
                              "--uv-map box");
    }
    UvMapSpec spec;
    spec.enabled = true;
    spec.intermediate = intermediate;
    spec.triplanar = 4.0f;
    if (method.rfind("triplanar:", 0) == 0) {
        const std::string text = method.substr(10);
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !(v >= 1.0 && v <= 64.0)) {
            return make_error(
                ErrorCode::InvalidArgument,
                "--uv-method " + method + ": the blend sharpness must be a number from 1 to 64");
        }
        spec.triplanar = static_cast<float>(v);
    }
    return spec;
}

Result<UvMapSpec> parse_uv_mapping(const std::string& map, const std::string& method,
                                   bool method_given) {
    UvMapSpec spec;
    if (map.empty()) {
        if (method_given) {
            return make_error(ErrorCode::InvalidArgument,
                              "--uv-method needs --uv-map sphere|cylinder|box");
        }
        return spec;
    }
    auto intermediate = math::parse_intermediate(map);
    if (!intermediate) {
        return make_error(ErrorCode::InvalidArgument, "--uv-map: " + intermediate.error().message);
    }
    if (method == "triplanar" || method.rfind("triplanar:", 0) == 0) {
        return parse_triplanar(*intermediate, method);
    }
    auto projection = math::parse_projection_method(method);
    if (!projection) {
        return make_error(ErrorCode::InvalidArgument, "--uv-method: " + projection.error().message);
    }
    spec.enabled = true;
    spec.intermediate = *intermediate;
    spec.method = *projection;
    return spec;
}

Result<SceneRef> parse_scene(const std::string& text) {
    constexpr std::string_view prefix = "builtin:";
    if (text.rfind(prefix, 0) == 0) {
        return SceneRef{text.substr(prefix.size()), ""};
    }
    std::string ext = std::filesystem::path(text).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".gltf" || ext == ".glb") {
        return SceneRef{"", text};
    }
    return make_error(ErrorCode::Unsupported, text +
                                                  ": not a scene texel reads; give a .gltf or .glb "
                                                  "file, or builtin:sphere, builtin:plane, "
                                                  "builtin:cube, builtin:torus or builtin:blob");
}

// The scene and image options `texel render` and `texel bench` share. Returns --uv-method.
CLI::Validator finite_range(double lo, double hi) {
    const std::string range =
        "[" + CLI::detail::to_string(lo) + " - " + CLI::detail::to_string(hi) + "]";
    return CLI::Validator(
        [lo, hi, range](std::string& text) -> std::string {
            double v = 0.0;
            if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v)) {
                return "'" + text + "' is not a finite number";
            }
            if (!(v >= lo && v <= hi)) {
                return "Value " + text + " not in range " + range;
            }
            return {};
        },
        "FLOAT in " + range);
}

}  // namespace texel::cli
