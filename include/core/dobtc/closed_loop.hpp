#pragma once
/// \file closed_loop.hpp
/// The sampled-data closed loop (SPEC 5), written once for every scalar type: double (scalar
/// rollouts), Pack<N> (the batch kernel) and ceres::Jet (autodiff through a rollout).
///
/// At each t_k = k h: read x_k; observer g0_k, g_j, dhat_k (eq. 4-5); control U_k (eq. 14);
/// hand the sample to the sink; then z_{k+1} by forward Euler and x_{k+1} by one RK4 step with
/// U_k held. The sink (metrics.hpp, a trajectory recorder, a residual writer) decides what is
/// kept; it returns false to stop early. Nothing here allocates.

#include "dobtc/disturbance.hpp"
#include "dobtc/gains.hpp"
#include "dobtc/observer.hpp"
#include "dobtc/plant.hpp"
#include "dobtc/simulation.hpp"

namespace dobtc {

/// What the loop computed at step k. T: state/gain type; D: disturbance value type.
template <typename T, typename D>
struct StepSample {
  long k;
  double t;
  ReferenceSample r;
  T xa, xb, U, dhat, zeta;
  D d;  ///< d(t_k)
};

/// Runs N = sim.Steps() steps from x(0) = 0. `q` is the observer order (Gamma_0..Gamma_q);
/// `ring` holds q * sim.Rule().RingSize() entries of T (simpson-window only, else may be null).
/// Returns the number of steps run. `Observer` is the paper's observer; benchmarks swap in one
/// with another integral (e.g. a naive re-summing Simpson) to run through this same loop.
template <typename T, typename D, typename Sink, typename Observer = DisturbanceObserver<T>>
DOBTC_INLINE long RunClosedLoop(const LoopSetup& setup, const GainsT<T>& gains, int q,
                                const DisturbanceCoefficients<D>& dist, T* ring, Sink& sink) {
  // Copies, not references: the sink's stores (doubles) could otherwise alias them, and the
  // compiler would reload every constant after each store.
  const ChannelModel m = setup.model;
  const Reference reference = setup.reference;
  const double h = setup.sim.h;
  const long N = setup.sim.Steps();
  const QuadratureRule rule = setup.sim.Rule();
  const SwitchRule sw = setup.sim.Switch();
  const T eta = gains.delta1 * m.F11 + gains.delta2 * m.F21;  // eq. (14)

  T xa(0.0), xb(0.0);
  Observer observer;
  observer.Reset(m, xa, xb, q, rule, ring);
  D d_now = dist(0.0);
  long k = 0;
  for (; k < N; ++k) {
    const double t = static_cast<double>(k) * h;
    const double t_next = static_cast<double>(k + 1) * h;  // the stage time t_k + h
    const ReferenceSample r = reference(t);
    const T dhat = observer.Estimate(m, xa, xb, gains, q, rule, k);
    const ControlOutput<T> u = SlidingModeControl(m, xa, xb, r, dhat, gains, eta, sw);
    const D d_mid = dist(t + h / 2.0);
    const D d_next = dist(t_next);
    if (!sink(StepSample<T, D>{k, t, r, xa, xb, u.U, dhat, u.zeta, d_now})) break;
    observer.Advance(m, xb, u.U, dhat, h);
    PlantStepRK4(m, xa, xb, u.U, d_now, d_mid, d_next, h);
    d_now = d_next;
  }
  return k;
}

}  // namespace dobtc
