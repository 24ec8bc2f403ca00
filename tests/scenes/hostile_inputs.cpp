#include "scenes/hostile_inputs.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "image/codecs.hpp"
#include "image/image.hpp"
#include "scenes/gltf_writer.hpp"

namespace texel::test_scenes {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// One textured triangle: positions (36 bytes), texture coordinates (24), u16 indices (6 + 2
// padding).
std::vector<unsigned char> triangle_buffer() {
    std::vector<unsigned char> b;
    append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    append<float>(b, {0, 0, 1, 0, 0, 1});
    append<std::uint16_t>(b, {0, 1, 2, 0});
    return b;
}

json base_json(const std::string& buffer_uri) {
    json j = json::parse(R"({
      "asset": {"version": "2.0"},
      "buffers": [{"byteLength": 68}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 60},
                      {"buffer": 0, "byteOffset": 60, "byteLength": 6}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
         "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3, "type": "VEC2"},
        {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
      "images": [{"uri": "tex.png"}],
      "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
      "textures": [{"source": 0, "sampler": 0}],
      "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1},
                                  "indices": 2, "material": 0}]}],
      "nodes": [{"mesh": 0}],
      "scenes": [{"nodes": [0]}],
      "scene": 0})");
    if (!buffer_uri.empty()) {
        j["buffers"][0]["uri"] = buffer_uri;
    }
    return j;
}

std::uint32_t crc32(const unsigned char* p, std::size_t n) {
    std::uint32_t c = 0xffffffffu;
    for (std::size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) {
            c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
        }
    }
    return ~c;
}

void png_chunk(std::vector<unsigned char>& out, const char* type,
               const std::vector<unsigned char>& data) {
    const auto be = [&](std::uint32_t v) {
        for (int s = 24; s >= 0; s -= 8) {
            out.push_back(static_cast<unsigned char>(v >> s));
        }
    };
    be(static_cast<std::uint32_t>(data.size()));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    be(crc32(out.data() + start, out.size() - start));
}

// A PNG whose header claims w x h RGBA8 and whose image data is `idat` garbage bytes.
std::vector<unsigned char> lying_png(std::uint32_t w, std::uint32_t h, std::size_t idat) {
    std::vector<unsigned char> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::vector<unsigned char> ihdr;
    for (std::uint32_t v : {w, h}) {
        for (int s = 24; s >= 0; s -= 8) {
            ihdr.push_back(static_cast<unsigned char>(v >> s));
        }
    }
    ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});
    png_chunk(out, "IHDR", ihdr);
    png_chunk(out, "IDAT", std::vector<unsigned char>(idat, 0x78));
    png_chunk(out, "IEND", {});
    return out;
}

// A GLB of `j` with `bin` as its BIN chunk; fields can be broken afterwards.
std::vector<unsigned char> glb(const json& j, const std::vector<unsigned char>& bin) {
    std::string text = j.dump();
    while (text.size() % 4) {
        text += ' ';
    }
    std::vector<unsigned char> out;
    append<std::uint32_t>(out, {0x46546C67u, 2u, 0u});
    append<std::uint32_t>(out, {static_cast<std::uint32_t>(text.size()), 0x4E4F534Au});
    out.insert(out.end(), text.begin(), text.end());
    if (!bin.empty()) {
        append<std::uint32_t>(out, {static_cast<std::uint32_t>(bin.size()), 0x004E4942u});
        out.insert(out.end(), bin.begin(), bin.end());
    }
    const auto total = static_cast<std::uint32_t>(out.size());
    std::memcpy(out.data() + 8, &total, 4);
    return out;
}

void set_u32(std::vector<unsigned char>& b, std::size_t at, std::uint32_t v) {
    std::memcpy(b.data() + at, &v, 4);
}

}  // namespace

namespace {

// Writes each case's file into `folder` and lists it: a glTF edited from the sound base
// file, raw bytes, or the sound GLB edited.
struct CaseWriter {
    fs::path folder;
    std::vector<unsigned char> bin;  // the sound file's buffer
    std::string data_uri;            // and as a data: URI
    std::vector<HostileCase> cases;

