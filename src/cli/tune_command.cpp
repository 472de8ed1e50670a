// dobtc tune PROBLEM [--algorithm NAME] [--budget EVALS] [--time-limit S] [--seed S]
//                    [--threads N] [--out DIR]   (SPEC 9)

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/evaluation_journal.hpp"
#include "dobtc/output_set.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/problem.hpp"
#include "dobtc/stability.hpp"
#include "dobtc/tuner.hpp"

namespace dobtc::cli {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

/// SIGINT (Ctrl-C), SIGTERM (kill, timeout, schedulers) and SIGHUP (a closed terminal) all stop
/// the search cleanly: the best point so far is written and marked interrupted. A second
/// signal of the same kind ends the process at once (its default action).
extern "C" void OnStopSignal(int sig) {
  g_stop.store(true);
  g_signal.store(sig);
  std::signal(sig, SIG_DFL);
}
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

/// Largest --budget: a billion evaluations is decades of simulation; more is a typo.
constexpr long kMaxBudget = 1'000'000'000;

struct TuneArgs {
  std::string problem, algorithm = "pipeline", out, resume;
  std::string budget = "3000", seed = "1";
  double time_limit = 0;
  int threads = 2;
  bool quiet = false;
};

/// Parses a whole decimal integer in [lo, hi], or throws InputError naming the option.
std::uint64_t ParseInteger(const std::string& text, const std::string& option, std::uint64_t lo,
                           std::uint64_t hi) {
  const std::string range = "must be an integer in " + std::to_string(lo) + ".." +
                            std::to_string(hi) + " (got '" + text + "')";
  if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(option, 0, "", range);
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (errno == ERANGE || *end != '\0' || v < lo || v > hi) throw InputError(option, 0, "", range);
  return v;
}

/// A problem name as a directory name: letters, digits, '.', '-', '_' kept, anything else
/// (a '/', "..", a control character) replaced by '_', never starting with '.'.
std::string SafeDirectoryName(const std::string& name) {
  std::string out;
  for (const char c : name.substr(0, 100)) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == '_';
    out += ok ? c : '_';
  }
  if (out.empty() || out[0] == '.') out = "_" + out;
  return out;
}

