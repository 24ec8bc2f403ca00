// Image-based lighting's CPU terms, and its maps written as KTX2 and JSON files and read
// back (render/ibl.hpp).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

#include "core/file_io.hpp"
#include "image/environment_integrals.hpp"
#include "image/ktx2.hpp"
#include "image/ktx2_write.hpp"
#include "image/mip.hpp"
#include "render/ibl.hpp"

namespace texel::render {
namespace {

constexpr std::uint32_t kRgba16Float = 97;  // VkFormat R16G16B16A16_SFLOAT
constexpr int kMapsVersion = 1;

std::string sh_json(const IblData& data, const IblSettings& settings, const std::string& source) {
    nlohmann::ordered_json j;
    j["texel_ibl_maps"] = kMapsVersion;
    j["source"] = source;
    j["sh_order"] =
        "real spherical harmonics, radiance L_lm, (0,0) (1,-1) (1,0) (1,1) (2,-2) "
        "(2,-1) (2,0) (2,1) (2,2) of unit (x, y, z); irradiance E(n) = sum over l, "
        "m of A_l L_lm Y_lm(n), A = (pi, 2 pi / 3, pi / 4)";
    for (const glm::dvec3& c : data.sh) {
        j["sh"].push_back({c.r, c.g, c.b});
    }
    j["sh_window_strength"] = data.window_strength;
    j["mean_luminance"] = data.mean_luminance;
    j["clamp_luminance"] = data.clamp_luminance;
    j["prefiltered_size"] = data.size;
    j["prefiltered_samples"] = settings.samples;
    for (std::uint32_t l = 0; l < data.levels; ++l) {
        j["level_roughness"].push_back(prefilter_level_roughness(l, data.levels));
    }
    j["lost_fraction"] = data.lost_fraction;
    j["irradiance_size"] = kIrradianceSize;
    return j.dump(1) + "\n";
}

// A cube KTX2 file of RGBA16F faces `side`^2 with `levels` levels, its images level-major.
Result<std::vector<image::Image>> read_cube(const std::filesystem::path& file, std::uint32_t side,
                                            std::uint32_t levels) {
    auto bytes = read_input_file(file);
    TEXEL_TRY(bytes);
    const std::string where = file.string();
    auto ktx = image::read_ktx2(*bytes, where, 16384);
    TEXEL_TRY(ktx);
    if (ktx->info.vk_format != kRgba16Float || ktx->info.faces != 6 || ktx->info.width != side ||
        ktx->info.levels != levels) {
        return make_error(ErrorCode::InvalidArgument,
                          where +
                              ": not the cube its .sh.json describes (R16G16B16A16_SFLOAT, "
                              "six faces of " +
                              std::to_string(side) + "^2, " + std::to_string(levels) +
                              " levels; the file: " + ktx->info.format_name + ", " +
                              std::to_string(ktx->info.faces) + " faces of " +
                              std::to_string(ktx->info.width) + "^2, " +
                              std::to_string(ktx->info.levels) + " levels)");
    }
    std::vector<image::Image> images;
    for (std::uint32_t l = 0; l < levels; ++l) {
        for (std::uint32_t f = 0; f < 6; ++f) {
            auto face = image::ktx2_image(*ktx, l, 0, f, where);
            TEXEL_TRY(face);
            for (std::uint32_t y = 0; y < face->height(); ++y) {
                for (std::uint32_t x = 0; x < face->width(); ++x) {
                    for (std::uint32_t c = 0; c < 4; ++c) {
                        const float v = face->get(x, y, c);
                        if (!std::isfinite(v) || v < 0.0f) {
                            return make_error(ErrorCode::InvalidArgument,
                                              where + ": level " + std::to_string(l) + " face " +
                                                  std::to_string(f) + " holds " +
                                                  std::to_string(v) +
                                                  " (radiance is finite and >= 0)");
                        }
                    }
                }
            }
            images.push_back(std::move(*face));
        }
    }
    return images;
}

Error field_error(const std::filesystem::path& file, const std::string& what) {
    return make_error(ErrorCode::ParseError, file.string() + ": " + what);
}

}  // namespace

IblData ibl_environment_terms(const scene::Environment& env, const IblSettings& settings) {
    IblData made;
    const image::ShProjection projection =
        image::project_sh(*env.image, env.rotation_deg, env.intensity);
    made.sh = projection.sh;
    made.window_strength = math::sh_window_strength(made.sh);
    made.mean_luminance = math::luminance(projection.mean);
    made.clamp_luminance = settings.clamp > 0.0f ? settings.clamp * made.mean_luminance : 0.0;
    for (image::Image& face :
         image::irradiance_cube(*env.image, env.rotation_deg, env.intensity, kIrradianceSize)) {
        // Half floats, clamped to their range (an irradiance above 65504 is a sun's).
        for (std::uint32_t y = 0; y < face.height(); ++y) {
            for (std::uint32_t x = 0; x < face.width(); ++x) {
                for (int c = 0; c < 3; ++c) {
                    face.set(x, y, c, std::min(face.get(x, y, c), image::kMaxHalfRadiance));
                }
            }
        }
        made.irradiance.push_back(face.converted(image::PixelType::F16, 4));
    }
    return made;
}

IblMapFiles ibl_maps_companions(const std::filesystem::path& ktx2) {
    std::filesystem::path stem = ktx2;
    stem.replace_extension();
    return {ktx2, stem.string() + ".irradiance.ktx2", stem.string() + ".sh.json"};
}

Status write_ibl_maps(const std::filesystem::path& ktx2, const IblData& data,
                      const IblSettings& settings, const std::string& source) {
    const IblMapFiles files = ibl_maps_companions(ktx2);
    auto prefiltered = image::write_ktx2_cube(data.prefiltered, data.levels,
                                              {{"texel.ibl", "prefiltered specular"}});
    TEXEL_TRY(prefiltered);
    auto irradiance = image::write_ktx2_cube(data.irradiance, 1, {{"texel.ibl", "irradiance"}});
    TEXEL_TRY(irradiance);
    const std::string json = sh_json(data, settings, source);
    TEXEL_TRY(write_file_atomic(files.prefiltered, std::as_bytes(std::span(*prefiltered))));
    TEXEL_TRY(write_file_atomic(files.irradiance, std::as_bytes(std::span(*irradiance))));
    return write_file_atomic(files.sh, json);
}

Result<IblData> read_ibl_maps(const std::filesystem::path& ktx2) {
    const IblMapFiles files = ibl_maps_companions(ktx2);
    auto text = read_input_file(files.sh);
    if (!text) {
        return make_error(text.error().code,
                          ktx2.string() + ": its SH coefficients: " + text.error().message);
    }
    const nlohmann::json j = nlohmann::json::parse(text->begin(), text->end(), nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
        return field_error(files.sh, "not JSON");
    }
    IblData data;
    try {
        if (j.at("texel_ibl_maps").get<int>() != kMapsVersion) {
            return field_error(files.sh,
                               "texel_ibl_maps: not version " + std::to_string(kMapsVersion));
        }
        const auto& sh = j.at("sh");
        if (!sh.is_array() || sh.size() != 9) {
            return field_error(files.sh, "sh: not 9 coefficients");
        }
        for (std::size_t i = 0; i < 9; ++i) {
            for (int c = 0; c < 3; ++c) {
                data.sh[i][c] = sh.at(i).at(c).get<double>();
                if (!std::isfinite(data.sh[i][c])) {
                    return field_error(files.sh, "sh[" + std::to_string(i) + "]: not finite");
                }
            }
        }
        data.mean_luminance = j.at("mean_luminance").get<double>();
        data.clamp_luminance = j.at("clamp_luminance").get<double>();
        data.size = j.at("prefiltered_size").get<std::uint32_t>();
        data.lost_fraction = j.at("lost_fraction").get<std::vector<double>>();
    } catch (const nlohmann::json::exception& e) {
        return field_error(
            files.sh, std::string("a field is missing or of the wrong type (") + e.what() + ")");
    }
    if (data.size < 4 || data.size > 4096 || !std::has_single_bit(data.size)) {
        return field_error(files.sh, "prefiltered_size: " + std::to_string(data.size) +
                                         " is not a power of two in 4..4096");
    }
    data.levels = prefilter_levels(data.size);
    data.window_strength = math::sh_window_strength(data.sh);
    auto prefiltered = read_cube(files.prefiltered, data.size, data.levels);
    TEXEL_TRY(prefiltered);
    data.prefiltered = std::move(*prefiltered);
    auto irradiance = read_cube(files.irradiance, kIrradianceSize, 1);
    TEXEL_TRY(irradiance);
    data.irradiance = std::move(*irradiance);
    data.lost_fraction.resize(data.levels, 0.0);
    return data;
}

}  // namespace texel::render
