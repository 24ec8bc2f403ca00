#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <set>
#include <stdexcept>
#include <string>

#include "core/hash.hpp"
#include "core/memory_budget.hpp"
#include "core/parallel.hpp"
#include "core/result.hpp"

namespace texel {
namespace {

TEST(Hash, KnownFnv1aVectors) {
    // FNV-1a 64-bit reference values.
    EXPECT_EQ(hash_bytes("", 0), 0xcbf29ce484222325ull);
    EXPECT_EQ(hash_bytes("a", 1), 0xaf63dc4c8601ec8cull);
    EXPECT_EQ(hash_bytes("foobar", 6), 0x85944171f73967e8ull);
}

TEST(Hash, StringsAreLengthPrefixed) {
    Hasher a;
    a.string("ab");
    a.string("c");
    Hasher b;
    b.string("a");
    b.string("bc");
    EXPECT_NE(a.digest(), b.digest());
}

// Pixel hashing eight bytes at a time in four lanes: equal data, equal digests; any one bit
// changed anywhere (the high bits of a word, any lane, the words after the lanes' blocks,
// the tail) or another length, another digest; two words of one block swapped (lanes
// holding each other's data) another digest too.
TEST(Hash, WordsSeeEveryBitAndTheLength) {
    std::vector<unsigned char> data(32 * 3 + 8 + 5);
    for (std::size_t i = 0; i < data.size(); ++i) {
        data[i] = static_cast<unsigned char>(i * 7 + 3);
    }
    auto digest = [](const std::vector<unsigned char>& d, std::size_t n) {
        Hasher h;
        h.words(d.data(), n);
        return h.digest();
    };
    const std::uint64_t base = digest(data, data.size());
    EXPECT_EQ(base, digest(data, data.size()));
    EXPECT_NE(base, digest(data, data.size() - 1));
    for (std::size_t i = 0; i < data.size(); ++i) {
        for (int bit : {0, 7}) {
            std::vector<unsigned char> changed = data;
            changed[i] ^= static_cast<unsigned char>(1u << bit);
            EXPECT_NE(digest(changed, changed.size()), base) << "byte " << i << " bit " << bit;
        }
    }
    std::vector<unsigned char> swapped = data;
    std::swap_ranges(swapped.begin() + 32, swapped.begin() + 40, swapped.begin() + 48);
    EXPECT_NE(digest(swapped, swapped.size()), base);
    std::vector<unsigned char> same_words(64, 0x5a);  // every lane sees the same words
    std::vector<unsigned char> other_words(64, 0x5a);
    other_words[63] = 0x5b;
    EXPECT_NE(digest(same_words, 64), digest(other_words, 64));
}

TEST(Hash, HexIsSixteenDigits) {
    Hasher h;
    h.string("texel");
    EXPECT_EQ(h.hex().size(), 16u);
    EXPECT_EQ(h.hex().find_first_not_of("0123456789abcdef"), std::string::npos);
}

TEST(Hash, DistinctSmallKeysDoNotCollide) {
    struct Key {
        std::uint32_t a;
        std::uint32_t b;
    };
    std::set<std::uint64_t> seen;
    for (std::uint32_t a = 0; a < 64; ++a) {
        for (std::uint32_t b = 0; b < 64; ++b) {
            seen.insert(hash_value(Key{a, b}));
        }
    }
    EXPECT_EQ(seen.size(), 64u * 64u);
}

Result<int> half_of(int v) {
    if (v % 2) {
        return make_error(ErrorCode::InvalidArgument, std::to_string(v) + " is odd");
    }
    return v / 2;
}

Result<int> quarter_of(int v) {
    auto h = half_of(v);
    TEXEL_TRY(h);
    return half_of(*h);
}

TEST(Result, ValueAndErrorPropagate) {
    auto ok = quarter_of(8);
    ASSERT_TRUE(ok.ok());
    EXPECT_EQ(*ok, 2);
    auto bad = quarter_of(6);
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().code, ErrorCode::InvalidArgument);
    EXPECT_EQ(bad.error().message, "3 is odd");
}

}  // namespace
}  // namespace texel

namespace texel {
namespace {

TEST(MemoryBudget, SizesParseAndPrint) {
    EXPECT_EQ(*parse_byte_size("512M", "--max-memory"), 512ull << 20);
    EXPECT_EQ(*parse_byte_size("4G", "--max-memory"), 4ull << 30);
    EXPECT_EQ(*parse_byte_size("1.5GiB", "--max-memory"), 3ull << 29);
    EXPECT_EQ(*parse_byte_size("64KB", "--max-memory"), 64ull << 10);
    EXPECT_EQ(*parse_byte_size("300000000", "--max-memory"), 300000000ull);
    for (const char* bad : {"", "-1G", "0", "G", "4X", "nan", "inf", "1e30", "4 G", "4GiBx"}) {
        auto r = parse_byte_size(bad, "--max-memory");
        ASSERT_FALSE(r) << bad;
        EXPECT_NE(r.error().message.find("--max-memory"), std::string::npos);
    }
    EXPECT_EQ(format_bytes(512), "512 bytes");
    EXPECT_EQ(format_bytes(3ull << 29), "1.5 GiB");
    EXPECT_EQ(format_bytes(300ull << 20), "300 MiB");
    EXPECT_GT(default_memory_budget(), 0u);
    EXPECT_LE(default_memory_budget(), physical_memory_bytes());
}

}  // namespace
}  // namespace texel

// parallel_for: every item exactly once whatever the thread count, the calling thread
// working too, and a thrown exception is the lowest-numbered failing item's.
TEST(ParallelFor, EveryItemOnceOnAnyThreadCount) {
    for (std::size_t threads : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{64}}) {
        std::vector<int> hits(1000, 0);
        texel::parallel_for(
            hits.size(), [&](std::size_t i) { hits[i] += 1; }, threads);
        for (std::size_t i = 0; i < hits.size(); ++i) {
            ASSERT_EQ(hits[i], 1) << "item " << i << " with " << threads << " threads";
        }
    }
    int calls = 0;
    texel::parallel_for(0, [&](std::size_t) { ++calls; });
    EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, RethrowsTheLowestFailingItem) {
    for (std::size_t threads : {std::size_t{1}, std::size_t{4}}) {
        try {
            texel::parallel_for(
                100,
                [](std::size_t i) {
                    if (i == 7 || i == 8) {
                        throw std::runtime_error("item " + std::to_string(i));
                    }
                },
                threads);
            FAIL() << "nothing thrown";
        } catch (const std::runtime_error& e) {
            // With one thread item 8 never starts; with four, 8 may fail first but 7 wins.
            EXPECT_STREQ(e.what(), "item 7") << threads << " threads";
        }
    }
}
