#pragma once
// Real roots of a x^2 + b x + c = 0.
//
// solve_quadratic() is the stable form from the lecture notes (and pbrt-v4's Quadratic):
//     q = -1/2 (b + sign(b) sqrt(D)),  x1 = q / a,  x2 = c / q
// which never subtracts nearly equal numbers in the root formula, plus two refinements:
//  - float coefficients are solved in double (their products are exact there, nothing
//    over- or underflows); double coefficients are scaled by a power of two (exact) so
//    that b*b cannot overflow however large |a|, |b|, |c| are;
//  - the discriminant D = b^2 - 4ac is computed with fused multiply-adds (Kahan's method),
//    so it keeps its relative accuracy even when b^2 and 4ac nearly cancel (near-tangent
//    rays).
// Measured bound (tests/unit/quadratic_test.cpp): float roots within 1 ulp (measured <= 0.5,
// i.e. correctly rounded) of the exact roots of the same float coefficients in every stiff
// case tested; double roots within 4 eps relative (measured 1.07 eps).
// sign(0) is taken as +1. a == 0 degrades to the linear root -c/b. Inputs that are NaN or
// infinite, or a == b == 0, give no roots.
//
// solve_quadratic_naive() is (-b -+ sqrt(b^2 - 4ac)) / 2a, kept only so tests can show
// how much the textbook form loses.

namespace texel::math {

template <typename T>
struct QuadraticRoots {
    int count = 0;  // 0, 1 (linear or double root) or 2
    T x0 = 0;       // the smaller root
    T x1 = 0;       // the larger root (== x0 when count == 1)
};

template <typename T>
QuadraticRoots<T> solve_quadratic(T a, T b, T c);

template <typename T>
QuadraticRoots<T> solve_quadratic_naive(T a, T b, T c);

// Difference of products a*b - c*d with one rounding error at most a few ulp (Kahan).
template <typename T>
T difference_of_products(T a, T b, T c, T d);

extern template QuadraticRoots<float> solve_quadratic(float, float, float);
extern template QuadraticRoots<double> solve_quadratic(double, double, double);
extern template QuadraticRoots<long double> solve_quadratic(long double, long double, long double);
extern template QuadraticRoots<float> solve_quadratic_naive(float, float, float);
extern template QuadraticRoots<double> solve_quadratic_naive(double, double, double);

}  // namespace texel::math
