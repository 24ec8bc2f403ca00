// core/stats.hpp: the order statistics of timed frames, and when the reports may trust one.

#include "core/stats.hpp"

#include <gtest/gtest.h>

namespace texel {
namespace {

TEST(Spread, MedianMinimumAndInterQuartileRange) {
    const Spread s = spread({4.0, 1.0, 3.0, 2.0, 5.0});
    EXPECT_DOUBLE_EQ(s.median, 3.0);
    EXPECT_DOUBLE_EQ(s.min, 1.0);
    EXPECT_DOUBLE_EQ(s.iqr, 2.0);  // percentiles 0.75 (4) and 0.25 (2)
    EXPECT_EQ(s.samples, 5u);
}

// A time is noisy with fewer than three samples (nothing to judge its spread by) or an IQR
// above a quarter of its median; --quick's one or two frames are always noisy.
TEST(Spread, NoisyWithFewSamplesOrAWideSpread) {
    EXPECT_TRUE(spread({}).noisy());
    EXPECT_TRUE(spread({10.0}).noisy());
    EXPECT_TRUE(spread({10.0, 10.0}).noisy());
    EXPECT_FALSE(spread({10.0, 10.5, 9.8, 10.1}).noisy());
    EXPECT_FALSE(spread({8.0, 10.0, 10.0, 10.0, 10.5}).noisy());  // IQR 0.5 of median 10
    EXPECT_TRUE(spread({5.0, 10.0, 20.0, 30.0}).noisy());         // IQR 11.25 of median 15
}

}  // namespace
}  // namespace texel
