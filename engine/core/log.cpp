#include "core/log.hpp"

#include <cstdio>
#include <string>

namespace texel::log {
namespace {
bool g_verbose = false;
std::string* g_capture = nullptr;

void write(const char* prefix, std::string_view message) {
    if (g_capture) {
        *g_capture += std::string(prefix) + std::string(message) + "\n";
        return;
    }
    std::fprintf(stderr, "%s%.*s\n", prefix, static_cast<int>(message.size()), message.data());
}
}  // namespace

void set_verbose(bool verbose) {
    g_verbose = verbose;
}
bool verbose() {
    return g_verbose;
}
void capture(std::string* sink) {
    g_capture = sink;
}

void info(std::string_view message) {
    if (g_verbose) {
        write("texel: ", message);
    }
}
void warn(std::string_view message) {
    write("texel: warning: ", message);
}
void error(std::string_view message) {
    write("texel: error: ", message);
}

}  // namespace texel::log
