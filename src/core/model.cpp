#include "dobtc/model.hpp"

#include <stdexcept>

namespace dobtc {

std::array<double, 2> PseudoInverse(const std::array<double, 2>& F) {
  const double n2 = F[0] * F[0] + F[1] * F[1];
  if (!(n2 > 0.0)) throw std::invalid_argument("F = 0 has no pseudo-inverse");
  return {F[0] / n2, F[1] / n2};
}

ChannelModel MakeChannelModel(const QuadrotorParameters& p, Channel channel,
                              const std::array<double, 2>& F) {
  ChannelModel c;
  c.channel = channel;
  c.F11 = F[0];
  c.F21 = F[1];
  const auto Fp = PseudoInverse(F);
  c.Fp1 = Fp[0];
  c.Fp2 = Fp[1];
  // Decoupled operating point: the other channels' states are 0, Omega_r = 0 (SPEC 1), so
  // k1phi x4 x6 + k2phi Omega_r x4 = 0 etc., and cos(x1) cos(x3) = 1 for altitude.
  switch (channel) {
    case Channel::kRoll: c.a = 0.0; c.b = p.l_phi(); break;      // eq. (11)
    case Channel::kPitch: c.a = 0.0; c.b = p.l_theta(); break;   // eq. (27)
    case Channel::kYaw: c.a = 0.0; c.b = p.l_psi(); break;       // eq. (34)
    case Channel::kAltitude: c.a = p.g; c.b = -1.0 / p.m; break; // eq. (42)
  }
  if (!(c.b != 0.0)) throw std::invalid_argument("channel input gain b is zero");
  return c;
}

}  // namespace dobtc
