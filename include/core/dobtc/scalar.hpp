#pragma once
/// \file scalar.hpp
/// The few non-arithmetic operations the closed-loop equations need, for every scalar type the
/// kernel runs on: double (scalar path), Pack<N> (batch path, pack.hpp) and ceres::Jet
/// (autodiff path, jet_ops.hpp). The equations (closed_loop.hpp) call only these and + - * /,
/// so they are written once for all three.

#include <cmath>

#if defined(__GNUC__)
#define DOBTC_INLINE inline __attribute__((always_inline))
#else
#define DOBTC_INLINE inline
#endif

namespace dobtc {

DOBTC_INLINE double Abs(double x) { return std::fabs(x); }
/// sgn with sgn(0) = 0 (SPEC 4).
DOBTC_INLINE double Sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
/// clamp(x, -1, 1).
DOBTC_INLINE double ClampUnit(double x) { return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x); }
DOBTC_INLINE double Tanh(double x) { return std::tanh(x); }
/// sin(x) by Cody-Waite reduction modulo pi/2 and fdlibm's minimax kernels: within about
/// 1 ulp of std::sin for the |x| < 1e5 the chirp needs, and written with plain arithmetic so
/// that Pack<N> (pack.hpp) evaluates exactly the same operations lane by lane, vectorised.
DOBTC_INLINE double Sin(double x);
DOBTC_INLINE double Max(double a, double b) { return a > b ? a : b; }
/// The plain double value of a scalar (the Jet's value part, a lane of a pack is lane-wise).
DOBTC_INLINE double Value(double x) { return x; }

namespace sin_detail {
constexpr double kInvPio2 = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits
constexpr double kPio2_3 = 2.02226624871116645580e-21;  // the rest
constexpr double kShifter = 6755399441055744.0;          // 1.5 * 2^52: rounds to an integer
constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                 S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                 S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                 C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                 C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;

/// r = x - n pi/2 with n = round(x 2/pi), and sin(r), cos(r) on |r| <= pi/4.
template <typename V>
DOBTC_INLINE void Reduce(const V& x, V* n, V* s, V* c) {
  *n = (x * kInvPio2 + kShifter) - kShifter;
  const V r = ((x - *n * kPio2_1) - *n * kPio2_2) - *n * kPio2_3;
  const V z = r * r;
  *s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
  *c = (1.0 - 0.5 * z) + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
}
}  // namespace sin_detail

DOBTC_INLINE double Sin(double x) {
  double n, s, c;
  sin_detail::Reduce(x, &n, &s, &c);
  switch (static_cast<long long>(n) & 3) {
    case 0: return s;
    case 1: return c;
    case 2: return -s;
    default: return -c;
  }
}

}  // namespace dobtc
