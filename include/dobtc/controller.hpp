#pragma once
/// \file controller.hpp
/// The sliding-mode tracking law (SPEC 4; eq. 14, 31, 38, 46):
///   xi1 = xa - r,  xi2 = xb - r',  zeta = delta1 xi1 + delta2 xi2  (sliding surface, eq. 12)
///   eta = delta1 F11 + delta2 F21
///   U = -1/(b delta2) [ delta1 xi2 + delta2 (a - r'') + eta dhat + K zeta + L s(zeta) ]
/// With b = l_c, a = 0 this is eq. 14/31/38 (roll/pitch/yaw), with b = -1/m, a = g eq. 46
/// (altitude): U = m/delta2 [ delta1 xi2 + delta2 (g - r'') + ... ]. The printed yaw law (38)
/// has delta1 times the angle error; the derivation needs the rate error xi2 (used here).
/// Closed loop: zeta' = eta (d - dhat) - K zeta - L s(zeta) (the reaching law).

#include "dobtc/enums.hpp"
#include "dobtc/gains.hpp"
#include "dobtc/model.hpp"
#include "dobtc/reference.hpp"
#include "dobtc/scalar.hpp"

namespace dobtc {

struct SwitchRule {
  SwitchFunction kind = SwitchFunction::kSgn;
  double phi = 0.01;  ///< boundary layer of sat / tanh
};

/// s(zeta): sgn (sgn(0) = 0), sat = clamp(zeta/phi, -1, 1), tanh(zeta/phi).
template <typename T>
DOBTC_INLINE T Switching(const T& zeta, const SwitchRule& rule) {
  switch (rule.kind) {
    case SwitchFunction::kSgn: return Sign(zeta);
    case SwitchFunction::kSat: return ClampUnit(zeta / rule.phi);
    case SwitchFunction::kTanh: return Tanh(zeta / rule.phi);
  }
  return Sign(zeta);
}

template <typename T>
struct ControlOutput {
  T U;     ///< control input
  T zeta;  ///< sliding variable
};

/// eq. (14)/(31)/(38)/(46) with the model's a(x), b(x) given: the vehicle (SPEC 10), where the
/// coupling terms and cos x1 cos x3 are those of the sample X_k. A, B: double or T.
template <typename T, typename A, typename B>
DOBTC_INLINE ControlOutput<T> SlidingModeControl(const A& a, const B& b, const T& xa,
                                                const T& xb, const ReferenceSample& r,
                                                const T& dhat, const GainsT<T>& g, const T& eta,
                                                const SwitchRule& rule) {
  const T xi1 = xa - r.r;
  const T xi2 = xb - r.rd;
  const T zeta = g.delta1 * xi1 + g.delta2 * xi2;
  const T bracket = g.delta1 * xi2 + g.delta2 * (a - r.rdd) + eta * dhat + g.K * zeta +
                    g.L * Switching(zeta, rule);
  return {-bracket / (b * g.delta2), zeta};
}

/// eq. (14)/(31)/(38)/(46) on a decoupled channel (a, b constants of the model).
template <typename T>
DOBTC_INLINE ControlOutput<T> SlidingModeControl(const ChannelModel& m, const T& xa, const T& xb,
                                                const ReferenceSample& r, const T& dhat,
                                                const GainsT<T>& g, const T& eta,
                                                const SwitchRule& rule) {
  return SlidingModeControl(m.a, m.b, xa, xb, r, dhat, g, eta, rule);
}

}  // namespace dobtc
