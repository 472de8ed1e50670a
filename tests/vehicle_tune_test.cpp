// Vehicle tuning (SPEC 10 `tune`): the vehicle objective (the baseline scores the sum of every
// channel's weights under baseline normalisation; constraints named per channel; unsearched
// channels contribute no criteria), the design search keeping unlisted channels' gains, the
// same result on 1 and 2 threads, and --gains-from starting from per-channel tune directories.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dobtc/tuner.hpp"
#include "dobtc/vehicle_objective.hpp"
#include "dobtc/vehicle_problem.hpp"
#include "support/cli_runner.hpp"
#include "support/small_vehicle.hpp"
#include "support/temp_dir.hpp"

namespace dobtc {
namespace {

using testing::SmallVehicle;

TEST(VehicleObjective, BaselineScoresTheSumOfEveryChannelsWeights) {
  const VehicleProblem p = ParseVehicleProblem(SmallVehicle("[objective]\nITAE = 2\n"
                                                            "[objective.yaw]\nISE = 1\n"),
                                               "tiny.toml");
  const VehicleObjectiveEvaluator ev(p, p.baseline, 2);
  // roll, pitch, altitude: ITAE weight 2; yaw: its own ISE weight 1. Each normalised by itself.
  EXPECT_NEAR(ev.Baseline().cost, 2.0 + 2.0 + 1.0 + 2.0, 1e-12);
  EXPECT_TRUE(ev.Baseline().feasible);
  EXPECT_EQ(ev.LanesPerEvaluation(), 4);  // 2 scenarios x 2 plants
  EXPECT_EQ(ev.Baseline().metrics.size(), 16u);
  const std::vector<std::string>& names = ev.ConstraintNames();
  EXPECT_EQ(names.front(), "roll.C1");
  EXPECT_NE(std::find(names.begin(), names.end(), "altitude.D2"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "pitch.C1"), names.end());  // not searched
  EXPECT_EQ(names.back(), "no_divergence");
  EXPECT_EQ(names[names.size() - 2], "vehicle.C6");
}

TEST(VehicleObjective, RotorSatLimitOfZeroIsAConstraint) {
  const VehicleProblem p =
      ParseVehicleProblem(SmallVehicle("[objective]\nrotor_sat_limit = 0.0\n"), "tiny.toml");
  const VehicleObjectiveEvaluator ev(p, p.baseline, 1);
  const auto& names = ev.ConstraintNames();
  ASSERT_NE(std::find(names.begin(), names.end(), "rotor_sat_limit"), names.end());
  // Whether the baseline saturates decides feasibility: feasible iff no rollout saturated.
  bool saturated = false;
  for (const VehicleMetrics& m : ev.BaselineRollouts()) saturated |= m.rotor_sat_frac > 0.0;
  EXPECT_EQ(ev.Baseline().feasible, !saturated);
}

TEST(VehicleTune, SearchesOnlyListedChannelsAndIsThreadIndependent) {
  const VehicleProblem p = ParseVehicleProblem(SmallVehicle(), "tiny.toml");
  const SearchSpace01 space = VehicleSearchSpace(p, p.baseline);
  EXPECT_EQ(space.Dimension(), 10);  // roll and altitude: K, L, Gamma0..2
  EXPECT_EQ(space.Parameters().front().name, "roll.K");
  TuneSummary runs[2];
  for (int t = 0; t < 2; ++t) {
    const VehicleObjectiveEvaluator ev(p, p.baseline, t + 1);
    TuneOptions opt;
    opt.algorithm = Algorithm::kRandom;
    opt.budget = 24;
    opt.seed = 7;
    opt.threads = t + 1;
    runs[t] = TuneDesign(ev, space, opt);
  }
  ASSERT_EQ(runs[0].best.design.size(), 4u);
  EXPECT_EQ(runs[0].best.design, runs[1].best.design);
  EXPECT_EQ(runs[0].best.cost, runs[1].best.cost);
  for (const HistoryRow& r : runs[0].history) {
    EXPECT_EQ(r.design[1], p.baseline.channel[1]);  // pitch and yaw are not searched
    EXPECT_EQ(r.design[2], p.baseline.channel[2]);
  }
  EXPECT_LE(runs[0].best.cost, runs[0].baseline.cost);
}

using testing::ReadFile;

TEST(VehicleTuneCli, WritesTheVehicleGainsFormAndStartsFromChannelRuns) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dobtc-vehicle-tune-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream(dir / "tiny.toml") << SmallVehicle();
  }
  // A per-channel tune directory for roll (its summary.json names the channel).
  fs::create_directories(dir / "roll");
  std::ofstream(dir / "roll" / "gains.json")
      << R"({"delta1": 4.0, "delta2": 0.5, "K": 7.5, "L": 0.6, "Gamma": [310.0, 5.0, 1.0]})";
  std::ofstream(dir / "roll" / "summary.json") << R"({"channel": "roll"})";

  const auto r = testing::RunCli("tune " + (dir / "tiny.toml").string() +
                                 " --algorithm random --budget 12 --quiet --out " +
                                 (dir / "out").string() + " --gains-from " + (dir / "roll").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json g = nlohmann::json::parse(ReadFile((dir / "out" / "gains.json").string()));
  for (const char* c : {"roll", "pitch", "yaw", "altitude"}) EXPECT_TRUE(g.contains(c)) << c;
  EXPECT_EQ(g["pitch"]["K"], 6.0);  // not searched: kept
  const nlohmann::json s = nlohmann::json::parse(ReadFile((dir / "out" / "summary.json").string()));
  EXPECT_EQ(s["kind"], "vehicle");
  EXPECT_EQ(s["gains_from"][0], (dir / "roll").string());
  EXPECT_EQ(s["rollouts_per_evaluation"], 4);
  const std::string history = ReadFile((dir / "out" / "history.csv").string());
  EXPECT_NE(history.find("warm-start"), std::string::npos);   // the --gains-from design
  EXPECT_NE(history.find(",7.5,0.6,310 5 1"), std::string::npos) << history;
  // The tuned gains read back with --gains.
  const auto sim = testing::RunCli("simulate " + (dir / "tiny.toml").string() + " --gains " +
                                   (dir / "out" / "gains.json").string());
  EXPECT_EQ(sim.status, 0) << sim.output;
  // Two sources for one channel: bad input.
  const auto twice = testing::RunCli("tune " + (dir / "tiny.toml").string() +
                                     " --budget 3 --quiet --out " + (dir / "o2").string() +
                                     " --gains-from " + (dir / "roll").string() + " " +
                                     (dir / "roll").string());
  EXPECT_EQ(twice.status, 2) << twice.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dobtc
