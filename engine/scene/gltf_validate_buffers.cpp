// glTF checks of buffers, buffer views and accessors (gltf_validate_checker.hpp).
#include "scene/gltf_validate_checker.hpp"

namespace texel::scene::gltf::detail {

Status Checker::buffers() {
    const json& list = items("buffers");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = at("buffers", i);
        auto length = integer(list[i], "byteLength", where, 1,
                              std::numeric_limits<std::int64_t>::max(), true);
        TEXEL_TRY(length);
        m_buffer_lengths.push_back(static_cast<std::uint64_t>(**length));
        auto present = uri(list[i], where);
        TEXEL_TRY(present);
        std::string source;
        m_fallback_buffers.push_back(!*present && is_meshopt_fallback(list[i]));
        if (m_fallback_buffers.back()) {
            continue;  // no data: only EXT_meshopt_compression views point into it
        }
        if (!*present) {
            if (i != 0 || !m_glb || !m_glb->bin) {
                return fail(where, !m_glb   ? "has no uri (only a .glb's buffers[0] may "
                                              "leave it out)"
                                   : i != 0 ? "has no uri; only buffers[0] may use the "
                                              "GLB BIN chunk"
                                            : "has no uri, and the GLB has no BIN chunk");
            }
            present = std::optional<std::uint64_t>(m_glb->bin->size());
            source = "the GLB BIN chunk";
        } else {
            source = "its uri";
        }
        if (**present < m_buffer_lengths.back()) {
            return fail(where, "byteLength " + std::to_string(m_buffer_lengths.back()) + ", but " +
                                   source + " holds " + std::to_string(**present) + " bytes");
        }
    }
    return ok_status();
}

Status Checker::buffer_views() {
    const json& list = items("bufferViews");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = at("bufferViews", i);
        auto buffer = reference(list[i], "buffer", where, "buffers", true);
        TEXEL_TRY(buffer);
        constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
        auto offset = integer(list[i], "byteOffset", where, 0, kMax);
        TEXEL_TRY(offset);
        auto length = integer(list[i], "byteLength", where, 1, kMax, true);
        TEXEL_TRY(length);
        auto stride = integer(list[i], "byteStride", where, 4, 252);
        TEXEL_TRY(stride);
        if (*stride && **stride % 4 != 0) {
            return fail(where + ".byteStride",
                        std::to_string(**stride) + " is not a multiple of 4");
        }
        TEXEL_TRY(member_in(list[i], "target", where, {34962, 34963}, "buffer-view target"));
        const auto begin = static_cast<std::uint64_t>(offset->value_or(0));
        const auto bytes = static_cast<std::uint64_t>(**length);
        const bool compressed = extension(list[i], "EXT_meshopt_compression") != nullptr;
        if (compressed) {
            TEXEL_TRY(meshopt_view(list[i], where, bytes));
        } else if (m_fallback_buffers[static_cast<std::size_t>(**buffer)]) {
            return fail(where, "points into buffers[" + std::to_string(**buffer) +
                                   "], an EXT_meshopt_compression fallback buffer with no "
                                   "data, without EXT_meshopt_compression of its own");
        }
        const std::uint64_t size = m_buffer_lengths[static_cast<std::size_t>(**buffer)];
        if (begin > size || bytes > size - begin) {
            return fail(where, "byteOffset " + std::to_string(begin) + " + byteLength " +
                                   std::to_string(bytes) + " lies beyond buffers[" +
                                   std::to_string(**buffer) + "] (byteLength " +
                                   std::to_string(size) + ")");
        }
        m_views.push_back({bytes, static_cast<std::uint64_t>(stride->value_or(0))});
    }
    return ok_status();
}

