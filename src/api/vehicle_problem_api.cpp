// A vehicle problem (SPEC 10) behind ProblemApi: the same calls as dobtc simulate and check.

#include <cstdio>
#include <optional>

#include "problem_kinds.hpp"
#include "streamed_json.hpp"
#include "terminal_tables.hpp"
#include "trajectory_csv.hpp"
#include "dobtc/atomic_file.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/vehicle_objective.hpp"
#include "dobtc/rollout_farm.hpp"
#include "dobtc/simulate_json.hpp"
#include "dobtc/vehicle_check_json.hpp"
#include "dobtc/vehicle_json.hpp"
#include "dobtc/vehicle_runs.hpp"
#include "dobtc/vehicle_stability.hpp"

namespace dobtc::api_internal {
namespace {

class VehicleProblemApi : public ProblemApi {
 public:
  VehicleProblemApi(std::string path, std::string text, VehicleProblem problem)
      : ProblemApi(std::move(path), std::move(text), AnyProblem(problem)),
        p_(std::move(problem)) {}

  std::string Kind() const override { return "vehicle"; }
  std::string Name() const override { return p_.name; }
  nlohmann::ordered_json BaselineJson() const override { return VehicleGainsToJson(p_.baseline); }
  nlohmann::ordered_json ScenariosJson() const override {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const VehicleScenario& s : p_.scenarios) out.push_back(VehicleScenarioToJson(s));
    return out;
  }

  nlohmann::ordered_json Simulate(const nlohmann::json& gains, int threads) const override {
    const VehicleFarm farm(p_, threads);  // as dobtc simulate: the same bits
    return SimulateVehicleJson(p_, GainsOf(gains), threads, farm.Runner());
  }

  RunOutcome SimulateToFiles(const SimulateFiles& f, int threads) const override {
    const TrajectoryRequest& w = f.which;
    const VehicleGains g = f.gains.empty() ? p_.baseline : GainsOf(ReadGainsFile(f.gains));
    CheckDraws(w, "--");
    CheckSimulateOutputs(f.json, f.trajectory, p_.setup.sim.Steps(), w.stride);
    if (!f.trajectory.empty())
      WriteOutput(f.trajectory, VehicleTrajectoryCsv(RecordPoints(g, w), p_.setup.HasSensors()));

    const bool many = VehicleSimulateHasSummary(p_);  // a Monte Carlo over plant or noise draws
    // The rollouts are streamed: into the summary, into --json element by element, and (one
    // plant, one draw: one table per scenario) kept for the text. Memory: a chunk, not every
    // rollout.
    std::optional<StreamedJson> json;
    nlohmann::ordered_json j;
    if (!f.json.empty()) {
      j = VehicleSimulateJson(p_, g, [](const std::string& name) {
        return nlohmann::ordered_json(StreamedJson::Slot(name));
      });
      json.emplace(f.json);
      if (VehicleSimulateHasPlants(p_)) {
        json->Until(j, "plants");
        for (const VehicleParameters& q : p_.plants) json->Element(VehicleParametersToJson(q));
        json->EndArray();
      }
      json->Until(j, "scenarios");
    }
    VehicleDrawAccumulator draws;
    std::vector<VehicleMetrics> tables;  // one plant, one draw: each scenario's rollout
    // The rollouts, a chunk at a time, each chunk spread over the ranks of an MPI run
    // (rollout_farm.hpp: the same bits, in the same order).
    const VehicleFarm farm(p_, threads);
    ForEachVehicleRollout(p_, {g}, threads, [&](std::size_t i, const VehicleMetrics& m) {
      draws.Add(m);
      if (!many && f.json != "-") tables.push_back(m);
      if (json) json->Element(VehicleRolloutJson(p_, i, m));
    }, kRolloutChunk, farm.Runner());
    const VehicleDrawSummary summary = draws.Result();
    if (json) {
      json->EndArray();
      if (VehicleSimulateHasSummary(p_)) {
        json->Until(j, "summary");
        json->Value(DrawSummaryJson(summary));
      }
      json->Finish();
    }
    RunOutcome out;
    if (f.json != "-") out.text = VehicleSimulateText(p_, tables, summary);
    out.ok = summary.diverged == 0;
    return out;
  }

