#include "dobtc/vehicle_stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dobtc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

bool VehicleStabilityReport::AllHold() const {
  for (const StabilityReport& r : channel)
    if (!r.AllHold()) return false;
  return c6.holds;
}

namespace {

/// C6 from what the rollouts showed: the first diverged one (its index and time), else the
/// largest attitude.
struct AttitudeSeen {
  std::size_t rollouts = 0;
  bool diverged = false;
  std::size_t diverged_index = 0;
  double diverged_at = 0.0;
  double worst = 0.0;
  void Add(std::size_t i, const VehicleMetrics& m) {
    ++rollouts;
    if (diverged) return;
    if (m.diverged) {
      diverged = true;
      diverged_index = i;
      diverged_at = m.diverged_at;
      return;
    }
    worst = std::max({worst, m.roll_max_abs, m.pitch_max_abs});
  }
  Criterion Result(const VehicleCase& problem) const {
    using A = CriterionDetail::Attitude;
    Criterion c;
    c.id = CriterionId::kC6;
    const std::size_t P = problem.plants.size();
    CriterionDetail& d = c.detail;
    d.plants = P;
    d.rollouts = rollouts;
    d.T = problem.setup.sim.T;
    d.rotors = problem.setup.rotors;
    if (diverged) {
      c.value = kInf;
      c.margin = -kInf;
      c.holds = false;
      d.attitude = A::kVehicleDiverged;
      const std::size_t R = problem.Draws();  // rollout ((s P) + p) R + r
      d.diverged_scenario = diverged_index / (P * R);
      d.diverged_plant = (diverged_index / R) % P;
      d.diverged_at = diverged_at;
      return c;
    }
    c.value = worst;
    c.margin = kAttitudeBound - worst;
    c.holds = c.margin > 0.0;
    d.attitude = A::kVehicleSimulated;
    return c;
  }
};

}  // namespace

Criterion VehicleAttitudeCriterion(const std::vector<VehicleMetrics>& rollouts,
                                   const VehicleCase& problem) {
  AttitudeSeen seen;
  for (std::size_t i = 0; i < rollouts.size(); ++i) seen.Add(i, rollouts[i]);
  return seen.Result(problem);
}

VehicleStabilityReport CheckVehicle(const VehicleCase& problem, const VehicleGains& gains,
                                    int threads, const VehicleLaneRunner& run) {
  VehicleStabilityReport r;
  for (int c = 0; c < kVehicleChannels; ++c)
    r.channel[c] = CheckGains(problem.ChannelSetup(c), gains.channel[c]);
  // Streamed: a Monte Carlo check of a million rollouts holds one chunk's metrics at a time.
  AttitudeSeen seen;
  VehicleDrawAccumulator draws;
  ForEachVehicleRollout(problem, {gains}, threads, [&](std::size_t i, const VehicleMetrics& m) {
    seen.Add(i, m);
    draws.Add(m);
  }, kRolloutChunk, run);
  r.c6 = seen.Result(problem);
  r.draws = draws.Result();
  return r;
}

}  // namespace dobtc
