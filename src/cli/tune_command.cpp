// dobtc tune PROBLEM [--algorithm NAME] [--budget EVALS] [--time-limit S] [--seed S]
//                    [--threads N] [--out DIR] [--gains-from DIR...]   (SPEC 9, SPEC 10)
// dobtc tune --resume DIR
//
// The flow, for channel and vehicle problems alike: check every input and the output
// directory, open the output set's staging directory with its journal, search (the kind's
// TuneJob), commit DIR/{gains.json, summary.json, history.csv, journal.txt} as one set.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <variant>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "search_run.hpp"
#include "dobtc/criterion_notes.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/evaluation_journal.hpp"
#include "dobtc/format.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/objective.hpp"
#include "dobtc/output_set.hpp"
#include "dobtc/problem.hpp"
#include "dobtc/problem_api.hpp"
#include "dobtc/rollout_farm.hpp"
#include "dobtc/tune_job.hpp"
#include "dobtc/tuner.hpp"
#include "dobtc/vehicle_problem.hpp"

namespace dobtc::cli {
namespace {

/// Every algorithm of the table (tuner.hpp) with its one-line description, for --help.
std::string AlgorithmHelp() {
  std::string out;
  for (const AlgorithmInfo& n : Algorithms())
    out += "  " + std::string(n.name) + std::string(16 - n.name.size(), ' ') +
           std::string(n.help) + "\n";
  return out;
}

struct TuneArgs {
  std::string problem, algorithm = "pipeline", out, resume;
  std::vector<std::string> gains_from;
  std::string budget = "3000", seed = "1";
  std::string holdout;  ///< --holdout N; empty: kDefaultHoldoutDraws if the problem has draws
  double time_limit = 0;
  int threads = 2;
  bool quiet = false;
};

// --- the flow -------------------------------------------------------------------------------------

/// The staging directory's history.csv while the search runs: one row per evaluation in
/// evaluation order, flushed at least every kFlushSeconds and at the first feasible point (the
/// committed history.csv is the final one, in the tuner's merged order).
class LiveHistory {
 public:
  static constexpr double kFlushSeconds = 2.0;
  LiveHistory(const std::string& path, const TuneJob& job)
      : job_(job), f_(std::fopen(path.c_str(), "w")) {
    if (f_) {
      std::fputs(job_.HistoryHeader().c_str(), f_);
      std::fflush(f_);
    }
  }
  ~LiveHistory() { Close(); }
  LiveHistory(const LiveHistory&) = delete;
  LiveHistory& operator=(const LiveHistory&) = delete;
  void Add(const HistoryRow& r) {
    if (!f_) return;
    std::fputs(job_.HistoryLine(r).c_str(), f_);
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
  const TuneJob& job_;
  std::FILE* f_;
  double last_flush_ = 0.0;
  bool any_feasible_ = false;
};

/// What a run is: the problem and the options, from the flags or, with --resume, from the
/// journal's header.
struct RunSpec {
  std::string problem, algorithm, budget, seed;
  double time_limit = 0;
  std::vector<std::string> gains_from;
  std::string fingerprint;  ///< of the problem text the journal answers (resume only)
};

/// The run a journal's header describes, every field checked (InputError naming the journal,
/// line 1 and the key): the header is input like a problem file. The whole journal is read
/// (every record checked) without changing it.
RunSpec SpecFromJournal(const nlohmann::json& h, const std::string& journal) {
  auto fail = [&](const std::string& key, const std::string& why) {
    throw InputError(journal, 1, key, "journal header: " + why);
  };
  auto field = [&](const char* key) -> const nlohmann::json& {
    if (!h.contains(key)) fail(key, "missing");
    return h.at(key);
  };
  auto text = [&](const char* key) {
    const nlohmann::json& v = field(key);
    if (!v.is_string() || v.get<std::string>().empty()) fail(key, "must be a non-empty string");
    return v.get<std::string>();
  };
  RunSpec r;
  r.problem = text("problem");
  r.algorithm = text("algorithm");
  if (!AlgorithmFromString(r.algorithm))
    fail("algorithm", "unknown algorithm '" + r.algorithm + "' (one of " + AlgorithmNames() + ")");
  // Whole numbers only: a budget of 300.5 or a seed of -1 is not what any run wrote (nlohmann
  // would truncate the one and wrap the other).
  const nlohmann::json& budget = field("budget");
  if (!budget.is_number_integer() || budget.get<long long>() < 1 ||
      budget.get<long long>() > kMaxBudget)
    fail("budget", "must be an integer in 1.." + std::to_string(kMaxBudget) + " (got " +
                       budget.dump() + ")");
  r.budget = std::to_string(budget.get<long long>());
  const nlohmann::json& seed = field("seed");
  if (!seed.is_number_unsigned())
    fail("seed", "must be an integer in 0..2^64-1 (got " + seed.dump() + ")");
  r.seed = std::to_string(seed.get<std::uint64_t>());
  const nlohmann::json& time_limit = field("time_limit");
  if (!time_limit.is_number() || !std::isfinite(time_limit.get<double>()) ||
      time_limit.get<double>() < 0)
    fail("time_limit", "must be a finite number of seconds >= 0 (got " + time_limit.dump() + ")");
  r.time_limit = time_limit.get<double>();
  if (h.contains("gains_from")) {
    const nlohmann::json& g = h.at("gains_from");
    if (!g.is_array()) fail("gains_from", "must be an array of paths");
    for (const nlohmann::json& p : g) {
      if (!p.is_string() || p.get<std::string>().empty())
        fail("gains_from", "must be an array of paths (non-empty strings)");
      r.gains_from.push_back(p.get<std::string>());
    }
  }
  r.fingerprint = text("problem_fnv1a");
  return r;
}

/// Before a resume writes anything: the records have the problem's shape, and the best of
/// them (where the resumed run would end unless it finds better) is what its simulation gives
/// (a journal whose records lie would otherwise steer the search, and be found out only when
/// the run's end re-simulates its best point).
void CheckRecordsFit(const EvaluationJournal& journal, const TuneJob& job) {
  const long best = journal.BestRecord();
  if (best < 0) return;
  const Evaluation& r = journal.Recorded()[static_cast<std::size_t>(best)];
  const Design base = job.BaselineDesign();
  bool same = r.design.size() == base.size();
  for (std::size_t c = 0; same && c < base.size(); ++c)
    same = r.design[c].Gamma.size() == base[c].Gamma.size();
  if (!same)
    throw InputError(journal.Path(), 2, "",
                     "the records' designs have " + std::to_string(r.design.size()) +
                         " channel(s) of other observer orders than this problem's: the "
                         "journal is not of this problem (start a new run)");
  if (const std::string why = EvaluationJournal::Disagreement(r, job.Simulate(r.design));
      !why.empty())
    throw InputError(journal.Path(), static_cast<int>(best) + 2, "", "the best record: " + why);
}

int RunTune(const TuneArgs& a) {
  // Everything about the inputs and the output directory is checked before the search.
  const bool resume = !a.resume.empty();
  std::unique_ptr<OutputSet> set;
  std::optional<EvaluationJournal> recorded;  // --resume: the journal as it is, read only
  RunSpec spec{a.problem, a.algorithm, a.budget, a.seed, a.time_limit, a.gains_from, ""};
  if (resume) {
    if (!a.problem.empty() || !a.out.empty() || !a.gains_from.empty())
      throw InputError("--resume", 0, "",
                       "takes the problem and the options from DIR's journal: give only "
                       "--resume DIR (and --threads, --quiet, --holdout)");
    set = std::make_unique<OutputSet>(a.resume, "--resume");
    const std::string journal = set->ResumableJournal();
    if (journal.empty())
      throw InputError(a.resume, 0, "", "--resume: no journal to resume (neither " +
                                            set->Staging() + "/journal.txt nor " + set->Dir() +
                                            "/journal.txt exists)");
    recorded.emplace(EvaluationJournal::Read(journal));
    spec = SpecFromJournal(recorded->Header(), journal);
  } else if (a.problem.empty()) {
    throw InputError("tune", 0, "", "a PROBLEM file is required (or --resume DIR)");
  }
  const std::optional<Algorithm> algorithm = AlgorithmFromString(spec.algorithm);
  if (!algorithm)
    throw InputError("--algorithm", 0, "", "unknown algorithm '" + spec.algorithm + "' (one of " +
                                               AlgorithmNames() + ")");
  TuneOptions opt;
  opt.algorithm = *algorithm;
  opt.budget = static_cast<long>(ParseInteger(spec.budget, "--budget", 1, kMaxBudget));
  opt.seed = ParseInteger(spec.seed, "--seed", 0, std::numeric_limits<std::uint64_t>::max());
  opt.time_limit = spec.time_limit;
  opt.threads = a.threads;
  opt.stop = StopSignals::Flag();

  std::string problem_text;
  AnyProblem any = LoadAnyProblem(spec.problem, &problem_text);
  CheckSameFileOnEveryRank(spec.problem, problem_text);  // an MPI run's ranks (rollout_farm.hpp)
  if (resume && spec.fingerprint != Fingerprint(problem_text))
    throw InputError(spec.problem, 0, "",
                     "changed since the run in " + set->Dir() +
                         " started (its journal answers the old problem): start a new run");
  std::unique_ptr<TuneJob> job = MakeTuneJob(std::move(any), spec.gains_from, opt);
  if (recorded) CheckRecordsFit(*recorded, *job);
  int holdout = job->HasHoldoutDraws() ? kDefaultHoldoutDraws : 0;
  if (!a.holdout.empty()) {
    holdout = static_cast<int>(ParseInteger(a.holdout, "--holdout", 0, kMaxHoldoutDraws));
    if (holdout > 0 && !job->HasHoldoutDraws())
      throw InputError("--holdout", 0, "",
                       "the problem has no noise draws ([sensors] noise) or plant draws "
                       "([uncertainty]) to hold out: use --holdout 0");
  }
  if (!set)
    set = std::make_unique<OutputSet>(
        a.out.empty() ? "runs/" + SafeDirectoryName(job->Name()) : a.out,
        a.out.empty() ? "the default output directory runs/<name>" : "--out");
  const std::string out_dir = set->Dir();

  set->Begin(resume);
  std::unique_ptr<EvaluationJournal> journal;
  if (resume) {
    journal = std::make_unique<EvaluationJournal>(
        EvaluationJournal::Resume(set->StagingPath("journal.txt")));
  } else {
    const nlohmann::json header =
        TuneJournalHeader(*job, spec.problem, problem_text, spec.algorithm, opt, spec.gains_from);
    journal = std::make_unique<EvaluationJournal>(
        EvaluationJournal::Create(set->StagingPath("journal.txt"), header));
  }
  opt.journal = journal.get();
  LiveHistory live(set->StagingPath("history.csv"), *job);
  opt.on_evaluation = [&live](const HistoryRow& r) { live.Add(r); };

  const StopSignals signals;
  std::optional<TuneSummary> run;
  {
    ProgressLine line(a.quiet);
    if (!a.quiet)
      opt.progress = [&line](const TuneProgress& p) { line.Show(TuneProgressText("tune", p), p.elapsed); };
    run = job->Run(opt);
  }
  const TuneSummary& s = *run;
  live.Close();

  TuneRunFacts facts;
  facts.problem_file = spec.problem;
  facts.threads = a.threads;
  facts.budget = opt.budget;
  facts.resumed = resume;
  facts.signal = StopSignals::Received();
  facts.holdout = holdout;
  const TuneReport report = ReportTune(*job, s, facts);
  const std::string& termination = report.termination;
  const std::optional<HoldoutScore>& held = report.holdout;
  const std::string& holdout_warning = report.holdout_warning;
  journal->Sync();
  set->Commit(report.files);

  std::printf("%s (%s)\n", job->Headline(s).c_str(), termination.c_str());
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
  std::printf("%s", job->TunedLines(s).c_str());
  if (held) std::printf("%s", HoldoutLine(*held).c_str());
  if (!holdout_warning.empty()) std::fprintf(stderr, "dobtc: %s\n", holdout_warning.c_str());
  std::printf("  wrote %s/{gains.json,summary.json,history.csv,journal.txt}%s\n", out_dir.c_str(),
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
      "hurwitz = C1, C4, none; D1 and D2 always) and the u_max / tv limits.\n"
      "Writes DIR/gains.json (readable by --gains; only if a feasible point was found),\n"
      "DIR/summary.json, DIR/history.csv and DIR/journal.txt as one set: DIR is replaced as a\n"
      "whole (it must be new, empty or an earlier tune output). While it runs, DIR.partial/\n"
      "holds the journal of every evaluation and a live history.csv (flushed every 2 s).\n"
      "Exit 1 if no feasible point was found. Ctrl-C, SIGTERM or SIGHUP stop it and write the\n"
      "best point so far (\"interrupted\": true). After any stop, even SIGKILL,\n"
      "`dobtc tune --resume DIR` replays the journal and continues to the same gains as an\n"
      "uninterrupted run.\n"
      "A vehicle problem (SPEC 10) searches every channel's [vehicle.<ch>.search] together on\n"
      "the coupled vehicle (objective summed over channels, normalised per channel and\n"
      "rollout by the baseline, over scenarios x [uncertainty] plants) and writes the vehicle\n"
      "gains form {\"roll\": {...}, ...}.\n"
      "Algorithms:\n" + AlgorithmHelp());
  sub->add_option("problem", a->problem, "problem file (TOML, SPEC 8 or SPEC 10)")
      ->check(NonEmptyPath);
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
  sub->add_option("--seed", a->seed, "random seed 0..2^64-1: the same seed gives the same gains")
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
  sub->add_option("--holdout", a->holdout,
                  "after the search, score the tuned and baseline gains on N fresh noise and\n"
                  "plant draws the search never saw (summary.json \"holdout\"; a warning if\n"
                  "the ratio is more than 10% worse than in sample); 0 skips; default " +
                      std::to_string(kDefaultHoldoutDraws) + " for a problem with draws, else 0");
  sub->add_option("--gains-from", a->gains_from,
                  "vehicle problems: start from these tune output directories (one per\n"
                  "channel, each DIR/gains.json with the channel its summary.json names) or\n"
                  "vehicle gains files; channels not given start from the file's gains")
      ->check(NonEmptyPath);
  return {sub, [a] { return RunTune(*a); }};
}

}  // namespace dobtc::cli
