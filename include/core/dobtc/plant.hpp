#pragma once
/// \file plant.hpp
/// One sampled-data plant step (SPEC 5): classical RK4 of x' = f(x, U_k) + F d(t) over
/// [t_k, t_k + h] with U held and d evaluated at the stage times t_k, t_k + h/2, t_k + h.

#include "dobtc/model.hpp"
#include "dobtc/scalar.hpp"

namespace dobtc {

/// Advances (xa, xb) by one RK4 step. T: state type; D: disturbance value type.
template <typename T, typename D>
DOBTC_INLINE void PlantStepRK4(const ChannelModel& m, T& xa, T& xb, const T& U, const D& d_start,
                               const D& d_mid, const D& d_end, double h) {
  // Decoupled channels: a(x) and b(x) do not depend on (xa, xb), so a + b U is the same at
  // all four stages; xa' = xb + F11 d does not depend on xa.
  const T c = m.a + m.b * U;
  const T k1a = xb + m.F11 * d_start;
  const T k1b = c + m.F21 * d_start;
  const T k2a = (xb + (h / 2.0) * k1b) + m.F11 * d_mid;
  const T k2b = c + m.F21 * d_mid;
  const T k3a = (xb + (h / 2.0) * k2b) + m.F11 * d_mid;
  const T k3b = c + m.F21 * d_mid;
  const T k4a = (xb + h * k3b) + m.F11 * d_end;
  const T k4b = c + m.F21 * d_end;
  xa = xa + (h / 6.0) * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
  xb = xb + (h / 6.0) * (k1b + 2.0 * k2b + 2.0 * k3b + k4b);
}

}  // namespace dobtc
