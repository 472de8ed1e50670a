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

/// eq. (14)/(31)/(38)/(46).
template <typename T>
DOBTC_INLINE ControlOutput<T> SlidingModeControl(const ChannelModel& m, const T& xa, const T& xb,
                                                const ReferenceSample& r, const T& dhat,
                                                const GainsT<T>& g, const T& eta,
                                                const SwitchRule& rule) {
  const T xi1 = xa - r.r;
  const T xi2 = xb - r.rd;
  const T zeta = g.delta1 * xi1 + g.delta2 * xi2;
  const T bracket = g.delta1 * xi2 + g.delta2 * (m.a - r.rdd) + eta * dhat + g.K * zeta +
                    g.L * Switching(zeta, rule);
  return {-bracket / (m.b * g.delta2), zeta};
}

}  // namespace dobtc
