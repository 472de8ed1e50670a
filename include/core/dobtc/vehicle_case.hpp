#pragma once
/// \file vehicle_case.hpp
/// What the vehicle rollouts (SPEC 10) need of a vehicle problem: its setup, the plants every
/// scenario is run on, the scenarios and the noise draws (SPEC 11), without the file's own
/// parts (name, path, scenario ranges, uncertainty, baseline, search, objective). The vehicle
/// drivers (vehicle_runs.hpp, vehicle_stability.hpp) take one; io's VehicleProblem
/// (vehicle_problem.hpp) is one.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dobtc/sensors.hpp"
#include "dobtc/simulation.hpp"
#include "dobtc/vehicle.hpp"

namespace dobtc {

struct VehicleCase {
  VehicleSetup setup;                      ///< model, rotors, channels, simulation
  std::vector<VehicleParameters> plants;   ///< {[plant]}, or the [uncertainty] draws (SPEC 10)
  std::vector<VehicleScenario> scenarios;  ///< the [[scenario]] specs expanded, in order
  NoiseDraws noise;  ///< [vehicle.sensors] count, seed (SPEC 11: one draw is all four channels')

  /// Noise draws per scenario and plant: noise.count with sensors, else 1.
  std::size_t Draws() const {
    return setup.HasSensors() ? static_cast<std::size_t>(noise.count) : 1;
  }
  /// The noise draws' keys, r = 0..Draws()-1 (NoiseDrawKey).
  std::vector<std::uint64_t> NoiseKeys() const;
  /// Rollouts one evaluation of a gain set runs: scenarios x plants x noise draws.
  std::size_t RolloutCount() const { return scenarios.size() * plants.size() * Draws(); }

  /// Channel c's decoupled closed loop (SPEC 8 with SPEC 10's channel c): the model's
  /// parameters, c's F, F+ and reference, the simulation and c's sensors (SPEC 11), as
  /// MakeLoopSetup builds it (the loop `check` reads C1-C5, D1, D2 from).
  LoopSetup ChannelSetup(int c) const;
};

}  // namespace dobtc
