#pragma once
/// \file plant.hpp
/// One sampled-data plant step (SPEC 5): classical RK4 of x' = f(x, U_k) + F d(t) over
/// [t_k, t_k + h] with U held and d evaluated at the stage times t_k, t_k + h/2, t_k + h.
///
/// Written once for every system of the closed loop (closed_loop.hpp): the system gives its
/// plant derivative at one stage, `State Derivative(const State& x, const Command& held,
/// const Dist& d, bool at_sample) const` (at_sample: x is the sample X_k itself, the first
/// stage, so the system may reuse what its Control computed at X_k), and this file does the
/// four stages and the combination.

#include "dobtc/scalar.hpp"

namespace dobtc {

/// A plant state of n entries of T (double, Pack<N> or a Jet). Plain aggregate, no allocation.
template <typename T, int n>
struct StateVector {
  static constexpr int kSize = n;
  T v[n];
  DOBTC_INLINE T& operator[](int i) { return v[i]; }
  DOBTC_INLINE const T& operator[](int i) const { return v[i]; }
};

/// The RK4 stage state x + c dx.
template <typename T, int n>
DOBTC_INLINE StateVector<T, n> StageState(const StateVector<T, n>& x, double c,
                                          const StateVector<T, n>& dx) {
  StateVector<T, n> y;
  for (int i = 0; i < n; ++i) y[i] = x[i] + c * dx[i];
  return y;
}

/// Advances x by one classical RK4 step of the system's plant, `held` (U_k and whatever else
/// the plant holds over the step) held, d at the stage times.
template <typename System, typename Command, typename Dist>
DOBTC_INLINE void PlantStepRK4(const System& sys, typename System::State& x, const Command& held,
                               const Dist& d_start, const Dist& d_mid, const Dist& d_end,
                               double h) {
  using State = typename System::State;
  const State k1 = sys.Derivative(x, held, d_start, true);
  const State k2 = sys.Derivative(StageState(x, h / 2.0, k1), held, d_mid, false);
  const State k3 = sys.Derivative(StageState(x, h / 2.0, k2), held, d_mid, false);
  const State k4 = sys.Derivative(StageState(x, h, k3), held, d_end, false);
  for (int i = 0; i < State::kSize; ++i)
    x[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

}  // namespace dobtc
