// NLopt stages of the tuner: several independent instances (own seed or start) run
// concurrently, each on its own thread, against one gather-scatter evaluator
// (gather_scatter.hpp) that evaluates their pending points in one batch. The objective and the
// constraints of one point come from one evaluation (cached: NLopt asks for f and then the
// constraints at the same x). No exception crosses NLopt's C callbacks: they are caught, the
// run is force-stopped, and rethrown after.
//
// NLopt's random generator (ISRES's population) is a Mersenne twister whose state is
// thread-local in NLopt 2.7 (Debian's libnlopt0 2.7.1 has it in .tbss: mt19937ar.c's THREADLOCAL
// state), so nlopt::srand(seed) in an instance's own thread makes that instance's sequence
// depend on its seed only (the test RunNloptInstances.AreDeterministicWhateverTheThreadTiming
// checks it).

#include <nlopt.hpp>

#include <cmath>
#include <exception>
#include <limits>
#include <thread>

#include "gather_scatter.hpp"
#include "tune_context.hpp"

namespace dobtc::internal {
namespace {

// NLopt needs finite objective values: a diverged point scores this (and is infeasible).
constexpr double kDivergedCost = 1e6;

struct Callback {
  GatherScatter* gs;
  int index;
  nlopt::opt* opt;
  long max_evals;
  long evals = 0;
  bool stopped = false;
  std::vector<double> last_u;
  Evaluation last;
  std::exception_ptr error;

  const Evaluation* At(unsigned n, const double* x) {
    std::vector<double> u(x, x + n);
    if (evals > 0 && u == last_u) return &last;
    if (stopped || evals >= max_evals || !gs->Request(index, u, &last)) {
      stopped = true;
      opt->force_stop();
      return nullptr;
    }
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
    case Algorithm::kPipeline:
    case Algorithm::kCeres:
    case Algorithm::kRandom: break;  // not NLopt algorithms: a caller's bug
  }
  throw std::logic_error("RunNloptInstances: " + std::string(ToString(a)) +
                         " is not an NLopt algorithm");
}

}  // namespace

namespace {

/// One instance, on its own thread: builds its optimiser, seeds NLopt's (thread-local)
/// generator and runs to convergence, its budget or a stop.
void RunInstance(const TuneContext& ctx, Algorithm algorithm, const NloptInstance& in,
                 GatherScatter* gs, int index, std::exception_ptr* error) {
  const unsigned n = static_cast<unsigned>(ctx.Space().Dimension());
  const unsigned m = static_cast<unsigned>(ctx.Evaluator().ConstraintNames().size());
  try {
    nlopt::opt opt(Primary(algorithm), n);
    Callback cb{gs, index, &opt, in.max_evals, 0, false, {}, {}, nullptr};
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_min_objective(Objective, &cb);
    opt.add_inequality_mconstraint(Constraints, &cb, std::vector<double>(m, 0.0));
    opt.set_maxeval(static_cast<int>(std::min<long>(in.max_evals, 1L << 30)));
    nlopt::srand(in.seed);  // this thread's generator: ISRES's population
    if (algorithm == Algorithm::kIsres && in.population > 0)
      opt.set_population(static_cast<unsigned>(in.population));
    if (algorithm == Algorithm::kAuglagIsres || algorithm == Algorithm::kAuglagBobyqa) {
      nlopt::opt local(algorithm == Algorithm::kAuglagIsres ? nlopt::GN_ISRES : nlopt::LN_BOBYQA,
                       n);
      local.set_lower_bounds(std::vector<double>(n, 0.0));
      local.set_upper_bounds(std::vector<double>(n, 1.0));
      local.set_xtol_rel(1e-4);
      local.set_maxeval(static_cast<int>(std::max<long>(50, in.max_evals / 10)));
      if (algorithm == Algorithm::kAuglagIsres && in.population > 0)
        local.set_population(static_cast<unsigned>(in.population));
      opt.set_local_optimizer(local);
    }
    if (algorithm == Algorithm::kCobyla || algorithm == Algorithm::kAuglagBobyqa) {
      opt.set_xtol_rel(1e-6);
      opt.set_initial_step(std::vector<double>(n, 0.1));  // a tenth of each box
    }
    std::vector<double> x = in.u0;
    double f = 0;
    try {
      if (in.max_evals > 0) opt.optimize(x, f);
    } catch (const nlopt::forced_stop&) {
      // budget, time limit or Ctrl-C: the trace has everything evaluated so far
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::runtime_error&) {
      // NLopt's generic failure (e.g. a local method stuck on an infeasible start)
    }
    if (cb.error) *error = cb.error;
  } catch (...) {
    *error = std::current_exception();
  }
  gs->Finish(index);
}

}  // namespace

long RunNloptInstances(TuneContext& ctx, Algorithm algorithm,
                       const std::vector<NloptInstance>& instances, double deadline,
                       Trace& trace) {
  if (instances.empty() || ctx.Space().Dimension() == 0) return 0;
  std::vector<std::string> labels;
  for (const NloptInstance& in : instances) labels.push_back(in.label);
  GatherScatter gs(ctx, labels, deadline, trace);
  std::vector<std::exception_ptr> errors(instances.size());
  std::vector<std::thread> threads;
  threads.reserve(instances.size());
  std::exception_ptr spawn_error;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    try {
      threads.emplace_back(RunInstance, std::cref(ctx), algorithm, std::cref(instances[i]), &gs,
                           static_cast<int>(i), &errors[i]);
    } catch (...) {  // no thread for this one: it and the rest never post
      spawn_error = std::current_exception();
      for (std::size_t j = i; j < instances.size(); ++j) gs.Finish(static_cast<int>(j));
      break;
    }
  }
  gs.Coordinate();
  for (std::thread& t : threads) t.join();
  if (spawn_error) std::rethrow_exception(spawn_error);
  if (gs.Error()) std::rethrow_exception(gs.Error());
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return gs.Rounds();
}

void RunNloptStage(TuneContext& ctx, Algorithm algorithm, const std::vector<double>& u0,
                   long max_evals, std::uint64_t seed, Trace& trace) {
  NloptInstance in;
  in.u0 = u0;
  in.max_evals = max_evals;
  in.seed = seed;
  RunNloptInstances(ctx, algorithm, {in}, 0.0, trace);
}

}  // namespace dobtc::internal