Status Checker::meshopt_view(const json& view, const std::string& where,
                             std::uint64_t decoded) const {
    const std::string ew = where + ".extensions.EXT_meshopt_compression";
    const json& e = *extension(view, "EXT_meshopt_compression");
    if (!e.is_object()) {
        return fail(ew, "is " + article_type(e) + ", expected an object");
    }
    constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
    auto buffer = reference(e, "buffer", ew, "buffers", true);
    TEXEL_TRY(buffer);
    auto offset = integer(e, "byteOffset", ew, 0, kMax);
    TEXEL_TRY(offset);
    auto length = integer(e, "byteLength", ew, 1, kMax, true);
    TEXEL_TRY(length);
    auto stride = integer(e, "byteStride", ew, 1, 256, true);
    TEXEL_TRY(stride);
    auto count = integer(e, "count", ew, 1, kMax, true);
    TEXEL_TRY(count);
    const auto b = static_cast<std::size_t>(**buffer);
    if (m_fallback_buffers[b]) {
        return fail(ew + ".buffer", "buffers[" + std::to_string(b) +
                                        "] is a fallback buffer with no data to decode");
    }
    const auto begin = static_cast<std::uint64_t>(offset->value_or(0));
    const auto bytes = static_cast<std::uint64_t>(**length);
    if (begin > m_buffer_lengths[b] || bytes > m_buffer_lengths[b] - begin) {
        return fail(ew, "byteOffset " + std::to_string(begin) + " + byteLength " +
                            std::to_string(bytes) + " lies beyond buffers[" + std::to_string(b) +
                            "] (byteLength " + std::to_string(m_buffer_lengths[b]) + ")");
    }
    const auto n = static_cast<std::uint64_t>(**count), s = static_cast<std::uint64_t>(**stride);
    std::uint64_t total = 0;
    if (__builtin_mul_overflow(n, s, &total) || total != decoded) {
        return fail(ew, "count " + std::to_string(n) + " x byteStride " + std::to_string(s) +
                            " is not the view's byteLength " + std::to_string(decoded));
    }
    const auto mode = e.find("mode");
    const std::string m = mode != e.end() && mode->is_string() ? mode->get<std::string>() : "";
    if (m != "ATTRIBUTES" && m != "TRIANGLES" && m != "INDICES") {
        return fail(ew + ".mode", (mode == e.end() ? std::string("is missing") : show(*mode)) +
                                      ": expected \"ATTRIBUTES\", \"TRIANGLES\" or "
                                      "\"INDICES\"");
    }
    const auto filter = e.find("filter");
    const std::string f = filter == e.end()     ? "NONE"
                          : filter->is_string() ? filter->get<std::string>()
                                                : "?";
    if (f != "NONE" && f != "OCTAHEDRAL" && f != "QUATERNION" && f != "EXPONENTIAL") {
        return fail(ew + ".filter", show(*filter) +
                                        ": expected \"NONE\", \"OCTAHEDRAL\", "
                                        "\"QUATERNION\" or \"EXPONENTIAL\"");
    }
    if (m == "ATTRIBUTES" && s % 4 != 0) {
        return fail(ew + ".byteStride", std::to_string(s) + " is not a multiple of 4 (ATTRIBUTES)");
    }
    if (m != "ATTRIBUTES" && s != 2 && s != 4) {
        return fail(ew + ".byteStride", std::to_string(s) + " is not 2 or 4 (" + m + ")");
    }
    if (m == "TRIANGLES" && n % 3 != 0) {
        return fail(ew + ".count", std::to_string(n) + " is not a multiple of 3 (TRIANGLES)");
    }
    if (f != "NONE" && (m != "ATTRIBUTES" || (f == "OCTAHEDRAL" && s != 4 && s != 8) ||
                        (f == "QUATERNION" && s != 8))) {
        return fail(ew + ".filter",
                    f + " does not go with " + m + " of byteStride " + std::to_string(s));
    }
    return ok_status();
}

