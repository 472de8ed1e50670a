#include "dobtc/tuner.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "dobtc/batch.hpp"
#include "dobtc/disturbance.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/evaluation_journal.hpp"
#include "internal/tune_context.hpp"

namespace dobtc {
namespace {

struct AlgorithmName {
  Algorithm algorithm;
  std::string_view name;
  std::string_view help;
};
constexpr std::array<AlgorithmName, 7> kAlgorithms{{
    {Algorithm::kPipeline, "pipeline",
     "isres (half the budget) -> cobyla from the 3 best distinct points -> ceres (sat/tanh)"},
    {Algorithm::kIsres, "isres", "NLopt GN_ISRES: global, constraints by stochastic ranking"},
    {Algorithm::kAuglagIsres, "auglag-isres",
     "NLopt AUGLAG (augmented Lagrangian) around GN_ISRES: global"},
    {Algorithm::kCobyla, "cobyla", "NLopt LN_COBYLA from the baseline: local, constrained"},
    {Algorithm::kAuglagBobyqa, "auglag-bobyqa", "NLopt AUGLAG around LN_BOBYQA: local"},
    {Algorithm::kCeres, "ceres",
     "Ceres least-squares refinement from the baseline, AutoDiff through the kernel (sat/tanh)"},
    {Algorithm::kRandom, "random", "uniform random search in the boxes (a yardstick)"},
}};

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Up to `count` feasible points of `history`, best first, at least `min_distance` apart in
/// the unit cube (max norm); the incumbent if none is feasible.
std::vector<std::vector<double>> DistinctStarts(const internal::TuneContext& ctx,
                                                const std::vector<HistoryRow>& history,
                                                int count, double min_distance) {
  std::vector<const HistoryRow*> rows;
  for (const HistoryRow& r : history)
    if (r.feasible) rows.push_back(&r);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const HistoryRow* a, const HistoryRow* b) { return a->cost < b->cost; });
  std::vector<std::vector<double>> starts;
  for (const HistoryRow* r : rows) {
    const std::vector<double> u = ctx.Space().ToUnit(r->gains);
    bool far = true;
    for (const auto& s : starts) {
      double d = 0;
      for (std::size_t i = 0; i < u.size(); ++i) d = std::max(d, std::fabs(u[i] - s[i]));
      far = far && d >= min_distance;
    }
    if (far) starts.push_back(u);
    if (static_cast<int>(starts.size()) >= count) break;
  }
  if (starts.empty()) starts.push_back(ctx.Space().ToUnit(ctx.Incumbent().gains));
  return starts;
}

}  // namespace

std::string_view ToString(Algorithm a) {
  for (const auto& n : kAlgorithms)
    if (n.algorithm == a) return n.name;
  return "?";
}
std::optional<Algorithm> AlgorithmFromString(std::string_view s) {
  for (const auto& n : kAlgorithms)
    if (n.name == s) return n.algorithm;
  return std::nullopt;
}
std::string AlgorithmNames() {
  std::string out;
  for (const auto& n : kAlgorithms) out += (out.empty() ? "" : ", ") + std::string(n.name);
  return out;
}
std::string AlgorithmHelp() {
  std::string out;
  for (const auto& n : kAlgorithms)
    out += "  " + std::string(n.name) + std::string(16 - n.name.size(), ' ') +
           std::string(n.help) + "\n";
  return out;
}

