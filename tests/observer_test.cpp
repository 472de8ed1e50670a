#include "dobtc/observer.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dobtc/rollout.hpp"
#include "support/closed_loop_fixtures.hpp"

namespace dobtc {
namespace {

using testing::MakeGains;
using testing::PaperSetup;

// Estimation error e = d - dhat at the end of a 10 s closed-loop rollout (roll, sat).
double FinalEstimationError(const Disturbance& d, std::vector<double> Gamma) {
  const LoopSetup setup = PaperSetup(Channel::kRoll, 0.4, SwitchFunction::kSat);
  std::vector<TrajectoryPoint> traj;
  RolloutOptions opt;
  opt.trajectory = &traj;
  opt.trajectory_stride = 100;
  const Metrics m = SimulateRollout(setup, MakeGains(5, 0.1, 25, 12, std::move(Gamma)), d, opt);
  EXPECT_FALSE(m.diverged);
  return traj.back().d - traj.back().dhat;
}

Disturbance Poly(Family f, double d0, double d1, double d2) {
  Disturbance d;
  d.family = f;
  d.d0 = d0;
  d.d1 = d1;
  d.d2 = d2;
  return d;
}

// With F+ F = 1, g0' = d - dhat exactly in continuous time, so E/D = s^{q+1} / p(s) with
// p(s) = s^{q+1} + Gamma_0 s^q + ... + Gamma_q (SPEC 3). Final values:
//   order matching the disturbance: e -> 0;  ramp d1 t with q = 0: e -> d1 / Gamma_0;
//   parabola d2 t^2 with q = 1: e -> 2 d2 / Gamma_1.
// The sampled-data loop adds a residual: z integrates F+ f(x_k) by Euler while x moves by RK4,
// a per-step mismatch Fp1 (h^2/2) xb', and on the surface xb' = -F11 d'(t), so the observer
// sees an extra disturbance of about Fp1 F11 h |d'| / 2 (~1e-6 here; 2.8e-6 measured for the
// parabola). "Vanishing" therefore means below kResidual, two orders under the lags tested
// below; and the lags carry the same residual plus a relative error of order h Gamma_0.
constexpr double kResidual = 1e-5;

TEST(DisturbanceObserver, EstimatesAConstantWithVanishingErrorAtOrderZero) {
  const double e = FinalEstimationError(Poly(Family::kConstant, 0.2, 0, 0), {50});
  EXPECT_LT(std::fabs(e), 1e-6);  // e(0) = 0.2 decays as exp(-50 t): ~0 at 10 s
}

TEST(DisturbanceObserver, EstimatesARampWithVanishingErrorAtOrderOne) {
  const double e = FinalEstimationError(Poly(Family::kRamp, 0.05, 0.03, 0), {20, 100});
  EXPECT_LT(std::fabs(e), kResidual);  // double pole at -10
}

TEST(DisturbanceObserver, EstimatesAParabolaWithVanishingErrorAtOrderTwo) {
  const double e = FinalEstimationError(Poly(Family::kParabolic, 0.1, 0.08, -0.008),
                                        {30, 300, 1000});
  EXPECT_LT(std::fabs(e), kResidual);  // triple pole at -10
}

TEST(DisturbanceObserver, LagsARampByD1OverGamma0AtOrderZero) {
  const double d1 = 0.03, gamma0 = 200;
  const double e = FinalEstimationError(Poly(Family::kRamp, 0.05, d1, 0), {gamma0});
  EXPECT_NEAR(e, d1 / gamma0, 0.03 * d1 / gamma0);  // 3%: lag error h Gamma_0 = 2e-2
}

TEST(DisturbanceObserver, LagsAParabolaBy2D2OverGamma1AtOrderOne) {
  const double d2 = -0.008, gamma1 = 100;
  const double e = FinalEstimationError(Poly(Family::kParabolic, 0.1, 0.08, d2), {20, gamma1});
  // 3%: the 2.8e-6 sampled-data residual of the parabola (see above) on a 1.6e-4 lag.
  EXPECT_NEAR(e, 2 * d2 / gamma1, 0.03 * std::fabs(2 * d2 / gamma1));
}

TEST(DisturbanceObserver, StartsAtZFromFPlusX) {
  const ChannelModel m = MakeChannelModel(QuadrotorParameters{}, Channel::kRoll, {4, 6});
  DisturbanceObserver<double> obs;
  const QuadratureRule rule{};
  obs.Reset(m, 0.3, 0.2, 0, rule, nullptr);
  EXPECT_NEAR(obs.z, 0.3 / 13.0 + 0.2 * 3.0 / 26.0, 1e-16);  // F+ = [1/13, 3/26]
  GainsT<double> g{};
  g.Gamma[0] = 7.0;
  EXPECT_EQ(obs.Estimate(m, 0.3, 0.2, g, 0, rule, 0), 0.0);  // g0(0) = 0
}

}  // namespace
}  // namespace dobtc
