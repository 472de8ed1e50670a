#include "dobtc/scalar.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dobtc/pack.hpp"

namespace dobtc {
namespace {

TEST(Sin, AgreesWithLibmToAFewUlps) {
  // The chirp's phase stays below 2 pi (f0 T + k T^2 / 2) ~ 35 rad for the presets; test wider.
  double worst = 0;
  for (int i = -200000; i <= 200000; ++i) {
    const double x = i * 1e-3 + 1e-7 * (i % 7);
    worst = std::max(worst, std::fabs(Sin(x) - std::sin(x)));
  }
  EXPECT_LT(worst, 4e-16);  // a few ulps of 1: the polynomial kernels' error
}

TEST(Sin, PackLanesEqualTheScalarBitForBit) {
  Pack<8> x;
  for (int i = 0; i < 8; ++i) x[i] = -30.0 + 7.77 * i;
  const Pack<8> s = Sin(x);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(s[i], Sin(x[i])) << x[i];
}

TEST(Pack, AbsSignClampMatchTheScalarOnes) {
  Pack<8> x;
  const double v[8] = {-2.0, -1.0, -0.5, -0.0, 0.0, 0.25, 1.0, 3.0};
  for (int i = 0; i < 8; ++i) x[i] = v[i];
  const Pack<8> a = Abs(x), s = Sign(x), c = ClampUnit(x);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(std::signbit(a[i]), std::signbit(Abs(v[i])));
    EXPECT_EQ(a[i], Abs(v[i]));
    EXPECT_EQ(s[i], Sign(v[i]));
    EXPECT_EQ(c[i], ClampUnit(v[i]));
  }
}

}  // namespace
}  // namespace dobtc
