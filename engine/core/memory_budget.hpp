#pragma once
// The memory budget of one job (--max-memory): what a scene may claim once decoded (vertex
// data, textures with their mips) and what its render targets take, checked against the
// budget before anything is allocated for it, so a file that claims too much is an error
// naming it instead of a machine swapping itself to death.

#include <cstdint>
#include <string>

#include "core/result.hpp"

namespace texel {

// This machine's physical memory (sysconf), 0 when unknown.
std::uint64_t physical_memory_bytes();
// The budget without --max-memory: half the physical memory (8 GiB when unknown).
std::uint64_t default_memory_budget();

// "4G", "512M", "1.5GiB", "300000000": bytes (K, M, G, T are powers of 1024; a trailing
// "B" or "iB" is allowed). An error names `option` and says what is expected.
Result<std::uint64_t> parse_byte_size(const std::string& text, const std::string& option);

// A --max-memory value as bytes: parse_byte_size, or default_memory_budget() when empty.
Result<std::uint64_t> memory_budget(const std::string& max_memory);

// "1.5 GiB", "300 MiB", "12 KiB", "512 bytes".
std::string format_bytes(std::uint64_t bytes);

}  // namespace texel