namespace internal {

void TuneContext::Count(long n, const Evaluation& e) {
  used_ += n;
  if (e.feasible) {
    double cur = best_live_.load();
    while (e.cost < cur && !best_live_.compare_exchange_weak(cur, e.cost)) {
    }
  }
  if (!options_.progress && !options_.on_evaluation) return;
  std::lock_guard<std::mutex> lock(mu_);
  const double t = Elapsed();
  if (options_.on_evaluation) {
    HistoryRow r;
    r.evaluation = ++evaluated_;
    r.elapsed = t;
    r.stage = stage_;
    r.cost = e.cost;
    r.feasible = e.feasible;
    r.max_violation = e.max_violation;
    r.best_feasible = best_live_.load();
    r.gains = e.gains;
    options_.on_evaluation(r);
  }
  if (!options_.progress) return;
  if (t - last_report_ < 0.25 && used_.load() < options_.budget) return;
  last_report_ = t;
  options_.progress(TuneProgress{used_.load(), options_.budget, t, best_live_.load(), stage_});
}

std::vector<Evaluation> TuneContext::EvaluateMany(const std::vector<std::vector<double>>& us,
                                                  Trace& trace) {
  std::vector<Gains> gains;
  for (const auto& u : us) gains.push_back(space_.ToGains(u));
  std::vector<Evaluation> out = evaluator_.EvaluateMany(gains);
  for (const Evaluation& e : out) {
    Count(1, e);
    trace.Add(e, Elapsed());
  }
  return out;
}

void TuneContext::Merge(const Trace& trace) {
  for (std::size_t i = 0; i < trace.points.size(); ++i) {
    const Evaluation& e = trace.points[i];
    if (Better(e, incumbent_)) incumbent_ = e;
    HistoryRow r;
    r.evaluation = static_cast<long>(history_.size()) + 1;
    r.elapsed = trace.times[i];
    r.stage = trace.stage;
    r.cost = e.cost;
    r.feasible = e.feasible;
    r.max_violation = e.max_violation;
    r.best_feasible = incumbent_.feasible ? incumbent_.cost : kInf;
    r.gains = e.gains;
    history_.push_back(std::move(r));
  }
}

void RunRandomStage(TuneContext& ctx, long max_evals, std::uint64_t seed, Trace& trace) {
  SplitMix64 rng(seed);
  const int n = ctx.Space().Dimension();
  constexpr long kChunk = 4 * kBatchLanes;  // points per batch-kernel call
  long done = 0;
  while (done < max_evals && !ctx.Interrupted()) {
    const long m = std::min(kChunk, max_evals - done);
    std::vector<std::vector<double>> us(static_cast<std::size_t>(m), std::vector<double>(n));
    for (auto& u : us)
      for (double& x : u) x = rng.Uniform();
    ctx.EvaluateMany(us, trace);
    done += m;
  }
}

}  // namespace internal

void CheckTuneInputs(const Problem& problem, const TuneOptions& options) {
  if (options.budget < 1) throw InputError("--budget", 0, "", "must be >= 1");
  const SearchSpace01 space(problem.search, problem.baseline);
  if (space.Dimension() == 0)
    throw InputError(problem.path, 0, "[search]",
                     "nothing to search: give at least one gain a [lo, hi] box");
  if (options.algorithm == Algorithm::kCeres && problem.sim.switch_function == SwitchFunction::kSgn)
    throw InputError(problem.path, 0, "[simulation] switch",
                     "the ceres algorithm needs smooth switching (sat or tanh), not sgn");
}

