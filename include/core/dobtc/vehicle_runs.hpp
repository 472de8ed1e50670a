#pragma once
/// \file vehicle_runs.hpp
/// The rollouts a vehicle problem asks for (SPEC 10): every gain set x scenario x plant draw,
/// on the vehicle kernel's batch path; one recorded trajectory; and the summary of a Monte
/// Carlo draw over plants (mean, worst, the share that diverged or broke C6). They take the
/// problem's rollout part, a VehicleCase (vehicle_case.hpp; io's VehicleProblem is one).

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "dobtc/vehicle.hpp"
#include "dobtc/vehicle_case.hpp"
#include "dobtc/vehicle_rollout.hpp"

namespace dobtc {

/// Every (gain set g, scenario s, plant p, noise draw r) of `problem`:
/// result[((g * S + s) * P + p) * R + r], with S = problem.scenarios.size(), P =
/// problem.plants.size(), R = problem.Draws() (1 without sensors). Bit-identical for any
/// `threads`.
std::vector<VehicleMetrics> SimulateVehicleProblem(const VehicleCase& problem,
                                                   const std::vector<VehicleGains>& gains,
                                                   int threads);

/// The lanes SimulateVehicleProblem runs for `gains` gain sets, in its order.
std::vector<VehicleLane> VehicleProblemLanes(const VehicleCase& problem, std::size_t gains);

/// Runs lanes of a problem's setup, plants and scenarios with `gains` (SimulateVehicleLanes, or
/// the same spread over the ranks of a run: rollout_farm.hpp); empty: SimulateVehicleLanes.
using VehicleLaneRunner = std::function<std::vector<VehicleMetrics>(
    const std::vector<VehicleGains>& gains, const std::vector<VehicleLane>& lanes)>;

/// Rollouts handed out per call of ForEachVehicleRollout: a chunk's metrics (about 600 bytes a
/// rollout) is all it holds, whatever the number of rollouts.
constexpr std::size_t kRolloutChunk = 1 << 14;
/// The rollouts of SimulateVehicleProblem, in its order, computed `chunk` at a time and handed
/// to `visit(i, metrics)` (i: the index SimulateVehicleProblem's result would have), so that a
/// Monte Carlo run of a million rollouts needs the memory of one chunk. The same numbers. Each
/// chunk runs through `run` (a chunk is one batch of a rollout farm) when it is given.
void ForEachVehicleRollout(const VehicleCase& problem, const std::vector<VehicleGains>& gains,
                           int threads,
                           const std::function<void(std::size_t, const VehicleMetrics&)>& visit,
                           std::size_t chunk = kRolloutChunk, const VehicleLaneRunner& run = {});

/// Simulates scenario `scenario` on plant `plant` with noise draw `noise` (SPEC 11; 0 without
/// sensors) and `gains`, recording every `stride`-th sample into `trajectory`; returns the
/// rollout's metrics.
VehicleMetrics SimulateVehicleTrajectory(const VehicleCase& problem, const VehicleGains& gains,
                                         std::size_t scenario, std::size_t plant,
                                         std::size_t noise, long stride,
                                         std::vector<VehicleTrajectoryPoint>* trajectory);

/// C6 (Assumption 3) on a vehicle rollout: |roll|, |pitch| < pi/2 throughout, not diverged.
bool HoldsC6(const VehicleMetrics& m);

/// Summary of the rollouts of one gain set over scenarios x plants: means and worst values over
/// the rollouts that did not diverge, and how many diverged or broke C6.
struct VehicleDrawSummary {
  long rollouts = 0;
  long diverged = 0;
  long c6_broken = 0;   ///< diverged, or max |roll| or |pitch| >= pi/2
  std::array<Metrics, kVehicleChannels> mean{}, worst{};  ///< worst = largest value
  double rotor_sat_mean = 0, rotor_sat_worst = 0;
  double omega_peak_mean = 0, omega_peak_worst = 0;
  double attitude_worst = 0;  ///< largest max(|roll|, |pitch|) [rad]
};
VehicleDrawSummary SummariseDraws(const std::vector<VehicleMetrics>& rollouts);
/// SummariseDraws one rollout at a time (the same sums in the same order: the same numbers).
class VehicleDrawAccumulator {
 public:
  void Add(const VehicleMetrics& m);
  VehicleDrawSummary Result() const;

 private:
  VehicleDrawSummary s_;
  long finite_ = 0;
};

}  // namespace dobtc
