// Stable quadratic roots against a long-double reference, in the stiff cases where the
// textbook formula loses its digits. Each case prints stable vs naive error in ulps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "math/quadratic.hpp"

namespace texel::math {
namespace {

// Error of x in units in the last place of the float nearest to ref.
double ulps(float x, long double ref) {
    if (!std::isfinite(x)) {
        return std::numeric_limits<double>::infinity();
    }
    const float r = static_cast<float>(ref);
    const float ulp =
        std::nextafter(std::fabs(r), std::numeric_limits<float>::infinity()) - std::fabs(r);
    return static_cast<double>(std::fabs(static_cast<long double>(x) - ref) /
                               static_cast<long double>(ulp));
}

struct Coefficients {
    float a, b, c;
};

struct CaseResult {
    double stable_max = 0.0;
    double naive_max = 0.0;
    int samples = 0;
};

// Compares both float solvers with the long-double solution of the same float coefficients.
CaseResult measure(const std::vector<Coefficients>& cases) {
    CaseResult out;
    for (const Coefficients& k : cases) {
        const auto ref = solve_quadratic<long double>(k.a, k.b, k.c);
        if (ref.count == 0) {
            continue;
        }
        const auto stable = solve_quadratic(k.a, k.b, k.c);
        const auto naive = solve_quadratic_naive(k.a, k.b, k.c);
        EXPECT_EQ(stable.count > 0, true) << k.a << " " << k.b << " " << k.c;
        out.stable_max =
            std::max({out.stable_max, ulps(stable.x0, ref.x0), ulps(stable.x1, ref.x1)});
        const double n = naive.count ? std::max(ulps(naive.x0, ref.x0), ulps(naive.x1, ref.x1))
                                     : std::numeric_limits<double>::infinity();
        out.naive_max = std::max(out.naive_max, n);
        ++out.samples;
    }
    return out;
}

void report(const char* name, const CaseResult& r) {
    std::printf("[stiff] %-44s samples %4d  stable max %8.2f ulp  naive max %12.4g ulp\n", name,
                r.samples, r.stable_max, r.naive_max);
}

// Float roots are computed in double and rounded once: within 1 ulp (measured: <= 0.5).
constexpr double kBoundUlps = 1.0;

TEST(StableQuadratic, LargeRadiusVertexJustInside) {
    // Ray from a vertex 1e-3 inside a sphere of radius r along the outward normal:
    // a = 1, b = 2 (r - e), c = (r - e)^2 - r^2 = -e (2r - e): |b| >> |ac|.
    std::vector<Coefficients> cases;
    for (double r : {1e2, 1e3, 1e4, 1e5}) {
        for (double e : {1e-1, 1e-2, 1e-3, 1e-4}) {
            cases.push_back(
                {1.0f, static_cast<float>(2.0 * (r - e)), static_cast<float>(-e * (2.0 * r - e))});
        }
    }
    const CaseResult r = measure(cases);
    report("|b|>>|ac|: r 1e2..1e5, vertex 1e-1..1e-4 inside", r);
    EXPECT_LE(r.stable_max, kBoundUlps);
    EXPECT_GT(r.naive_max, 1000.0) << "the naive form should visibly lose digits here";
    // The root itself: d = e (2r - e) / ((r - e) + r) ~ e, to float accuracy.
    const auto roots = solve_quadratic(1.0f, static_cast<float>(2.0 * (1e4 - 1e-3)),
                                       static_cast<float>(-1e-3 * (2e4 - 1e-3)));
    EXPECT_NEAR(roots.x1, 1e-3f, 1e-3f * 1e-6f);
}

TEST(StableQuadratic, RandomCoefficientsWithLargeB) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> unit(0.5f, 2.0f);
    std::vector<Coefficients> cases;
    for (int i = 0; i < 2000; ++i) {
        const float scale = std::pow(10.0f, static_cast<float>(i % 7 + 1));
        cases.push_back({unit(rng), (i % 2 ? -1.0f : 1.0f) * unit(rng) * scale,
                         (i % 3 ? -1.0f : 1.0f) * unit(rng)});
    }
    const CaseResult r = measure(cases);
    report("random a,c in [0.5,2], |b| up to 2e7", r);
    EXPECT_LE(r.stable_max, kBoundUlps);
}

TEST(StableQuadratic, NearlyTangent) {
    // b just above 2 sqrt(ac): the discriminant is a small difference of large products.
    std::vector<Coefficients> cases;
    for (float a : {1.1f, 0.7f, 3.3f}) {
        for (float c : {0.9f, 1.3f, 0.45f}) {
            float b = static_cast<float>(2.0 * std::sqrt(static_cast<double>(a) * c));
            for (int k = 0; k < 64; ++k) {
                cases.push_back({a, b, c});
                b = std::nextafter(b, 10.0f);
            }
        }
    }
    const CaseResult r = measure(cases);
    report("nearly tangent: b = 2 sqrt(ac) + k ulp", r);
    EXPECT_LE(r.stable_max, kBoundUlps);
    EXPECT_GT(r.naive_max, 100.0);
}

TEST(StableQuadratic, TinyAndHugeDirectionLengths) {
    // |N| scaled by s: a = s^2, b = 2 s (V0.N), c = |V0|^2 - r^2. Roots scale by 1/s.
    std::vector<Coefficients> tiny;
    std::vector<Coefficients> huge;
    for (float s : {3e-21f, 1e-20f, 1e-19f, 1e-18f}) {
        tiny.push_back({s * s, 2.0f * s * 0.3f, -0.5f});
    }
    for (float s : {1e18f, 5e18f, 1e19f}) {
        huge.push_back({s * s, 2.0f * s * 0.3f, -0.5f});
    }
    const CaseResult rt = measure(tiny);
    const CaseResult rh = measure(huge);
    report("tiny |N| (a ~ 1e-41..1e-36, subnormal)", rt);
    report("huge |N| (a ~ 1e36..1e38, b*b overflows)", rh);
    EXPECT_EQ(rt.samples, 4);
    EXPECT_EQ(rh.samples, 3);
    EXPECT_LE(rt.stable_max, kBoundUlps);
    EXPECT_LE(rh.stable_max, kBoundUlps);
    EXPECT_TRUE(std::isinf(rh.naive_max) || rh.naive_max > 1e6);
}

TEST(StableQuadratic, DegenerateCoefficientsHaveDefinedResults) {
    // a = 0: linear.
    auto lin = solve_quadratic(0.0f, 2.0f, -4.0f);
    EXPECT_EQ(lin.count, 1);
    EXPECT_EQ(lin.x0, 2.0f);
    // a = b = 0: no root (c != 0) and no invented root (c == 0).
    EXPECT_EQ(solve_quadratic(0.0f, 0.0f, 1.0f).count, 0);
    EXPECT_EQ(solve_quadratic(0.0f, 0.0f, 0.0f).count, 0);
    // b = 0: sign(0) = +1, symmetric roots.
    auto sym = solve_quadratic(1.0f, 0.0f, -4.0f);
    EXPECT_EQ(sym.count, 2);
    EXPECT_EQ(sym.x0, -2.0f);
    EXPECT_EQ(sym.x1, 2.0f);
    // b = 0, D = 0: the double root 0, no division by zero.
    auto zero = solve_quadratic(1.0f, 0.0f, 0.0f);
    EXPECT_EQ(zero.count, 1);
    EXPECT_EQ(zero.x0, 0.0f);
    // Exact double root.
    auto dbl = solve_quadratic(1.0f, -2.0f, 1.0f);
    EXPECT_EQ(dbl.count, 1);
    EXPECT_EQ(dbl.x0, 1.0f);
    // No real roots; non-finite input.
    EXPECT_EQ(solve_quadratic(1.0f, 0.0f, 1.0f).count, 0);
    EXPECT_EQ(solve_quadratic(std::nanf(""), 1.0f, 1.0f).count, 0);
    EXPECT_EQ(solve_quadratic(1.0f, std::numeric_limits<float>::infinity(), 1.0f).count, 0);
    // c = 0 with b != 0: roots 0 and -b/a, none NaN.
    auto c0 = solve_quadratic(2.0f, -6.0f, 0.0f);
    EXPECT_EQ(c0.count, 2);
    EXPECT_EQ(c0.x0, 0.0f);
    EXPECT_EQ(c0.x1, 3.0f);
}

TEST(StableQuadratic, DoublePrecisionAgreesWithLongDouble) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.5, 2.0);
    double worst = 0.0;
    for (int i = 0; i < 1000; ++i) {
        const double a = unit(rng);
        const double b = unit(rng) * std::pow(10.0, i % 12);
        const double c = -unit(rng);
        const auto d = solve_quadratic(a, b, c);
        const auto ref = solve_quadratic<long double>(a, b, c);
        ASSERT_EQ(d.count, 2);
        for (auto [x, r] : {std::pair{d.x0, ref.x0}, std::pair{d.x1, ref.x1}}) {
            worst = std::max(worst, static_cast<double>(std::fabs((x - r) / r)));
        }
    }
    std::printf("[stiff] double: worst relative error vs long double %.3g (%.2f eps)\n", worst,
                worst / std::numeric_limits<double>::epsilon());
    EXPECT_LE(worst, 4.0 * std::numeric_limits<double>::epsilon());
}

}  // namespace
}  // namespace texel::math
