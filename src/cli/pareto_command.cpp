// dobtc pareto PROBLEM [--metric tv_per_s|effort|u_max|rotor_sat_frac] [--points N]
//                      [--budget B] [--seed S] [--threads T] [--switch LIST] [--out DIR]
// (issue 12; the method in pareto.hpp)

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "dobtc/enums.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/pareto.hpp"
#include "dobtc/problem.hpp"
#include "dobtc/report.hpp"

namespace dobtc::cli {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void OnParetoInterrupt(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

struct ParetoArgs {
  std::string problem, metric = "tv_per_s", out, switches;
  int points = 8;
  long budget = 3000;
  std::uint64_t seed = 1;
  int threads = 2;
  bool quiet = false;
};

std::string GammaText(const Gains& g) {
  std::string s;
  char b[32];
  for (double x : g.Gamma) {
    std::snprintf(b, sizeof b, "%s%.10g", s.empty() ? "" : " ", x);
    s += b;
  }
  return s;
}

nlohmann::ordered_json PointJson(double objective, double metric, const Gains& g) {
  nlohmann::ordered_json j;
  j["objective"] = JsonNumber(objective);
  j["metric"] = JsonNumber(metric);
  j["gains"] = GainsToOrderedJson(g);
  return j;
}

/// front.csv: point, objective, metric, each SPEC 6 metric aggregated like the objective, gains.
std::string FrontCsv(const ParetoSummary& s) {
  std::string out = "point,objective," + s.metric;
  for (const MetricInfo& m : kMetrics)
    if (m.spec6) out += "," + std::string(m.name);
  out += ",delta1,delta2,K,L,Gamma\n";
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  auto row = [&](const std::string& label, double objective, double metric, const Evaluation& e) {
    out += label + "," + num(objective) + "," + num(metric);
    for (const MetricInfo& m : kMetrics)
      if (m.spec6) out += "," + num(AggregateMetric(e, m.id, s.aggregate));
    const Gains& g = e.design.front();  // a channel problem: one entry
    out += "," + num(g.delta1) + "," + num(g.delta2) + "," + num(g.K) + "," + num(g.L) + "," +
           GammaText(g) + "\n";
  };
  row("baseline", s.baseline.cost, s.baseline_metric, s.baseline);
  for (std::size_t i = 0; i < s.points.size(); ++i)
    row(std::to_string(i + 1), s.points[i].objective, s.points[i].metric, s.points[i].evaluation);
  return out;
}

/// Writes front.json, front.csv and point-NN.json of one front into `dir`, each atomically.
void WriteFront(const std::string& dir, const Problem& p, const ParetoSummary& s,
                const ParetoArgs& a) {
  nlohmann::ordered_json j;
  j["metric"] = s.metric;
  j["problem"] = p.name;
  j["problem_file"] = p.path;
  j["switch"] = std::string(ToString(p.sim.switch_function));
  j["aggregate"] = std::string(ToString(s.aggregate));
  j["objective_units"] = "tune's cost (the problem's [objective])";
  nlohmann::ordered_json b = PointJson(s.baseline.cost, s.baseline_metric, s.baseline.design.front());
  b["feasible"] = s.baseline.feasible;
  b["placement"] = s.placement.text;
  j["baseline"] = b;
  j["points"] = nlohmann::ordered_json::array();
  for (const ParetoPoint& q : s.points) {
    nlohmann::ordered_json pj = PointJson(q.objective, q.metric, q.evaluation.design.front());
    pj["rung"] = q.rung;
    j["points"].push_back(pj);
  }
  j["rungs"] = nlohmann::ordered_json::array();
  for (const ParetoRung& r : s.rungs)
    j["rungs"].push_back({{"name", r.name},
                          {"epsilon", JsonNumber(r.epsilon)},
                          {"evaluations", r.evaluations},
                          {"wall_time_s", r.wall_time},
                          {"found_feasible", r.found_feasible},
                          {"objective", JsonNumber(r.objective)},
                          {"metric", JsonNumber(r.metric)},
                          {"fate", r.fate}});
  j["points_requested"] = a.points;
  j["budget"] = a.budget;
  j["evaluations"] = s.evaluations;
  j["verifications"] = s.verifications;
  j["seed"] = a.seed;
  j["threads"] = a.threads;
  j["wall_time_s"] = s.wall_time;
  j["interrupted"] = s.interrupted;
  j["termination"] = s.termination;
  WriteOutput(dir + "/front.json", j.dump(2) + "\n");
  WriteOutput(dir + "/front.csv", FrontCsv(s));
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    char name[48];
    std::snprintf(name, sizeof name, "/point-%02u.json", static_cast<unsigned>(i + 1) % 1000u);
    WriteOutput(dir + name, GainsToOrderedJson(s.points[i].evaluation.design.front()).dump(2) + "\n");
  }
}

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

int RunPareto(const ParetoArgs& a) {
  CheckParetoMetric(a.metric);  // before the problem loads: a bad flag is bad whatever the file
  if (a.points < 1 || a.points > kMaxParetoPoints)
    throw InputError("--points", 0, "", "must be 1.." + std::to_string(kMaxParetoPoints));
  if (a.budget <= 0) throw InputError("--budget", 0, "", "must be > 0 (evaluations)");
  std::vector<SwitchFunction> variants;
  if (!a.switches.empty()) {
    std::stringstream in(a.switches == "all" ? std::string("sgn,sat,tanh") : a.switches);
    std::string item;
    while (std::getline(in, item, ',')) {
      const auto sw = SwitchFunctionFromString(item);
      if (!sw)
        throw InputError("--switch", 0, "", "unknown switching function '" + item +
                                                "'; a comma list of sgn, sat, tanh, or all");
      for (SwitchFunction v : variants)
        if (v == *sw) throw InputError("--switch", 0, "", "'" + item + "' given twice");
      variants.push_back(*sw);
    }
    if (variants.empty()) throw InputError("--switch", 0, "", "empty list");
  }
  const Problem problem = LoadProblem(a.problem);
  const std::string out_dir = a.out.empty() ? "runs/" + problem.name + "-pareto" : a.out;
  const bool several = !variants.empty();
  if (!several) variants.push_back(problem.sim.switch_function);

  const bool tty = ::isatty(STDERR_FILENO) != 0;
  double last_line = -10.0;
  std::signal(SIGINT, OnParetoInterrupt);
  std::vector<FrontSeries> series;
  bool all_feasible = true;
  for (std::size_t v = 0; v < variants.size() && !g_stop.load(); ++v) {
    Problem p = problem;
    p.sim.switch_function = variants[v];
    const std::string sw(ToString(variants[v]));
    ParetoOptions o;
    o.metric = a.metric;
    o.points = a.points;
    o.budget = a.budget;
    o.seed = a.seed;
    o.threads = a.threads;
    o.stop = &g_stop;
    if (!a.quiet)
      o.progress = [&](const ParetoProgress& pr) {
        const double eta = pr.evaluations > 0 && pr.budget > pr.evaluations
                               ? pr.elapsed * static_cast<double>(pr.budget - pr.evaluations) /
                                     static_cast<double>(pr.evaluations)
                               : 0.0;
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "pareto %s%srung %d/%d %-22s %-8s %6ld/%ld evals  best %-11.5g %6.1f s  ETA %5.0f s",
                      several ? sw.c_str() : "", several ? " " : "", pr.rung, pr.rungs,
                      pr.rung_name.c_str(), pr.tune.stage.c_str(), pr.evaluations, pr.budget,
                      pr.tune.best_cost, pr.elapsed, eta);
        if (tty) {
          std::fprintf(stderr, "\r%s\033[K", buf);
        } else if (pr.elapsed - last_line >= 5.0) {
          std::fprintf(stderr, "%s\n", buf);
          last_line = pr.elapsed;
        }
      };
    last_line = -10.0;
    const ParetoSummary s = Pareto(p, o);
    if (!a.quiet && tty) std::fprintf(stderr, "\n");
    const std::string dir = several ? out_dir + "/" + sw : out_dir;
    WriteFront(dir, p, s, a);
    PrintFront(several ? p.name + " (" + sw + ")" : p.name, s);
    all_feasible = all_feasible && s.found_feasible;
    FrontSeries f;
    f.label = several ? sw : p.name;
    for (const ParetoPoint& q : s.points) f.points.emplace_back(q.metric, q.objective);
    f.baseline_metric = s.baseline_metric;
    f.baseline_objective = s.baseline.cost;
    f.baseline_feasible = s.baseline.feasible;
    series.push_back(std::move(f));
  }
  std::signal(SIGINT, SIG_DFL);
  const std::string why =
      PlotParetoFronts(out_dir, "front", problem.name + ": objective against " + a.metric,
                       a.metric, series);
  if (!why.empty()) std::fprintf(stderr, "dobtc pareto: warning: front.png not drawn: %s\n", why.c_str());
  std::printf("  wrote %s/%s{front.json,front.csv,point-NN.json}, %s/front.png%s\n",
              out_dir.c_str(), several ? "<switch>/" : "", out_dir.c_str(),
              g_stop.load() ? " (interrupted: the rungs run so far)" : "");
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
      "constraints: the non-dominated points with their gains. Method: the epsilon-constraint\n"
      "ladder on the tune pipeline: the unconstrained optimum (rung 0, = `tune`), the smallest\n"
      "feasible metric, and limits metric <= eps spaced geometrically between them, each a tune\n"
      "run warm-started from its neighbour; the budget is split into N + 1 equal runs (N = 1:\n"
      "one run, the same as `tune`). Every point is re-simulated and verified feasible,\n"
      "dominated points are dropped, and the baseline gains are placed against the front.\n"
      "Writes DIR/front.json, DIR/front.csv, DIR/point-NN.json (the --gains form) and\n"
      "DIR/front.png (gnuplot), atomically. With --switch, each switching function runs its own\n"
      "ladder with the whole budget (files in DIR/<switch>/); DIR/front.png shows every front.\n"
      "Exit 0 ok, 1 no feasible point, 2 bad input. Ctrl-C stops and writes what was found.");
  sub->add_option("problem", a->problem, "problem file (TOML, SPEC 8)")->required();
  sub->add_option("--metric", a->metric,
                  "the traded metric: tv_per_s, effort, u_max (rotor_sat_frac: vehicle problems)")
      ->capture_default_str();
  sub->add_option("--points", a->points, "front points asked for (rungs)")->capture_default_str();
  sub->add_option("--budget", a->budget, "objective evaluations over the whole ladder")
      ->capture_default_str();
  sub->add_option("--seed", a->seed, "random seed: the same seed gives the same front")
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "OpenMP threads (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->add_option("--switch", a->switches,
                  "run the ladder for each switching function: a comma list of sgn, sat, tanh, "
                  "or all (default: the problem's own)");
  sub->add_option("--out", a->out, "output directory (default runs/<problem name>-pareto)");
  sub->add_flag("--quiet", a->quiet, "no progress line on stderr");
  return {sub, [a] { return RunPareto(*a); }};
}

}  // namespace dobtc::cli
