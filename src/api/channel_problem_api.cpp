// A channel problem (SPEC 8) behind ProblemApi: the same calls as dobtc simulate and check.

#include <cstdint>

#include "problem_kinds.hpp"
#include "terminal_tables.hpp"
#include "trajectory_csv.hpp"
#include "dobtc/atomic_file.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/batch.hpp"
#include "dobtc/check_report.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/objective.hpp"
#include "dobtc/rollout.hpp"
#include "dobtc/rollout_farm.hpp"
#include "dobtc/simulate_json.hpp"
#include "dobtc/stability.hpp"

namespace dobtc::api_internal {
namespace {

class ChannelProblemApi : public ProblemApi {
 public:
  ChannelProblemApi(std::string path, std::string text, Problem problem)
      : ProblemApi(std::move(path), std::move(text), AnyProblem(problem)),
        p_(std::move(problem)) {}

  std::string Kind() const override { return "channel"; }
  std::string Name() const override { return p_.name; }
  nlohmann::ordered_json BaselineJson() const override { return GainsToOrderedJson(p_.baseline); }
  nlohmann::ordered_json ScenariosJson() const override {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const Disturbance& d : p_.scenarios)
      out.push_back({{"family", std::string(ToString(d.family))},
                     {"parameters", DisturbanceToJson(d)}});
    return out;
  }

  nlohmann::ordered_json Simulate(const nlohmann::json& gains, int threads) const override {
    const Gains g = GainsOf(gains);
    return ChannelSimulateJson(p_, g, Rollouts(g, threads));
  }

  RunOutcome SimulateToFiles(const SimulateFiles& f, int threads) const override {
    const TrajectoryRequest& w = f.which;
    CheckIndex(w.plant, 1, "--plant", "only vehicle problems have plant draws");
    const Gains g = f.gains.empty() ? p_.baseline : LoadGainsFile(f.gains);
    CheckIndex(w.scenario, p_.scenarios.size(), "--scenario");
    const std::vector<std::uint64_t> keys = p_.NoiseKeys();
    CheckIndex(w.noise, keys.size(), "--noise",
               p_.sensors.Active() ? "" : "only problems with [sensors] have noise draws");
    CheckSimulateOutputs(f.json, f.trajectory, p_.sim.Steps(), w.stride);
    const std::vector<Metrics> metrics = Rollouts(g, threads);
    if (!f.trajectory.empty())
      WriteOutput(f.trajectory, ChannelTrajectoryCsv(RecordPoints(g, w), p_.sensors.Active()));
    if (!f.json.empty()) WriteOutput(f.json, ChannelSimulateJson(p_, g, metrics).dump(2) + "\n");
    RunOutcome out;
    if (f.json != "-") out.text = MetricsTable(p_, metrics);
    for (const Metrics& m : metrics) out.ok = out.ok && !m.diverged;
    return out;
  }

  Trajectory Record(const nlohmann::json& gains, const TrajectoryRequest& w) const override {
    const Gains g = GainsOf(gains);
    CheckIndex(w.scenario, p_.scenarios.size(), "scenario");
    CheckIndex(w.plant, 1, "plant", "only vehicle problems have plant draws");
    CheckIndex(w.noise, p_.NoiseKeys().size(), "noise",
               p_.sensors.Active() ? "" : "only problems with [sensors] have noise draws");
    if (w.stride < 1) throw InputError("stride", 0, "", "must be >= 1");
    const std::vector<TrajectoryPoint> traj = RecordPoints(g, w);
    // simulate --trajectory's columns (t,r,xa,xb,U,d,dhat,zeta; with sensors ya, yb).
    Trajectory out;
    out.rows = traj.size();
    auto column = [&](const char* name, double TrajectoryPoint::*member) {
      TrajectoryColumn c{name, 1, {}};
      c.values.reserve(traj.size());
      for (const TrajectoryPoint& q : traj) c.values.push_back(q.*member);
      out.columns.push_back(std::move(c));
    };
    column("t", &TrajectoryPoint::t);
    column("r", &TrajectoryPoint::r);
    column("xa", &TrajectoryPoint::xa);
    column("xb", &TrajectoryPoint::xb);
    column("U", &TrajectoryPoint::U);
    column("d", &TrajectoryPoint::d);
    column("dhat", &TrajectoryPoint::dhat);
    column("zeta", &TrajectoryPoint::zeta);
    if (p_.sensors.Active()) {
      column("ya", &TrajectoryPoint::ya);
      column("yb", &TrajectoryPoint::yb);
    }
    return out;
  }

  CheckOutcome CheckReport(const nlohmann::json& gains, int threads) const override {
    auto c = std::make_shared<CheckedProblem>(CheckedProblem{p_, GainsOf(gains), {}});
    c->report = CheckStability(p_.Setup(), p_.scenarios, c->gains, threads, p_.NoiseKeys());
    CheckOutcome out;
    out.text = CheckTable(*c);
    out.ok = c->report.AllHold();
    out.json = CheckJson(*c);
    out.channel = std::move(c);
    return out;
  }

  nlohmann::json ReadGainsFile(const std::string& path) const override {
    nlohmann::json j = LoadJsonFile(path, "gains file");
    GainsFromJson(j, path);  // checked here, so that errors name the file
    return j;
  }

 protected:
  Design DesignOf(const nlohmann::json& gains, nlohmann::ordered_json* form) const override {
    const Gains g = GainsOf(gains);
    *form = GainsToOrderedJson(g);
    return {g};
  }
  std::unique_ptr<PointEvaluator> Objective(int threads) const override {
    return std::make_unique<ObjectiveEvaluator>(p_, threads);
  }

 private:
  Gains GainsOf(const nlohmann::json& j) const {
    return j.is_null() ? p_.baseline : GainsFromJson(j, "gains");
  }
  /// Every rollout (scenario s, noise draw r at s R + r) through the farm, as dobtc simulate
  /// (rollout_farm.hpp: the same bits on any number of ranks and threads).
  std::vector<Metrics> Rollouts(const Gains& g, int threads) const {
    const ChannelFarm farm(p_.Setup(), p_.scenarios, threads);
    return farm.Run({g}, BatchLanes(1, p_.scenarios.size(), p_.NoiseKeys()));
  }
  /// The rollout `w` names, every w.stride-th sample recorded (indices checked by the caller).
  std::vector<TrajectoryPoint> RecordPoints(const Gains& g, const TrajectoryRequest& w) const {
    std::vector<TrajectoryPoint> traj;
    RolloutOptions opt;
    opt.trajectory = &traj;
    opt.trajectory_stride = w.stride;
    opt.noise_key = p_.NoiseKeys()[static_cast<std::size_t>(w.noise)];
    SimulateRollout(p_.Setup(), g, p_.scenarios[static_cast<std::size_t>(w.scenario)], opt);
    return traj;
  }
  Problem p_;
};

}  // namespace

std::unique_ptr<ProblemApi> MakeChannelProblemApi(std::string path, std::string text,
                                                  Problem problem) {
  return std::make_unique<ChannelProblemApi>(std::move(path), std::move(text), std::move(problem));
}

}  // namespace dobtc::api_internal