Status Checker::fits_view(std::int64_t view, std::uint64_t offset, std::uint64_t n,
                          std::uint64_t element, std::uint64_t stride,
                          const std::string& where) const {
    const View& v = m_views[static_cast<std::size_t>(view)];
    const std::string view_name = at("bufferViews", static_cast<std::size_t>(view));
    if (stride == 0) {
        if (v.stride != 0 && v.stride < element) {
            return fail(where, view_name + ".byteStride " + std::to_string(v.stride) +
                                   " is smaller than its " + std::to_string(element) +
                                   "-byte elements (they would overlap)");
        }
        stride = v.stride ? v.stride : element;
    }
    std::uint64_t span = 0, end = 0;
    const bool wraps = __builtin_mul_overflow(n - 1, stride, &span) ||
                       __builtin_add_overflow(span, element, &end) ||
                       __builtin_add_overflow(end, offset, &end);
    if (wraps || end > v.bytes) {
        return fail(where, "byteOffset " + std::to_string(offset) + " and " + std::to_string(n) +
                               " elements of " + std::to_string(element) + " bytes (stride " +
                               std::to_string(stride) + ") do not fit " + view_name + "'s " +
                               std::to_string(v.bytes) + " bytes");
    }
    return ok_status();
}

Status Checker::accessors() {
    const json& list = items("accessors");
    constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
    for (std::size_t i = 0; i < list.size(); ++i) {
        const json& a = list[i];
        const std::string where = at("accessors", i);
        auto view = reference(a, "bufferView", where, "bufferViews");
        TEXEL_TRY(view);
        auto offset = integer(a, "byteOffset", where, 0, kMax);
        TEXEL_TRY(offset);
        TEXEL_TRY(member_in(a, "componentType", where, {5120, 5121, 5122, 5123, 5125, 5126},
                            "component type"));
        auto component = integer(a, "componentType", where, 0, kMax, true);
        TEXEL_TRY(component);
        auto n = integer(a, "count", where, 1, kMax, true);
        TEXEL_TRY(n);
        const auto type = a.find("type");
        if (type == a.end()) {
            return fail(where, "'type' is missing");
        }
        const int components = type->is_string() ? components_of(*type) : 0;
        if (components == 0) {
            return fail(where + ".type", show(*type) +
                                             " is not an accessor type (SCALAR, VEC2, VEC3, "
                                             "VEC4, MAT2, MAT3, MAT4)");
        }
        if (const auto norm = a.find("normalized"); norm != a.end() && !norm->is_boolean()) {
            return fail(where + ".normalized", show(*norm) + " is not true or false");
        }
        const std::uint64_t csize = component_bytes(**component);
        if (offset->value_or(0) % static_cast<std::int64_t>(csize) != 0) {
            return fail(where + ".byteOffset", std::to_string(**offset) +
                                                   " is not a multiple of the component "
                                                   "size " +
                                                   std::to_string(csize));
        }
        m_accessors.push_back(
            {**component, type->get<std::string>(), a.value("normalized", false)});
        if (*view) {
            TEXEL_TRY(fits_view(**view, static_cast<std::uint64_t>(offset->value_or(0)),
                                static_cast<std::uint64_t>(**n), csize * components, 0, where));
        }
        const auto sparse = a.find("sparse");
        if (sparse == a.end()) {
            continue;
        }
        const std::string sw = where + ".sparse";
        if (!sparse->is_object()) {
            return fail(sw, "is " + article_type(*sparse) + ", expected an object");
        }
        auto sn = integer(*sparse, "count", sw, 1, **n, true);
        TEXEL_TRY(sn);
        for (const char* part : {"indices", "values"}) {
            const auto p = sparse->find(part);
            const std::string pw = sw + "." + part;
            if (p == sparse->end() || !p->is_object()) {
                return fail(sw, std::string("'") + part + "' is missing or not an object");
            }
            auto pv = reference(*p, "bufferView", pw, "bufferViews", true);
            TEXEL_TRY(pv);
            auto po = integer(*p, "byteOffset", pw, 0, kMax);
            TEXEL_TRY(po);
            std::uint64_t element = csize * components;
            if (std::strcmp(part, "indices") == 0) {
                TEXEL_TRY(
                    member_in(*p, "componentType", pw, {5121, 5123, 5125}, "sparse index type"));
                auto ic = integer(*p, "componentType", pw, 0, kMax, true);
                TEXEL_TRY(ic);
                element = component_bytes(**ic);
            }
            TEXEL_TRY(fits_view(**pv, static_cast<std::uint64_t>(po->value_or(0)),
                                static_cast<std::uint64_t>(**sn), element, element, pw));
        }
    }
    return ok_status();
}

}  // namespace texel::scene::gltf::detail
