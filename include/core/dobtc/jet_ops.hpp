#pragma once
/// \file jet_ops.hpp
/// scalar.hpp's operations for ceres::Jet, so that the closed loop (closed_loop.hpp) runs
/// with derivatives with respect to the gains (AutoDiff). sgn and the clamp of sat are
/// piecewise constant/linear: their derivative is taken on the piece the value lies on.
///
/// They live in namespace ceres so that argument-dependent lookup finds them from the kernel's
/// templates whatever the include order (the kernel's own headers never include Ceres).

#include <ceres/jet.h>

#include "dobtc/scalar.hpp"

namespace ceres {

template <typename T, int N>
inline ceres::Jet<T, N> Abs(const ceres::Jet<T, N>& x) {
  return x.a < T(0) ? -x : x;
}
template <typename T, int N>
inline ceres::Jet<T, N> Sign(const ceres::Jet<T, N>& x) {
  return ceres::Jet<T, N>(x.a > T(0) ? T(1) : (x.a < T(0) ? T(-1) : T(0)));
}
template <typename T, int N>
inline ceres::Jet<T, N> ClampUnit(const ceres::Jet<T, N>& x) {
  if (x.a > T(1)) return ceres::Jet<T, N>(T(1));
  if (x.a < T(-1)) return ceres::Jet<T, N>(T(-1));
  return x;
}
template <typename T, int N>
inline ceres::Jet<T, N> Tanh(const ceres::Jet<T, N>& x) {
  return ceres::tanh(x);
}
template <typename T, int N>
inline ceres::Jet<T, N> Max(const ceres::Jet<T, N>& a, const ceres::Jet<T, N>& b) {
  return a.a > b.a ? a : b;
}
template <typename T, int N>
inline double Value(const ceres::Jet<T, N>& x) {
  return x.a;
}

}  // namespace ceres