  Trajectory Record(const nlohmann::json& gains, const TrajectoryRequest& w) const override {
    const VehicleGains g = GainsOf(gains);
    CheckDraws(w, "");
    if (w.stride < 1) throw InputError("stride", 0, "", "must be >= 1");
    const std::vector<VehicleTrajectoryPoint> traj = RecordPoints(g, w);
    // simulate --trajectory's signals: per channel (roll, pitch, yaw, altitude) xa = its angle
    // or h, xb = its rate; per rotor omega, omega_cmd.
    Trajectory out;
    out.rows = traj.size();
    auto column = [&](const char* name, std::size_t width, auto get) {
      TrajectoryColumn c{name, width, {}};
      c.values.reserve(traj.size() * width);
      for (const VehicleTrajectoryPoint& q : traj)
        for (std::size_t i = 0; i < width; ++i) c.values.push_back(get(q, i));
      out.columns.push_back(std::move(c));
    };
    column("t", 1, [](const VehicleTrajectoryPoint& q, std::size_t) { return q.t; });
    column("r", 4, [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.r[i]; });
    column("xa", 4, [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.x[2 * i]; });
    column("xb", 4, [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.x[2 * i + 1]; });
    column("U", 4, [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.U[i]; });
    column("d", 4, [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.d[i]; });
    column("dhat", 4, [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.dhat[i]; });
    column("zeta", 4, [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.zeta[i]; });
    column("omega", 4, [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.omega[i]; });
    column("omega_cmd", 4,
           [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.omega_cmd[i]; });
    column("saturated", 1,
           [](const VehicleTrajectoryPoint& q, std::size_t) { return q.saturated ? 1.0 : 0.0; });
    if (p_.setup.HasSensors()) {
      column("ya", 4, [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.ya[i]; });
      column("yb", 4, [](const VehicleTrajectoryPoint& q, std::size_t i) { return q.yb[i]; });
    }
    return out;
  }

  CheckOutcome CheckReport(const nlohmann::json& gains, int threads) const override {
    const VehicleGains g = GainsOf(gains);
    const VehicleFarm farm(p_, threads);  // C6's rollouts over the ranks, as dobtc check
    const VehicleStabilityReport r = CheckVehicle(p_, g, threads, farm.Runner());
    CheckOutcome out;
    out.text = VehicleCheckTable(p_, g, r);
    out.ok = r.AllHold();
    out.json = VehicleCheckJson(p_, g, r);
    return out;
  }

  nlohmann::json ReadGainsFile(const std::string& gains_file) const override {
    nlohmann::json j = LoadJsonFile(gains_file, "gains file");
    const VehicleGains g = VehicleGainsFromJson(j, gains_file, p_.baseline);
    // A file may give some channels only, or another observer order: it is not refused (the
    // library reads partial files on purpose), but the run says what it then simulates.
    std::string kept;
    for (int c = 0; c < kVehicleChannels; ++c)
      if (!j.contains(VehicleChannelName(c)))
        kept += (kept.empty() ? "" : ", ") + VehicleChannelName(c);
    if (!kept.empty())
      std::fprintf(stderr,
                   "dobtc: note: %s gives no %s gains: those channels keep the problem's "
                   "[vehicle.<channel>.gains]\n",
                   InputError::OneLine(gains_file).c_str(), kept.c_str());
    for (int c = 0; c < kVehicleChannels; ++c) {
      const std::size_t file = g.channel[c].Gamma.size();
      const std::size_t own = p_.baseline.channel[c].Gamma.size();
      if (file != own)
        std::fprintf(stderr,
                     "dobtc: note: %s: %s.Gamma has %zu entries, the problem's [vehicle.%s.gains] "
                     "%zu: the %s observer runs at the file's order q = %zu\n",
                     InputError::OneLine(gains_file).c_str(), VehicleChannelName(c).c_str(), file,
                     VehicleChannelName(c).c_str(), own, VehicleChannelName(c).c_str(), file - 1);
    }
    return j;
  }

 protected:
  Design DesignOf(const nlohmann::json& gains, nlohmann::ordered_json* form) const override {
    const VehicleGains g = GainsOf(gains);
    *form = VehicleGainsToJson(g);
    return ToDesign(g);
  }
  /// As tune's without --gains-from: normalised by the baseline, the rollouts over the ranks.
  std::unique_ptr<PointEvaluator> Objective(int threads) const override {
    return std::make_unique<VehicleObjectiveEvaluator>(p_, p_.baseline, threads);
  }

 private:
  VehicleGains GainsOf(const nlohmann::json& j) const {
    return j.is_null() ? p_.baseline : VehicleGainsFromJson(j, "gains", p_.baseline);
  }
  /// The indices of `w` checked, the keys named `prefix` + scenario, plant, noise.
  void CheckDraws(const TrajectoryRequest& w, const std::string& prefix) const {
    CheckIndex(w.scenario, p_.scenarios.size(), prefix + "scenario");
    CheckIndex(w.plant, p_.plants.size(), prefix + "plant");
    CheckIndex(w.noise, p_.Draws(), prefix + "noise",
               p_.setup.HasSensors() ? "" : "only problems with sensors have noise draws");
  }
  /// The rollout `w` names, every w.stride-th sample recorded (indices checked by the caller).
  std::vector<VehicleTrajectoryPoint> RecordPoints(const VehicleGains& g,
                                                   const TrajectoryRequest& w) const {
    std::vector<VehicleTrajectoryPoint> traj;
    SimulateVehicleTrajectory(p_, g, static_cast<std::size_t>(w.scenario),
                              static_cast<std::size_t>(w.plant), static_cast<std::size_t>(w.noise),
                              w.stride, &traj);
    return traj;
  }
  VehicleProblem p_;
};

}  // namespace

std::unique_ptr<ProblemApi> MakeVehicleProblemApi(std::string path, std::string text,
                                                  VehicleProblem problem) {
  return std::make_unique<VehicleProblemApi>(std::move(path), std::move(text), std::move(problem));
}

}  // namespace dobtc::api_internal
