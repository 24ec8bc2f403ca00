#pragma once
// Minimal logging to stderr. Info messages show only when verbose logging is on
// (`--verbose`); warnings and errors always show. Not thread-safe by design: texel
// logs from the main thread only.

#include <string>
#include <string_view>

namespace texel::log {

void set_verbose(bool verbose);
bool verbose();
// While `sink` is set, messages are appended to it instead of stderr (tests read them).
void capture(std::string* sink);

void info(std::string_view message);
void warn(std::string_view message);
void error(std::string_view message);

}  // namespace texel::log
