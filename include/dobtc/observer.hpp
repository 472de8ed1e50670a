#pragma once
/// \file observer.hpp
/// The high-order disturbance observer (SPEC 3; Lemma 2, eq. 4, 5, 9, 28, 35, 43):
///   g0 = F+ x - z,  g_j = integral_0^t g_{j-1}  (j = 1..q),  dhat = sum_j Gamma_j g_j,
///   z' = F+ f(x, U) + dhat,  f(x, U) = [xb, a + b U]^T (nominal, no disturbance),
/// so that g0' = d - dhat. The integrals are the quadratures of quadrature.hpp; g1 takes the
/// sample of g0 at step k, g2 the value of g1 just computed. z(0) = F+ x(0); z advances by
/// forward Euler (SPEC 5).

#include "dobtc/gains.hpp"
#include "dobtc/model.hpp"
#include "dobtc/quadrature.hpp"

namespace dobtc {

/// `Accumulator` takes the integrals: the O(1) QuadratureAccumulator, or (benchmarks only) any
/// type with Reset(T* ring) and Push(y, k, rule).
template <typename T, typename Accumulator = QuadratureAccumulator<T>>
struct DisturbanceObserver {
  T z;
  Accumulator integral[kMaxObserverOrder];  ///< g_1..g_q

  /// z(0) = F+ x(0); `ring` holds q * rule.RingSize() entries (may be null if that is 0).
  DOBTC_INLINE void Reset(const ChannelModel& m, const T& xa, const T& xb, int q,
                          const QuadratureRule& rule, T* ring) {
    z = m.Fp1 * xa + m.Fp2 * xb;
    for (int j = 0; j < q; ++j) integral[j].Reset(ring ? ring + j * rule.RingSize() : nullptr);
  }

  /// dhat_k from the state sample x_k (eq. 4, 5).
  DOBTC_INLINE T Estimate(const ChannelModel& m, const T& xa, const T& xb, const GainsT<T>& g,
                          int q, const QuadratureRule& rule, long k) {
    T gj = m.Fp1 * xa + m.Fp2 * xb - z;  // g0
    T dhat = g.Gamma[0] * gj;
    for (int j = 1; j <= q; ++j) {
      gj = integral[j - 1].Push(gj, k, rule);
      dhat = dhat + g.Gamma[j] * gj;
    }
    return dhat;
  }

  /// z_{k+1} = z_k + h (F+ f(x_k, U_k) + dhat_k)  (forward Euler, SPEC 5).
  DOBTC_INLINE void Advance(const ChannelModel& m, const T& xb, const T& U, const T& dhat,
                            double h) {
    Advance(m, m.a, m.b, xb, U, dhat, h);
  }
  /// The same with the model's a(x_k), b(x_k) given (the vehicle, where they depend on x_k);
  /// m gives F+ only. A, B: double or T.
  template <typename A, typename B>
  DOBTC_INLINE void Advance(const ChannelModel& m, const A& a, const B& b, const T& xb,
                            const T& U, const T& dhat, double h) {
    z = z + h * (m.Fp1 * xb + m.Fp2 * (a + b * U) + dhat);
  }
};

}  // namespace dobtc
