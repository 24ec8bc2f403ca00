// libFuzzer target: the CLI's argument parsing (parse_command_line, with the option
// parsers it calls) and, for inputs that look like JSON, the job lists of texel batch
// (parse_jobs). Arguments are the input split at NUL bytes, after "texel".
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "texel/cli_options.hpp"
#include "texel/jobs.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // Help and usage errors are printed by the parser: not the fuzzer's output.
    std::freopen("/dev/null", "w", stdout);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string input(reinterpret_cast<const char*>(data), size);
    if (!input.empty() && (input[0] == '{' || input[0] == '[')) {
        auto jobs = texel::cli::parse_jobs(input);
        (void)jobs;
        return 0;
    }
    std::vector<std::string> args = {"texel"};
    std::string current;
    for (char c : input) {
        if (c == '\0') {
            args.push_back(current);
            current.clear();
        } else {
            current += c;
        }
    }
    args.push_back(current);
    std::vector<const char*> argv;
    for (const std::string& a : args) {
        argv.push_back(a.c_str());
    }
    const auto cmd = texel::cli::parse_command_line(static_cast<int>(argv.size()), argv.data());
    if (cmd.kind == texel::cli::Command::Kind::Render) {
        // The option values parsed later, by the render itself.
        (void)texel::cli::parse_size(cmd.render.size);
        (void)texel::cli::parse_camera(cmd.render.camera);
        (void)texel::cli::parse_background(cmd.render.background);
        (void)texel::cli::parse_scene(cmd.render.scene);
    }
    return 0;
}
