// glTF accessors and buffer views: every offset, count and stride checked against the buffer.
#include "scene/gltf_loader_internal.hpp"

#include "core/memory_budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

namespace texel::scene::gltf {

std::size_t component_size(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

float component_value(const unsigned char* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const auto v = static_cast<float>(*reinterpret_cast<const std::int8_t*>(p));
            return normalized ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? *p / 255.0f : *p;
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(v / 32767.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return normalized ? static_cast<float>(v / 4294967295.0) : static_cast<float>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v;
            std::memcpy(&v, p, 4);
            return v;
        }
        default:
            return 0.0f;
    }
}

namespace {

// a + b and a * b, or nothing where they wrap.
std::optional<std::size_t> add(std::size_t a, std::size_t b) {
    std::size_t r = 0;
    return __builtin_add_overflow(a, b, &r) ? std::nullopt : std::optional<std::size_t>(r);
}
std::optional<std::size_t> mul(std::size_t a, std::size_t b) {
    std::size_t r = 0;
    return __builtin_mul_overflow(a, b, &r) ? std::nullopt : std::optional<std::size_t>(r);
}

// The most elements an accessor without a buffer view (all zeros, or sparse) may claim:
// nothing backs the count, so it is bounded (2^26 VEC4s of floats are 1 GiB).
constexpr std::size_t kMaxUnbackedElements = std::size_t{1} << 26;

}  // namespace

Status Loader::claim(std::uint64_t bytes, const std::string& element,
                     const std::string& what) const {
    if (m_options.max_memory == 0) {
        return ok_status();
    }
    if (bytes > m_options.max_memory || m_claimed > m_options.max_memory - bytes) {
        return make_error(ErrorCode::InvalidArgument,
                          m_file + ": " + element + ": " + what + " need " + format_bytes(bytes) +
                              (m_claimed ? ", which with the " + format_bytes(m_claimed) +
                                               " the scene already holds"
                                         : std::string()) +
                              " exceeds the memory budget of " +
                              format_bytes(m_options.max_memory) + " (--max-memory)");
    }
    m_claimed += bytes;
    return ok_status();
}

Status Loader::read_view(int view, std::size_t offset, std::size_t count, std::size_t element_size,
                         int stride_override, const std::string& element,
                         const unsigned char** data, std::size_t* stride) const {
    if (view < 0 || view >= static_cast<int>(m_model.bufferViews.size())) {
        return error(element, "bufferView " + std::to_string(view) + " does not exist");
    }
    const tinygltf::BufferView& bv = m_model.bufferViews[view];
    const std::string view_name = "bufferViews[" + std::to_string(view) + "]";
    // EXT_meshopt_compression views hold what decode_meshopt() decoded.
    const auto decoded = m_decoded_views.find(view);
    if (decoded == m_decoded_views.end() &&
        (bv.buffer < 0 || bv.buffer >= static_cast<int>(m_model.buffers.size()))) {
        return error(view_name, "buffer " + std::to_string(bv.buffer) + " does not exist");
    }
    const std::vector<unsigned char>& bytes =
        decoded != m_decoded_views.end() ? decoded->second : m_model.buffers[bv.buffer].data;
    const std::size_t first = decoded != m_decoded_views.end() ? 0 : bv.byteOffset;
    // Every sum and product is checked for wrap-around before it is compared or used.
    const std::optional<std::size_t> view_end = add(first, bv.byteLength);
    if (!view_end || *view_end > bytes.size()) {
        return error(view_name, "byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " +
                                    std::to_string(bv.byteLength) + " lies beyond buffers[" +
                                    std::to_string(bv.buffer) + "] (" +
                                    std::to_string(bytes.size()) + " bytes)");
    }
    if (stride_override <= 0 && bv.byteStride != 0 && bv.byteStride < element_size) {
        return error(view_name, "byteStride " + std::to_string(bv.byteStride) +
                                    " is smaller than the " + std::to_string(element_size) +
                                    "-byte elements " + element + " reads (they would overlap)");
    }
    *stride = stride_override > 0 ? static_cast<std::size_t>(stride_override)
                                  : (bv.byteStride ? bv.byteStride : element_size);
    std::optional<std::size_t> needed = 0;
    if (count > 0) {
        const auto span = mul(count - 1, *stride);
        needed = span ? add(offset, *span) : std::nullopt;
        needed = needed ? add(*needed, element_size) : std::nullopt;
    }
    if (!needed || *needed > bv.byteLength) {
        return error(element, "byteOffset " + std::to_string(offset) + " and " +
                                  std::to_string(count) + " elements of " +
                                  std::to_string(element_size) + " bytes (stride " +
                                  std::to_string(*stride) + ") do not fit " + view_name + "'s " +
                                  std::to_string(bv.byteLength) + " bytes");
    }
    *data = bytes.data() + first + offset;
    return ok_status();
}

Result<std::vector<float>> Loader::read_floats(int index, int components,
                                               const std::string& element) const {
    if (index < 0 || index >= static_cast<int>(m_model.accessors.size())) {
        return error(element, "accessor " + std::to_string(index) +
                                  " does not exist (the file has " +
                                  std::to_string(m_model.accessors.size()) + ")");
    }
    const tinygltf::Accessor& a = m_model.accessors[index];
    const int n = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    const std::size_t csize = component_size(a.componentType);
    if (n != components || csize == 0) {
        return error(element, "accessors[" + std::to_string(index) + "] has " + std::to_string(n) +
                                  " components of type " + std::to_string(a.componentType) +
                                  ", expected " + std::to_string(components));
    }
    // The count is checked against the bytes present (or bounded, without a buffer view)
    // before anything is allocated for it.
    const unsigned char* data = nullptr;
    std::size_t stride = 0;
    if (a.bufferView >= 0) {
        TEXEL_TRY(read_view(a.bufferView, a.byteOffset, a.count, csize * n, 0,
                            element + " (accessors[" + std::to_string(index) + "])", &data,
                            &stride));
    } else if (a.count > kMaxUnbackedElements) {
        return error(element, "accessors[" + std::to_string(index) + "] claims " +
                                  std::to_string(a.count) +
                                  " elements without a bufferView; at most " +
                                  std::to_string(kMaxUnbackedElements));
    }
    TEXEL_TRY(claim(a.count * static_cast<std::uint64_t>(n) * sizeof(float),
                    element + " (accessors[" + std::to_string(index) + "])",
                    std::to_string(a.count) + " elements"));
    std::vector<float> out(a.count * static_cast<std::size_t>(n), 0.0f);
    if (a.bufferView >= 0) {
        for (std::size_t i = 0; i < a.count; ++i) {
            for (int c = 0; c < n; ++c) {
                out[i * n + c] =
                    component_value(data + i * stride + c * csize, a.componentType, a.normalized);
            }
        }
    }
    if (a.sparse.isSparse) {
        const auto& sp = a.sparse;
        const std::string sparse_name =
            element + " (accessors[" + std::to_string(index) + "].sparse)";
        const std::size_t isize = component_size(sp.indices.componentType);
        const unsigned char* idx = nullptr;
        const unsigned char* val = nullptr;
        std::size_t istride = 0, vstride = 0;
        TEXEL_TRY(read_view(sp.indices.bufferView, sp.indices.byteOffset, sp.count, isize,
                            static_cast<int>(isize), sparse_name + ".indices", &idx, &istride));
        TEXEL_TRY(read_view(sp.values.bufferView, sp.values.byteOffset, sp.count, csize * n,
                            static_cast<int>(csize * n), sparse_name + ".values", &val, &vstride));
        for (int k = 0; k < sp.count; ++k) {
            const auto target = static_cast<std::size_t>(
                component_value(idx + k * istride, sp.indices.componentType, false));
            if (target >= a.count) {
                return error(sparse_name, "index " + std::to_string(target) + " >= count " +
                                              std::to_string(a.count));
            }
            for (int c = 0; c < n; ++c) {
                out[target * n + c] =
                    component_value(val + k * vstride + c * csize, a.componentType, a.normalized);
            }
        }
    }
    return out;
}

Result<std::vector<std::uint32_t>> Loader::read_indices(int index,
                                                        const std::string& element) const {
    if (index >= 0 && index < static_cast<int>(m_model.accessors.size())) {
        const int type = m_model.accessors[index].componentType;
        if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
            return error(element, "indices must be unsigned integers (component type " +
                                      std::to_string(type) + ")");
        }
    }
    auto values = read_floats(index, 1, element);
    TEXEL_TRY(values);
    std::vector<std::uint32_t> out;
    out.reserve(values->size());
    for (float v : *values) {
        out.push_back(static_cast<std::uint32_t>(
            v));  // u32 indices above 2^24 lose nothing: read exactly below
    }
    const tinygltf::Accessor& a = m_model.accessors[index];
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT && a.bufferView >= 0 &&
        !a.sparse.isSparse) {
        const unsigned char* data = nullptr;
        std::size_t stride = 0;
        TEXEL_TRY(read_view(a.bufferView, a.byteOffset, a.count, 4, 0, element, &data, &stride));
        for (std::size_t i = 0; i < a.count; ++i) {
            std::memcpy(&out[i], data + i * stride, 4);
        }
    }
    return out;
}

}  // namespace texel::scene::gltf
