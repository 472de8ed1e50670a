// ProblemApi's operations written once for both kinds (tune on TuneJob, pareto on FrontKind)
// and OpenProblem.

#include "dobtc/problem_api.hpp"

#include <optional>
#include <variant>

#include "problem_kinds.hpp"
#include "dobtc/atomic_file.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/evaluation_journal.hpp"
#include "dobtc/front_kind.hpp"
#include "dobtc/holdout.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/output_set.hpp"
#include "dobtc/report.hpp"
#include "dobtc/tune_job.hpp"

namespace dobtc {
namespace {

void CheckThreads(int threads) {
  if (threads < 1 || threads > 256) throw InputError("threads", 0, "", "must be in 1..256");
}

/// The holdout draws asked for (-1: the CLI's default), checked against the problem's draws.
int HoldoutDraws(int asked, bool has_draws) {
  if (asked < 0) return has_draws ? kDefaultHoldoutDraws : 0;
  if (asked > kMaxHoldoutDraws)
    throw InputError("holdout", 0, "", "must be in 0.." + std::to_string(kMaxHoldoutDraws));
  if (asked > 0 && !has_draws)
    throw InputError("holdout", 0, "",
                     "the problem has no noise draws ([sensors] noise) or plant draws "
                     "([uncertainty]) to hold out: use holdout 0");
  return asked;
}

std::string StopReason(const StopCheck& stop) {
  if (!stop.flag || !stop.flag->load()) return "";
  return stop.reason ? stop.reason() : "a stop request";
}

}  // namespace

namespace api_internal {

void CheckIndex(long index, std::size_t count, const std::string& key, const std::string& none) {
  if (index >= 0 && index < static_cast<long>(count)) return;
  throw InputError(key, 0, "", count == 1 && !none.empty()
                                   ? none
                                   : "must be in 0.." + std::to_string(count - 1));
}

void CheckSimulateOutputs(const std::string& json, const std::string& trajectory, long steps,
                          long stride) {
  // --trajectory rows above this are taken for a mistake: 2e6 rows are ~130 MB in memory and
  // ~300 MB of CSV (20 times the default problem's 1e5 samples).
  constexpr long kMaxTrajectoryRows = 2'000'000;
  if (!json.empty()) CheckOutputPath(json, "--json");
  if (!trajectory.empty()) {
    CheckOutputPath(trajectory, "--trajectory");
    const long rows = steps / stride + 1;
    if (rows > kMaxTrajectoryRows)
      throw InputError("--stride", 0, "",
                       "the trajectory would have " + std::to_string(rows) + " rows (N = " +
                           std::to_string(steps) + " samples, stride " + std::to_string(stride) +
                           "), more than the " + std::to_string(kMaxTrajectoryRows) +
                           " allowed: use --stride " +
                           std::to_string(steps / kMaxTrajectoryRows + 1) + " or more");
  }
  if (json == "-" && trajectory == "-")
    throw InputError("--json/--trajectory", 0, "", "only one of them can be - (stdout)");
}

}  // namespace api_internal

nlohmann::ordered_json ProblemApi::Evaluate(const std::vector<nlohmann::json>& gains,
                                           int threads) const {
  if (gains.size() < 1 || gains.size() > kMaxEvaluateBatch)
    throw InputError("gains", 0, "", "must be 1.." + std::to_string(kMaxEvaluateBatch) +
                                         " gain sets (got " + std::to_string(gains.size()) + ")");
  CheckThreads(threads);
  std::vector<Design> designs;
  std::vector<nlohmann::ordered_json> forms(gains.size());
  for (std::size_t i = 0; i < gains.size(); ++i) designs.push_back(DesignOf(gains[i], &forms[i]));
  const std::unique_ptr<PointEvaluator> objective = Objective(threads);
  const std::vector<Evaluation> evaluations = objective->EvaluateMany(designs);
  const std::vector<std::string>& names = objective->ConstraintNames();
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < evaluations.size(); ++i) {
    const Evaluation& e = evaluations[i];
    nlohmann::ordered_json j;
    j["gains"] = forms[i];
    j["cost"] = JsonNumber(e.cost);
    j["feasible"] = e.feasible;
    j["max_violation"] = JsonNumber(e.max_violation);
    j["constraints"] = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < e.constraints.size() && k < names.size(); ++k)
      j["constraints"][names[k]] = JsonNumber(e.constraints[k]);
    out.push_back(std::move(j));
  }
  return out;
}

