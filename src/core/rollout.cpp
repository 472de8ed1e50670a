#include "dobtc/rollout.hpp"

#include <stdexcept>
#include <string>

#include "dobtc/closed_loop.hpp"
#include "dobtc/metrics_accumulator.hpp"

namespace dobtc {

void ValidateRolloutInputs(const LoopSetup& setup, const Gains& gains) {
  const SimulationOptions& s = setup.sim;
  if (!(s.h > 0.0)) throw std::invalid_argument("h must be > 0");
  if (!(s.T >= s.h)) throw std::invalid_argument("T must be >= h");
  if (!(s.T / s.h <= kMaxRolloutSteps))
    throw std::invalid_argument("N = T/h must be <= " + std::to_string(kMaxRolloutSteps));
  if (s.quadrature == Quadrature::kSimpsonWindow &&
      (s.window < 2 || s.window % 2 != 0 || s.window > kMaxWindowIntervals))
    throw std::invalid_argument("window must be even and in 2.." +
                                std::to_string(kMaxWindowIntervals));
  if (!(s.phi > 0.0)) throw std::invalid_argument("phi must be > 0");
  ToKernelGains(gains);
}

namespace {

/// Records every stride-th sample, then forwards to the metrics.
struct RecordingSink {
  MetricsAccumulator<double>* metrics;
  std::vector<TrajectoryPoint>* out;
  long stride;
  bool operator()(const StepSample<double, double>& s) {
    if (s.k % stride == 0) out->push_back({s.t, s.r.r, s.xa, s.xb, s.U, s.d, s.dhat, s.zeta});
    return (*metrics)(s);
  }
};

}  // namespace

Metrics SimulateRolloutInto(const LoopSetup& setup, const Gains& gains,
                            const Disturbance& disturbance, double* ring) noexcept {
  const GainsT<double> kg = KernelGainsOf(gains);
  const DisturbanceCoefficients<double> dist = CoefficientsOf(disturbance);
  MetricsAccumulator<double> metrics(setup.sim);
  RunClosedLoop(setup, kg, gains.Order(), dist, ring, metrics);
  return metrics.Result(0);
}

Metrics SimulateRollout(const LoopSetup& setup, const Gains& gains, const Disturbance& disturbance,
                        const RolloutOptions& options) {
  ValidateRolloutInputs(setup, gains);
  const GainsT<double> kg = ToKernelGains(gains);
  const int q = gains.Order();
  std::vector<double> ring(static_cast<std::size_t>(q) * setup.sim.Rule().RingSize());
  const DisturbanceCoefficients<double> dist = CoefficientsOf(disturbance);
  MetricsAccumulator<double> metrics(setup.sim);
  if (options.trajectory) {
    options.trajectory->clear();
    const long stride = options.trajectory_stride > 0 ? options.trajectory_stride : 1;
    options.trajectory->reserve(static_cast<std::size_t>(setup.sim.Steps() / stride + 1));
    RecordingSink sink{&metrics, options.trajectory, stride};
    RunClosedLoop(setup, kg, q, dist, ring.empty() ? nullptr : ring.data(), sink);
  } else {
    RunClosedLoop(setup, kg, q, dist, ring.empty() ? nullptr : ring.data(), metrics);
  }
  return metrics.Result(0);
}

}  // namespace dobtc
