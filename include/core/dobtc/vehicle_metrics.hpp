#pragma once
/// \file vehicle_metrics.hpp
/// The metrics of one vehicle rollout (SPEC 10), a sink of the closed loop for T = double or
/// Pack<N>: per channel the SPEC 6 metrics with U = that channel's commanded U_k (what the law
/// asks for), and for the vehicle rotor_sat_frac = saturated samples / N, omega_peak = the
/// largest Omega_cmd,i (0 with rotors = none), roll/pitch max |x1|, |x3| (C6).
///
/// Divergence (SPEC 10): any state non-finite (x1..x8, the rotor speeds) or |x1|, |x3|, |x5|
/// or |x7| > 1e6. Like the channel's rule (metrics.hpp) it also counts a non-finite U_k or
/// dhat_k of any channel (their metrics would be non-finite; with the mixer an infinite U is
/// clipped and would never reach the state), and a sum of the checked values that overflows
/// (> ~1e308). A diverged rollout reports every metric +inf.

#include <cmath>
#include <limits>

#include "dobtc/metrics_accumulator.hpp"
#include "dobtc/pack.hpp"
#include "dobtc/vehicle.hpp"
#include "dobtc/vehicle_system.hpp"

namespace dobtc {

template <typename T>
class VehicleMetricsAccumulator {
 public:
  using Lanes = LaneTraits<T>;
  static constexpr int kLanes = Lanes::kLanes;

  explicit VehicleMetricsAccumulator(const SimulationOptions& sim)
      : channel_{MetricsAccumulator<T>(sim), MetricsAccumulator<T>(sim),
                 MetricsAccumulator<T>(sim), MetricsAccumulator<T>(sim)},
        h_(sim.h),
        N_(sim.Steps()) {
    saturated_ = omega_peak_ = T(0.0);
    diverged_step_ = T(std::numeric_limits<double>::infinity());
  }

  template <typename D>
  DOBTC_INLINE bool operator()(const VehicleStepSample<T, D>& s) {
    for (int c = 0; c < kVehicleChannels; ++c) channel_[c].Accumulate(s.channel[c]);
    saturated_ += s.saturated;
    omega_peak_ = Max(omega_peak_, Max(Max(s.omega_cmd[0], s.omega_cmd[1]),
                                       Max(s.omega_cmd[2], s.omega_cmd[3])));
    // Vectorised over the lanes: the largest position-like magnitude, and the plain sum of
    // every checked value, which is non-finite iff one of them is (inf - inf is NaN, NaN
    // propagates) or the sum overflows.
    const StepSample<T, D>* ch = s.channel.data();
    const T bound = Max(Max(Abs(ch[0].xa), Abs(ch[1].xa)), Max(Abs(ch[2].xa), Abs(ch[3].xa)));
    T sum = (ch[0].xb + ch[1].xb) + (ch[2].xb + ch[3].xb) + (ch[0].xa + ch[1].xa) +
            (ch[2].xa + ch[3].xa);
    sum = sum + ((ch[0].U + ch[1].U) + (ch[2].U + ch[3].U)) +
          ((ch[0].dhat + ch[1].dhat) + (ch[2].dhat + ch[3].dhat)) +
          ((s.omega[0] + s.omega[1]) + (s.omega[2] + s.omega[3]));
    // The first bad step, per lane: diverged_step_ = min(diverged_step_, k if bad else inf).
    // A min of selects, not masks combined with & (see BothBelow in pack.hpp: GCC lowers
    // those lane by lane in the AVX-512 clone). probe is 0 iff the sum is finite and the
    // bound within kDivergenceBound (a NaN bound fails the comparison).
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double kd = static_cast<double>(s.k);
    if constexpr (kLanes > 1) {  // Pack<N>: the scalar rule below, lane-wise
      using Vec = typename T::Vec;
      const Vec inf = Vec{} + kInf;
      const Vec checked = bound.v <= kDivergenceBound ? sum.v : inf;
      const Vec probe = checked - checked;
      diverged_step_ = Min(diverged_step_, T::Of(probe == 0.0 ? inf : (Vec{} + kd)));
    } else {
      const double checked = bound <= kDivergenceBound ? sum : kInf;
      const double probe = checked - checked;  // NaN unless finite
      diverged_step_ = Min(diverged_step_, probe == 0.0 ? kInf : kd);
    }
    if (kLanes > 1 && (s.k & 255) != 0) return true;  // scalar: stop at once
    bool all_dead = true;
    for (int i = 0; i < kLanes; ++i) all_dead = all_dead && Lanes::Get(diverged_step_, i) < kInf;
    return !all_dead;
  }

  /// The metrics of lane i.
  VehicleMetrics Result(int i) const {
    VehicleMetrics m;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double dk = Lanes::Get(diverged_step_, i);
    if (dk < kInf) {
      for (int c = 0; c < kVehicleChannels; ++c)
        m.channel[c] = MetricsAccumulator<T>::Diverged(dk * h_);
      m.rotor_sat_frac = m.omega_peak = m.roll_max_abs = m.pitch_max_abs = kInf;
      m.diverged = true;
      m.diverged_at = dk * h_;
      return m;
    }
    for (int c = 0; c < kVehicleChannels; ++c) m.channel[c] = channel_[c].Sums(i);
    m.rotor_sat_frac = Lanes::Get(saturated_, i) / static_cast<double>(N_);
    m.omega_peak = Lanes::Get(omega_peak_, i);
    m.roll_max_abs = m.channel[0].xa_max_abs;
    m.pitch_max_abs = m.channel[1].xa_max_abs;
    return m;
  }

 private:
  MetricsAccumulator<T> channel_[kVehicleChannels];
  double h_;
  long N_;
  T saturated_, omega_peak_;
  T diverged_step_;  ///< per lane: first bad k, or +inf
};

}  // namespace dobtc
