#include "math/quadratic.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace texel::math {

template <typename T>
T difference_of_products(T a, T b, T c, T d) {
    const T cd = c * d;
    const T err = std::fma(-c, d, cd);  // cd - c*d exactly
    const T dop = std::fma(a, b, -cd);  // a*b - cd, one rounding
    return dop + err;
}

template <typename T>
QuadraticRoots<T> solve_quadratic(T a, T b, T c) {
    QuadraticRoots<T> r;
    if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c)) {
        return r;
    }
    // Float coefficients are solved in double: their products are exact there and nothing
    // over- or underflows, so the float roots come out correctly rounded or nearly so.
    // Double and long double scale by a power of two instead (exact, roots unchanged) so
    // the largest coefficient is in [0.5, 1) and b*b cannot overflow.
    using W = std::conditional_t<std::is_same_v<T, float>, double, T>;
    W wa = a;
    W wb = b;
    W wc = c;
    const W largest = std::max({std::fabs(wa), std::fabs(wb), std::fabs(wc)});
    if (largest == W(0)) {
        return r;  // 0 = 0: every x is a root; report none rather than invent one
    }
    if constexpr (!std::is_same_v<T, float>) {
        int exponent = 0;
        std::frexp(largest, &exponent);
        wa = std::ldexp(wa, -exponent);
        wb = std::ldexp(wb, -exponent);
        wc = std::ldexp(wc, -exponent);
    }
    if (wa == W(0)) {
        if (wb == W(0)) {
            return r;
        }
        r.count = 1;
        r.x0 = r.x1 = static_cast<T>(-wc / wb);
        return r;
    }
    const W discriminant = difference_of_products(wb, wb, W(4) * wa, wc);
    if (discriminant < W(0)) {
        return r;
    }
    const W root = std::sqrt(discriminant);
    const W q = W(-0.5) * (wb + std::copysign(root, wb == W(0) ? W(1) : wb));
    if (q == W(0)) {
        // b == 0 and D == 0, so c == 0: the double root x = 0.
        r.count = 1;
        r.x0 = r.x1 = T(0);
        return r;
    }
    W x0 = q / wa;
    W x1 = wc / q;
    if (x0 > x1) {
        std::swap(x0, x1);
    }
    r.count = discriminant == W(0) ? 1 : 2;
    r.x0 = static_cast<T>(x0);
    r.x1 = static_cast<T>(r.count == 1 ? x0 : x1);
    return r;
}

template <typename T>
QuadraticRoots<T> solve_quadratic_naive(T a, T b, T c) {
    QuadraticRoots<T> r;
    if (a == T(0)) {
        return r;
    }
    const T discriminant = b * b - T(4) * a * c;
    if (discriminant < T(0)) {
        return r;
    }
    const T root = std::sqrt(discriminant);
    T x0 = (-b - root) / (T(2) * a);
    T x1 = (-b + root) / (T(2) * a);
    if (x0 > x1) {
        std::swap(x0, x1);
    }
    r.count = discriminant == T(0) ? 1 : 2;
    r.x0 = x0;
    r.x1 = x1;
    return r;
}

template float difference_of_products(float, float, float, float);
template double difference_of_products(double, double, double, double);
template long double difference_of_products(long double, long double, long double, long double);
template QuadraticRoots<float> solve_quadratic(float, float, float);
template QuadraticRoots<double> solve_quadratic(double, double, double);
template QuadraticRoots<long double> solve_quadratic(long double, long double, long double);
template QuadraticRoots<float> solve_quadratic_naive(float, float, float);
template QuadraticRoots<double> solve_quadratic_naive(double, double, double);

}  // namespace texel::math
