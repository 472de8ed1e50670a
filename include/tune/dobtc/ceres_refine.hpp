#pragma once
/// \file ceres_refine.hpp
/// The least-squares surrogate of the tuning objective that Ceres refines, with derivatives
/// by AutoDiff through the same templated closed loop (closed_loop.hpp) that the metrics use.
///
/// Residuals of one scenario s, per step k (sum of squares ~ the objective's terms):
///   tracking   sqrt(w_track h (1 + t_k) / n_track(s)) e_k      (ITAE-like: late error weighs more)
///   estimation sqrt(w_est h / (T n_est(s)^2)) (dhat_k - d(t_k))  (est_rms^2 / n_est^2)
/// with w_track the summed weight of ISE/IAE/ITAE/ss_err, w_est that of est_rms, and n the
/// baseline normalisers. Only every `stride`-th step is a residual (the loop runs every step).
///
/// Parameters (feasible by construction for C2-C4 under constraints = "paper"):
///   delta1 = e^a1, delta2 = e^a2, L = e^l, K = (L^2 + 1)/2 + e^k  (eq. 25: C3),
///   Gamma_j = e^g_j (j >= 1), Gamma_0 = sum_{j>=1} Gamma_j^2 + 1/2 + e^g0  (eq. 22: C2).
/// C1, D1, D2 and the limits are not built in: the caller keeps the result only if it is
/// feasible and lowers the true objective.

#include <cmath>
#include <vector>

#include "dobtc/gains.hpp"

namespace dobtc {

/// Number of parameters of the refinement: delta1, delta2, K, L, Gamma_0..Gamma_kMax.
constexpr int kRefineParameters = 4 + kMaxObserverOrder + 1;

/// Which gains take the C2/C3-preserving form (only when that gain is searched).
struct Reparameterization {
  bool K_from_L = false;           ///< K = (L^2 + 1)/2 + e^k
  bool Gamma0_from_rest = false;   ///< Gamma_0 = sum Gamma_j^2 + 1/2 + e^g0
};

/// theta (kRefineParameters entries; unused Gamma entries ignored) -> gains of order q.
template <typename T>
void ThetaToGains(const T* theta, int q, const Reparameterization& r, GainsT<T>* g) {
  using std::exp;
  g->delta1 = exp(theta[0]);
  g->delta2 = exp(theta[1]);
  g->L = exp(theta[3]);
  g->K = r.K_from_L ? (g->L * g->L + 1.0) * 0.5 + exp(theta[2]) : exp(theta[2]);
  T sum_sq(0.0);
  for (int j = 1; j <= kMaxObserverOrder; ++j) {
    g->Gamma[j] = j <= q ? T(exp(theta[4 + j])) : T(0.0);
    if (j <= q) sum_sq = sum_sq + g->Gamma[j] * g->Gamma[j];
  }
  g->Gamma[0] = r.Gamma0_from_rest ? sum_sq + 0.5 + exp(theta[4]) : exp(theta[4]);
}

/// gains -> theta; a gain that violates the form's inequality (or is <= 0) is first moved
/// just inside it (that entry of the start then differs from `g`).
std::vector<double> GainsToTheta(const Gains& g, const Reparameterization& r);
Gains ThetaToPlainGains(const std::vector<double>& theta, int q, const Reparameterization& r);

}  // namespace dobtc
