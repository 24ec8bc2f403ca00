#include "core/result.hpp"

namespace texel {

const char* error_code_name(ErrorCode code) {
    switch (code) {
        case ErrorCode::InvalidArgument:
            return "invalid argument";
        case ErrorCode::NotFound:
            return "not found";
        case ErrorCode::IoError:
            return "I/O error";
        case ErrorCode::ParseError:
            return "parse error";
        case ErrorCode::Unsupported:
            return "unsupported";
        case ErrorCode::CompileError:
            return "compile error";
        case ErrorCode::DeviceError:
            return "device error";
        case ErrorCode::ValidationError:
            return "validation error";
    }
    return "unknown error";
}

}  // namespace texel
