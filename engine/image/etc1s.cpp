#include "image/etc1s.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace texel::image {
namespace {

// Bits are read from each byte's least significant bit up; a field's first bit is its
// least significant. Reading past the end gives zeros and marks the reader.
class BitReader {
public:
    explicit BitReader(std::span<const unsigned char> bytes) : m_bytes(bytes) {}

    std::uint32_t bits(std::uint32_t n) {
        std::uint32_t v = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
            v |= bit() << i;
        }
        return v;
    }
    std::uint32_t bit() {
        if (m_at >= m_bytes.size() * 8) {
            m_past_end = true;
            return 0;
        }
        const std::uint32_t b = (m_bytes[m_at / 8] >> (m_at % 8)) & 1u;
        ++m_at;
        return b;
    }
    bool past_end() const { return m_past_end; }

private:
    std::span<const unsigned char> m_bytes;
    std::size_t m_at = 0;
    bool m_past_end = false;
};

constexpr std::uint32_t kMaxCodeBits = 16;
constexpr std::uint32_t kMaxSymbols = 1u << 14;

// A canonical Huffman code (Deflate's assignment: shorter codes first, equal lengths in
// symbol order), decoded a bit at a time with the code's first bit most significant.
class Huffman {
public:
    // From each symbol's code length (0: unused); an error for an over-subscribed set.
    Status build(const std::vector<std::uint8_t>& lengths, const std::string& what) {
        m_count.fill(0);
        for (std::uint8_t l : lengths) {
            ++m_count[l];
        }
        m_count[0] = 0;
        std::int64_t left = 1;
        for (std::uint32_t l = 1; l <= kMaxCodeBits; ++l) {
            left = left * 2 - m_count[l];
            if (left < 0) {
                return make_error(ErrorCode::ParseError,
                                  what + ": its code lengths are over-subscribed");
            }
        }
        if (left == (std::int64_t{1} << kMaxCodeBits)) {
            return make_error(ErrorCode::ParseError, what + ": no symbol has a code");
        }
        std::array<std::uint32_t, kMaxCodeBits + 2> offset{};
        for (std::uint32_t l = 1; l <= kMaxCodeBits; ++l) {
            offset[l + 1] = offset[l] + m_count[l];
        }
        m_symbols.assign(offset[kMaxCodeBits + 1], 0);
        for (std::uint32_t s = 0; s < lengths.size(); ++s) {
            if (lengths[s] != 0) {
                m_symbols[offset[lengths[s]]++] = static_cast<std::uint16_t>(s);
            }
        }
        return ok_status();
    }

    // The next symbol, or -1 for a code that names none.
    int decode(BitReader& in) const {
        std::uint32_t code = 0, first = 0, index = 0;
        for (std::uint32_t l = 1; l <= kMaxCodeBits; ++l) {
            code |= in.bit();
            const std::uint32_t n = m_count[l];
            if (code - first < n) {
                return m_symbols[index + code - first];
            }
            index += n;
            first = (first + n) << 1;
            code <<= 1;
        }
        return -1;
    }

private:
    std::array<std::uint32_t, kMaxCodeBits + 1> m_count{};
    std::vector<std::uint16_t> m_symbols;
};

Error bad(const std::string& what, const std::string& why) {
    return make_error(ErrorCode::ParseError, what + ": " + why);
}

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

struct Endpoint {
    std::array<std::uint8_t, 3> color5{};
    std::uint8_t inten = 0;
};
using Selector = std::array<std::uint8_t, 4>;  // a byte per row, 2 bits per texel

struct Codebooks {
    std::vector<Endpoint> endpoints;
    std::vector<Selector> selectors;
    Huffman endpoint_pred, delta_endpoint, selector, selector_run;
    std::uint32_t history_size = 0;
};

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

// Section 10.2: a value in chunks of `chunk` bits, each followed by a continue flag.
std::uint32_t read_vlc(BitReader& in, std::uint32_t chunk) {
    std::uint32_t v = 0;
    for (std::uint32_t shift = 0; shift < 32; shift += chunk) {
        const std::uint32_t s = in.bits(chunk + 1);
        v |= (s & ((1u << chunk) - 1)) << shift;
        if ((s >> chunk) == 0) {
            break;
        }
    }
    return v;
}

