#include "dobtc/controller.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dobtc/rollout.hpp"
#include "support/closed_loop_fixtures.hpp"

namespace dobtc {
namespace {

using testing::MakeGains;
using testing::PaperSetup;

TEST(Switching, FollowsSpec4) {
  const SwitchRule sgn{SwitchFunction::kSgn, 0.01}, sat{SwitchFunction::kSat, 0.01},
      th{SwitchFunction::kTanh, 0.01};
  EXPECT_EQ(Switching(0.0, sgn), 0.0);
  EXPECT_EQ(Switching(-3.0, sgn), -1.0);
  EXPECT_EQ(Switching(0.005, sat), 0.5);
  EXPECT_EQ(Switching(0.5, sat), 1.0);
  EXPECT_EQ(Switching(-0.5, sat), -1.0);
  EXPECT_DOUBLE_EQ(Switching(0.01, th), std::tanh(1.0));
}

TEST(SlidingModeControl, CancelsTheDynamicsSoZetaFollowsTheReachingLaw) {
  // zeta' = delta1 xi2 + delta2 (a + b U - r'') + eta d; with U from eq. (14) and dhat = d this
  // is -K zeta - L s(zeta), whatever the state.
  const ChannelModel m = MakeChannelModel(QuadrotorParameters{}, Channel::kAltitude, {4, 6});
  GainsT<double> g{};
  g.delta1 = 2;
  g.delta2 = 0.1;
  g.K = 25;
  g.L = 100;
  const double eta = g.delta1 * m.F11 + g.delta2 * m.F21, d = 0.3;
  const ReferenceSample r{25.0, 0.0, 0.0};
  const SwitchRule rule{SwitchFunction::kSat, 0.01};
  const double xa = 24.999, xb = 0.02;
  const ControlOutput<double> u = SlidingModeControl(m, xa, xb, r, d, g, eta, rule);
  const double xi2 = xb - r.rd;
  const double zeta_dot = g.delta1 * (xb + m.F11 * d - r.rd) + g.delta2 * (m.a + m.b * u.U + m.F21 * d - r.rdd);
  EXPECT_NEAR(zeta_dot, -g.K * u.zeta - g.L * Switching(u.zeta, rule), 1e-9);
  (void)xi2;
}

TEST(ReachingLaw, ReachesTheSurfaceInTheAnalyticTime) {
  // d = 0, so dhat stays ~0 and zeta' = -K zeta - L sgn(zeta): from zeta0 < 0 the surface is
  // reached at t_r = ln(1 + K |zeta0| / L) / K, then zeta chatters in a band of width ~ L h.
  const double delta1 = 5, K = 25, L = 12, r = 0.4, h = 1e-4;
  const LoopSetup setup = PaperSetup(Channel::kRoll, r, SwitchFunction::kSgn, Quadrature::kSimpson, h, 0.5);
  Disturbance none;
  none.family = Family::kConstant;
  none.d0 = 0.0;
  std::vector<TrajectoryPoint> traj;
  RolloutOptions opt;
  opt.trajectory = &traj;
  SimulateRollout(setup, MakeGains(delta1, 0.1, K, L, {600}), none, opt);
  const double zeta0 = -delta1 * r;
  ASSERT_DOUBLE_EQ(traj[0].zeta, zeta0);
  const double t_reach = std::log(1 + K * std::fabs(zeta0) / L) / K;
  std::size_t k = 0;
  while (k < traj.size() && traj[k].zeta < 0) ++k;
  ASSERT_LT(k, traj.size());
  EXPECT_NEAR(traj[k].t, t_reach, 2 * h);  // sampled: crossing within a couple of steps
  for (std::size_t j = k + 10; j < traj.size(); ++j)
    ASSERT_LT(std::fabs(traj[j].zeta), 2 * L * h) << "t=" << traj[j].t;
}

TEST(ReachingLaw, SatSettlesInsideTheBoundaryLayerWithTheUnmatchedOffset) {
  // On the surface delta1 xi1 + delta2 xi2 = 0 with xa constant, xa' = xb + F11 d = 0 forces
  // xb = -F11 d0, hence xi1 = delta2 F11 d0 / delta1: the paper's unmatched disturbance
  // (F11 != 0) leaves this steady tracking offset (0.008 rad here).
  const LoopSetup setup = PaperSetup(Channel::kPitch, 0.5, SwitchFunction::kSat, Quadrature::kSimpson, 1e-4, 2.0);
  std::vector<TrajectoryPoint> traj;
  RolloutOptions opt;
  opt.trajectory = &traj;
  const Metrics m = SimulateRollout(setup, MakeGains(10, 0.1, 25, 15, {500}),
                                    Disturbance::PaperPreset(Family::kConstant), opt);
  EXPECT_FALSE(m.diverged);
  EXPECT_LT(std::fabs(traj.back().zeta), 0.01);  // phi
  const double offset = 0.1 * 4.0 * 0.2 / 10.0;
  EXPECT_NEAR(traj.back().xa - 0.5, offset, 1e-6);  // zeta residual / delta1 ~ 1e-7
}

}  // namespace
}  // namespace dobtc
