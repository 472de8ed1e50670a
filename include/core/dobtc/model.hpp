#pragma once
/// \file model.hpp
/// The quadrotor plant (SPEC 1; paper eq. 1 and the decoupled channels eq. 11, 27, 34, 42).
///
/// Each channel is a 2-state system with position-like state xa and rate xb:
///   xa' = xb + F11 d,   xb' = a(x) + b(x) U + F21 d.
/// In decoupled mode (the paper's simulations) the other channels' states are 0 and
/// Omega_r = 0, so the coupling terms vanish: a = 0 and b = l_c for roll/pitch/yaw, a = g and
/// b = -cos(x1)cos(x3)/m = -1/m for altitude.

#include <array>

#include "dobtc/enums.hpp"

namespace dobtc {

/// Physical parameters (paper section IV, Table 1). SI units.
struct QuadrotorParameters {
  double m = 0.468;          ///< mass [kg]
  double g = 9.81;           ///< gravity [m/s^2]; the paper prints 9.91, a misprint (SPEC 1)
  double l = 0.225;          ///< arm length [m]
  double Ixx = 4.856e-3;     ///< roll inertia [kg m^2]
  double Iyy = 4.856e-3;     ///< pitch inertia [kg m^2]
  double Izz = 8.801e-3;     ///< yaw inertia [kg m^2]
  double Jr = 3.357e-5;      ///< rotor inertia [kg m^2]
  double k_thrust = 2.980e-6;  ///< thrust coefficient (not used by the decoupled channels)
  double b_drag = 1.140e-7;    ///< drag coefficient (not used by the decoupled channels)

  // Derived constants (SPEC 1), as printed.
  double k1phi() const { return (Iyy - Izz) / Ixx; }
  double k2phi() const { return Jr / Ixx; }
  double k1theta() const { return (Izz - Ixx) / Iyy; }
  double k2theta() const { return Jr / Iyy; }
  double k1psi() const { return (Ixx - Iyy) / Izz; }
  double l_phi() const { return l / Ixx; }
  double l_theta() const { return l / Iyy; }
  double l_psi() const { return l / Izz; }
};

/// Moore-Penrose pseudo-inverse of a column vector: F+ = F^T / (F^T F) (SPEC 1, eq. 54).
std::array<double, 2> PseudoInverse(const std::array<double, 2>& F);

/// One decoupled channel: xb' = a + b U + F21 d, xa' = xb + F11 d. Immutable during a rollout.
struct ChannelModel {
  Channel channel = Channel::kRoll;
  double a = 0.0;    ///< drift term a(x) at the decoupled operating point
  double b = 0.0;    ///< input gain b(x) at the decoupled operating point
  double F11 = 4.0;  ///< disturbance input into xa'
  double F21 = 6.0;  ///< disturbance input into xb'
  double Fp1 = 0.0;  ///< F+ first entry (pseudo-inverse unless overridden)
  double Fp2 = 0.0;  ///< F+ second entry
  bool fplus_stated = false;  ///< F+ given by the user (`[channel] Fplus`), not computed
};

/// The decoupled channel model of `params` for `channel` with disturbance vector `F`.
/// F+ is the true pseudo-inverse of F. Throws std::invalid_argument if F = 0 or b = 0.
ChannelModel MakeChannelModel(const QuadrotorParameters& params, Channel channel,
                              const std::array<double, 2>& F);

}  // namespace dobtc
