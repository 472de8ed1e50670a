#pragma once
/// \file pack.hpp
/// Pack<N>: N independent rollouts ("lanes") as one value, with element-wise arithmetic written
/// as fixed-length loops that GCC turns into SIMD instructions (AVX-512, AVX2 or SSE2 depending
/// on the clone of the batch kernel that includes it, see batch.cpp). Lanes never interact, so
/// each lane computes exactly what the scalar path computes for that rollout, bit for bit
/// (the build disables multiply-add contraction, -ffp-contract=off).

#include <cmath>

#include "dobtc/scalar.hpp"

namespace dobtc {

template <int N>
struct Pack {
  alignas(64) double v[N];

  DOBTC_INLINE Pack() = default;
  DOBTC_INLINE Pack(double s) {  // NOLINT: broadcast, as a scalar constant in an equation
    for (int i = 0; i < N; ++i) v[i] = s;
  }
  DOBTC_INLINE double& operator[](int i) { return v[i]; }
  DOBTC_INLINE double operator[](int i) const { return v[i]; }

#define DOBTC_PACK_COMPOUND(op)                                         \
  DOBTC_INLINE Pack& operator op##=(const Pack& o) {                    \
    for (int i = 0; i < N; ++i) v[i] op## = o.v[i];                     \
    return *this;                                                       \
  }
  DOBTC_PACK_COMPOUND(+)
  DOBTC_PACK_COMPOUND(-)
  DOBTC_PACK_COMPOUND(*)
  DOBTC_PACK_COMPOUND(/)
#undef DOBTC_PACK_COMPOUND
};

#define DOBTC_PACK_BINARY(op)                                                 \
  template <int N>                                                            \
  DOBTC_INLINE Pack<N> operator op(const Pack<N>& a, const Pack<N>& b) {      \
    Pack<N> r;                                                                \
    for (int i = 0; i < N; ++i) r.v[i] = a.v[i] op b.v[i];                    \
    return r;                                                                 \
  }                                                                           \
  template <int N>                                                            \
  DOBTC_INLINE Pack<N> operator op(const Pack<N>& a, double b) {              \
    Pack<N> r;                                                                \
    for (int i = 0; i < N; ++i) r.v[i] = a.v[i] op b;                         \
    return r;                                                                 \
  }                                                                           \
  template <int N>                                                            \
  DOBTC_INLINE Pack<N> operator op(double a, const Pack<N>& b) {              \
    Pack<N> r;                                                                \
    for (int i = 0; i < N; ++i) r.v[i] = a op b.v[i];                         \
    return r;                                                                 \
  }
DOBTC_PACK_BINARY(+)
DOBTC_PACK_BINARY(-)
DOBTC_PACK_BINARY(*)
DOBTC_PACK_BINARY(/)
#undef DOBTC_PACK_BINARY

template <int N>
DOBTC_INLINE Pack<N> operator-(const Pack<N>& a) {
  Pack<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = -a.v[i];
  return r;
}
template <int N>
DOBTC_INLINE Pack<N> Abs(const Pack<N>& a) {
  Pack<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::fabs(a.v[i]);
  return r;
}
template <int N>
DOBTC_INLINE Pack<N> Sign(const Pack<N>& a) {
  Pack<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = a.v[i] > 0.0 ? 1.0 : (a.v[i] < 0.0 ? -1.0 : 0.0);
  return r;
}
template <int N>
DOBTC_INLINE Pack<N> ClampUnit(const Pack<N>& a) {
  Pack<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = a.v[i] > 1.0 ? 1.0 : (a.v[i] < -1.0 ? -1.0 : a.v[i]);
  return r;
}
template <int N>
DOBTC_INLINE Pack<N> Max(const Pack<N>& a, const Pack<N>& b) {
  Pack<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
  return r;
}
// Transcendentals go lane by lane through libm, so that each lane equals the scalar path.
template <int N>
DOBTC_INLINE Pack<N> Tanh(const Pack<N>& a) {
  Pack<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::tanh(a.v[i]);
  return r;
}
template <int N>
DOBTC_INLINE Pack<N> Sin(const Pack<N>& a) {
  Pack<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::sin(a.v[i]);
  return r;
}

}  // namespace dobtc

namespace dobtc {

/// Lane access for code that must look at lanes one by one (divergence bookkeeping, results).
template <typename T>
struct LaneTraits;
template <>
struct LaneTraits<double> {
  static constexpr int kLanes = 1;
  static DOBTC_INLINE double& At(double& x, int) { return x; }
  static DOBTC_INLINE double Get(const double& x, int) { return x; }
};
template <int N>
struct LaneTraits<Pack<N>> {
  static constexpr int kLanes = N;
  static DOBTC_INLINE double& At(Pack<N>& x, int i) { return x.v[i]; }
  static DOBTC_INLINE double Get(const Pack<N>& x, int i) { return x.v[i]; }
};

}  // namespace dobtc
