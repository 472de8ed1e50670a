#pragma once
/// \file metrics.hpp
/// The metrics of one rollout (SPEC 6), rectangle rule over k = 0..N-1, e_k = xa_k - r(t_k):
///   ISE = sum e_k^2 h,  IAE = sum |e_k| h,  ITAE = sum t_k |e_k| h,
///   est_rms = sqrt(sum (dhat_k - d(t_k))^2 h / T),  effort = sum U_k^2 h,  u_max = max |U_k|,
///   tv_per_s = sum_{k>=1} |U_k - U_{k-1}| / T  (chattering),
///   ss_err = mean |e_k| over the last max(1, floor(N/10)) samples.
/// Extra: zeta_crossings = sign changes of the sliding variable (a chattering count);
/// xa_max_abs = max |xa_k| (Assumption 3 / check C6 for the roll and pitch channels).
/// A rollout diverges if any state is non-finite or |xa| > 1e6; it then reports diverged,
/// the time, and every metric is +inf (its cost is +inf, never a silent number).

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dobtc/closed_loop.hpp"
#include "dobtc/pack.hpp"

namespace dobtc {

/// |xa| above this is divergence (SPEC 6).
constexpr double kDivergenceBound = 1e6;

struct Metrics {
  double ISE = 0, IAE = 0, ITAE = 0, est_rms = 0, effort = 0, u_max = 0, tv_per_s = 0,
         ss_err = 0;
  double zeta_crossings = 0;
  double xa_max_abs = 0;
  bool diverged = false;
  double diverged_at = 0;  ///< t_k of the first non-finite / out-of-bound sample [s]

  /// The named metric ("ISE", "IAE", ...); throws std::invalid_argument for an unknown name.
  double Get(const std::string& name) const;
  /// The names Get accepts, in SPEC 6 order.
  static const std::vector<std::string>& Names();
};

/// A sink for RunClosedLoop that accumulates SPEC 6 metrics, for T = double or Pack<N>.
template <typename T>
class MetricsAccumulator {
 public:
  using Lanes = LaneTraits<T>;
  static constexpr int kLanes = Lanes::kLanes;

  explicit MetricsAccumulator(const SimulationOptions& sim)
      : h_(sim.h), T_(sim.T), N_(sim.Steps()) {
    const long tail = N_ / 10;
    ss_from_ = N_ - (tail > 1 ? tail : 1);
    ise_ = iae_ = itae_ = est2_ = effort_ = umax_ = tv_ = ss_ = u_prev_ = zeta_prev_ =
        crossings_ = xamax_ = T(0.0);
    diverged_step_ = T(-1.0);
  }

  template <typename D>
  DOBTC_INLINE bool operator()(const StepSample<T, D>& s) {
    Accumulate(s);
    // Divergence: |xa| > bound or any non-finite value (NaN fails every comparison). Written
    // branch-free over the lanes so that it vectorises; the all-dead test runs every 256 steps.
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double kd = static_cast<double>(s.k);
    for (int i = 0; i < kLanes; ++i) {
      const bool ok = (Abs(Lanes::Get(s.xa, i)) <= kDivergenceBound) &
                      (Abs(Lanes::Get(s.xb, i)) < kInf) & (Abs(Lanes::Get(s.U, i)) < kInf) &
                      (Abs(Lanes::Get(s.dhat, i)) < kInf);
      double& dk = Lanes::At(diverged_step_, i);
      dk = (!ok & (dk < 0.0)) ? kd : dk;
    }
    if (kLanes > 1 && (s.k & 255) != 0) return true;  // scalar: stop at once
    bool all_dead = true;
    for (int i = 0; i < kLanes; ++i) all_dead = all_dead && Lanes::Get(diverged_step_, i) >= 0.0;
    return !all_dead;
  }

  /// The sums of SPEC 6 only, without the divergence bookkeeping (the vehicle's accumulator
  /// keeps one divergence for its four channels).
  template <typename D>
  DOBTC_INLINE void Accumulate(const StepSample<T, D>& s) {
    const T e = s.xa - s.r.r;
    const T ae = Abs(e);
    ise_ += e * e * h_;
    iae_ += ae * h_;
    itae_ += s.t * ae * h_;
    const T de = s.dhat - s.d;
    est2_ += de * de * h_;
    effort_ += s.U * s.U * h_;
    umax_ = Max(umax_, Abs(s.U));
    xamax_ = Max(xamax_, Abs(s.xa));
    if (s.k >= 1) {
      tv_ += Abs(s.U - u_prev_);
      crossings_ += Abs(Sign(s.zeta) - Sign(zeta_prev_)) * 0.5;
    }
    u_prev_ = s.U;
    zeta_prev_ = s.zeta;
    if (s.k >= ss_from_) ss_ += ae;
  }

  /// The metrics of lane i.
  Metrics Result(int i) const {
    const double dk = Lanes::Get(diverged_step_, i);
    return dk >= 0.0 ? Diverged(dk * h_) : Sums(i);
  }

  /// What a diverged rollout reports: every metric +inf (SPEC 6).
  static Metrics Diverged(double at) {
    Metrics m;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    m.ISE = m.IAE = m.ITAE = m.est_rms = m.effort = m.u_max = m.tv_per_s = m.ss_err =
        m.zeta_crossings = m.xa_max_abs = kInf;
    m.diverged = true;
    m.diverged_at = at;
    return m;
  }

  /// The metrics of lane i from the sums, whatever the divergence bookkeeping says.
  Metrics Sums(int i) const {
    Metrics m;
    m.ISE = Lanes::Get(ise_, i);
    m.IAE = Lanes::Get(iae_, i);
    m.ITAE = Lanes::Get(itae_, i);
    m.est_rms = std::sqrt(Lanes::Get(est2_, i) / T_);
    m.effort = Lanes::Get(effort_, i);
    m.u_max = Lanes::Get(umax_, i);
    m.tv_per_s = Lanes::Get(tv_, i) / T_;
    m.ss_err = Lanes::Get(ss_, i) / static_cast<double>(N_ - ss_from_);
    m.zeta_crossings = Lanes::Get(crossings_, i);
    m.xa_max_abs = Lanes::Get(xamax_, i);
    return m;
  }

 private:
  double h_, T_;
  long N_, ss_from_;
  T ise_, iae_, itae_, est2_, effort_, umax_, tv_, ss_, u_prev_, zeta_prev_, crossings_, xamax_;
  T diverged_step_;  ///< per lane: first bad k, or -1
};

}  // namespace dobtc
