#pragma once
// The filtering report's magnification section (`texel report filtering`): textures of
// known smooth functions magnified 4x to 32x by each magnification filter, against the
// functions' exact values. Writes DIR/filtering_magnification.csv and
// DIR/filtering_magnification.png (RMSE against median GPU time, log-log).
//
// Two functions, each periodic over its 32 x 32 texture and band-limited below Nyquist, so
// the exact value between texel centres is the function itself: "sines" (three plane waves,
// at most 7 cycles per 32 texels) and "edge" (a square wave's odd harmonics to the 11th,
// Lanczos-windowed: a soft edge of a few texels). The texels hold the function at their
// centres in RGBA32F (the texel-centre convention). An unlit quad, seen orthographically,
// shows a window of side / m texels at m output pixels per texel, centred on the edge;
// each pixel is compared with the function at its centre's texture coordinate, in linear
// light. The RGBA16F target rounds to 2^-11 relative (about 1.4e-4 RMS here): the floor.

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/progress.hpp"
#include "core/result.hpp"

namespace texel::render {
class Renderer;
}

namespace texel::report {

struct MagnificationOptions {
    std::uint32_t side = 256;   // output pixels (square)
    std::uint32_t frames = 15;  // timed frames per setting, interleaved across settings
};

// The function `name` ("sines" or "edge") at texture coordinate (u, v).
double magnification_function(const std::string& name, double u, double v);

// Measures, writes the CSV and plot into `dir`, and prints the table.
Status report_magnification(render::Renderer& renderer, const std::filesystem::path& dir,
                            const MagnificationOptions& options, Progress& progress);

// How many Progress items report_magnification uses.
std::size_t magnification_items(const MagnificationOptions& options);

}  // namespace texel::report
