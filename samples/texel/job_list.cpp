// The job lists of `texel batch` (parse_jobs) and the output patterns of `--turntable`
// (format_output_pattern), declared in texel/jobs.hpp: plain parsing, no GPU work.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "texel/jobs.hpp"

namespace texel::cli {
namespace {
// The options a batch job may carry: texel render's scene options (add_scene_options) and
// its output, declared once; a job list's keys are their names without the dashes. Made
// once per thread and cleared for each parse (building it is most of a job's parse time).
struct JobApp {
    RenderOptions r;  // what a parse writes (bound by the options below)
    CLI::App app{"texel batch job"};
    CLI::Option* uv_method = nullptr;
    JobApp() {
        app.add_option("-o,--output", r.output);
        uv_method = add_scene_options(&app, r);
    }
    JobApp(const JobApp&) = delete;
    JobApp& operator=(const JobApp&) = delete;
    // Parses `args` (as job_arguments gives them) from the defaults; throws CLI::ParseError.
    void parse(std::vector<std::string> args) {
        r = RenderOptions{};
        app.clear();
        app.parse(args);
        r.uv_method_given = uv_method->count() > 0;
        record_scene_options(app, r);
    }
};

// "job N": the option a key names ("scene" the positional scene, "gltf-scene" --scene N).
std::string option_name(const std::string& key) {
    return key == "scene" ? "scene" : key == "gltf-scene" ? "--scene" : "--" + key;
}

// CLI11's message about `key`'s option, as a job list's message ("--msaa: four" ->
// "four is not UINT:{1,4}").
std::string job_message(const CLI::Option& opt, const std::string& value, std::string what) {
    const std::string name = opt.get_name();
    for (const std::string& prefix : {"Could not convert: " + name + " = ", name + ": "}) {
        if (what.rfind(prefix, 0) == 0) {
            what.erase(0, prefix.size());
        }
    }
    if (what == value) {
        return "'" + value + "' is not " + opt.get_type_name();
    }
    return what;
}
}  // namespace

namespace {
// CLI11's arguments for `keys` (already checked against `app`), last first as
// CLI::App::parse(vector) reads them: "--name=value" per value, the scene after "--".
std::vector<std::string> job_arguments(const CLI::App& app, const std::vector<JobKey>& keys) {
    std::vector<std::string> args;
    std::string scene;
    for (const JobKey& k : keys) {
        const CLI::Option* opt = app.get_option_no_throw(option_name(k.key));
        for (const std::string& v : k.values) {
            if (k.key == "scene") {
                scene = v;
            } else {
                args.push_back(opt->get_name() + "=" + v);
            }
        }
    }
    if (!scene.empty()) {
        args.push_back("--");
        args.push_back(scene);
    }
    std::reverse(args.begin(), args.end());
    return args;
}
}  // namespace

Result<RenderOptions> parse_job_options(const std::vector<JobKey>& keys, const std::string& where) {
    thread_local JobApp job;
    const auto bad = [&](const std::string& key, const std::string& what) {
        return make_error(ErrorCode::InvalidArgument, where + ": \"" + key + "\" " + what);
    };
    for (const JobKey& k : keys) {
        const CLI::Option* opt = job.app.get_option_no_throw(option_name(k.key));
        if (!opt) {
            return make_error(ErrorCode::InvalidArgument,
                              where + ": unknown key \"" + k.key + "\"");
        }
        const bool flag = opt->get_type_name().empty();  // flags show no type in --help
        if (flag != k.boolean) {
            return bad(k.key, flag ? "must be true or false" : "must be a string or a number");
        }
        if (k.values.size() != 1 && opt->get_items_expected_max() <= 1) {
            return bad(k.key, "takes one value, not a list");
        }
    }
    try {
        job.parse(job_arguments(job.app, keys));
    } catch (const CLI::ParseError& e) {
        // Each key alone names the one at fault (only a failing job pays for it).
        for (const JobKey& k : keys) {
            try {
                job.parse(job_arguments(job.app, {k}));
            } catch (const CLI::ParseError& ek) {
                const CLI::Option& opt = *job.app.get_option_no_throw(option_name(k.key));
                return make_error(
                    ErrorCode::InvalidArgument,
                    where + ": \"" + k.key + "\": " +
                        job_message(opt, k.values.empty() ? "" : k.values.back(), ek.what()));
            }
        }
        return make_error(ErrorCode::InvalidArgument, where + ": " + e.what());
    }
    return job.r;
}

namespace {

// A batch job's options from its JSON object.
Result<RenderOptions> job_from_json(const nlohmann::json& j, std::size_t index) {
    const std::string where = "job " + std::to_string(index);
    if (!j.is_object()) {
        return make_error(ErrorCode::InvalidArgument, where + ": not an object");
    }
    auto bad = [&](const std::string& key, const char* want) {
        return make_error(ErrorCode::InvalidArgument, where + ": \"" + key + "\" must be " + want);
    };
    // One value as the command line would give it.
    auto text_of = [&](const std::string& key, const nlohmann::json& v) -> Result<std::string> {
        if (v.is_string()) {
            return v.get<std::string>();
        }
        if (v.is_number_unsigned()) {
            return std::to_string(v.get<std::uint64_t>());
        }
        if (v.is_number_integer()) {
            return std::to_string(v.get<std::int64_t>());
        }
        if (v.is_number()) {
            // Range-checked as a double: 1e300 would become infinity as a float.
            const double d = v.get<double>();
            if (!(std::fabs(d) <= 3.4e38)) {
                return bad(key, "a finite number");
            }
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.17g", d);
            return std::string(buf);
        }
        return bad(key, "a string, a number or true/false");
    };
    std::vector<JobKey> keys;
    for (const auto& item : j.items()) {
        const std::string& key = item.key();
        const nlohmann::json& value = item.value();
        if (key == "device" || key == "validate" || key == "no-cache" || key == "stats" ||
            key == "quiet" || key == "turntable") {
            return make_error(
                ErrorCode::InvalidArgument,
                where + ": \"" + key + "\" applies to the whole batch; give it to texel batch");
        }
        JobKey k{key, {}, value.is_boolean()};
        if (value.is_boolean()) {
            k.values.push_back(value.get<bool>() ? "true" : "false");
        } else if (value.is_array()) {
            for (const nlohmann::json& one : value) {
                auto t = text_of(key, one);
                TEXEL_TRY(t);
                k.values.push_back(std::move(*t));
            }
        } else {
            auto t = text_of(key, value);
            TEXEL_TRY(t);
            k.values.push_back(std::move(*t));
        }
        keys.push_back(std::move(k));
    }
    if (!j.contains("scene") || !j.contains("output")) {
        return make_error(ErrorCode::InvalidArgument,
                          where + ": \"scene\" and \"output\" are required");
    }
    return parse_job_options(keys, where);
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
