// dobtc pareto PROBLEM [--metric tv_per_s|effort|u_max|rotor_sat_frac|<ch>.<metric>]
//                      [--points N] [--budget B] [--seed S] [--threads T] [--switch LIST]
//                      [--out DIR]
// (the method in pareto.hpp). Channel and vehicle problems (SPEC 8, SPEC 10): the
// kind's FrontKind builds the evaluator, the space and the metric, and owns the gains forms.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <variant>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "search_run.hpp"
#include "dobtc/atomic_file.hpp"
#include "dobtc/enums.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/front_kind.hpp"
#include "dobtc/format.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/output_set.hpp"
#include "dobtc/pareto.hpp"
#include "dobtc/problem_api.hpp"
#include "dobtc/problem.hpp"
#include "dobtc/report.hpp"
#include "dobtc/rollout_farm.hpp"
#include "dobtc/vehicle_json.hpp"
#include "dobtc/vehicle_objective.hpp"
#include "dobtc/vehicle_problem.hpp"

namespace dobtc::cli {
namespace {

struct ParetoArgs {
  std::string problem, metric = "tv_per_s", out, switches;
  int points = 8;
  std::string budget = "3000", seed = "1";
  std::string holdout;  ///< --holdout N; empty: kDefaultHoldoutDraws if the problem has draws
  int threads = 2;
  bool quiet = false;
  bool switches_given = false;  ///< --switch was on the command line (even as '')
};

void PrintFront(const std::string& label, const ParetoSummary& s) {
  std::printf("%s: %zu point(s), %ld evaluations in %.1f s (%s)\n", label.c_str(), s.points.size(),
              s.evaluations, s.wall_time, s.termination.c_str());
  for (const ParetoRung& r : s.rungs)
    std::printf("  rung %-24s %5ld evals  objective %-11.5g %s %-11.5g -> %s\n", r.name.c_str(),
                r.evaluations, r.objective, s.metric.c_str(), r.metric, r.fate.c_str());
  std::printf("  %5s  %-12s %-12s\n", "point", "objective", s.metric.c_str());
  std::printf("  %5s  %-12.6g %-12.6g%s\n", "base", s.baseline.cost, s.baseline_metric,
              s.baseline.feasible ? "" : "  (infeasible)");
  for (std::size_t i = 0; i < s.points.size(); ++i)
    std::printf("  %5zu  %-12.6g %-12.6g\n", i + 1, s.points[i].objective, s.points[i].metric);
  std::printf("  %s\n", s.placement.text.c_str());
}

/// --switch's list, when given (`given`): every item one of sgn, sat, tanh, or the list "all";
/// an empty list or an empty item ("", "sat,") is bad input, not "the problem's own".
std::vector<SwitchFunction> ParseSwitches(const std::string& list, bool given) {
  std::vector<SwitchFunction> variants;
  if (!given) return variants;
  if (list.empty())
    throw InputError("--switch", 0, "",
                     "empty list; a comma list of sgn, sat, tanh, or all (leave --switch out for "
                     "the problem's own)");
  const std::string items = list == "all" ? std::string("sgn,sat,tanh") : list;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = items.find(',', start);
    const std::string item = items.substr(start, comma == std::string::npos ? std::string::npos
                                                                            : comma - start);
    const auto sw = SwitchFunctionFromString(item);
    if (!sw)
      throw InputError("--switch", 0, "", "unknown switching function '" + item +
                                              "'; a comma list of sgn, sat, tanh, or all");
    for (SwitchFunction v : variants)
      if (v == *sw) throw InputError("--switch", 0, "", "'" + item + "' given twice");
    variants.push_back(*sw);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return variants;
}

int RunPareto(const ParetoArgs& a) {
  // Every input and the output directory are checked before the first rung runs.
  CheckParetoPoints(a.points, "--points");
  const long budget = static_cast<long>(ParseInteger(a.budget, "--budget", 1, kMaxBudget));
  CheckParetoBudget(a.points, budget, "--budget");
  const std::uint64_t seed =
      ParseInteger(a.seed, "--seed", 0, std::numeric_limits<std::uint64_t>::max());
  std::vector<SwitchFunction> variants = ParseSwitches(a.switches, a.switches_given);
  std::string problem_text;
  AnyProblem any = LoadAnyProblem(a.problem, &problem_text);
  CheckSameFileOnEveryRank(a.problem, problem_text);  // an MPI run's ranks (rollout_farm.hpp)
  std::unique_ptr<FrontKind> kind = MakeFrontKind(std::move(any), a.metric, a.threads);
  int holdout = kind->HasHoldoutDraws() ? kDefaultHoldoutDraws : 0;
  if (!a.holdout.empty()) {
    holdout = static_cast<int>(ParseInteger(a.holdout, "--holdout", 0, kMaxHoldoutDraws));
    if (holdout > 0 && !kind->HasHoldoutDraws())
      throw InputError("--holdout", 0, "",
                       "the problem has no noise draws ([sensors] noise) or plant draws "
                       "([uncertainty]) to hold out: use --holdout 0");
  }
  // The outputs are one set, as tune's (output_set.hpp): they grow in DIR.partial, under the
  // lock tune takes too, and replace DIR whole at the end, so no point-NN.json of an earlier,
  // longer front and no temporary file of a killed run is ever beside a front.json.
  const std::string out_dir =
      a.out.empty() ? "runs/" + SafeDirectoryName(kind->Name()) + "-pareto" : a.out;
  OutputSet set(out_dir, a.out.empty() ? "the default output directory runs/<name>-pareto" : "--out",
                ParetoOutputLayout());
  const bool several = !variants.empty();
  if (!several) variants.push_back(kind->Switch());

  const StopSignals signals;
  set.Begin(false);
  std::map<std::string, std::string> files;
  std::vector<FrontSeries> series;
  bool all_feasible = true;
  for (std::size_t v = 0; v < variants.size() && !StopSignals::Flag()->load(); ++v) {
    const std::string sw(ToString(variants[v]));
    ParetoOptions o;
    o.metric = a.metric;
    o.points = a.points;
    o.budget = budget;
    o.seed = seed;
    o.threads = a.threads;
    o.stop = StopSignals::Flag();
    ParetoSummary s;
    {
      ProgressLine line(a.quiet);
      if (!a.quiet)
        o.progress = [&](const ParetoProgress& pr) {
          const double eta = EtaSeconds(pr.evaluations, pr.budget, pr.elapsed);
          char buf[320];
          std::snprintf(buf, sizeof buf,
                        "pareto %s%srung %d/%d %-22s %-8s %6ld/%ld evals  best %-11.5g %6.1f s  "
                        "ETA %5.0f s\033[K",
                        several ? sw.c_str() : "", several ? " " : "", pr.rung, pr.rungs,
                        pr.rung_name.c_str(), pr.tune.stage.c_str(), pr.evaluations, pr.budget,
                        pr.tune.best_cost, pr.elapsed, eta);
          line.Show(buf, pr.elapsed);
        };
      s = kind->Run(variants[v], o);
    }
    AddFront(files, several ? sw + "/" : "", *kind, variants[v], s,
             FrontRunFacts{a.points, budget, seed, a.threads, holdout});
    PrintFront(several ? kind->Name() + " (" + sw + ")" : kind->Name(), s);
    all_feasible = all_feasible && s.found_feasible;
    series.push_back(FrontSeriesOf(several ? sw : kind->Name(), s));
  }
  const std::string stopped = StopSignals::Received();
  if (series.empty()) {  // stopped before the first rung: the earlier set stays as it was
    std::printf("  interrupted by %s before the first rung: nothing written\n", stopped.c_str());
    return 1;
  }
  const std::string why =
      PlotParetoFronts(set.Staging(), "front", kind->Name() + ": objective against " + a.metric,
                       a.metric, series, "gnuplot", out_dir);
  if (!why.empty())
    std::fprintf(stderr, "dobtc pareto: warning: front.png not drawn: %s\n",
                 InputError::OneLine(why).c_str());
  set.Commit(files);
  std::printf("  wrote %s/%s{front.json,front.csv,point-NN.json}, %s/front.png%s\n",
              out_dir.c_str(), several ? "<switch>/" : "", out_dir.c_str(),
              stopped.empty() ? "" : (" (interrupted by " + stopped + ": the rungs run so far)").c_str());
  if (!all_feasible) {
    std::printf("  no feasible point found%s\n", several ? " for some switching function" : "");
    return 1;
  }
  return 0;
}

}  // namespace

Command AddParetoCommand(CLI::App& app) {
  auto a = std::make_shared<ParetoArgs>();
  CLI::App* sub = app.add_subcommand(
      "pareto",
      "The trade-off between PROBLEM's objective (tune's cost) and one metric aggregated over\n"
      "its scenarios like the objective (tv_per_s = chattering, effort, u_max), under tune's\n"
      "constraints: the non-dominated points with their gains. A vehicle problem (SPEC 10)\n"
      "also takes rotor_sat_frac and <channel>.<metric> (e.g. roll.tv_per_s); there tv_per_s,\n"
      "effort and u_max are summed over the four channels, each divided by its normaliser. Method: the epsilon-constraint\n"
      "ladder on the tune pipeline: the unconstrained optimum (rung 0, = `tune`), the smallest\n"
      "feasible metric, and limits metric <= eps spaced geometrically between them, each a tune\n"
      "run warm-started from its neighbour; the budget is split into N + 1 equal runs (N = 1:\n"
      "one run, the same as `tune`). Every point is re-simulated and verified feasible,\n"
      "dominated points are dropped, and the baseline gains are placed against the front.\n"
      "Writes DIR/front.json, DIR/front.csv, DIR/point-NN.json (the --gains form) and\n"
      "DIR/front.png (gnuplot) as one set, as tune does: DIR is replaced whole (it must be new,\n"
      "empty or an earlier pareto output). With --switch, each switching function runs its own\n"
      "ladder with the whole budget (files in DIR/<switch>/); DIR/front.png shows every front.\n"
      "Exit 0 ok, 1 no feasible point, 2 bad input. Ctrl-C, SIGTERM or SIGHUP stop it and\n"
      "write what was found.");
  sub->add_option("problem", a->problem, "problem file (TOML, SPEC 8 or SPEC 10)")
      ->required()
      ->check(NonEmptyPath);
  sub->add_option("--metric", a->metric,
                  "the traded metric: tv_per_s, effort, u_max (vehicle problems also\n"
                  "rotor_sat_frac and <channel>.<metric>)")
      ->capture_default_str();
  sub->add_option("--points", a->points, "front points asked for (rungs)")->capture_default_str();
  sub->add_option("--budget", a->budget, "objective evaluations over the whole ladder, 1..1e9")
      ->capture_default_str();
  sub->add_option("--seed", a->seed, "random seed 0..2^64-1: the same seed gives the same front")
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "OpenMP threads (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  CLI::Option* switch_option = sub->add_option("--switch", a->switches,
                  "run the ladder for each switching function: a comma list of sgn, sat, tanh, "
                  "or all (default: the problem's own)");
  sub->add_option("--out", a->out, "output directory (default runs/<problem name>-pareto)")
      ->check(NonEmptyPath);
  sub->add_flag("--quiet", a->quiet, "no progress line on stderr");
  sub->add_option("--holdout", a->holdout,
                  "score every point on N fresh noise and plant draws the ladder never saw\n"
                  "(front.json points[].holdout); 0 skips; default " +
                      std::to_string(kDefaultHoldoutDraws) + " for a problem with draws, else 0");
  return {sub, [a, switch_option] {
            a->switches_given = switch_option->count() > 0;
            return RunPareto(*a);
          }};
}

}  // namespace dobtc::cli