TuneSummary Tune(const Problem& problem, const TuneOptions& options) {
  CheckTuneInputs(problem, options);
  const SearchSpace01 space(problem.search, problem.baseline);
  const ObjectiveEvaluator evaluator(problem, options.threads);
  std::optional<JournalingEvaluator> journaled;
  if (options.journal) journaled.emplace(evaluator, *options.journal);
  const PointEvaluator& points = journaled ? static_cast<const PointEvaluator&>(*journaled)
                                           : static_cast<const PointEvaluator&>(evaluator);
  internal::TuneContext ctx(points, space, options, &evaluator);
  TuneSummary out;
  out.algorithm = std::string(ToString(options.algorithm));
  out.seed = options.seed;
  out.baseline = evaluator.Baseline();
  {
    internal::Trace t("baseline");
    t.Add(evaluator.Baseline());
    ctx.Merge(t);
    if (!space.Contains(problem.baseline)) ctx.DropIncumbent();
  }
  const std::vector<double> u0 = space.ToUnit(problem.baseline);
  const long budget = options.budget - 1;  // the baseline was one evaluation
  const bool smooth = problem.sim.switch_function != SwitchFunction::kSgn;

  auto run_nlopt = [&](Algorithm a, const std::vector<double>& start, long evals,
                       std::uint64_t seed, const std::string& stage) {
    internal::Trace t(stage);
    ctx.SetStage(stage);
    internal::RunNloptStage(ctx, a, start, evals, seed, t);
    ctx.Merge(t);
    out.stages.push_back(stage + ": " + std::to_string(t.points.size()) + " evaluations");
  };
  auto run_ceres = [&](const Gains& start, long evals) {
    internal::Trace t("ceres");
    ctx.SetStage("ceres");
    std::string msg;
    internal::RunCeresStage(ctx, start, evals, t, &msg);
    ctx.Merge(t);
    out.stages.push_back("ceres: " + msg);
  };
  auto multistart = [&](long evals) {
    const std::vector<std::vector<double>> starts = DistinctStarts(ctx, ctx.History(), 3, 0.05);
    const int n = static_cast<int>(starts.size());
    const long each = std::max<long>(1, evals / n);
    std::vector<internal::Trace> traces(static_cast<std::size_t>(n));
    const int threads = std::max(1, std::min(options.threads, n));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int i = 0; i < n; ++i) {
      traces[static_cast<std::size_t>(i)].stage = "cobyla#" + std::to_string(i + 1);
      internal::RunNloptStage(ctx, Algorithm::kCobyla, starts[static_cast<std::size_t>(i)], each,
                              options.seed + 1000 + static_cast<std::uint64_t>(i),
                              traces[static_cast<std::size_t>(i)]);
    }
    for (const auto& t : traces) {  // fixed order: independent of the thread count
      ctx.Merge(t);
      out.stages.push_back(t.stage + ": " + std::to_string(t.points.size()) + " evaluations");
    }
  };

  switch (options.algorithm) {
    case Algorithm::kPipeline: {
      run_nlopt(Algorithm::kIsres, u0, budget / 2, options.seed, "isres");
      const long local = smooth ? (ctx.Remaining() * 4) / 5 : ctx.Remaining();
      if (!ctx.Interrupted()) {
        ctx.SetStage("cobyla");
        multistart(local);
      }
      if (smooth && !ctx.Interrupted() && ctx.Remaining() > 0)
        run_ceres(ctx.Incumbent().gains, ctx.Remaining());
      break;
    }
    case Algorithm::kIsres:
    case Algorithm::kAuglagIsres:
    case Algorithm::kCobyla:
    case Algorithm::kAuglagBobyqa:
      run_nlopt(options.algorithm, u0, budget, options.seed, std::string(ToString(options.algorithm)));
      break;
    case Algorithm::kCeres:
      if (!smooth)
        throw InputError(problem.path, 0, "[simulation] switch",
                         "the ceres algorithm needs smooth switching (sat or tanh), not sgn");
      run_ceres(problem.baseline, budget);
      break;
    case Algorithm::kRandom: {
      internal::Trace t("random");
      ctx.SetStage("random");
      internal::RunRandomStage(ctx, budget, options.seed, t);
      ctx.Merge(t);
      out.stages.push_back("random: " + std::to_string(t.points.size()) + " evaluations");
      break;
    }
  }

  out.best = ctx.Incumbent();
  if (out.best.metrics.empty() && !out.best.constraints.empty()) {
    // Replayed from the journal (which keeps what the optimisers read, not the per-scenario
    // metrics): simulated again for the report. Deterministic, so the same cost to the bit.
    const Evaluation full = evaluator.Evaluate(out.best.gains);
    if (!(full.cost == out.best.cost || (std::isnan(full.cost) && std::isnan(out.best.cost))) ||
        full.feasible != out.best.feasible)
      throw std::logic_error("journal replay: the best point's recorded cost " +
                             std::to_string(out.best.cost) + " differs from its simulation " +
                             std::to_string(full.cost));
    out.best.metrics = full.metrics;
  }
  if (journaled) {
    out.replayed = journaled->Replayed();
    out.simulated = journaled->Simulated();
  }
  out.found_feasible = out.best.feasible;
  out.history = std::move(ctx.History());
  out.evaluations = ctx.Used();  // budget units: autodiff rollouts are charged too
  out.wall_time = ctx.Elapsed();
  out.interrupted = ctx.Interrupted();
  if (options.stop && options.stop->load())
    out.termination = "interrupted (stop requested): best point so far";
  else if (out.interrupted)
    out.termination = "time limit reached: best point so far";
  else
    out.termination = "budget or convergence";
  return out;
}

}  // namespace dobtc
