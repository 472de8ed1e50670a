#pragma once
/// \file objective.hpp
/// The tuning objective and constraints of a problem (SPEC 8 [objective], [search]).
///
/// cost = aggregate over scenarios s (mean or max) of  sum_m w_m metric_m(s) / n_m(s),
/// with n_m(s) = 1, or the baseline gains' metric in that scenario when normalize = "baseline"
/// (so the baseline scores the sum of the weights). A diverged rollout makes the cost +inf
/// and the point infeasible.
///
/// Constraints, each as c <= 0 (scaled to be O(1) near the boundary, for the optimisers):
///   the stability criteria of the constraint set (paper: C1-C4; hurwitz: C1, C4; none), and
///   always D1 and D2 (stability.hpp, the same code as `check`); u_max <= u_max_limit and
///   tv_per_s <= tv_limit in every scenario (a number or the baseline's value); no divergence.

#include <string>
#include <vector>

#include "dobtc/gains.hpp"
#include "dobtc/metrics.hpp"
#include "dobtc/problem.hpp"
#include "dobtc/stability.hpp"

namespace dobtc {

struct Evaluation {
  Gains gains;
  double cost = 0;                  ///< +inf if any rollout diverged
  bool feasible = false;            ///< every criterion holds and every limit is met
  std::vector<double> constraints;  ///< c_i <= 0 when satisfied; ConstraintNames() order
  double max_violation = 0;         ///< max(0, max_i c_i)
  std::vector<Metrics> metrics;     ///< per scenario
};

/// What a search stage needs of an objective: scores of points and the constraint names.
/// ObjectiveEvaluator is the real one; tests plug in analytic problems.
class PointEvaluator {
 public:
  virtual ~PointEvaluator() = default;
  virtual Evaluation Evaluate(const Gains& gains) const = 0;
  /// Several points; the default evaluates them one by one.
  virtual std::vector<Evaluation> EvaluateMany(const std::vector<Gains>& gains) const;
  virtual const std::vector<std::string>& ConstraintNames() const = 0;
  virtual const Evaluation& Baseline() const = 0;
};

class ObjectiveEvaluator : public PointEvaluator {
 public:
  /// Simulates the baseline gains once (for normalisation and "baseline" limits).
  ObjectiveEvaluator(const Problem& problem, int threads);

  /// Simulates every scenario with `gains` (in parallel over `threads`) and scores it.
  Evaluation Evaluate(const Gains& gains) const override;
  /// All points' rollouts in one batch-kernel call (packs of 8 rollouts, both cores).
  std::vector<Evaluation> EvaluateMany(const std::vector<Gains>& gains) const override;
  /// Scores precomputed rollouts (metrics per scenario) of `gains`.
  Evaluation Score(const Gains& gains, std::vector<Metrics> metrics) const;

  /// The cost of one scenario's metrics (weighted, normalised), +inf if diverged.
  double ScenarioCost(const Metrics& m, std::size_t scenario) const;

  const std::vector<std::string>& ConstraintNames() const override { return names_; }
  const Evaluation& Baseline() const override { return baseline_; }
  const Problem& GetProblem() const { return problem_; }
  int Threads() const { return threads_; }
  /// The normaliser n_m(s) of metric `name` in scenario s (1 unless normalize = baseline).
  double Normaliser(MetricId metric, std::size_t scenario) const;

 private:
  const Problem& problem_;
  LoopSetup setup_;  ///< problem_.Setup(), built once
  int threads_;
  std::vector<Metrics> baseline_metrics_;
  std::vector<std::string> names_;
  std::vector<double> u_max_limit_, tv_limit_;  ///< per scenario; empty = no limit
  Evaluation baseline_;
};

}  // namespace dobtc
