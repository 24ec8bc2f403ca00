#include "image/etc1s.hpp"
#include "image/etc1s_internal.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace texel::image {
namespace {

using namespace etc1s_detail;  // the reader's shared parts (etc1s_internal.hpp)

// A table as section 6 of the ETC1S specification stores it: the number of symbols, a
// small code for the code lengths (sent in a fixed order, 3 bits each), then the lengths
// with runs of zeros and repeats.
Result<Huffman> read_table(BitReader& in, const std::string& what) {
    const std::uint32_t symbols = in.bits(14);
    const std::uint32_t length_codes = in.bits(5);
    if (symbols < 1 || symbols > kMaxSymbols) {
        return bad(what, "total_used_syms " + std::to_string(symbols) + " is not 1-16384");
    }
    if (length_codes < 1 || length_codes > 21) {
        return bad(what, "num_codelength_codes " + std::to_string(length_codes) + " is not 1-21");
    }
    constexpr std::uint8_t kOrder[21] = {17, 18, 19, 20, 0,  8, 7,  9, 6,  10, 5,
                                         11, 4,  12, 3,  13, 2, 14, 1, 15, 16};
    std::vector<std::uint8_t> small(21, 0);
    for (std::uint32_t i = 0; i < length_codes; ++i) {
        small[kOrder[i]] = static_cast<std::uint8_t>(in.bits(3));
    }
    Huffman lengths_code;
    TEXEL_TRY(lengths_code.build(small, what + " code-length code"));
    std::vector<std::uint8_t> lengths(symbols, 0);
    for (std::uint32_t at = 0; at < symbols;) {
        const int s = lengths_code.decode(in);
        if (s < 0 || in.past_end()) {
            return bad(what, "its code lengths end early or hold an unknown code");
        }
        if (s <= 16) {
            lengths[at++] = static_cast<std::uint8_t>(s);
            continue;
        }
        std::uint32_t run = 0;
        std::uint8_t value = 0;
        if (s == 17 || s == 18) {
            run = s == 17 ? in.bits(3) + 3 : in.bits(7) + 11;
        } else {
            run = s == 19 ? in.bits(2) + 3 : in.bits(7) + 7;
            if (at == 0 || lengths[at - 1] == 0) {
                return bad(what, "a repeat of code lengths has no non-zero length before it");
            }
            value = lengths[at - 1];
        }
        if (run > symbols - at) {
            return bad(what, "a run of code lengths goes past its " + std::to_string(symbols) +
                                 " symbols");
        }
        std::fill_n(lengths.begin() + at, run, value);
        at += run;
    }
    Huffman h;
    TEXEL_TRY(h.build(lengths, what));
    return h;
}

constexpr const char* kGlobal = "supercompressionGlobalData";

// Section 7: four tables, a greyscale flag, then DPCM-coded endpoints.
Status read_endpoints(std::span<const unsigned char> bytes, std::uint32_t count, Codebooks& cb) {
    const std::string what = std::string(kGlobal) + " endpoints";
    BitReader in(bytes);
    std::array<Huffman, 3> colour;
    for (int i = 0; i < 3; ++i) {
        auto t = read_table(in, what + " color5_delta_model" + std::to_string(i));
        TEXEL_TRY(t);
        colour[i] = std::move(*t);
    }
    auto inten = read_table(in, what + " inten_delta_model");
    TEXEL_TRY(inten);
    const bool grey = in.bit() != 0;
    cb.endpoints.resize(count);
    std::array<std::uint32_t, 3> prev{16, 16, 16};
    std::uint32_t prev_inten = 0;
    for (Endpoint& e : cb.endpoints) {
        const int di = inten->decode(in);
        if (di < 0) {
            return bad(what, "an intensity delta has no code");
        }
        e.inten = static_cast<std::uint8_t>((prev_inten + di) & 7u);
        prev_inten = e.inten;
        for (int c = 0; c < (grey ? 1 : 3); ++c) {
            const Huffman& model = prev[c] <= 9 ? colour[0] : prev[c] <= 21 ? colour[1] : colour[2];
            const int d = model.decode(in);
            if (d < 0) {
                return bad(what, "a colour delta has no code");
            }
            prev[c] = (prev[c] + d) & 31u;
            e.color5[c] = static_cast<std::uint8_t>(prev[c]);
        }
        if (grey) {
            e.color5[1] = e.color5[2] = e.color5[0];
        }
    }
    if (in.past_end()) {
        return bad(what, "the codebook ends early (endpointsByteLength " +
                             std::to_string(bytes.size()) + " is too short for " +
                             std::to_string(count) + " endpoints)");
    }
    return ok_status();
}

// Section 8: flags, then raw selectors or XOR-DPCM coded bytes.
Status read_selectors(std::span<const unsigned char> bytes, std::uint32_t count, Codebooks& cb) {
    const std::string what = std::string(kGlobal) + " selectors";
    BitReader in(bytes);
    if (in.bit() != 0 || in.bit() != 0) {
        return bad(what, "global or hybrid selector codebooks are not part of the format");
    }
    const bool raw = in.bit() != 0;
    cb.selectors.resize(count);
    if (raw) {
        for (Selector& s : cb.selectors) {
            for (std::uint8_t& row : s) {
                row = static_cast<std::uint8_t>(in.bits(8));
            }
        }
    } else {
        auto model = read_table(in, what + " delta_selector_pal_model");
        TEXEL_TRY(model);
        Selector prev{};
        for (std::uint32_t i = 0; i < count; ++i) {
            for (int j = 0; j < 4; ++j) {
                int v = 0;
                if (i == 0) {
                    v = static_cast<int>(in.bits(8));
                } else {
                    const int d = model->decode(in);
                    if (d < 0 || d > 255) {
                        return bad(what, "a selector delta has no code");
                    }
                    v = d ^ prev[j];
                }
                prev[j] = static_cast<std::uint8_t>(v);
            }
            cb.selectors[i] = prev;
        }
    }
    if (in.past_end()) {
        return bad(what, "the codebook ends early (selectorsByteLength " +
                             std::to_string(bytes.size()) + " is too short for " +
                             std::to_string(count) + " selectors)");
    }
    return ok_status();
}

// Section 9: the slices' four tables and the selector history size.
Status read_tables(std::span<const unsigned char> bytes, Codebooks& cb) {
    const std::string what = std::string(kGlobal) + " tables";
    BitReader in(bytes);
    const char* names[4] = {"endpoint_pred_model", "delta_endpoint_model", "selector_model",
                            "selector_history_buf_rle_model"};
    Huffman* into[4] = {&cb.endpoint_pred, &cb.delta_endpoint, &cb.selector, &cb.selector_run};
    for (int i = 0; i < 4; ++i) {
        auto t = read_table(in, what + " " + names[i]);
        TEXEL_TRY(t);
        *into[i] = std::move(*t);
    }
    cb.history_size = in.bits(13);
    if (in.past_end()) {
        return bad(what, "tablesByteLength " + std::to_string(bytes.size()) + " ends early");
    }
    return ok_status();
}

std::uint32_t u32(std::span<const unsigned char> b, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

}  // namespace

Result<std::vector<std::vector<unsigned char>>> decode_basislz(
    std::span<const unsigned char> g, const std::vector<std::span<const unsigned char>>& levels,
    std::uint32_t images_per_level, const std::vector<std::uint32_t>& blocks_x,
    const std::vector<std::uint32_t>& blocks_y, bool alpha) {
    const std::string gd = kGlobal;
    const std::uint64_t images = std::uint64_t{images_per_level} * levels.size();
    constexpr std::size_t kHeader = 20, kDesc = 20;
    if (g.size() < kHeader + images * kDesc) {
        return bad(gd, "sgdByteLength " + std::to_string(g.size()) + " is shorter than its " +
                           std::to_string(kHeader) + "-byte header and " + std::to_string(images) +
                           " image descriptions");
    }
    const std::uint32_t n_endpoints = g[0] | (g[1] << 8), n_selectors = g[2] | (g[3] << 8);
    const std::uint64_t lengths[4] = {u32(g, 4), u32(g, 8), u32(g, 12), u32(g, 16)};
    const std::uint64_t desc_end = kHeader + images * kDesc;
    if (desc_end + lengths[0] + lengths[1] + lengths[2] + lengths[3] > g.size()) {
        return bad(gd,
                   "endpointsByteLength + selectorsByteLength + tablesByteLength + "
                   "extendedByteLength run past its " +
                       std::to_string(g.size()) + " bytes");
    }
    if (n_endpoints == 0 || n_selectors == 0) {
        return bad(gd, std::string(n_endpoints == 0 ? "endpointCount" : "selectorCount") + " is 0");
    }
    Codebooks cb;
    const auto* at = g.data() + desc_end;
    TEXEL_TRY(read_endpoints({at, lengths[0]}, n_endpoints, cb));
    at += lengths[0];
    TEXEL_TRY(read_selectors({at, lengths[1]}, n_selectors, cb));
    at += lengths[1];
    TEXEL_TRY(read_tables({at, lengths[2]}, cb));

    const std::size_t stride = alpha ? 2 * kEtc1sBlockBytes : kEtc1sBlockBytes;
    std::vector<std::vector<unsigned char>> out(levels.size());
    for (std::size_t l = 0; l < levels.size(); ++l) {
        const std::size_t blocks = std::size_t{blocks_x[l]} * blocks_y[l];
        out[l].assign(blocks * stride * images_per_level, 0);
        for (std::uint32_t i = 0; i < images_per_level; ++i) {
            const std::size_t d = kHeader + (l * images_per_level + i) * kDesc;
            const std::string image =
                "levels[" + std::to_string(l) + "] image " + std::to_string(i);
            const std::uint32_t flags = u32(g, d);
            if ((flags & 2u) != 0) {
                return make_error(ErrorCode::Unsupported,
                                  gd + " imageDescs: " + image +
                                      " is a texture video P-frame, which texel does not "
                                      "decode");
            }
            unsigned char* dst = out[l].data() + i * blocks * stride;
            for (int slice = 0; slice < (alpha ? 2 : 1); ++slice) {
                const char* name = slice == 0 ? "rgbSlice" : "alphaSlice";
                const std::uint64_t offset = u32(g, d + 4 + 8 * slice);
                const std::uint64_t length = u32(g, d + 8 + 8 * slice);
                if (offset > levels[l].size() || length > levels[l].size() - offset ||
                    length == 0) {
                    return bad(gd, "imageDescs: " + image + " " + name + "ByteOffset " +
                                       std::to_string(offset) + " + " + name + "ByteLength " +
                                       std::to_string(length) + " is not inside the level's " +
                                       std::to_string(levels[l].size()) + " bytes");
                }
                TEXEL_TRY(decode_slice(levels[l].subspan(offset, length), cb, blocks_x[l],
                                       blocks_y[l], dst + slice * kEtc1sBlockBytes, stride,
                                       image + (slice == 0 ? " RGB slice" : " alpha slice")));
            }
        }
    }
    return out;
}

void decode_etc1s_block(const unsigned char* rgb, const unsigned char* alpha, std::uint8_t* rgba) {
    // ETC1's intensity modifier tables, in selector order (most negative first).
    constexpr int kInten[8][4] = {{-8, -2, 2, 8},       {-17, -5, 5, 17},    {-29, -9, 9, 29},
                                  {-42, -13, 13, 42},   {-60, -18, 18, 60},  {-80, -24, 24, 80},
                                  {-106, -33, 33, 106}, {-183, -47, 47, 183}};
    auto palette = [&](const unsigned char* b, std::array<std::array<std::uint8_t, 3>, 4>& p) {
        for (int s = 0; s < 4; ++s) {
            for (int c = 0; c < 3; ++c) {
                const int base = (b[c] << 3) | (b[c] >> 2);
                p[s][c] = static_cast<std::uint8_t>(std::clamp(base + kInten[b[3] & 7][s], 0, 255));
            }
        }
    };
    std::array<std::array<std::uint8_t, 3>, 4> colours{}, alphas{};
    palette(rgb, colours);
    if (alpha != nullptr) {
        palette(alpha, alphas);
    }
    for (int y = 0; y < 4; ++y) {
        for (int x = 0; x < 4; ++x) {
            std::uint8_t* t = rgba + (y * 4 + x) * 4;
            const auto& c = colours[(rgb[4 + y] >> (2 * x)) & 3];
            t[0] = c[0];
            t[1] = c[1];
            t[2] = c[2];
            t[3] = alpha != nullptr ? alphas[(alpha[4 + y] >> (2 * x)) & 3][1] : 255;
        }
    }
}

}  // namespace texel::image
