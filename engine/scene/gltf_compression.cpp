// Compressed glTF geometry: KHR_draco_mesh_compression primitives (decoded by libdraco),
// EXT_meshopt_compression buffer views (decoded by libmeshoptimizer), and the .glb
// container rebuilt around JSON that check_json rewrote for tinygltf.
#include "scene/gltf_loader_internal.hpp"

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>
#include <meshoptimizer.h>

#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <tuple>

namespace texel::scene::gltf {

std::vector<unsigned char> rebuild_glb(const std::string& json,
                                       std::optional<std::span<const unsigned char>> bin) {
    auto u32 = [](std::vector<unsigned char>& out, std::uint32_t v) {
        for (int i = 0; i < 4; ++i) {
            out.push_back(static_cast<unsigned char>(v >> (8 * i)));
        }
    };
    // Chunks are 4-byte aligned: JSON padded with spaces, BIN with zeros.
    const std::size_t json_len = (json.size() + 3) & ~std::size_t{3};
    const std::size_t bin_len = bin ? (bin->size() + 3) & ~std::size_t{3} : 0;
    std::vector<unsigned char> out;
    out.reserve(12 + 8 + json_len + (bin ? 8 + bin_len : 0));
    u32(out, 0x46546C67u);  // "glTF"
    u32(out, 2);
    u32(out, static_cast<std::uint32_t>(12 + 8 + json_len + (bin ? 8 + bin_len : 0)));
    u32(out, static_cast<std::uint32_t>(json_len));
    u32(out, 0x4E4F534Au);  // "JSON"
    out.insert(out.end(), json.begin(), json.end());
    out.resize(out.size() + (json_len - json.size()), ' ');
    if (bin) {
        u32(out, static_cast<std::uint32_t>(bin_len));
        u32(out, 0x004E4942u);  // "BIN\0"
        out.insert(out.end(), bin->begin(), bin->end());
        out.resize(out.size() + (bin_len - bin->size()), 0);
    }
    return out;
}

Status Loader::decode_meshopt() {
    for (std::size_t v = 0; v < m_model.bufferViews.size(); ++v) {
        const tinygltf::BufferView& bv = m_model.bufferViews[v];
        const auto ext = bv.extensions.find("EXT_meshopt_compression");
        if (ext == bv.extensions.end()) {
            continue;
        }
        // The checker validated every field, its range and its combination with the mode.
        const tinygltf::Value& e = ext->second;
        const std::string where =
            "bufferViews[" + std::to_string(v) + "].extensions.EXT_meshopt_compression";
        const int buffer = e.Get("buffer").GetNumberAsInt();
        const auto offset = static_cast<std::size_t>(
            e.Has("byteOffset") ? e.Get("byteOffset").GetNumberAsDouble() : 0.0);
        const auto length = static_cast<std::size_t>(e.Get("byteLength").GetNumberAsDouble());
        const auto stride = static_cast<std::size_t>(e.Get("byteStride").GetNumberAsInt());
        const auto count = static_cast<std::size_t>(e.Get("count").GetNumberAsDouble());
        const std::string mode = e.Get("mode").Get<std::string>();
        const std::string filter =
            e.Has("filter") ? e.Get("filter").Get<std::string>() : std::string("NONE");
        if (buffer < 0 || buffer >= static_cast<int>(m_model.buffers.size()) ||
            offset > m_model.buffers[buffer].data.size() ||
            length > m_model.buffers[buffer].data.size() - offset) {
            return error(where, "bytes " + std::to_string(offset) + " + " + std::to_string(length) +
                                    " lie outside buffers[" + std::to_string(buffer) + "]");
        }
        // What `length` bytes can encode, at most, before anything is allocated (a 1,767-byte
        // stream claiming 201,326,592 elements of 16 bytes zero-filled 3 GiB before the
        // decoder refused it): the vertex codec spends at least 4 bytes on every byte
        // channel of a 256-vertex block (16 groups' 2-bit headers); the index codec a byte
        // per triangle (its code), the index sequence a byte per index.
        const std::uint64_t least = mode == "ATTRIBUTES"  ? std::uint64_t{count} / 256 * stride * 4
                                    : mode == "TRIANGLES" ? std::uint64_t{count} / 3
                                                          : std::uint64_t{count};
        if (length < least) {
            return error(where, std::to_string(count) + " " + mode + " elements of " +
                                    std::to_string(stride) + " bytes take at least " +
                                    std::to_string(least) + " encoded bytes; the stream has " +
                                    std::to_string(length));
        }
        TEXEL_TRY(claim(std::uint64_t{count} * stride, where,
                        std::to_string(count) + " decoded elements"));
        std::vector<unsigned char> out(count * stride);
        const unsigned char* src = m_model.buffers[buffer].data.data() + offset;
        const int rc = mode == "ATTRIBUTES"
                           ? meshopt_decodeVertexBuffer(out.data(), count, stride, src, length)
                       : mode == "TRIANGLES"
                           ? meshopt_decodeIndexBuffer(out.data(), count, stride, src, length)
                           : meshopt_decodeIndexSequence(out.data(), count, stride, src, length);
        if (rc != 0) {
            return error(where, "the " + std::to_string(length) + " bytes at buffers[" +
                                    std::to_string(buffer) + "] + " + std::to_string(offset) +
                                    " do not decode as " + std::to_string(count) + " " + mode +
                                    " elements of " + std::to_string(stride) +
                                    " bytes (meshoptimizer error " + std::to_string(rc) + ")");
        }
        if (filter == "OCTAHEDRAL") {
            meshopt_decodeFilterOct(out.data(), count, stride);
        } else if (filter == "QUATERNION") {
            meshopt_decodeFilterQuat(out.data(), count, stride);
        } else if (filter == "EXPONENTIAL") {
            meshopt_decodeFilterExp(out.data(), count, stride);
        }
        m_decoded_views[static_cast<int>(v)] = std::move(out);
    }
    return ok_status();
}

bool is_draco(const tinygltf::Primitive& prim) {
    return prim.extensions.count("KHR_draco_mesh_compression") != 0;
}

namespace {

// Why attribute `id` of the decoded Draco mesh cannot give `name`'s `components` values a
// point, or nothing.
std::optional<std::string> draco_attribute_problem(const draco::Mesh& mesh, int id,
                                                   const std::string& name,
                                                   std::size_t components) {
    const draco::PointAttribute* a = mesh.GetAttributeByUniqueId(id);
    if (a == nullptr) {
        return "the Draco mesh has no attribute with id " + std::to_string(id);
    }
    if (static_cast<std::size_t>(a->num_components()) < components) {
        return "Draco attribute " + std::to_string(id) + " has " +
               std::to_string(a->num_components()) + " components, " + name + " needs " +
               std::to_string(components);
    }
    return std::nullopt;
}

// Attribute `id` as `components` floats per point into `data`, or the point without one.
std::optional<std::string> draco_floats(const draco::Mesh& mesh, int id, std::size_t components,
                                        std::vector<float>& data) {
    const draco::PointAttribute* a = mesh.GetAttributeByUniqueId(id);
    const std::size_t points = mesh.num_points();
    data.resize(points * components);
    for (std::size_t p = 0; p < points; ++p) {
        const auto value = a->mapped_index(draco::PointIndex(static_cast<std::uint32_t>(p)));
        if (value.value() >= a->size() ||
            !a->ConvertValue<float>(value, static_cast<std::int8_t>(components),
                                    &data[p * components])) {
            return "point " + std::to_string(p) + " has no value";
        }
    }
    return std::nullopt;
}

// The mesh's triangles as point indices, or the face naming a point past the mesh's.
std::optional<std::string> draco_indices(const draco::Mesh& mesh,
                                         std::vector<std::uint32_t>& indices) {
    const std::size_t points = mesh.num_points();
    const std::size_t faces = mesh.num_faces();
    indices.clear();
    indices.reserve(faces * 3);
    for (std::uint32_t f = 0; f < faces; ++f) {
        for (const draco::PointIndex& p : mesh.face(draco::FaceIndex(f))) {
            if (p.value() >= points) {
                return "face " + std::to_string(f) + " names point " + std::to_string(p.value()) +
                       " of " + std::to_string(points);
            }
            indices.push_back(p.value());
        }
    }
    return std::nullopt;
}

// bufferViews[view]'s bytes as a Draco triangle mesh, or null and why not in `problem`.
std::unique_ptr<draco::Mesh> decode_draco_mesh(const unsigned char* bytes, std::size_t length,
                                               int view, std::string& problem) {
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(bytes), length);
    auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
    if (!type.ok() || type.value() != draco::TRIANGULAR_MESH) {
        problem =
            "bufferViews[" + std::to_string(view) + "] (" + std::to_string(length) +
            " bytes) is not a Draco triangle mesh" +
            (type.ok() ? " (it holds a point cloud)" : ": " + type.status().error_msg_string());
        return nullptr;
    }
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) {
        problem = "the Draco data in bufferViews[" + std::to_string(view) +
                  "] does not decode: " + decoded.status().error_msg_string();
        return nullptr;
    }
    return std::move(decoded).value();
}

}  // namespace

