// NLopt stages of the tuner: the objective and the constraints of one point come from one
// evaluation (cached: NLopt asks for f and then the constraints at the same x). No exception
// crosses NLopt's C callbacks: they are caught, the run is force-stopped, and rethrown after.

#include <nlopt.hpp>

#include <cmath>
#include <exception>
#include <limits>

#include "tune_context.hpp"

namespace dobtc::internal {
namespace {

// NLopt needs finite objective values: a diverged point scores this (and is infeasible).
constexpr double kDivergedCost = 1e6;

struct Callback {
  TuneContext* ctx;
  Trace* trace;
  nlopt::opt* opt;
  long max_evals;
  long evals = 0;
  std::vector<double> last_u;
  Evaluation last;
  std::exception_ptr error;

  const Evaluation* At(unsigned n, const double* x) {
    std::vector<double> u(x, x + n);
    if (evals > 0 && u == last_u) return &last;
    if (evals >= max_evals || ctx->Interrupted() || ctx->Remaining() <= 0) {
      opt->force_stop();
      return nullptr;
    }
    last = ctx->Evaluate(u, *trace);
    last_u = std::move(u);
    ++evals;
    return &last;
  }
};

double Objective(unsigned n, const double* x, double* grad, void* data) {
  auto* cb = static_cast<Callback*>(data);
  if (grad) std::fill(grad, grad + n, 0.0);  // derivative-free algorithms only
  try {
    const Evaluation* e = cb->At(n, x);
    if (!e) return kDivergedCost;
    return std::isfinite(e->cost) ? e->cost : kDivergedCost;
  } catch (...) {
    cb->error = std::current_exception();
    cb->opt->force_stop();
    return kDivergedCost;
  }
}

void Constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                 void* data) {
  auto* cb = static_cast<Callback*>(data);
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(m) * n, 0.0);
  try {
    const Evaluation* e = cb->At(n, x);
    for (unsigned i = 0; i < m; ++i) result[i] = e ? e->constraints[i] : 1.0;
  } catch (...) {
    cb->error = std::current_exception();
    cb->opt->force_stop();
    for (unsigned i = 0; i < m; ++i) result[i] = 1.0;
  }
}

nlopt::algorithm Primary(Algorithm a) {
  switch (a) {
    case Algorithm::kIsres: return nlopt::GN_ISRES;
    case Algorithm::kAuglagIsres: return nlopt::AUGLAG;
    case Algorithm::kCobyla: return nlopt::LN_COBYLA;
    case Algorithm::kAuglagBobyqa: return nlopt::AUGLAG;
    default: return nlopt::LN_COBYLA;
  }
}

}  // namespace

void RunNloptStage(TuneContext& ctx, Algorithm algorithm, const std::vector<double>& u0,
                   long max_evals, std::uint64_t seed, Trace& trace) {
  const unsigned n = static_cast<unsigned>(ctx.Space().Dimension());
  if (max_evals <= 0 || n == 0) return;
  nlopt::opt opt(Primary(algorithm), n);
  const unsigned m = static_cast<unsigned>(ctx.Evaluator().ConstraintNames().size());
  Callback cb{&ctx, &trace, &opt, max_evals, 0, {}, {}, nullptr};
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_min_objective(Objective, &cb);
  opt.add_inequality_mconstraint(Constraints, &cb, std::vector<double>(m, 0.0));
  opt.set_maxeval(static_cast<int>(std::min<long>(max_evals, 1L << 30)));
  if (algorithm == Algorithm::kIsres || algorithm == Algorithm::kAuglagIsres)
    nlopt::srand(seed);  // ISRES's population; NLopt's generator is process-wide
  if (algorithm == Algorithm::kAuglagIsres || algorithm == Algorithm::kAuglagBobyqa) {
    nlopt::opt local(algorithm == Algorithm::kAuglagIsres ? nlopt::GN_ISRES : nlopt::LN_BOBYQA, n);
    local.set_lower_bounds(std::vector<double>(n, 0.0));
    local.set_upper_bounds(std::vector<double>(n, 1.0));
    local.set_xtol_rel(1e-4);
    local.set_maxeval(static_cast<int>(std::max<long>(50, max_evals / 10)));
    opt.set_local_optimizer(local);
  }
  if (algorithm == Algorithm::kCobyla || algorithm == Algorithm::kAuglagBobyqa) {
    opt.set_xtol_rel(1e-6);
    opt.set_initial_step(std::vector<double>(n, 0.1));  // a tenth of each box
  }
  std::vector<double> x = u0;
  double f = 0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
    // budget, time limit or Ctrl-C: the trace has everything evaluated so far
  } catch (const nlopt::roundoff_limited&) {
  } catch (const std::runtime_error&) {
    // NLopt's generic failure (e.g. a local method stuck on an infeasible start): keep the trace
  }
  if (cb.error) std::rethrow_exception(cb.error);
}

}  // namespace dobtc::internal
