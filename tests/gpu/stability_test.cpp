// Every case of `texel report stability` meets its bound and produces no NaN or Inf, with
// validation on.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <set>

#include "report/stability.hpp"
#include "session/device.hpp"

namespace texel::test {
namespace {

class Stability : public ::testing::TestWithParam<std::string> {};

TEST_P(Stability, MeetsItsBound) {
    const auto& cases = report::stability_cases();
    const auto it = std::find_if(cases.begin(), cases.end(), [&](const report::StabilityCase& c) {
        return c.name == GetParam();
    });
    ASSERT_NE(it, cases.end());
    report::StabilityEnv env(true, "llvmpipe",
                             std::filesystem::path(TEXEL_TEST_OUTPUT_DIR) / "stability");
    const report::StabilityOutcome o = report::run_stability_case(*it, env);
    ASSERT_TRUE(o.error.empty()) << o.error;
    EXPECT_EQ(o.m.nonfinite, 0u) << it->name << ": NaN or Inf produced";
    EXPECT_LE(o.m.value, it->bound)
        << it->name << " (" << it->unit << "): " << it->stresses << "; " << o.m.detail;
    if (auto s = env.session(); s.ok() && *s) {
        EXPECT_TRUE((*s)->check_validation().ok()) << "validation messages";
    }
}

std::vector<std::string> case_names() {
    std::vector<std::string> names;
    for (const report::StabilityCase& c : report::stability_cases()) {
        names.push_back(c.name);
    }
    return names;
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
    std::string n = info.param;
    for (char& ch : n) {
        ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
    }
    return n;
}

INSTANTIATE_TEST_SUITE_P(Cases, Stability, ::testing::ValuesIn(case_names()), test_name);

// At least 90 cases (issue 31), and none passes by merely being finite and at most fp16's
// 65504: each is held to an expected value (20 were not).
TEST(StabilityRegistry, HasNinetyNamedCasesEachHeldToAnExpectedValue) {
    const auto& cases = report::stability_cases();
    EXPECT_GE(cases.size(), 90u);
    for (const report::StabilityCase& c : cases) {
        EXPECT_NE(c.bound, 65504.0) << c.name << " is bounded by the half-float maximum only";
        EXPECT_FALSE(c.expected.empty()) << c.name << " has no expected value";
    }
    std::set<std::string> names;
    for (const report::StabilityCase& c : cases) {
        EXPECT_TRUE(names.insert(c.name).second) << "duplicate " << c.name;
        EXPECT_FALSE(c.stresses.empty()) << c.name;
        EXPECT_FALSE(c.why.empty()) << c.name;
        EXPECT_FALSE(c.unit.empty()) << c.name;
    }
}

}  // namespace
}  // namespace texel::test
