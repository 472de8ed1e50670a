// dobtc tune PROBLEM [--algorithm NAME] [--budget EVALS] [--time-limit S] [--seed S]
//                    [--threads N] [--out DIR]   (SPEC 9)

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "vehicle_commands.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/problem.hpp"
#include "dobtc/stability.hpp"
#include "dobtc/tuner.hpp"
#include "dobtc/vehicle_problem.hpp"

namespace dobtc::cli {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void OnInterrupt(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

struct TuneArgs {
  std::string problem, algorithm = "pipeline", out;
  std::vector<std::string> gains_from;
  long budget = 3000;
  double time_limit = 0;
  std::uint64_t seed = 1;
  int threads = 2;
  bool quiet = false;
};

nlohmann::ordered_json PointJson(const Problem& p, const Evaluation& e, int threads) {
  nlohmann::ordered_json j;
  j["gains"] = GainsToOrderedJson(e.design.front());
  j["cost"] = JsonNumber(e.cost);
  j["feasible"] = e.feasible;
  j["max_violation"] = e.max_violation;
  const StabilityReport r = CheckStability(p.Setup(), p.scenarios, e.design.front(), threads);
  j["criteria"] = CriteriaToJson(r.criteria);
  j["scenarios"] = nlohmann::ordered_json::array();
  for (std::size_t s = 0; s < e.metrics.size(); ++s)
    j["scenarios"].push_back({{"family", std::string(ToString(p.scenarios[s].family))},
                              {"parameters", DisturbanceToJson(p.scenarios[s])},
                              {"metrics", MetricsToJson(e.metrics[s])}});
  return j;
}

std::string HistoryCsv(const TuneSummary& s) {
  std::string out = "evaluation,elapsed_s,stage,cost,feasible,max_violation,best_feasible_cost,"
                    "delta1,delta2,K,L,Gamma\n";
  char buf[640];
  for (const HistoryRow& r : s.history) {
    const Gains& gains = r.design.front();  // a channel problem: one channel
    std::string gamma;
    for (double g : gains.Gamma) {
      char b[32];
      std::snprintf(b, sizeof b, "%s%.10g", gamma.empty() ? "" : " ", g);
      gamma += b;
    }
    std::snprintf(buf, sizeof buf, "%ld,%.3f,%s,%.10g,%d,%.6g,%.10g,%.10g,%.10g,%.10g,%.10g,%s\n",
                  r.evaluation, r.elapsed, r.stage.c_str(), r.cost, r.feasible ? 1 : 0,
                  r.max_violation, r.best_feasible, gains.delta1, gains.delta2, gains.K, gains.L,
                  gamma.c_str());
    out += buf;
  }
  return out;
}

int RunTune(const TuneArgs& a) {
  const std::optional<Algorithm> algorithm = AlgorithmFromString(a.algorithm);
  if (!algorithm)
    throw InputError("--algorithm", 0, "", "unknown algorithm '" + a.algorithm +
                                               "'; one of:\n" + AlgorithmHelp());
  if (a.budget <= 0) throw InputError("--budget", 0, "", "must be > 0 (evaluations)");
  AnyProblem any = LoadAnyProblem(a.problem);
  const VehicleProblem* vehicle = std::get_if<VehicleProblem>(&any);
  if (!vehicle && !a.gains_from.empty())
    throw InputError("--gains-from", 0, "", "is for vehicle problems (a [vehicle] table)");

  TuneOptions opt;
  opt.algorithm = *algorithm;
  opt.budget = a.budget;
  opt.time_limit = a.time_limit;
  opt.seed = a.seed;
  opt.threads = a.threads;
  opt.stop = &g_stop;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  double last_line = -10.0;
  if (!a.quiet)
    opt.progress = [&](const TuneProgress& p) {
      const double eta =
          p.evaluations > 0 && p.budget > p.evaluations
              ? p.elapsed * static_cast<double>(p.budget - p.evaluations) / static_cast<double>(p.evaluations)
              : 0.0;
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "tune %-10s %6ld/%ld evals  best feasible %-12.6g  %6.1f s  ETA %5.0f s",
                    p.stage.c_str(), p.evaluations, p.budget, p.best_cost, p.elapsed, eta);
      if (tty) {
        std::fprintf(stderr, "\r%s", buf);
      } else if (p.elapsed - last_line >= 5.0) {
        std::fprintf(stderr, "%s\n", buf);
        last_line = p.elapsed;
      }
    };
  if (vehicle) {
    std::signal(SIGINT, OnInterrupt);
    const int rc = RunVehicleTune(
        *vehicle, VehicleTuneArgs{a.problem, a.out, a.gains_from, a.budget, a.threads}, opt);
    std::signal(SIGINT, SIG_DFL);
    if (!a.quiet && tty) std::fprintf(stderr, "\n");
    return rc;
  }
  const Problem problem = std::get<Problem>(std::move(any));
  const std::string out_dir = a.out.empty() ? "runs/" + problem.name : a.out;
  std::signal(SIGINT, OnInterrupt);
  const TuneSummary s = Tune(problem, opt);
  std::signal(SIGINT, SIG_DFL);
  if (!a.quiet && tty) std::fprintf(stderr, "\n");

  nlohmann::ordered_json j;
  j["problem"] = problem.name;
  j["problem_file"] = problem.path;
  j["channel"] = std::string(ToString(problem.channel));  // for tune --gains-from (vehicles)
  j["algorithm"] = s.algorithm;
  j["seed"] = s.seed;
  j["threads"] = a.threads;
  j["budget"] = a.budget;
  j["evaluations"] = s.evaluations;          // budget units (an autodiff rollout counts 60/S)
  j["evaluated_points"] = s.history.size();  // rows of history.csv
  j["wall_time_s"] = s.wall_time;
  j["interrupted"] = s.interrupted;
  j["termination"] = s.termination;
  j["found_feasible"] = s.found_feasible;
  j["constraints"] = std::string(ToString(problem.search.constraints));
  const double ratio = s.best.cost / s.baseline.cost;
  j["objective_ratio"] = JsonNumber(ratio);
  j["stages"] = s.stages;
  j["baseline"] = PointJson(problem, s.baseline, a.threads);
  j["tuned"] = PointJson(problem, s.best, a.threads);
  WriteOutput(out_dir + "/summary.json", j.dump(2) + "\n");
  WriteOutput(out_dir + "/history.csv", HistoryCsv(s));
  if (s.found_feasible) {
    // Exactly the --gains format; an interrupted run is marked in summary.json.
    WriteOutput(out_dir + "/gains.json", GainsToOrderedJson(s.best.design.front()).dump(2) + "\n");
  }

  std::printf("%s: %s, %ld evaluations in %.1f s (%s)\n", problem.name.c_str(),
              s.algorithm.c_str(), s.evaluations, s.wall_time, s.termination.c_str());
  for (const std::string& st : s.stages) std::printf("  %s\n", st.c_str());
  std::printf("  baseline cost %.6g (%s)\n", s.baseline.cost,
              s.baseline.feasible ? "feasible" : "infeasible");
  if (!s.found_feasible) {
    std::printf("  no feasible point found (least violation %.3g); see %s/summary.json\n",
                s.best.max_violation, out_dir.c_str());
    return 1;
  }
  const Gains& best = s.best.design.front();
  std::printf("  tuned cost    %.6g (ratio %.4f)  delta1 %.6g delta2 %.6g K %.6g L %.6g Gamma",
              s.best.cost, ratio, best.delta1, best.delta2, best.K, best.L);
  for (double g : best.Gamma) std::printf(" %.6g", g);
  std::printf("\n  wrote %s/{gains.json,summary.json,history.csv}%s\n", out_dir.c_str(),
              s.interrupted ? " (interrupted: best point so far)" : "");
  return 0;
}

}  // namespace

