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
DOBTC_INLINE double Sin(double x) { return std::sin(x); }
DOBTC_INLINE double Max(double a, double b) { return a > b ? a : b; }
/// The plain double value of a scalar (the Jet's value part, a lane of a pack is lane-wise).
DOBTC_INLINE double Value(double x) { return x; }

}  // namespace dobtc
