#pragma once
/// \file problem.hpp
/// Problem files (SPEC 8): a TOML description of one channel's closed loop, its scenario batch,
/// its baseline gains, and what `tune` searches and minimises. Parsing is strict: unknown keys,
/// wrong types and out-of-range values throw InputError naming the file, the line and the key.
/// Defaults are the paper's.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <string>
#include <utility>
#include <vector>

#include "dobtc/disturbance.hpp"
#include "dobtc/gains.hpp"
#include "dobtc/metrics.hpp"
#include "dobtc/model.hpp"
#include "dobtc/reference.hpp"
#include "dobtc/sensors.hpp"
#include "dobtc/simulation.hpp"

namespace dobtc {

/// `[search] constraints`: which stability criteria (SPEC 7) `tune` enforces; D1 and D2 always.
enum class ConstraintSet { kPaper, kHurwitz, kNone };  // paper: C1-C4; hurwitz: C1, C4
enum class Aggregate { kMean, kMax };
enum class Normalize { kNone, kBaseline };

/// A search box [lo, hi] of one gain.
struct Box {
  double lo = 0.0, hi = 0.0;
};

/// `[search]`: the boxes `tune` varies; a gain without a box stays at the baseline.
struct SearchSpace {
  std::optional<Box> delta1, delta2, K, L;
  std::vector<std::optional<Box>> Gamma;  ///< size q + 1 when given, else empty
  ConstraintSet constraints = ConstraintSet::kPaper;
};

/// A hard limit on a metric: none, a number, or the baseline's value in each scenario.
struct Limit {
  enum class Kind { kNone, kValue, kBaseline };
  Kind kind = Kind::kNone;
  double value = 0.0;
};

/// `[objective]`: weighted sum of SPEC 6 metrics per rollout, aggregated over the scenarios.
struct Objective {
  std::vector<std::pair<MetricId, double>> weights{{MetricId::kITAE, 1.0}, {MetricId::kEstRms, 1.0}};
  Aggregate aggregate = Aggregate::kMean;
  Normalize normalize = Normalize::kNone;
  Limit u_max_limit;
  Limit tv_limit;
};

struct Problem {
  std::string name;  ///< `name`, or the file's stem
  std::string path;  ///< the file it came from
  QuadrotorParameters params;
  Channel channel = Channel::kRoll;
  std::array<double, 2> F{4.0, 6.0};
  /// `[channel] Fplus`: an F+ stated by the user (e.g. the paper's printed [1.6, 0.8]); the
  /// observer then uses it and `check` C5 reports it. Absent: the pseudo-inverse of F.
  std::optional<std::array<double, 2>> Fplus;
  Reference reference = Reference::Step(0.4);
  SimulationOptions sim;
  std::vector<ScenarioSpec> scenario_specs;
  std::vector<Disturbance> scenarios;  ///< the specs expanded (SampleScenarios), in order
  Gains baseline;
  SearchSpace search;
  Objective objective;
  SensorSpec sensors;  ///< [sensors] (SPEC 11); inactive without the table
  NoiseDraws noise;    ///< [sensors] count, seed

  /// The closed loop this problem simulates (model with F+ as above, reference, options,
  /// sensors): MakeLoopSetup (simulation.hpp), as a vehicle channel's ChannelSetup.
  LoopSetup Setup() const;
  /// The noise draws' keys, r = 0..noise.count-1 (NoiseDrawKey); one key without sensors.
  std::vector<std::uint64_t> NoiseKeys() const;
  /// Noise draws per scenario: noise.count with active sensors, else 1.
  std::size_t Draws() const { return sensors.Active() ? static_cast<std::size_t>(noise.count) : 1; }
  /// Rollouts one evaluation runs: scenarios x noise draws, rollout i = s Draws() + r.
  std::size_t RolloutCount() const { return scenarios.size() * Draws(); }
};

/// Reads (at most 4 MiB) and validates a problem file. Throws InputError ("file:line: [section]
/// key: what"). `text`, if given, receives the file's content (tune hashes it for its journal).
Problem LoadProblem(const std::string& path, std::string* text = nullptr);
/// Same, from text; `source` names it in messages.
Problem ParseProblem(const std::string& toml_text, const std::string& source);

std::string_view ToString(ConstraintSet c);
std::string_view ToString(Aggregate a);
std::string_view ToString(Normalize n);

}  // namespace dobtc