Command AddTuneCommand(CLI::App& app) {
  auto a = std::make_shared<TuneArgs>();
  CLI::App* sub = app.add_subcommand(
      "tune",
      "Search the gains of PROBLEM's [search] boxes that minimise its [objective] over its\n"
      "scenarios, subject to the stability criteria ([search] constraints: paper = C1-C4,\n"
      "hurwitz = C1, C4, none; D1 and D2 always) and the u_max / tv limits. Writes\n"
      "DIR/gains.json (readable by --gains), DIR/summary.json and DIR/history.csv, atomically.\n"
      "Exit 1 if no feasible point was found. Ctrl-C stops and writes the best point so far.\n"
      "A vehicle problem (SPEC 10) searches every channel's [vehicle.<ch>.search] together on\n"
      "the coupled vehicle (objective summed over channels, normalised per channel and\n"
      "rollout by the baseline, over scenarios x [uncertainty] plants) and writes the vehicle\n"
      "gains form {\"roll\": {...}, ...}.\n"
      "Algorithms:\n" + AlgorithmHelp());
  sub->add_option("problem", a->problem, "problem file (TOML, SPEC 8)")->required();
  sub->add_option("--algorithm", a->algorithm, "search method (see above)")->capture_default_str();
  sub->add_option("--budget", a->budget, "objective evaluations (each simulates every scenario)")
      ->capture_default_str();
  sub->add_option("--time-limit", a->time_limit, "stop after this many seconds (0: none)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", a->seed, "random seed: the same seed gives the same gains")
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "OpenMP threads (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->add_option("--out", a->out, "output directory (default runs/<problem name>)");
  sub->add_flag("--quiet", a->quiet, "no progress line on stderr");
  sub->add_option("--gains-from", a->gains_from,
                  "vehicle problems: start from these tune output directories (one per\n"
                  "channel, each DIR/gains.json with the channel its summary.json names) or\n"
                  "vehicle gains files; channels not given start from the file's gains");
  return {sub, [a] { return RunTune(*a); }};
}

}  // namespace dobtc::cli
