#pragma once
/// \file simulation.hpp
/// The settings of a sampled-data simulation (SPEC 5, problem section [simulation]) and the
/// fixed part of a closed loop that every rollout of a batch shares.

#include <array>
#include <cmath>
#include <optional>

#include "dobtc/controller.hpp"
#include "dobtc/model.hpp"
#include "dobtc/quadrature.hpp"
#include "dobtc/reference.hpp"
#include "dobtc/sensors.hpp"

namespace dobtc {

/// N = round(T/h) above this is taken for a typo (and keeps std::lround far from overflow):
/// 1e9 samples is about an hour per rollout at the kernel's speed.
constexpr double kMaxRolloutSteps = 1e9;

struct SimulationOptions {
  double h = 1e-4;                              ///< sample period [s], > 0
  double T = 10.0;                              ///< horizon [s], >= h
  Quadrature quadrature = Quadrature::kSimpson;
  int window = 1000;                            ///< simpson-window intervals (even)
  SwitchFunction switch_function = SwitchFunction::kSgn;
  double phi = 0.01;                            ///< boundary layer [units of zeta], > 0

  /// N = round(T/h) samples, k = 0..N-1.
  long Steps() const { return std::lround(T / h); }
  QuadratureRule Rule() const { return {quadrature, window, h}; }
  SwitchRule Switch() const { return {switch_function, phi}; }
};

/// Everything of a closed loop that is not a gain or a disturbance.
struct LoopSetup {
  ChannelModel model;
  Reference reference;
  SimulationOptions sim;
  SensorSpec sensors;  ///< SPEC 11; inactive (the default): the loop reads the true state
};

/// The closed loop of one decoupled channel (SPEC 8 [channel], or SPEC 10's [vehicle.<ch>]):
/// MakeChannelModel(params, channel, F), whose F+ a stated `Fplus` replaces (fplus_stated: check
/// C5 reports it; absent, the pseudo-inverse of F), with `reference`, `sim` and `sensors`
/// (SPEC 11). The one formula of a channel problem's Setup() and a vehicle's ChannelSetup(c).
LoopSetup MakeLoopSetup(const QuadrotorParameters& params, Channel channel,
                        const std::array<double, 2>& F,
                        const std::optional<std::array<double, 2>>& Fplus,
                        const Reference& reference, const SimulationOptions& sim,
                        const SensorSpec& sensors);

}  // namespace dobtc
