// texel: offscreen renderer CLI. See `texel --help`.
#include "texel/cli_options.hpp"
#include "texel/commands.hpp"

int main(int argc, char** argv) {
    return texel::cli::run(texel::cli::parse_command_line(argc, argv));
}