nlohmann::ordered_json ProblemApi::Tune(const ProblemTuneOptions& o) const {
  const std::optional<Algorithm> algorithm = AlgorithmFromString(o.algorithm);
  if (!algorithm)
    throw InputError("algorithm", 0, "", "unknown algorithm '" + o.algorithm + "' (one of " +
                                             AlgorithmNames() + ")");
  if (o.budget < 1 || o.budget > kMaxBudget)
    throw InputError("budget", 0, "", "must be an integer in 1.." + std::to_string(kMaxBudget));
  CheckThreads(o.threads);
  TuneOptions opt;
  opt.algorithm = *algorithm;
  opt.budget = o.budget;
  opt.seed = o.seed;
  opt.time_limit = o.time_limit;
  opt.threads = o.threads;
  opt.stop = o.stop.flag;
  opt.progress = o.progress;
  const std::unique_ptr<TuneJob> job = MakeTuneJob(problem_, o.gains_from, opt, "gains_from");
  const int holdout = HoldoutDraws(o.holdout, job->HasHoldoutDraws());
  std::unique_ptr<OutputSet> set;
  std::unique_ptr<EvaluationJournal> journal;
  if (!o.out.empty()) {  // the CLI's output set: staging directory, journal, one swap
    set = std::make_unique<OutputSet>(o.out, "out");
    set->Begin(false);
    journal = std::make_unique<EvaluationJournal>(EvaluationJournal::Create(
        set->StagingPath("journal.txt"),
        TuneJournalHeader(*job, path_, text_, o.algorithm, opt, o.gains_from)));
    opt.journal = journal.get();
  }
  const TuneSummary s = job->Run(opt);
  TuneRunFacts facts;
  facts.problem_file = path_;
  facts.threads = o.threads;
  facts.budget = opt.budget;
  facts.signal = StopReason(o.stop);
  facts.holdout = holdout;
  TuneReport report = ReportTune(*job, s, facts);
  if (set) {
    journal->Sync();
    set->Commit(report.files);
  }
  return std::move(report.summary);
}

nlohmann::ordered_json ProblemApi::Pareto(const ProblemParetoOptions& o) const {
  CheckParetoPoints(o.points, "points");
  if (o.budget < 1 || o.budget > kMaxBudget)
    throw InputError("budget", 0, "", "must be an integer in 1.." + std::to_string(kMaxBudget));
  CheckParetoBudget(o.points, o.budget, "budget");
  CheckThreads(o.threads);
  const std::unique_ptr<FrontKind> kind = MakeFrontKind(problem_, o.metric, o.threads, "metric");
  const int holdout = HoldoutDraws(o.holdout, kind->HasHoldoutDraws());
  ParetoOptions p;
  p.metric = o.metric;
  p.points = o.points;
  p.budget = o.budget;
  p.seed = o.seed;
  p.threads = o.threads;
  p.stop = o.stop.flag;
  p.progress = o.progress;
  // The CLI's output set (output_set.hpp): checked before the first rung, replaced whole.
  std::unique_ptr<OutputSet> set;
  if (!o.out.empty()) {
    set = std::make_unique<OutputSet>(o.out, "out", ParetoOutputLayout());
    set->Begin(false);
  }
  if (!StopReason(o.stop).empty()) return nullptr;  // stopped before the ladder: nothing written
  const ParetoSummary s = kind->Run(kind->Switch(), p);
  std::map<std::string, std::string> files;
  const nlohmann::ordered_json front = AddFront(files, "", *kind, kind->Switch(), s,
                                          FrontRunFacts{o.points, o.budget, o.seed, o.threads,
                                                        holdout});
  if (set) {
    // front.png is missing where gnuplot is (PlotParetoFronts says why; the CLI warns).
    PlotParetoFronts(set->Staging(), "front", kind->Name() + ": objective against " + o.metric,
                     o.metric, {FrontSeriesOf(kind->Name(), s)}, "gnuplot", set->Dir());
    set->Commit(files);
  }
  return front;
}

std::unique_ptr<ProblemApi> OpenProblem(const std::string& path) {
  std::string text;
  AnyProblem any = LoadAnyProblem(path, &text);
  if (auto* v = std::get_if<VehicleProblem>(&any))
    return api_internal::MakeVehicleProblemApi(path, std::move(text), std::move(*v));
  return api_internal::MakeChannelProblemApi(path, std::move(text),
                                             std::get<Problem>(std::move(any)));
}

void CheckParetoPoints(int points, const std::string& key) {
  if (points < 1 || points > kMaxParetoPoints)
    throw InputError(key, 0, "", "must be 1.." + std::to_string(kMaxParetoPoints));
}

void CheckParetoBudget(int points, long budget, const std::string& key) {
  if (budget < MinParetoBudget(points))
    throw InputError(key, 0, "",
                     "must be >= " + std::to_string(MinParetoBudget(points)) + " for " +
                         std::to_string(points) + " points (" + std::to_string(kMinRungBudget) +
                         " evaluations for each of the ladder's runs; got " +
                         std::to_string(budget) + ")");
}

}  // namespace dobtc
