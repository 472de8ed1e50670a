#pragma once
/// \file vehicle_problem.hpp
/// Vehicle problem files (SPEC 10): the four channels of eq. (1) at once on a plant that may
/// differ from the controller's model, with rotor limits and a parameter-uncertainty draw.
/// Parsed as strictly as channel problems (problem.hpp, the same readers): unknown keys, wrong
/// types and out-of-range values throw InputError "file:line: [section] key: what".
///
///   name = "..."                 optional; defaults to the file's stem
///   [model]                      what the controllers, observers and allocation believe:
///                                m g l Ixx Iyy Izz Jr k_thrust b_drag (section 1, > 0; Jr >= 0),
///                                omega_max (> 0, rad/s, default 1000), motor_tau (>= 0, s)
///   [plant]                      the simulated vehicle, same keys, each defaulting to [model]'s
///   [simulation]                 as SPEC 8
///   [vehicle]  rotors = "mixer" | "none", allocation = "clip" | "priority",
///              observer_input = "command" | "rpm" (SPEC 12)
///   [vehicle.sensors]            count, seed of the noise draws (SPEC 11)
///   [vehicle.<ch>.sensors]       the channel's sensors (SPEC 11 keys, sensors.hpp)
///   [vehicle.<ch>]               ch = roll, pitch, yaw, altitude: all four required;
///                                F, Fplus, reference as SPEC 8 [channel] (default: the paper's step)
///   [vehicle.<ch>.gains]         required, as SPEC 8 [gains]
///   [vehicle.<ch>.search]        optional, as SPEC 8 [search]; a channel without one keeps its
///                                gains in `tune`
///   [[scenario]]                 one vehicle rollout per scenario (times `count`):
///                                <ch> = { family, parameters as numbers or [lo, hi] ranges }
///                                per channel (a channel without one has d = 0), count, seed
///   [objective]                  SPEC 8's keys (normalize defaults to "baseline" here: the
///                                channels' metrics have different units), rotor_sat_limit
///                                (a number in [0, 1] or "baseline"), and [objective.<ch>] with
///                                that channel's own weights, u_max_limit, tv_limit
///   [uncertainty]                relative half-widths of any [plant] key but omega_max (SPEC 10
///                                clips at [model]'s) (m = 0.15: m drawn in
///                                m (1 +- 0.15)); motor_tau absolute (a half-width or [lo, hi]);
///                                count, seed. Every scenario is run on every drawn plant.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "dobtc/problem.hpp"
#include "dobtc/vehicle.hpp"
#include "dobtc/vehicle_case.hpp"

namespace dobtc {

std::string_view ToString(RotorMode r);
std::optional<RotorMode> RotorModeFromString(std::string_view s);

/// `[vehicle] rotors` x `[[scenario]]` expanded: total rollouts (scenarios x plants) above this
/// are taken for a typo, checked before anything is allocated.
constexpr std::int64_t kMaxVehicleRollouts = 1'000'000;

/// `[uncertainty]`: half-widths of the plant parameters. Relative (a fraction of the nominal
/// [plant] value, in [0, 1)) for every key but motor_tau, which is absolute [s].
struct ParameterUncertainty {
  /// (key, half-width) in the order of UncertainKeys(), only the keys given (> 0).
  std::vector<std::pair<std::string, double>> relative;
  std::optional<Range> motor_tau;  ///< absolute range [lo, hi] of the plant's motor_tau
  int count = 1;
  std::uint64_t seed = 1;
};

/// The [plant] keys [uncertainty] can vary, in draw order: the kVehicleParameters rows whose
/// draw is not kNone (all but omega_max, which SPEC 10 takes from [model], the allocation's
/// clip, so a plant draw of it would change nothing).
const std::vector<std::string>& UncertainKeys();

/// Draws `u.count` plants around `nominal`: for each plant, each key of UncertainKeys() with a
/// non-zero width in that order takes nominal (1 + w (2 U - 1)) (motor_tau: lo + (hi - lo) U),
/// U uniform in [0, 1) from one SplitMix64 stream seeded with `u.seed`; a zero width consumes no
/// draw. Deterministic and platform independent.
std::vector<VehicleParameters> DrawPlants(const VehicleParameters& nominal,
                                          const ParameterUncertainty& u);

/// `[objective]` of a vehicle: per channel an SPEC 8 objective (weights, limits; aggregate and
/// normalize are the vehicle's), plus the rotor saturation limit.
struct VehicleObjective {
  std::array<Objective, kVehicleChannels> channel;
  Aggregate aggregate = Aggregate::kMean;
  Normalize normalize = Normalize::kBaseline;
  Limit rotor_sat_limit;  ///< largest rotor_sat_frac allowed in every rollout
};

/// One `[[scenario]]` of a vehicle file, as written (ranges), and its line.
struct VehicleScenarioSpec {
  std::array<std::optional<ScenarioSpec>, kVehicleChannels> channel;
  int count = 1;
  std::uint64_t seed = 1;
  int line = 0;
};

/// Expands a spec into `count` vehicle scenarios. Channel c's ranges are drawn as
/// SampleScenarios does, from its own SplitMix64 stream seeded with the c-th output of
/// SplitMix64(spec.seed), so that two channels with the same ranges draw different values.
std::vector<VehicleScenario> SampleVehicleScenarios(const VehicleScenarioSpec& spec);

/// A vehicle problem file: the rollouts' part (VehicleCase: setup, plants, scenarios, noise
/// draws, what the drivers vehicle_runs.hpp and vehicle_stability.hpp take) and the file's own.
struct VehicleProblem : VehicleCase {
  std::string name;  ///< `name`, or the file's stem
  std::string path;  ///< the file it came from
  VehicleParameters plant;    ///< [plant]: the simulated vehicle (nominal)
  std::optional<ParameterUncertainty> uncertainty;
  std::vector<VehicleScenarioSpec> scenario_specs;  ///< expanded into `scenarios`
  VehicleGains baseline;
  /// [vehicle.<ch>.search]; absent = the channel keeps its gains in `tune`.
  std::array<std::optional<SearchSpace>, kVehicleChannels> search;
  VehicleObjective objective;

  /// Channel c as a SPEC 8 channel problem (the decoupled view `check` uses for C1-C5, D1,
  /// D2, D3 and `tune` for each channel's constraints): the model's parameters, c's F, F+,
  /// reference, simulation, sensors (SPEC 11, with the vehicle's noise draws: channel c's noise
  /// is the same in both), baseline, search and objective; its scenarios are c's disturbance
  /// of each vehicle scenario (d = 0 as a constant 0 where a scenario has none).
  Problem ChannelView(int c) const;
};

/// Reads and validates a vehicle problem file. Throws InputError.
VehicleProblem LoadVehicleProblem(const std::string& path);
VehicleProblem ParseVehicleProblem(const std::string& toml_text, const std::string& source);

/// A problem file of either kind: a vehicle problem is one with a [vehicle] table.
using AnyProblem = std::variant<Problem, VehicleProblem>;
/// `text`, if given, receives the file's content (tune fingerprints it for its journal).
AnyProblem LoadAnyProblem(const std::string& path, std::string* text = nullptr);
AnyProblem ParseAnyProblem(const std::string& toml_text, const std::string& source);

}  // namespace dobtc
