#pragma once
/// \file rollout.hpp
/// One closed-loop rollout on the scalar path (T = double): the reference implementation of
/// SPEC 5-6 that the batch kernel reproduces bit for bit.

#include <vector>

#include "dobtc/disturbance.hpp"
#include "dobtc/gains.hpp"
#include "dobtc/metrics.hpp"
#include "dobtc/simulation.hpp"

namespace dobtc {

/// One row of a recorded trajectory (the CSV of `simulate --trajectory`).
struct TrajectoryPoint {
  double t, r, xa, xb, U, d, dhat, zeta;
};

struct RolloutOptions {
  std::vector<TrajectoryPoint>* trajectory = nullptr;  ///< if set, filled with samples
  long trajectory_stride = 1;                          ///< keep every stride-th sample
};

/// Simulates `gains` against `disturbance` and returns the SPEC 6 metrics.
/// Throws std::invalid_argument if the gains' order is outside 0..kMaxObserverOrder.
Metrics SimulateRollout(const LoopSetup& setup, const Gains& gains, const Disturbance& disturbance,
                        const RolloutOptions& options = {});

/// The same rollout without validation or allocation, for callers that validated the inputs
/// (ValidateRolloutInputs) and own the simpson-window ring of q * sim.Rule().RingSize()
/// entries (null when that is 0). Never throws: the batch kernel calls it in parallel regions.
Metrics SimulateRolloutInto(const LoopSetup& setup, const Gains& gains,
                            const Disturbance& disturbance, double* ring) noexcept;

/// Checks the simulation options (h > 0, T >= h, N <= kMaxRolloutSteps, window even in
/// 2..kMaxWindowIntervals, phi > 0) and the gains'
/// order; throws std::invalid_argument naming the field.
void ValidateRolloutInputs(const LoopSetup& setup, const Gains& gains);

}  // namespace dobtc