Result<PrimitiveData> Loader::read_draco(const tinygltf::Primitive& prim, const std::string& where,
                                         std::vector<std::uint32_t>* indices) const {
    const std::string dw = where + ".extensions.KHR_draco_mesh_compression";
    const tinygltf::Value& ext = prim.extensions.at("KHR_draco_mesh_compression");
    const int view = ext.Get("bufferView").GetNumberAsInt();
    if (view < 0 || view >= static_cast<int>(m_model.bufferViews.size())) {
        return error(dw + ".bufferView", "bufferView " + std::to_string(view) + " does not exist");
    }
    const unsigned char* bytes = nullptr;
    std::size_t stride = 0;
    const std::size_t length = m_model.bufferViews[view].byteLength;
    TEXEL_TRY(read_view(view, 0, length, 1, 1, dw, &bytes, &stride));

    std::string not_decoded;
    const std::unique_ptr<draco::Mesh> decoded =
        decode_draco_mesh(bytes, length, view, not_decoded);
    if (!decoded) {
        return error(dw, not_decoded);
    }
    const draco::Mesh& mesh = *decoded;
    const std::size_t points = mesh.num_points();
    const std::size_t faces = mesh.num_faces();
    TEXEL_TRY(claim(faces * 3 * sizeof(std::uint32_t), dw, std::to_string(faces) + " triangles"));

    PrimitiveData d;
    d.count = points;
    if (auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end()) {
        if (it->second >= 0 && it->second < static_cast<int>(m_model.accessors.size()) &&
            m_model.accessors[it->second].type == TINYGLTF_TYPE_VEC3) {
            d.color_components = 3;
        }
    }
    const auto per = static_cast<std::size_t>(d.color_components);
    const tinygltf::Value& ids = ext.Get("attributes");
    for (const auto& [name, data, components] :
         {std::tuple{"POSITION", &d.positions, std::size_t{3}},
          std::tuple{"TANGENT", &d.tangents, std::size_t{4}},
          std::tuple{"NORMAL", &d.normals, std::size_t{3}},
          std::tuple{"TEXCOORD_0", &d.uvs, std::size_t{2}},
          std::tuple{"TEXCOORD_1", &d.uvs1, std::size_t{2}},
          std::tuple{"COLOR_0", &d.colors, per}}) {
        const auto attribute = prim.attributes.find(name);
        if (attribute == prim.attributes.end()) {
            continue;
        }
        const std::string element = where + ".attributes." + name;
        if (!ids.Has(name)) {
            // Not in the Draco data: read from its own accessor.
            auto values = read_floats(attribute->second, static_cast<int>(components), element);
            TEXEL_TRY(values);
            *data = std::move(*values);
        } else {
            const int id = ids.Get(name).GetNumberAsInt();
            if (auto problem = draco_attribute_problem(mesh, id, name, components)) {
                return error(dw + ".attributes." + name, *problem);
            }
            TEXEL_TRY(claim(points * components * sizeof(float), element,
                            std::to_string(points) + " decoded values"));
            if (auto problem = draco_floats(mesh, id, components, *data)) {
                return error(dw + ".attributes." + name, *problem);
            }
        }
        if (data->size() != d.count * components) {
            return error(element, "count differs from the Draco mesh's " + std::to_string(d.count) +
                                      " points");
        }
    }
    if (d.positions.empty()) {
        return error(where, "has no POSITION");
    }
    TEXEL_TRY(check_values(d, where));
    if (auto problem = draco_indices(mesh, *indices)) {
        return error(dw, *problem);
    }
    return d;
}

}  // namespace texel::scene::gltf