    void text(const std::string& name, const std::function<void(json&)>& edit,
              const std::string& message, bool warning_only = false) {
        json j = base_json(data_uri);
        edit(j);
        const fs::path p = folder / (name + ".gltf");
        write_file(p, j.dump());
        cases.push_back({name, p, message, warning_only});
    }
    void raw(const std::string& name, const std::string& ext,
             const std::vector<unsigned char>& bytes, const std::string& message,
             bool warning_only = false) {
        const fs::path p = folder / (name + ext);
        write_file(p, bytes);
        cases.push_back({name, p, message, warning_only});
    }
    void glb_file(const std::string& name,
                  const std::function<void(std::vector<unsigned char>&)>& edit,
                  const std::string& message, bool warning_only = false) {
        std::vector<unsigned char> b = glb(base_json(""), bin);
        edit(b);
        raw(name, ".glb", b, message, warning_only);
    }
};

json& acc(json& j) {
    return j["accessors"][0];
}

// `head` followed by `count` bytes of `fill`.
std::vector<unsigned char> padded(std::string_view head, std::size_t count, unsigned char fill) {
    std::vector<unsigned char> out(head.begin(), head.end());
    out.resize(head.size() + count, fill);
    return out;
}

// The images the cases name: a sound texture, PNGs that lie about their size, GIFs.
void write_images(const fs::path& folder) {
    fs::create_directories(folder);
    fs::create_directories(folder / "a_folder");
    image::Image tex(4, 4, 4, image::PixelType::U8);
    if (auto png = image::codecs::encode_png(tex, "tex.png")) {
        write_file(folder / "tex.png", *png);
    }
    write_file(folder / "lying.png", lying_png(16384, 16384, 64));
    write_file(folder / "wide.png", lying_png(25000, 25000, 64));
    write_file(folder / "garbage.gif", padded("GIF89a", 200, 0x7f));
    // fuzz-image's first finding: a GIF header claiming a 24390x19778 canvas made
    // OpenImageIO's GIF reader allocate 1.9 GB for 90 bytes (GIF is no longer read).
    write_file(folder / "huge_canvas.gif", padded(std::string_view("GIF89IF_BMF\0", 12), 78, 0x80));
}

// The sound file itself, to show the cases fail for their fault alone.
void sound_cases(CaseWriter& w) {
    w.text(
        "sound", [](json&) {}, "", true);
    w.glb_file(
        "sound_glb", [](auto&) {}, "", true);
}

// Accessor and buffer-view arithmetic at its limits.
void accessor_cases(CaseWriter& w) {
    w.text(
        "count_2_62", [&](json& j) { acc(j)["count"] = std::uint64_t{1} << 62; },
        "accessors[0]: byteOffset 0 and 4611686018427387904 elements of 12 bytes");
    w.text(
        "count_times_stride_wraps",
        [&](json& j) { acc(j)["count"] = (~std::uint64_t{0}) / 12 + 2; },
        "accessors[0]: byteOffset 0 and 1537228672809129303 elements of 12 bytes");
    w.text(
        "count_200_million", [&](json& j) { acc(j)["count"] = 200000000; },
        "accessors[0]: byteOffset 0 and 200000000 elements of 12 bytes (stride 12) do not "
        "fit bufferViews[0]'s 60 bytes");
    w.text(
        "offset_plus_length_wraps",
        [](json& j) {
            j["bufferViews"][0]["byteOffset"] = 9223372036854775800ull;
            j["bufferViews"][0]["byteLength"] = 16;
        },
        "bufferViews[0]: byteOffset 9223372036854775800 + byteLength 16 lies beyond "
        "buffers[0]");
    w.text(
        "offset_beyond_int64",
        [](json& j) { j["bufferViews"][0]["byteOffset"] = ~std::uint64_t{0} - 7; },
        "bufferViews[0].byteOffset: 18446744073709551608 is out of range");
    w.text(
        "accessor_offset_huge", [&](json& j) { acc(j)["byteOffset"] = 1ull << 62; },
        "accessors[0]: byteOffset 4611686018427387904 and 3 elements");
    w.text(
        "stride_smaller_than_element", [](json& j) { j["bufferViews"][0]["byteStride"] = 4; },
        "accessors[0]: bufferViews[0].byteStride 4 is smaller than its 12-byte elements");
    w.text(
        "stride_not_multiple_of_4", [](json& j) { j["bufferViews"][0]["byteStride"] = 14; },
        "bufferViews[0].byteStride: 14 is not a multiple of 4");
    w.text(
        "stride_too_large", [](json& j) { j["bufferViews"][0]["byteStride"] = 1ll << 40; },
        "bufferViews[0].byteStride: 1099511627776 is out of range: expected 4..252");
    w.text(
        "count_negative", [&](json& j) { acc(j)["count"] = -1; },
        "accessors[0].count: -1 is out of range: expected at least 1");
    w.text(
        "count_not_a_number", [&](json& j) { acc(j)["count"] = "three"; },
        "accessors[0].count: \"three\" is not an integer");
    w.text(
        "count_fraction", [&](json& j) { acc(j)["count"] = 2.5; },
        "accessors[0].count: 2.5 is not an integer");
    w.text(
        "buffer_length_lies", [](json& j) { j["buffers"][0]["byteLength"] = 1e12; },
        "buffers[0]: byteLength 1000000000000, but its uri holds 68 bytes");
}

// Indices and enums.
void index_cases(CaseWriter& w) {
    w.text(
        "negative_buffer_view", [&](json& j) { acc(j)["bufferView"] = -5; },
        "accessors[0].bufferView: -5 is not an index into bufferViews");
    w.text(
        "buffer_view_missing", [&](json& j) { acc(j)["bufferView"] = 7; },
        "accessors[0].bufferView: bufferViews[7] does not exist (the file has 2)");
    w.text(
        "negative_texture",
        [](json& j) {
            j["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = -3;
        },
        "materials[0].pbrMetallicRoughness.baseColorTexture.index: -3 is not an index "
        "into textures");
    w.text(
        "sampler_out_of_range", [](json& j) { j["textures"][0]["sampler"] = 7; },
        "textures[0].sampler: samplers[7] does not exist (the file has 1)");
    w.text(
        "unknown_mag_filter", [](json& j) { j["samplers"][0]["magFilter"] = 1234; },
        "samplers[0].magFilter: 1234 is not a magnification filter (one of 9728, 9729)");
    w.text(
        "unknown_wrap", [](json& j) { j["samplers"][0]["wrapS"] = 5; },
        "samplers[0].wrapS: 5 is not a wrap mode");
    w.text(
        "mode_99", [](json& j) { j["meshes"][0]["primitives"][0]["mode"] = 99; },
        "meshes[0].primitives[0].mode: 99 is not a primitive mode (one of 0, 1, 2, 3, 4, "
        "5, 6)");
    w.text(
        "light_index_1e10",
        [](json& j) {
            j["extensionsUsed"] = {"KHR_lights_punctual"};
            j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}}};
            j["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 1e10;
        },
        "nodes[0].extensions.KHR_lights_punctual.light: lights[10000000000] does not exist "
        "(the file has 1)");
    w.text(
        "default_scene_missing", [](json& j) { j["scene"] = 5; },
        "scene: the default scene 5 is not one of the file's scenes (it has 1)");
    w.text(
        "alpha_mode_unknown", [](json& j) { j["materials"][0]["alphaMode"] = "GLASS"; },
        "materials[0].alphaMode: \"GLASS\" is not OPAQUE, MASK or BLEND");
}

