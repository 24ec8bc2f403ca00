#pragma once
// What texel's programs exit with: the contract scripts and CI jobs rely on.

namespace texel {

inline constexpr int kExitOk = 0;
// The command ran and failed (render, I/O, validation, a diff or report that did not pass).
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;  // the command line is wrong

}  // namespace texel