/// FNV-1a of the problem file: the journal belongs to this exact problem text.
std::string Fingerprint(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

nlohmann::ordered_json PointJson(const Problem& p, const Evaluation& e, int threads) {
  nlohmann::ordered_json j;
  j["gains"] = GainsToOrderedJson(e.gains);
  j["cost"] = JsonNumber(e.cost);
  j["feasible"] = e.feasible;
  j["max_violation"] = e.max_violation;
  const StabilityReport r = CheckStability(p, e.gains, threads);
  j["criteria"] = CriteriaToJson(r.criteria);
  j["scenarios"] = nlohmann::ordered_json::array();
  for (std::size_t s = 0; s < e.metrics.size(); ++s)
    j["scenarios"].push_back({{"family", std::string(ToString(p.scenarios[s].family))},
                              {"parameters", DisturbanceToJson(p.scenarios[s])},
                              {"metrics", MetricsToJson(e.metrics[s])}});
  return j;
}

constexpr const char* kHistoryHeader =
    "evaluation,elapsed_s,stage,cost,feasible,max_violation,best_feasible_cost,"
    "delta1,delta2,K,L,Gamma\n";

std::string HistoryLine(const HistoryRow& r) {
  std::string gamma;
  for (double g : r.gains.Gamma) {
    char b[32];
    std::snprintf(b, sizeof b, "%s%.10g", gamma.empty() ? "" : " ", g);
    gamma += b;
  }
  char buf[640];
  std::snprintf(buf, sizeof buf, "%ld,%.3f,%s,%.10g,%d,%.6g,%.10g,%.10g,%.10g,%.10g,%.10g,%s\n",
                r.evaluation, r.elapsed, r.stage.c_str(), r.cost, r.feasible ? 1 : 0,
                r.max_violation, r.best_feasible, r.gains.delta1, r.gains.delta2, r.gains.K,
                r.gains.L, gamma.c_str());
  return buf;
}

std::string HistoryCsv(const TuneSummary& s) {
  std::string out = kHistoryHeader;
  for (const HistoryRow& r : s.history) out += HistoryLine(r);
  return out;
}

/// The staging directory's history.csv while the search runs: one row per evaluation in
/// evaluation order, flushed at least every kFlushSeconds (the committed history.csv is the
/// final one, in the tuner's merged order).
class LiveHistory {
 public:
  static constexpr double kFlushSeconds = 2.0;
  explicit LiveHistory(const std::string& path) : f_(std::fopen(path.c_str(), "w")) {
    if (f_) {
      std::fputs(kHistoryHeader, f_);
      std::fflush(f_);
    }
  }
  ~LiveHistory() { Close(); }
  void Add(const HistoryRow& r) {
    if (!f_) return;
    std::fputs(HistoryLine(r).c_str(), f_);
    if (r.elapsed - last_flush_ >= kFlushSeconds || (r.feasible && !any_feasible_)) {
      std::fflush(f_);
      last_flush_ = r.elapsed;
    }
    any_feasible_ = any_feasible_ || r.feasible;
  }
  void Close() {
    if (f_) std::fclose(f_);
    f_ = nullptr;
  }

 private:
  std::FILE* f_;
  double last_flush_ = 0.0;
  bool any_feasible_ = false;
};

int RunTune(const TuneArgs& a) {
  // Everything about the inputs and the output directory is checked before the search.
  const bool resume = !a.resume.empty();
  std::string problem_path = a.problem, algorithm_name = a.algorithm;
  std::string budget_text = a.budget, seed_text = a.seed;
  double time_limit = a.time_limit;
  std::unique_ptr<OutputSet> set;
  nlohmann::json resumed_header;
  if (resume) {
    if (!a.problem.empty() || !a.out.empty())
      throw InputError("--resume", 0, "",
                       "takes the problem and the options from DIR's journal: give only "
                       "--resume DIR (and --threads, --quiet)");
    set = std::make_unique<OutputSet>(a.resume, "--resume");
    const std::string journal = set->ResumableJournal();
    if (journal.empty())
      throw InputError(a.resume, 0, "", "--resume: no journal to resume (neither " +
                                            set->Staging() + "/journal.txt nor " + set->Dir() +
                                            "/journal.txt exists)");
    resumed_header = EvaluationJournal::Resume(journal).Header();
    try {
      problem_path = resumed_header.at("problem").get<std::string>();
      algorithm_name = resumed_header.at("algorithm").get<std::string>();
      budget_text = std::to_string(resumed_header.at("budget").get<long>());
      seed_text = std::to_string(resumed_header.at("seed").get<std::uint64_t>());
      time_limit = resumed_header.at("time_limit").get<double>();
    } catch (const nlohmann::json::exception& e) {
      throw InputError(journal, 1, "", std::string("journal header: ") + e.what());
    }
  } else if (a.problem.empty()) {
    throw InputError("tune", 0, "", "a PROBLEM file is required (or --resume DIR)");
  }
  const std::optional<Algorithm> algorithm = AlgorithmFromString(algorithm_name);
  if (!algorithm)
    throw InputError("--algorithm", 0, "", "unknown algorithm '" + algorithm_name +
                                               "' (one of " + AlgorithmNames() + ")");
  const long budget = static_cast<long>(ParseInteger(budget_text, "--budget", 1, kMaxBudget));
  const std::uint64_t seed =
      ParseInteger(seed_text, "--seed", 0, std::numeric_limits<std::uint64_t>::max());
  std::string problem_text;
  const Problem problem = LoadProblem(problem_path, &problem_text);
  if (resume && resumed_header.value("problem_fnv1a", "") != Fingerprint(problem_text))
    throw InputError(problem_path, 0, "",
                     "changed since the run in " + set->Dir() +
                         " started (its journal answers the old problem): start a new run");

  TuneOptions opt;
  opt.algorithm = *algorithm;
  opt.budget = budget;
  opt.time_limit = time_limit;
  opt.seed = seed;
  opt.threads = a.threads;
  opt.stop = &g_stop;
  CheckTuneInputs(problem, opt);
  if (!set)
    set = std::make_unique<OutputSet>(
        a.out.empty() ? "runs/" + SafeDirectoryName(problem.name) : a.out,
        a.out.empty() ? "the default output directory runs/<name>" : "--out");
  const std::string out_dir = set->Dir();

  set->Begin(resume);
  std::unique_ptr<EvaluationJournal> journal;
  if (resume) {
    journal = std::make_unique<EvaluationJournal>(
        EvaluationJournal::Resume(set->StagingPath("journal.txt")));
  } else {
    nlohmann::json header;
    header["problem"] = std::filesystem::absolute(problem_path).lexically_normal().string();
    header["problem_fnv1a"] = Fingerprint(problem_text);
    header["algorithm"] = algorithm_name;
    header["budget"] = budget;
    header["seed"] = seed;
    header["time_limit"] = time_limit;
    journal = std::make_unique<EvaluationJournal>(
        EvaluationJournal::Create(set->StagingPath("journal.txt"), header));
  }
  opt.journal = journal.get();
  LiveHistory live(set->StagingPath("history.csv"));
  opt.on_evaluation = [&live](const HistoryRow& r) { live.Add(r); };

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
  for (int sig : kStopSignals) std::signal(sig, OnStopSignal);
  const TuneSummary s = Tune(problem, opt);
  live.Close();
  if (!a.quiet && tty) std::fprintf(stderr, "\n");

  nlohmann::ordered_json j;
  j["problem"] = problem.name;
  j["problem_file"] = problem.path;
  j["algorithm"] = s.algorithm;
  j["seed"] = s.seed;
  j["threads"] = a.threads;
  j["budget"] = budget;
  j["evaluations"] = s.evaluations;          // budget units (an autodiff rollout counts 15/S)
  j["evaluated_points"] = s.history.size();  // rows of history.csv
  j["wall_time_s"] = s.wall_time;
  j["interrupted"] = s.interrupted;
  const int sig = g_signal.load();
  const std::string signal_name = sig == SIGINT ? "SIGINT (Ctrl-C)"
                                  : sig == SIGTERM ? "SIGTERM"
                                  : sig == SIGHUP  ? "SIGHUP"
                                                   : "";
  const std::string termination =
      signal_name.empty() ? s.termination : "interrupted by " + signal_name + ": best point so far";
  j["termination"] = termination;
  if (!signal_name.empty()) j["signal"] = signal_name;
  j["resumed"] = resume;
  j["replayed_evaluations"] = s.replayed;  // answered from the journal (--resume)
  j["found_feasible"] = s.found_feasible;
  j["constraints"] = std::string(ToString(problem.search.constraints));
  const double ratio = s.best.cost / s.baseline.cost;
  j["objective_ratio"] = JsonNumber(ratio);
  j["stages"] = s.stages;
  j["baseline"] = PointJson(problem, s.baseline, a.threads);
  j["tuned"] = PointJson(problem, s.best, a.threads);
  // One set: summary, history, the journal and (only if feasible) gains.json, swapped into
  // DIR at once, so no stale gains.json of an earlier run can sit beside this summary.
  std::map<std::string, std::string> files{{"summary.json", j.dump(2) + "\n"},
                                           {"history.csv", HistoryCsv(s)}};
  if (s.found_feasible)  // exactly the --gains format; an interrupted run is marked in summary
    files["gains.json"] = GainsToOrderedJson(s.best.gains).dump(2) + "\n";
  journal->Sync();
  set->Commit(files);
  for (int sig : kStopSignals) std::signal(sig, SIG_DFL);

  std::printf("%s: %s, %ld evaluations in %.1f s (%s)\n", problem.name.c_str(),
              s.algorithm.c_str(), s.evaluations, s.wall_time, termination.c_str());
  if (resume)
    std::printf("  resumed: %ld evaluations replayed from the journal, %ld simulated\n",
                s.replayed, s.simulated);
  for (const std::string& st : s.stages) std::printf("  %s\n", st.c_str());
  std::printf("  baseline cost %.6g (%s)\n", s.baseline.cost,
              s.baseline.feasible ? "feasible" : "infeasible");
  if (!s.found_feasible) {
    std::printf("  no feasible point found (least violation %.3g); see %s/summary.json\n",
                s.best.max_violation, out_dir.c_str());
    return 1;
  }
  std::printf("  tuned cost    %.6g (ratio %.4f)  delta1 %.6g delta2 %.6g K %.6g L %.6g Gamma",
              s.best.cost, ratio, s.best.gains.delta1, s.best.gains.delta2, s.best.gains.K,
              s.best.gains.L);
  for (double g : s.best.gains.Gamma) std::printf(" %.6g", g);
  std::printf("\n  wrote %s/{gains.json,summary.json,history.csv,journal.txt}%s\n",
              out_dir.c_str(), s.interrupted ? " (interrupted: best point so far)" : "");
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
      "DIR/gains.json (readable by --gains; only if a feasible point was found),\n"
      "DIR/summary.json, DIR/history.csv and DIR/journal.txt as one set: DIR is replaced as a\n"
      "whole (it must be new, empty or an earlier tune output). While it runs, DIR.partial/\n"
      "holds the journal of every evaluation and a live history.csv (flushed every 2 s).\n"
      "Exit 1 if no feasible point was found. Ctrl-C, SIGTERM or SIGHUP stop it and write the\n"
      "best point so far (\"interrupted\": true). After any stop, even SIGKILL,\n"
      "`dobtc tune --resume DIR` replays the journal and continues to the same gains as an\n"
      "uninterrupted run.\n"
      "Algorithms:\n" + AlgorithmHelp());
  sub->add_option("problem", a->problem, "problem file (TOML, SPEC 8)")->check(NonEmptyPath);
  sub->add_option("--algorithm", a->algorithm, "search method (see above)")->capture_default_str();
  sub->add_option("--budget", a->budget,
                  "objective evaluations (each simulates every scenario), 1.." +
                      std::to_string(kMaxBudget))
      ->capture_default_str();
  sub->add_option("--time-limit", a->time_limit, "stop after this many seconds (0: none)")
      ->check([](const std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !std::isfinite(x) || x < 0)
          return "must be a finite number of seconds >= 0 (got '" + v + "')";
        return "";
      });
  sub->add_option("--seed", a->seed,
                  "random seed 0..2^64-1: the same seed gives the same gains")
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "OpenMP threads (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->add_option("--out", a->out, "output directory (default runs/<problem name>)")
      ->check(NonEmptyPath);
  sub->add_option("--resume", a->resume,
                  "continue the run of DIR (killed, interrupted or finished) from its journal, "
                  "with its problem and options")
      ->check(NonEmptyPath);
  sub->add_flag("--quiet", a->quiet, "no progress line on stderr");
  return {sub, [a] { return RunTune(*a); }};
}

}  // namespace dobtc::cli