// Section 10.1: the approximate move-to-front list of recent selector indices.
class History {
public:
    explicit History(std::uint32_t n) : m_values(n, 0), m_rover(n / 2) {}
    std::uint32_t size() const { return static_cast<std::uint32_t>(m_values.size()); }
    std::uint32_t operator[](std::uint32_t i) const { return m_values[i]; }
    void add(std::uint32_t v) {
        m_values[m_rover++] = v;
        if (m_rover == m_values.size()) {
            m_rover = size() / 2;
        }
    }
    void use(std::uint32_t i) {
        if (i != 0) {
            std::swap(m_values[i / 2], m_values[i]);
        }
    }

private:
    std::vector<std::uint32_t> m_values;
    std::uint32_t m_rover;
};

// Section 10.3's decoder across one slice: the endpoint predictions of this row and the
// one above, the previous endpoint, the selector history and the runs in progress.
class SliceDecoder {
public:
    SliceDecoder(std::span<const unsigned char> bytes, const Codebooks& cb, std::uint32_t bx,
                 const std::string& what)
        : m_in(bytes),
          m_cb(cb),
          m_what(what),
          m_rows{std::vector<Pred>(bx), std::vector<Pred>(bx)},
          m_history(std::max(cb.history_size, 1u)) {}

    // Block (x, y): its endpoint and selector, as the 8 bytes of a block at `b`.
    Status block(std::uint32_t x, std::uint32_t y, unsigned char* b) {
        auto pred = prediction(x, y);
        TEXEL_TRY(pred);
        auto endpoint = endpoint_of(x, y, *pred);
        TEXEL_TRY(endpoint);
        auto selector = selector_of(x, y);
        TEXEL_TRY(selector);
        const Endpoint& e = m_cb.endpoints[*endpoint];
        b[0] = e.color5[0];
        b[1] = e.color5[1];
        b[2] = e.color5[2];
        b[3] = e.inten;
        std::memcpy(b + 4, m_cb.selectors[*selector].data(), 4);
        return ok_status();
    }
    bool past_end() const { return m_in.past_end(); }

private:
    static constexpr std::uint32_t kRepeatLast = 4 * 4 * 4 * 4;  // the predictions' run code
    struct Pred {
        std::uint32_t endpoint = 0;
        std::uint32_t bits = 0;
    };

    Error block_error(std::uint32_t x, std::uint32_t y, const std::string& why) const {
        return bad(m_what, "block " + std::to_string(x) + ", " + std::to_string(y) + ": " + why);
    }

    // The 2-bit endpoint prediction of block (x, y): one symbol per 2x2 blocks, read at the
    // top-left block of each (the two blocks below take its upper half).
    Result<std::uint32_t> prediction(std::uint32_t x, std::uint32_t y) {
        std::vector<Pred>& cur = m_rows[y & 1];
        std::vector<Pred>& above = m_rows[(y & 1) ^ 1];
        if ((x & 1) == 0) {
            if ((y & 1) == 0) {
                if (m_pred_run != 0) {
                    --m_pred_run;
                    m_pred_bits = m_prev_pred;
                } else {
                    const int s = m_cb.endpoint_pred.decode(m_in);
                    if (s < 0 || static_cast<std::uint32_t>(s) > kRepeatLast) {
                        return block_error(x, y, "an endpoint prediction has no code");
                    }
                    if (static_cast<std::uint32_t>(s) == kRepeatLast) {
                        m_pred_run = read_vlc(m_in, 4) + 3 - 1;
                        m_pred_bits = m_prev_pred;
                    } else {
                        m_pred_bits = m_prev_pred = static_cast<std::uint32_t>(s);
                    }
                }
                above[x].bits = m_pred_bits >> 4;
            } else {
                m_pred_bits = cur[x].bits;
            }
        }
        const std::uint32_t pred = m_pred_bits & 3;
        m_pred_bits >>= 2;
        return pred;
    }

