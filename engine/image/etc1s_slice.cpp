// Section 10 of the ETC1S specification: the slices' endpoint predictions, endpoint
// deltas and selectors, block by block (image/etc1s_internal.hpp).
#include "image/etc1s_internal.hpp"

#include <algorithm>
#include <cstring>

namespace texel::image::etc1s_detail {
namespace {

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

}  // namespace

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

}  // namespace texel::image::etc1s_detail
