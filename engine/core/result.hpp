#pragma once
// Result<T>: the return type of every operation that can fail for reasons outside the
// program's control (files, decoding, shader compilation, missing devices or layers).
// Programming errors use TEXEL_ASSERT instead.

#include <string>
#include <utility>
#include <variant>

namespace texel {

enum class ErrorCode {
    InvalidArgument,  // a value the caller or user passed is out of range or malformed
    NotFound,         // a file, device, layer or scene name that does not exist
    IoError,          // reading or writing a file failed
    ParseError,       // a file exists but its contents are malformed
    Unsupported,      // valid request the device or build cannot do
    CompileError,     // GLSL did not compile
    DeviceError,      // a Vulkan call that may legitimately fail did
    ValidationError,  // the validation layer reported messages
};

const char* error_code_name(ErrorCode code);

struct Error {
    ErrorCode code;
    std::string message;  // complete, user-facing: names the thing that is wrong and where
};

template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : m_state(std::move(value)) {}      // NOLINT: implicit by design
    Result(Error error) : m_state(std::move(error)) {}  // NOLINT

    bool ok() const { return std::holds_alternative<T>(m_state); }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<T>(m_state); }
    const T& value() const& { return std::get<T>(m_state); }
    T&& value() && { return std::get<T>(std::move(m_state)); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T&& operator*() && { return std::move(*this).value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

    const Error& error() const { return std::get<Error>(m_state); }

private:
    std::variant<T, Error> m_state;
};

// Result<void> equivalent.
struct Ok {};
using Status = Result<Ok>;
inline Status ok_status() {
    return Ok{};
}

inline Error make_error(ErrorCode code, std::string message) {
    return Error{code, std::move(message)};
}

}  // namespace texel

// Propagates an error from an expression returning Result<...>; usable in functions that
// return any Result type.
#define TEXEL_TRY(expr)                       \
    do {                                      \
        auto&& texel_try_result_ = (expr);    \
        if (!texel_try_result_.ok()) {        \
            return texel_try_result_.error(); \
        }                                     \
    } while (false)
