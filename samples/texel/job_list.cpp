// The job lists of `texel batch` (parse_jobs) and the output patterns of `--turntable`
// (format_output_pattern), declared in texel/jobs.hpp: plain parsing, no GPU work.
#include <cctype>
#include <cmath>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "texel/jobs.hpp"

namespace texel::cli {
namespace {

// A batch job's options from its JSON object.
Result<RenderOptions> job_from_json(const nlohmann::json& j, std::size_t index) {
    const std::string where = "job " + std::to_string(index);
    if (!j.is_object()) {
        return make_error(ErrorCode::InvalidArgument, where + ": not an object");
    }
    RenderOptions o;
    auto bad = [&](const std::string& key, const char* want) {
        return make_error(ErrorCode::InvalidArgument, where + ": \"" + key + "\" must be " + want);
    };
    for (const auto& item : j.items()) {
        // Named, not structured bindings: lambdas below use them (clang 14 cannot capture
        // a structured binding).
        const std::string& key = item.key();
        const nlohmann::json& value = item.value();
        auto text = [&](std::string& out) -> Status {
            if (!value.is_string()) {
                return bad(key, "a string");
            }
            out = value.get<std::string>();
            return ok_status();
        };
        auto number = [&](std::optional<float>& out) -> Status {
            // Range-checked as a double before narrowing: 1e300 would become infinity.
            if (!value.is_number() || !(std::fabs(value.get<double>()) <= 3.4e38)) {
                return bad(key, "a finite number");
            }
            out = value.get<float>();
            return ok_status();
        };
        Status s = ok_status();
        if (key == "scene") {
            s = text(o.scene);
        } else if (key == "output") {
            s = text(o.output);
        } else if (key == "size") {
            s = text(o.size);
        } else if (key == "msaa") {
            // Checked before narrowing: 4294967297 would wrap to 1.
            if (!value.is_number_unsigned() ||
                (value.get<std::uint64_t>() != 1 && value.get<std::uint64_t>() != 4)) {
                return bad(key, "1 or 4");
            }
            o.msaa = value.get<std::uint32_t>();
        } else if (key == "camera") {
            if (value.is_number() &&
                (!value.is_number_unsigned() || value.get<std::uint64_t>() > 0x7fffffffu)) {
                return bad(key, "a camera index (0, 1, ...) or a camera string");
            }
            s = value.is_number_unsigned()
                    ? (o.camera = std::to_string(value.get<std::uint64_t>()), ok_status())
                    : text(o.camera);
        } else if (key == "azimuth") {
            s = number(o.azimuth);
        } else if (key == "elevation") {
            s = number(o.elevation);
        } else if (key == "distance-scale") {
            s = number(o.distance_scale);
        } else if (key == "fov") {
            s = number(o.fov);
        } else if (key == "tonemap") {
            s = text(o.tonemap);
        } else if (key == "exposure") {
            std::optional<float> e;
            s = number(e);
            o.exposure = e.value_or(0.0f);
        } else if (key == "default-anisotropy") {
            s = number(o.default_anisotropy);
        } else if (key == "texture-levels") {
            s = text(o.texture_levels);
        } else if (key == "mips") {
            s = text(o.mips);
        } else if (key == "basis-target") {
            s = text(o.basis_target);
        } else if (key == "max-memory") {
            s = text(o.max_memory);
        } else if (key == "gltf-scene") {
            // `--scene N` on the command line; "scene" here is the file, as it is there.
            if (!value.is_number_unsigned() || value.get<std::uint64_t>() > 0x7fffffffu) {
                return bad(key, "a scene index (0, 1, ...)");
            }
            o.gltf_scene = value.get<int>();
        } else if (key == "variant") {
            s = text(o.variant);
        } else if (key == "texture") {
            s = text(o.texture);
        } else if (key == "filter") {
            s = text(o.filter);
        } else if (key == "uv-map") {
            s = text(o.uv_map);
        } else if (key == "uv-method") {
            s = text(o.uv_method);
            o.uv_method_given = true;
        } else if (key == "background") {
            s = text(o.background);
        } else if (key == "environment") {
            s = text(o.environment);
        } else if (key == "environment-size") {
            if (!value.is_number_unsigned() || value.get<std::uint64_t>() > 16384) {
                return bad(key, "a face size 1..16384");
            }
            o.environment_size = value.get<std::uint32_t>();
        } else if (key == "environment-rotation" || key == "environment-intensity" ||
                   key == "chrome") {
            std::optional<float> v;
            s = number(v);
            if (key == "chrome") {
                o.chrome = v;
            } else {
                (key == "environment-rotation" ? o.environment_rotation : o.environment_intensity) =
                    v.value_or(0.0f);
            }
        } else if (key == "cube-seams") {
            s = text(o.cube_seams);
        } else if (key == "material") {
            s = text(o.material);
        } else if (key == "env-method") {
            s = text(o.env_method);
        } else if (key == "env-proxy") {
            s = text(o.env_proxy);
        } else if (key == "highlights") {
            s = text(o.highlights);
        } else if (key == "projector-wrap") {
            s = text(o.projector_wrap);
        } else if (key == "projector") {
            // One projector, or a list of them.
            const std::vector<nlohmann::json> items = value.is_array()
                                                          ? value.get<std::vector<nlohmann::json>>()
                                                          : std::vector<nlohmann::json>{value};
            for (const nlohmann::json& one : items) {
                if (!one.is_string()) {
                    return bad(key, "a projector string or a list of them");
                }
                o.projectors.push_back(one.get<std::string>());
            }
        } else if (key == "tess-pixels") {
            s = number(o.tess_pixels);
        } else if (key == "tess-max-level") {
            if (!value.is_number_unsigned() || value.get<std::uint64_t>() > 64) {
                return bad(key, "1..64");
            }
            o.tess_max_level = value.get<std::uint32_t>();
        } else if (key == "tess-spacing") {
            s = text(o.tess_spacing);
        } else if (key == "parallax-shadows" || key == "parallax-depth") {
            if (!value.is_boolean()) {
                return bad(key, "true or false");
            }
            (key == "parallax-shadows" ? o.parallax_shadows : o.parallax_depth) = value.get<bool>();
        } else if (key == "normal-filter") {
            s = text(o.normal_filter);
        } else if (key == "surface") {
            s = text(o.surface);
        } else if (key == "height") {
            s = text(o.height);
        } else if (key == "height-scale") {
            s = number(o.height_scale);
        } else if (key == "parallax-steps" || key == "parallax-refine") {
            if (!value.is_number_unsigned() || value.get<std::uint64_t>() > 256) {
                return bad(key, "a step count");
            }
            (key == "parallax-steps" ? o.parallax_steps : o.parallax_refine) =
                value.get<std::uint32_t>();
        } else if (key == "ibl") {
            s = text(o.ibl);
        } else if (key == "ibl-samples" || key == "ibl-size") {
            const std::uint64_t limit = key == "ibl-samples" ? 65536 : 2048;
            if (!value.is_number_unsigned() || value.get<std::uint64_t>() > limit ||
                value.get<std::uint64_t>() < (key == "ibl-size" ? 4u : 1u)) {
                return bad(key, key == "ibl-samples" ? "1..65536" : "4..2048");
            }
            (key == "ibl-samples" ? o.ibl_samples : o.ibl_size) = value.get<std::uint32_t>();
        } else if (key == "ibl-clamp") {
            std::optional<float> v;
            s = number(v);
            o.ibl_clamp = v.value_or(0.0f);
        } else if (key == "trace-samples") {
            if (!value.is_number_unsigned() || value.get<std::uint64_t>() > 16) {
                return bad(key, "1..16");
            }
            o.trace_samples = value.get<std::uint32_t>();
        } else if (key == "device" || key == "validate" || key == "no-cache" || key == "stats" ||
                   key == "turntable") {
            return make_error(
                ErrorCode::InvalidArgument,
                where + ": \"" + key + "\" applies to the whole batch; give it to texel batch");
        } else {
            return make_error(ErrorCode::InvalidArgument, where + ": unknown key \"" + key + "\"");
        }
        TEXEL_TRY(s);
    }
    if (!j.contains("scene") || !j.contains("output")) {
        return make_error(ErrorCode::InvalidArgument,
                          where + ": \"scene\" and \"output\" are required");
    }
    return o;
}

}  // namespace

Result<std::string> format_output_pattern(const std::string& pattern, std::uint32_t index) {
    std::string out;
    int conversions = 0;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') {
            out += pattern[i];
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            out += '%';
            ++i;
            continue;
        }
        // %[0][width]d
        std::size_t j = i + 1;
        const bool zero = j < pattern.size() && pattern[j] == '0';
        if (zero) {
            ++j;
        }
        int width = 0;
        while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) &&
               width < 100) {
            width = width * 10 + (pattern[j] - '0');
            ++j;
        }
        if (j >= pattern.size() || pattern[j] != 'd' || width > 16) {
            return make_error(ErrorCode::InvalidArgument,
                              "-o " + pattern +
                                  ": --turntable needs one integer conversion such as %03d (and "
                                  "%% for a literal %)");
        }
        std::string digits = std::to_string(index);
        if (digits.size() < static_cast<std::size_t>(width)) {
            digits.insert(0, static_cast<std::size_t>(width) - digits.size(), zero ? '0' : ' ');
        }
        out += digits;
        ++conversions;
        i = j;
    }
    if (conversions != 1) {
        return make_error(ErrorCode::InvalidArgument,
                          "-o " + pattern +
                              ": --turntable needs exactly one integer conversion "
                              "such as %03d, so each view gets its own file");
    }
    return out;
}