    // The endpoint of block (x, y): the left, above or above-left block's, or a delta from
    // the previous one.
    Result<std::uint32_t> endpoint_of(std::uint32_t x, std::uint32_t y, std::uint32_t pred) {
        const std::vector<Pred>& above = m_rows[(y & 1) ^ 1];
        const auto n_endpoints = static_cast<std::uint32_t>(m_cb.endpoints.size());
        std::uint32_t endpoint = 0;
        if (pred == 0) {
            if (x == 0) {
                return block_error(x, y, "reuses the endpoints of a block left of the slice");
            }
            endpoint = m_prev_endpoint;
        } else if (pred == 1) {
            if (y == 0) {
                return block_error(x, y, "reuses the endpoints of a block above the slice");
            }
            endpoint = above[x].endpoint;
        } else if (pred == 2) {
            if (x == 0 || y == 0) {
                return block_error(x, y, "reuses the endpoints of a block outside the slice");
            }
            endpoint = above[x - 1].endpoint;
        } else {
            const int d = m_cb.delta_endpoint.decode(m_in);
            if (d < 0) {
                return block_error(x, y, "an endpoint delta has no code");
            }
            endpoint = m_prev_endpoint + static_cast<std::uint32_t>(d);
            if (endpoint >= n_endpoints) {
                endpoint -= n_endpoints;
            }
            if (endpoint >= n_endpoints) {
                return block_error(x, y,
                                   "endpoint " + std::to_string(endpoint) +
                                       " is not in the codebook of " + std::to_string(n_endpoints));
            }
        }
        m_rows[y & 1][x].endpoint = endpoint;
        m_prev_endpoint = endpoint;
        return endpoint;
    }

    // The selector of the next block: a codebook entry, a history entry, or a run of the
    // last one.
    Result<std::uint32_t> selector_of(std::uint32_t x, std::uint32_t y) {
        const auto n_selectors = static_cast<std::uint32_t>(m_cb.selectors.size());
        const std::uint32_t run_symbol = n_selectors + m_cb.history_size;
        std::uint32_t symbol = 0;
        if (m_selector_run != 0) {
            --m_selector_run;
            symbol = n_selectors;
        } else {
            const int s = m_cb.selector.decode(m_in);
            if (s < 0 || static_cast<std::uint32_t>(s) > run_symbol) {
                return block_error(x, y, "a selector has no code");
            }
            symbol = static_cast<std::uint32_t>(s);
            if (symbol == run_symbol) {
                if (m_cb.history_size == 0) {
                    return block_error(x, y, "a selector run without a history");
                }
                const int r = m_cb.selector_run.decode(m_in);
                if (r < 0) {
                    return block_error(x, y, "a selector run length has no code");
                }
                m_selector_run = (r == 63 ? read_vlc(m_in, 7) : static_cast<std::uint32_t>(r)) + 3;
                symbol = n_selectors;
                --m_selector_run;
            }
        }
        std::uint32_t selector = 0;
        if (symbol >= n_selectors) {
            const std::uint32_t h = symbol - n_selectors;
            if (m_cb.history_size == 0 || h >= m_cb.history_size) {
                return block_error(x, y, "a selector history index past the history");
            }
            selector = m_history[h];
            m_history.use(h);
        } else {
            selector = symbol;
            if (m_cb.history_size != 0) {
                m_history.add(selector);
            }
        }
        if (selector >= n_selectors) {
            return block_error(x, y, "a selector past the codebook");
        }
        return selector;
    }

    BitReader m_in;
    const Codebooks& m_cb;
    const std::string& m_what;
    std::array<std::vector<Pred>, 2> m_rows;
    History m_history;
    std::uint32_t m_selector_run = 0, m_pred_bits = 0, m_prev_pred = 0, m_pred_run = 0;
    std::uint32_t m_prev_endpoint = 0;
};

// Section 10.3: one slice's blocks into `out` (8 bytes each, `stride` bytes apart).
Status decode_slice(std::span<const unsigned char> bytes, const Codebooks& cb, std::uint32_t bx,
                    std::uint32_t by, unsigned char* out, std::size_t stride,
                    const std::string& what) {
    SliceDecoder decoder(bytes, cb, bx, what);
    for (std::uint32_t y = 0; y < by; ++y) {
        for (std::uint32_t x = 0; x < bx; ++x) {
            TEXEL_TRY(decoder.block(x, y, out + (std::size_t{y} * bx + x) * stride));
        }
    }
    if (decoder.past_end()) {
        return bad(what,
                   "the slice data ends before its " + std::to_string(bx * by) + " blocks do");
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