// Transforms and formats.
void transform_cases(CaseWriter& w) {
    w.text(
        "matrix_of_3",
        [](json& j) {
            j["nodes"][0]["matrix"] = {1, 2, 3};
        },
        "nodes[0].matrix: has 3 numbers, expected 16");
    w.text(
        "zero_quaternion",
        [](json& j) {
            j["nodes"][0]["rotation"] = {0, 0, 0, 0};
        },
        "nodes[0].rotation: is the zero quaternion");
    w.text(
        "non_unit_quaternion",
        [](json& j) {
            j["nodes"][0]["rotation"] = {0, 0, 0, 2};
        },
        "nodes[0].rotation: is not a unit quaternion (length 2.000000); it is normalised", true);
    w.text(
        "unsigned_byte_positions", [&](json& j) { acc(j)["componentType"] = 5121; },
        "POSITION: accessors[0] is VEC3 of component type 5121; POSITION must be VEC3 of "
        "floats (5126) without KHR_mesh_quantization");
    w.text(
        "unnormalised_byte_uvs", [](json& j) { j["accessors"][1]["componentType"] = 5121; },
        "TEXCOORD_0: accessors[1] is VEC2 of component type 5121");
    w.text(
        "float_indices",
        [](json& j) {
            j["accessors"][2]["componentType"] = 5126;
            j["accessors"][2]["count"] = 1;  // fits the view: the format is the fault
        },
        "meshes[0].primitives[0].indices: accessors[2] is SCALAR of component type 5126; "
        "indices are SCALAR unsigned bytes, shorts or ints");
    w.text(
        "version_3", [](json& j) { j["asset"]["version"] = "3.0"; },
        "asset.version: \"3.0\": texel reads glTF 2.x");
    w.text(
        "version_garbage", [](json& j) { j["asset"]["version"] = "two"; },
        "asset.version: \"two\" is not a version \"MAJOR.MINOR\"");
    w.text(
        "no_asset", [](json& j) { j.erase("asset"); }, "asset: is missing");
    w.text(
        "required_unsupported",
        [](json& j) {
            j["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
            j["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
            j["accessors"][0].erase("bufferView");  // as compressed files leave it
        },
        "extensionsRequired lists EXT_mesh_gpu_instancing, which texel does not support");
}

// The node graph.
void graph_cases(CaseWriter& w) {
    w.text(
        "self_parent", [](json& j) { j["nodes"][0]["children"] = {0}; },
        "nodes[0].children[0]: the node is its own child");
    w.text(
        "cycle",
        [](json& j) {
            j["nodes"][0]["children"] = {1};
            j["nodes"][1] = {{"children", {0}}};
        },
        "scenes[0].nodes[0]: nodes[0] is not a root: nodes[1] is its parent");
    w.text(
        "shared_child",
        [](json& j) {
            j["nodes"][0]["children"] = {2};
            j["nodes"][1] = {{"children", {2}}};
            j["nodes"][2] = {{"mesh", 0}};
            j["scenes"][0]["nodes"] = {0, 1};
        },
        "nodes[1].children[0]: nodes[2] already has a parent, nodes[0]");
    w.text(
        "deep_chain",
        [](json& j) {
            for (int i = 1; i <= 300; ++i) {
                j["nodes"][i - 1]["children"] = {i};
                j["nodes"][i] = json::object();
            }
            j["nodes"][300]["mesh"] = 0;
            j["nodes"][0].erase("mesh");
        },
        "the node hierarchy is deeper than 256 levels");
}

// Files the buffers and images name.
void file_cases(CaseWriter& w) {
    w.text(
        "buffer_is_a_folder", [](json& j) { j["buffers"][0]["uri"] = "a_folder"; },
        "a_folder: a directory, not a regular file");
    w.text(
        "buffer_absolute", [](json& j) { j["buffers"][0]["uri"] = "/etc/passwd"; },
        "buffers[0].uri: \"/etc/passwd\" is an absolute path");
    w.text(
        "buffer_http", [](json& j) { j["buffers"][0]["uri"] = "https://example.com/b.w.bin"; },
        "texel reads relative paths and data: URIs, not https: URIs");
    w.text(
        "buffer_missing", [](json& j) { j["buffers"][0]["uri"] = "missing.w.bin"; },
        "buffers[0].uri: \"missing.w.bin\": file not found");
    w.text(
        "image_missing", [](json& j) { j["images"][0]["uri"] = "missing.png"; },
        "images[0].uri: \"missing.png\": file not found");
    w.text(
        "image_header_lies", [](json& j) { j["images"][0]["uri"] = "lying.png"; },
        "its header claims 16384x16384 (1073758208 bytes), more than its 64 bytes of "
        "compressed data can hold");
    w.text(
        "image_too_wide", [](json& j) { j["images"][0]["uri"] = "wide.png"; },
        "25000x25000 exceeds the largest allowed side of 16384");
    w.text(
        "image_gif_garbage", [](json& j) { j["images"][0]["uri"] = "garbage.gif"; },
        "images[0] (garbage.gif): a GIF image: not a format texel reads");
    w.text(
        "image_gif_huge_canvas", [](json& j) { j["images"][0]["uri"] = "huge_canvas.gif"; },
        "images[0] (huge_canvas.gif): a GIF image: not a format texel reads");
    w.text(
        "image_both_sources", [](json& j) { j["images"][0]["bufferView"] = 0; },
        "images[0]: has both a uri and a bufferView");
}

// Not JSON, or not a glTF object.
void json_cases(CaseWriter& w) {
    w.raw("empty", ".gltf", {}, "the file holds no JSON (it is empty or blank)");
    w.raw("not_json", ".gltf", {'{', '{', '{'}, "not valid JSON: parse error at line 1");
    w.raw("json_array", ".gltf", {'[', ']'}, "the JSON is an array; a glTF file is one object");
    w.raw(
        "deep_json", ".gltf",
        [] {
            std::string t = R"({"asset":{"version":"2.0","extras":)";
            t += std::string(100000, '[') + std::string(100000, ']') + "}}";
            return std::vector<unsigned char>(t.begin(), t.end());
        }(),
        "JSON nested 100002 levels deep; texel reads at most 256");
}

// The GLB container, one fault each (tinygltf said "Invalid glTF binary." for all).
void glb_container_cases(CaseWriter& w) {
    w.glb_file(
        "glb_version_1", [](auto& b) { set_u32(b, 4, 1); },
        "GLB header: version 1; texel reads GLB version 2");
    w.glb_file(
        "glb_version_99", [](auto& b) { set_u32(b, 4, 99); }, "GLB header: version 99");
    w.glb_file(
        "glb_bad_magic", [](auto& b) { b[3] = 'X'; },
        "GLB header: magic is 'glTX' (0x58546C67), expected 'glTF'");
    w.glb_file(
        "glb_cut_in_header", [](auto& b) { b.resize(7); },
        "GLB header: the file is 7 bytes; a GLB header alone is 12");
    w.glb_file(
        "glb_cut_in_json", [](auto& b) { b.resize(40); },
        "GLB header: length ");  // "... does not match the file's 40 bytes"
    w.glb_file(
        "glb_length_too_large", [](auto& b) { set_u32(b, 8, 1000000000); },
        "GLB header: length 1000000000 does not match the file's");
    w.glb_file(
        "glb_json_length_lies", [](auto& b) { set_u32(b, 12, 100000000); },
        "GLB chunk 0 (at byte 12): chunkLength 100000000 runs past the end of the file");
    w.glb_file(
        "glb_first_chunk_not_json", [](auto& b) { set_u32(b, 16, 0x58585858u); },
        "GLB chunk 0 (at byte 12): type 'XXXX' (0x58585858), expected 'JSON'");
    w.glb_file(
        "glb_chunk_header_cut",
        [&](auto& b) {
            b.resize(b.size() - w.bin.size() - 4);  // 4 bytes of the BIN chunk's header
            set_u32(b, 8, static_cast<std::uint32_t>(b.size()));
        },
        "its 8-byte header is cut off after 4 bytes");
    w.glb_file(
        "glb_bin_missing",
        [&](auto& b) {
            b.resize(b.size() - w.bin.size() - 8);
            set_u32(b, 8, static_cast<std::uint32_t>(b.size()));
        },
        "buffers[0]: has no uri, and the GLB has no BIN chunk");
    w.glb_file(
        "glb_bin_too_short",
        [&](auto& b) {
            b.resize(b.size() - 8);  // the BIN chunk's header now starts 68 bytes from the end
            set_u32(b, 8, static_cast<std::uint32_t>(b.size()));
            set_u32(b, b.size() - w.bin.size(), static_cast<std::uint32_t>(w.bin.size() - 8));
        },
        "buffers[0]: byteLength 68, but the GLB BIN chunk holds 60 bytes");
    w.glb_file(
        "glb_unknown_chunk",
        [](auto& b) {
            append<std::uint32_t>(b, {4u, 0x4B4E554Au, 0u});
            set_u32(b, 8, static_cast<std::uint32_t>(b.size()));
        },
        "unknown chunk type 'JUNK' (0x4B4E554A) skipped", true);
}

}  // namespace

std::vector<HostileCase> write_hostile_gltf_cases(const fs::path& folder) {
    write_images(folder);
    CaseWriter w{folder, triangle_buffer(), "", {}};
    w.data_uri = "data:application/octet-stream;base64," + base64(w.bin);
    for (auto group : {sound_cases, accessor_cases, index_cases, transform_cases, graph_cases,
                       file_cases, json_cases, glb_container_cases}) {
        group(w);
    }
    return std::move(w.cases);
}

}  // namespace texel::test_scenes