Result<std::vector<BatchJob>> parse_jobs(const std::string& json_text) {
    const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
    if (j.is_discarded()) {
        return make_error(ErrorCode::ParseError, "not valid JSON");
    }
    if (!j.is_array()) {
        return make_error(ErrorCode::ParseError, "the top level must be a list of job objects");
    }
    // Bounded before any job is built (issue 35: a 2 MB list of a million numbers built a
    // million jobs, 1.2 GiB): at most kMaxBatchJobs entries, each an object.
    if (j.size() > kMaxBatchJobs) {
        return make_error(ErrorCode::InvalidArgument,
                          std::to_string(j.size()) + " jobs; a list holds at most " +
                              std::to_string(kMaxBatchJobs) + " (split it)");
    }
    for (std::size_t i = 0; i < j.size(); ++i) {
        if (!j[i].is_object()) {
            return make_error(ErrorCode::ParseError, "job " + std::to_string(i) +
                                                         " is not an object (a job is {\"scene\": "
                                                         "..., \"output\": ..., ...})");
        }
    }
    std::vector<BatchJob> jobs;
    jobs.reserve(j.size());
    for (std::size_t i = 0; i < j.size(); ++i) {
        const bool named = j[i].is_object() && j[i].contains("scene") && j[i]["scene"].is_string();
        jobs.push_back({named ? j[i]["scene"].get<std::string>() : "?", job_from_json(j[i], i)});
    }
    return jobs;
}

}  // namespace texel::cli
