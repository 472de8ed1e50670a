#pragma once
/// \file tuner.hpp
/// Automated gain search (`dobtc tune`): minimise the problem's objective (objective.hpp)
/// over its [search] boxes subject to its constraints, with NLopt (global and local methods)
/// and a Ceres refinement for smooth switching.
///
/// Batches: the NLopt stages run several independent instances at once (different seeds or
/// starts), each on its own thread, against one gather-scatter evaluator that evaluates the
/// pending point of every instance in one PointEvaluator::EvaluateMany call (the batch kernel:
/// SIMD packs over OpenMP threads); the random search evaluates in chunks; the Ceres stage's
/// autodiff rollouts of all scenarios run in parallel.
///
/// Reproducibility: every random choice derives from `seed`; evaluations are bit-identical for
/// any thread count (batch.hpp); an instance's points depend only on its own results and the
/// number of instances only on the problem, so the batches, the history and the gains are the
/// same for any `threads` (unless a time limit or Ctrl-C cuts a run).

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dobtc/design.hpp"
#include "dobtc/objective.hpp"
#include "dobtc/problem.hpp"
#include "dobtc/search_space.hpp"

namespace dobtc {

enum class Algorithm {
  kPipeline,      ///< default: isres (global, 1/3) -> cobyla multistart (local) -> ceres (sat/tanh)
  kIsres,         ///< NLopt GN_ISRES, inequality constraints by stochastic ranking
  kAuglagIsres,   ///< NLopt AUGLAG (augmented Lagrangian) around GN_ISRES
  kCobyla,        ///< NLopt LN_COBYLA from the baseline (local, constrained)
  kAuglagBobyqa,  ///< NLopt AUGLAG around LN_BOBYQA (local)
  kCeres,         ///< Ceres least-squares refinement from the baseline (sat/tanh only)
  kRandom,        ///< uniform random search in the boxes (a yardstick)
};
namespace internal {
class StageKit;  // tuner.cpp: the stages a run function composes (global, multistart, ceres, random)
}
/// The algorithm table (the stage registry), one row per algorithm, in the order help lists
/// them: adding an algorithm is its enum value and its row in tuner.cpp, with its run
/// function there (an NLopt method also needs its NLopt mapping, nlopt_driver.cpp). TuneDesign
/// calls the row's `run`; the report and the CLI read the other fields.
struct AlgorithmInfo {
  Algorithm algorithm;
  std::string_view name;
  std::string_view help;
  /// Starts from the baseline and draws no random number: every seed gives the same run.
  bool seed_independent;
  /// Needs smooth switching (sat or tanh): the Ceres stage differentiates through the loop.
  bool needs_smooth_switching;
  /// Runs the algorithm's stages on the budget left after the baseline and any warm start.
  void (*run)(internal::StageKit& kit);
};
const std::vector<AlgorithmInfo>& Algorithms();
const AlgorithmInfo& Info(Algorithm a);
std::string_view ToString(Algorithm a);
std::optional<Algorithm> AlgorithmFromString(std::string_view s);
/// The names, comma-separated, for one-line messages.
std::string AlgorithmNames();

struct TuneProgress {
  long evaluations = 0;
  long budget = 0;
  double elapsed = 0;       ///< [s]
  double best_cost = 0;     ///< best feasible cost so far (+inf if none)
  std::string stage;
};

class EvaluationJournal;

/// One evaluated point, for history.csv.
struct HistoryRow {
  long evaluation = 0;
  double elapsed = 0;
  std::string stage;
  double cost = 0;
  bool feasible = false;
  double max_violation = 0;
  double best_feasible = 0;  ///< best feasible cost up to and including this row
  Design design;
};

struct TuneOptions {
  Algorithm algorithm = Algorithm::kPipeline;
  long budget = 3000;          ///< objective evaluations (each simulates every scenario)
  double time_limit = 0;       ///< [s]; 0 = none
  std::uint64_t seed = 1;
  int threads = 2;
  std::function<void(const TuneProgress&)> progress;  ///< called now and then (any thread)
  const std::atomic<bool>* stop = nullptr;            ///< set to stop early (Ctrl-C)
  /// If set, every evaluation is appended to it and its recorded evaluations are replayed
  /// instead of simulated (evaluation_journal.hpp: `tune --resume`).
  EvaluationJournal* journal = nullptr;
  /// Called once per evaluated point, in evaluation order, serialised (the live history.csv).
  std::function<void(const HistoryRow&)> on_evaluation;
  /// Designs evaluated first (after the baseline, in one batch, counted against the budget):
  /// the global stage may start from the best of them and they are candidates for the local
  /// stage's starts like every other point of the history. Each must have the space's channels.
  std::vector<Design> warm_start;
};

struct TuneSummary {
  std::string algorithm;
  std::uint64_t seed = 1;
  Evaluation baseline;
  Evaluation best;            ///< best feasible point, else the least infeasible one
  bool found_feasible = false;
  long evaluations = 0;        ///< budget used (a Ceres autodiff rollout is charged 60 / S)
  double wall_time = 0;        ///< [s]
  bool interrupted = false;    ///< stopped by Ctrl-C or the time limit
  std::string termination;     ///< why it stopped, in words
  std::vector<std::string> stages;  ///< what ran, with a result each ("ceres: kept", ...)
  std::vector<HistoryRow> history;
  long replayed = 0;   ///< evaluations answered from the journal (--resume)
  long simulated = 0;  ///< evaluations simulated (with a journal)
};

/// Throws the InputErrors Tune would throw before searching (nothing to search; the ceres
/// algorithm with sgn switching; a budget < 1), so that a caller can check before it prepares
/// outputs.
void CheckTuneInputs(const Problem& problem, const TuneOptions& options);

/// Runs the search of a channel problem (its [search] boxes, its objective). Throws
/// InputError if the problem has nothing to search.
TuneSummary Tune(const Problem& problem, const TuneOptions& options);

/// Runs the search over any design space: `evaluator` scores the designs of `space` (a
/// vehicle's, a replay of recorded evaluations, ...). The Ceres stage runs on
/// evaluator.ChannelObjective(), a channel objective with smooth switching; without one the
/// pipeline skips Ceres and the ceres algorithm throws InputError. Throws InputError if
/// the space has no dimension; std::invalid_argument if a warm-start design has the wrong size.
TuneSummary TuneDesign(const PointEvaluator& evaluator, const SearchSpace01& space,
                       const TuneOptions& options);

}  // namespace dobtc
