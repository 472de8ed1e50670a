#include "dobtc/vehicle_runs.hpp"

#include "dobtc/stability.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace dobtc {
namespace {

/// Rollout i of SimulateVehicleProblem's order: gain set g, scenario s, plant p, draw r at
/// ((g S + s) P + p) R + r.
VehicleLane LaneOf(std::size_t i, std::size_t S, std::size_t P,
                   const std::vector<std::uint64_t>& keys) {
  const std::size_t R = keys.size();
  const std::size_t r = i % R, p = (i / R) % P, s = (i / (R * P)) % S, g = i / (R * P * S);
  return {static_cast<int>(p), static_cast<int>(g), static_cast<int>(s), keys[r]};
}

}  // namespace

std::vector<VehicleLane> VehicleProblemLanes(const VehicleCase& problem, std::size_t gains) {
  const std::size_t S = problem.scenarios.size(), P = problem.plants.size();
  const std::vector<std::uint64_t> keys = problem.NoiseKeys();
  std::vector<VehicleLane> lanes;
  const std::size_t total = gains * S * P * keys.size();  // S P R <= the cap (parser)
  lanes.reserve(total);
  for (std::size_t i = 0; i < total; ++i) lanes.push_back(LaneOf(i, S, P, keys));
  return lanes;
}

std::vector<VehicleMetrics> SimulateVehicleProblem(const VehicleCase& problem,
                                                   const std::vector<VehicleGains>& gains,
                                                   int threads) {
  return SimulateVehicleLanes(problem.setup, problem.plants, gains, problem.scenarios,
                              VehicleProblemLanes(problem, gains.size()),
                              BatchOptions{threads, false});
}

void ForEachVehicleRollout(const VehicleCase& problem, const std::vector<VehicleGains>& gains,
                           int threads,
                           const std::function<void(std::size_t, const VehicleMetrics&)>& visit,
                           std::size_t chunk, const VehicleLaneRunner& run) {
  const std::size_t S = problem.scenarios.size(), P = problem.plants.size();
  const std::vector<std::uint64_t> keys = problem.NoiseKeys();
  const std::size_t total = gains.size() * S * P * keys.size();
  chunk = std::max<std::size_t>(1, chunk);
  std::vector<VehicleLane> lanes;
  lanes.reserve(std::min(chunk, total));
  for (std::size_t first = 0; first < total; first += chunk) {
    lanes.clear();
    for (std::size_t i = first; i < std::min(total, first + chunk); ++i)
      lanes.push_back(LaneOf(i, S, P, keys));
    // The batch kernel's lanes are bit-identical whatever their packing: the same numbers as
    // one call over all of them.
    const std::vector<VehicleMetrics> m =
        run ? run(gains, lanes)
            : SimulateVehicleLanes(problem.setup, problem.plants, gains, problem.scenarios, lanes,
                                   BatchOptions{threads, false});
    for (std::size_t k = 0; k < m.size(); ++k) visit(first + k, m[k]);
  }
}

VehicleMetrics SimulateVehicleTrajectory(const VehicleCase& problem, const VehicleGains& gains,
                                         std::size_t scenario, std::size_t plant,
                                         std::size_t noise, long stride,
                                         std::vector<VehicleTrajectoryPoint>* trajectory) {
  VehicleRolloutOptions options;
  if (trajectory)
    options.trajectory = [trajectory](const VehicleTrajectoryPoint& p) {
      trajectory->push_back(p);
    };
  options.trajectory_stride = stride;
  options.noise_key = problem.NoiseKeys().at(noise);
  return SimulateVehicle(problem.setup, problem.plants.at(plant), gains,
                         problem.scenarios.at(scenario), options);
}

bool HoldsC6(const VehicleMetrics& m) {
  return !m.diverged && m.roll_max_abs < kAttitudeBound && m.pitch_max_abs < kAttitudeBound;
}

void VehicleDrawAccumulator::Add(const VehicleMetrics& m) {
  VehicleDrawSummary& s = s_;
  ++s.rollouts;
  s.c6_broken += HoldsC6(m) ? 0 : 1;
  if (m.diverged) {
    ++s.diverged;
    return;
  }
  ++finite_;
  for (int c = 0; c < kVehicleChannels; ++c)
    for (const MetricInfo& info : kMetrics) {
      const double v = m.channel[c].*info.value;
      s.mean[c].*info.value += v;
      s.worst[c].*info.value = std::max(s.worst[c].*info.value, v);
    }
  s.rotor_sat_mean += m.rotor_sat_frac;
  s.rotor_sat_worst = std::max(s.rotor_sat_worst, m.rotor_sat_frac);
  s.omega_peak_mean += m.omega_peak;
  s.omega_peak_worst = std::max(s.omega_peak_worst, m.omega_peak);
  s.attitude_worst = std::max({s.attitude_worst, m.roll_max_abs, m.pitch_max_abs});
}

VehicleDrawSummary VehicleDrawAccumulator::Result() const {
  VehicleDrawSummary s = s_;
  if (finite_ > 0) {
    const double n = static_cast<double>(finite_);
    for (Metrics& mean : s.mean)
      for (const MetricInfo& info : kMetrics) mean.*info.value /= n;
    s.rotor_sat_mean /= n;
    s.omega_peak_mean /= n;
  }
  return s;
}

VehicleDrawSummary SummariseDraws(const std::vector<VehicleMetrics>& rollouts) {
  VehicleDrawAccumulator a;
  for (const VehicleMetrics& m : rollouts) a.Add(m);
  return a.Result();
}

}  // namespace dobtc
