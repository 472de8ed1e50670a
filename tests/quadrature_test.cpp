#include "dobtc/quadrature.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace dobtc {
namespace {

// Feeds y(t_k) for k = 0..n and returns S_0..S_n.
template <typename F>
std::vector<double> Integrate(const QuadratureRule& rule, long n, F y) {
  std::vector<double> ring(static_cast<std::size_t>(rule.RingSize()) + 1);
  QuadratureAccumulator<double> acc;
  acc.Reset(ring.data());
  std::vector<double> out;
  for (long k = 0; k <= n; ++k) out.push_back(acc.Push(y(k * rule.h), k, rule));
  return out;
}

double Cubic(double t) { return 2.0 - 3.0 * t + 0.5 * t * t + 1.25 * t * t * t; }
double CubicIntegral(double t) {
  return 2.0 * t - 1.5 * t * t + t * t * t / 6.0 + 1.25 * t * t * t * t / 4.0;
}

TEST(Simpson, IsExactOnCubicsForEveryK) {
  const QuadratureRule rule{Quadrature::kSimpson, 0, 0.01};
  const auto S = Integrate(rule, 301, Cubic);
  // k = 0 and k = 1 (trapezoid) are not Simpson; from k = 2 on, both the 1/3 rule (k even)
  // and the 3/8 rule (k odd) are exact on cubics. Tolerance: rounding of ~300 terms.
  EXPECT_EQ(S[0], 0.0);
  for (long k = 2; k <= 301; ++k)
    EXPECT_NEAR(S[static_cast<std::size_t>(k)], CubicIntegral(k * rule.h), 1e-12) << "k=" << k;
}

TEST(Simpson, FirstStepIsTheTrapezoid) {
  const QuadratureRule rule{Quadrature::kSimpson, 0, 0.1};
  const auto S = Integrate(rule, 1, [](double t) { return 1.0 + 10.0 * t * t; });
  EXPECT_DOUBLE_EQ(S[1], 0.05 * (1.0 + 1.1));
}

TEST(Simpson, ConvergesAtFourthOrder) {
  // integral_0^1 exp(t) dt with n and about 2n intervals, n even (1/3 rule) and n odd (ends
  // with the 3/8 rule): the observed order log(e0/e1)/log(n1/n0) is 4.
  const long sizes[2][2] = {{40, 80}, {41, 81}};
  for (const auto& pair : sizes) {
    double err[2];
    for (int level = 0; level < 2; ++level) {
      const long n = pair[level];
      const auto S = Integrate({Quadrature::kSimpson, 0, 1.0 / static_cast<double>(n)}, n,
                               [](double t) { return std::exp(t); });
      err[level] = std::fabs(S.back() - (std::exp(1.0) - 1.0));
    }
    const double order = std::log(err[0] / err[1]) / std::log(double(pair[1]) / double(pair[0]));
    EXPECT_NEAR(order, 4.0, 0.15) << "n = " << pair[0];  // 0.15: pre-asymptotic terms at n ~ 40
  }
}

TEST(Trapezoid, MatchesItsClosedFormOnAParabola) {
  // Trapezoid on y = t^2 over [0, t]: t^3/3 + h^2 t / 6 exactly.
  const QuadratureRule rule{Quadrature::kTrapezoid, 0, 0.05};
  const auto S = Integrate(rule, 50, [](double t) { return t * t; });
  for (long k = 0; k <= 50; ++k) {
    const double t = k * rule.h;
    EXPECT_NEAR(S[static_cast<std::size_t>(k)], t * t * t / 3.0 + rule.h * rule.h * t / 6.0,
                1e-13);
  }
}

TEST(Euler, MatchesItsClosedFormOnARamp) {
  // Rectangle rule on y = t: h^2 k (k-1) / 2 = t^2/2 - h t/2.
  const QuadratureRule rule{Quadrature::kEuler, 0, 0.05};
  const auto S = Integrate(rule, 50, [](double t) { return t; });
  for (long k = 0; k <= 50; ++k) {
    const double t = k * rule.h;
    EXPECT_NEAR(S[static_cast<std::size_t>(k)], t * t / 2.0 - rule.h * t / 2.0, 1e-13);
  }
}

TEST(SimpsonWindow, IsSimpsonBeforeTheWindowFillsAndTheWindowIntegralAfter) {
  const int n = 10;
  const QuadratureRule rule{Quadrature::kSimpsonWindow, n, 0.01};
  const QuadratureRule full{Quadrature::kSimpson, 0, 0.01};
  const auto W = Integrate(rule, 60, Cubic);
  const auto S = Integrate(full, 60, Cubic);
  for (long k = 0; k < n; ++k) EXPECT_EQ(W[static_cast<std::size_t>(k)], S[static_cast<std::size_t>(k)]);
  for (long k = n; k <= 60; ++k) {
    // Exact on cubics over [t_{k-n}, t_k]; tolerance: difference of two running sums.
    const double t = k * rule.h, t0 = (k - n) * rule.h;
    EXPECT_NEAR(W[static_cast<std::size_t>(k)], CubicIntegral(t) - CubicIntegral(t0), 1e-12)
        << "k=" << k;
  }
}

TEST(SimpsonWindow, ForgetsWhatLeftTheWindow) {
  // A unit pulse at k = 0..2 has left a window of 4 intervals by k = 7.
  const QuadratureRule rule{Quadrature::kSimpsonWindow, 4, 0.1};
  std::vector<double> ring(static_cast<std::size_t>(rule.RingSize()));
  QuadratureAccumulator<double> acc;
  acc.Reset(ring.data());
  double s = 0;
  for (long k = 0; k <= 9; ++k) s = acc.Push(k <= 2 ? 1.0 : 0.0, k, rule);
  EXPECT_NEAR(s, 0.0, 1e-15);
}

}  // namespace
}  // namespace dobtc
