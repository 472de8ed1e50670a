// dobtc tune VEHICLE.toml [--gains-from DIR...]: all four channels' gains searched together
// (SPEC 10) with the design search of tuner.hpp and the vehicle objective
// (vehicle_objective.hpp). Writes DIR/gains.json in the vehicle form, DIR/summary.json and
// DIR/history.csv.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "vehicle_commands.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/vehicle_json.hpp"
#include "dobtc/vehicle_objective.hpp"
#include "dobtc/vehicle_stability.hpp"

namespace dobtc::cli {
namespace {

namespace fs = std::filesystem;

std::string ChannelName(int c) { return std::string(ToString(kVehicleChannelOrder[c])); }

nlohmann::ordered_json PointJson(const VehicleProblem& p, const VehicleObjectiveEvaluator& ev,
                                 const Evaluation& e, int threads) {
  nlohmann::ordered_json j;
  const VehicleGains g = ToVehicleGains(e.design);
  j["gains"] = VehicleGainsToJson(g);
  j["cost"] = JsonNumber(e.cost);
  j["feasible"] = e.feasible;
  j["max_violation"] = e.max_violation;
  for (std::size_t i = 0; i < e.constraints.size() && i < ev.ConstraintNames().size(); ++i)
    j["constraints"][ev.ConstraintNames()[i]] = JsonNumber(e.constraints[i]);
  const VehicleStabilityReport r = CheckVehicle(p, g, threads);
  for (int c = 0; c < kVehicleChannels; ++c)
    j["criteria"][ChannelName(c)] = CriteriaToJson(r.channel[c].criteria);
  j["criteria"]["vehicle"] = CriteriaToJson({r.c6});
  j["rollouts"] = DrawSummaryJson(r.draws);  // the rollouts C6 was read from
  return j;
}

std::string HistoryCsv(const TuneSummary& s) {
  std::string out = "evaluation,elapsed_s,stage,cost,feasible,max_violation,best_feasible_cost";
  for (int c = 0; c < kVehicleChannels; ++c)
    for (const char* k : {"delta1", "delta2", "K", "L", "Gamma"})
      out += "," + ChannelName(c) + "." + k;
  out += "\n";
  char buf[256];
  for (const HistoryRow& r : s.history) {
    std::snprintf(buf, sizeof buf, "%ld,%.3f,%s,%.10g,%d,%.6g,%.10g", r.evaluation, r.elapsed,
                  r.stage.c_str(), r.cost, r.feasible ? 1 : 0, r.max_violation, r.best_feasible);
    out += buf;
    for (const Gains& g : r.design) {
      std::snprintf(buf, sizeof buf, ",%.10g,%.10g,%.10g,%.10g,", g.delta1, g.delta2, g.K, g.L);
      out += buf;
      for (std::size_t j = 0; j < g.Gamma.size(); ++j) {
        std::snprintf(buf, sizeof buf, "%s%.10g", j ? " " : "", g.Gamma[j]);
        out += buf;
      }
    }
    out += "\n";
  }
  return out;
}

/// The channel a channel tune directory was tuned for.
int ChannelOfRun(const std::string& dir) {
  const std::string summary = (fs::path(dir) / "summary.json").string();
  const nlohmann::json j = LoadJsonFile(summary, "tune summary (summary.json)");
  std::string name;
  if (j.contains("channel") && j["channel"].is_string()) {
    name = j["channel"].get<std::string>();
  } else if (j.contains("problem_file") && j["problem_file"].is_string()) {
    name = std::string(ToString(LoadProblem(j["problem_file"].get<std::string>()).channel));
  } else {
    throw InputError(summary, 0, "channel", "missing (and no problem_file to read it from)");
  }
  for (int c = 0; c < kVehicleChannels; ++c)
    if (name == ChannelName(c)) return c;
  throw InputError(summary, 0, "channel", "unknown channel \"" + name + "\"");
}

}  // namespace

VehicleGains GainsFrom(const VehicleProblem& problem, const std::vector<std::string>& sources) {
  VehicleGains g = problem.baseline;
  std::array<std::string, kVehicleChannels> from;
  auto take = [&](int c, const Gains& gains, const std::string& source) {
    if (!from[c].empty())
      throw InputError("--gains-from", 0, "",
                       "two sources for the " + ChannelName(c) + " channel: " + from[c] +
                           " and " + source);
    from[c] = source;
    g.channel[c] = gains;
  };
  for (const std::string& src : sources) {
    std::error_code ec;
    const bool dir = fs::is_directory(src, ec);
    const std::string file = dir ? (fs::path(src) / "gains.json").string() : src;
    const nlohmann::json j = LoadJsonFile(file, "gains file");
    if (j.is_object() && j.contains("delta1")) {  // a channel's gains
      if (!dir)
        throw InputError(file, 0, "",
                         "a channel gains file: give its tune directory (its summary.json "
                         "names the channel), or write {\"roll\": {...}} ");
      take(ChannelOfRun(src), GainsFromJson(j, file), src);
    } else {
      const VehicleGains v = VehicleGainsFromJson(j, file, g);
      for (int c = 0; c < kVehicleChannels; ++c)
        if (j.contains(ChannelName(c))) take(c, v.channel[c], src);
    }
  }
  return g;
}

int RunVehicleTune(const VehicleProblem& p, const VehicleTuneArgs& a, TuneOptions opt) {
  const VehicleGains start = GainsFrom(p, a.gains_from);
  const std::string out_dir = a.out.empty() ? "runs/" + p.name : a.out;
  const SearchSpace01 space = VehicleSearchSpace(p, p.baseline);
  if (space.Dimension() == 0)
    throw InputError(p.path, 0, "[vehicle.<channel>.search]",
                     "nothing to search: give at least one channel's gain a [lo, hi] box");
  const VehicleObjectiveEvaluator evaluator(p, p.baseline, a.threads);
  if (!a.gains_from.empty()) opt.warm_start.push_back(ToDesign(start));
  const TuneSummary s = TuneDesign(evaluator, space, opt, nullptr);

  nlohmann::ordered_json j;
  j["problem"] = p.name;
  j["problem_file"] = p.path;
  j["kind"] = "vehicle";
  j["algorithm"] = s.algorithm;
  j["seed"] = s.seed;
  j["threads"] = a.threads;
  j["budget"] = a.budget;
  j["evaluations"] = s.evaluations;
  j["evaluated_points"] = s.history.size();
  j["rollouts_per_evaluation"] = p.RolloutCount();
  j["wall_time_s"] = s.wall_time;
  j["interrupted"] = s.interrupted;
  j["termination"] = s.termination;
  j["found_feasible"] = s.found_feasible;
  j["gains_from"] = a.gains_from;
  nlohmann::ordered_json searched = nlohmann::ordered_json::array();
  for (const SearchParameter& q : space.Parameters()) searched.push_back(q.name);
  j["searched"] = searched;
  j["objective_ratio"] = JsonNumber(s.best.cost / s.baseline.cost);
  j["stages"] = s.stages;
  j["baseline"] = PointJson(p, evaluator, s.baseline, a.threads);
  j["tuned"] = PointJson(p, evaluator, s.best, a.threads);
  WriteOutput(out_dir + "/summary.json", j.dump(2) + "\n");
  WriteOutput(out_dir + "/history.csv", HistoryCsv(s));
  if (s.found_feasible)
    WriteOutput(out_dir + "/gains.json",
                VehicleGainsToJson(ToVehicleGains(s.best.design)).dump(2) + "\n");

  std::printf("%s: vehicle, %s, %ld evaluations (%zu rollouts each) in %.1f s (%s)\n",
              p.name.c_str(), s.algorithm.c_str(), s.evaluations, p.RolloutCount(), s.wall_time,
              s.termination.c_str());
  for (const std::string& st : s.stages) std::printf("  %s\n", st.c_str());
  std::printf("  baseline cost %.6g (%s)\n", s.baseline.cost,
              s.baseline.feasible ? "feasible" : "infeasible");
  if (!s.found_feasible) {
    std::printf("  no feasible point found (least violation %.3g); see %s/summary.json\n",
                s.best.max_violation, out_dir.c_str());
    return 1;
  }
  std::printf("  tuned cost    %.6g (ratio %.4f)\n", s.best.cost, s.best.cost / s.baseline.cost);
  for (int c = 0; c < kVehicleChannels; ++c) {
    const Gains& g = s.best.design[static_cast<std::size_t>(c)];
    std::printf("    %-8s delta1 %.6g delta2 %.6g K %.6g L %.6g Gamma", ChannelName(c).c_str(),
                g.delta1, g.delta2, g.K, g.L);
    for (double x : g.Gamma) std::printf(" %.6g", x);
    std::printf("%s\n", p.search[c] ? "" : "  (not searched)");
  }
  std::printf("  wrote %s/{gains.json,summary.json,history.csv}%s\n", out_dir.c_str(),
              s.interrupted ? " (interrupted: best point so far)" : "");
  return 0;
}

}  // namespace dobtc::cli
