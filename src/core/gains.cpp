#include "dobtc/gains.hpp"

#include <stdexcept>
#include <string>

namespace dobtc {

std::vector<std::string> GainKeys() {
  std::vector<std::string> keys;
  for (const ScalarGain& s : kScalarGains) keys.emplace_back(s.name);
  keys.emplace_back(kGammaKey);
  return keys;
}

double& GainAt(Gains& g, int index) {
  if (index >= 0 && index < kGammaIndex) return g.*kScalarGains[static_cast<std::size_t>(index)].member;
  return g.Gamma.at(static_cast<std::size_t>(index - kGammaIndex));
}
double GainAt(const Gains& g, int index) { return GainAt(const_cast<Gains&>(g), index); }

std::string GainName(int index) {
  if (index >= 0 && index < kGammaIndex) return kScalarGains[static_cast<std::size_t>(index)].name;
  return kGammaKey + std::to_string(index - kGammaIndex);
}

GainsT<double> ToKernelGains(const Gains& g) {
  if (g.Gamma.empty() || g.Order() > kMaxObserverOrder)
    throw std::invalid_argument("Gamma must have 1.." + std::to_string(kMaxObserverOrder + 1) +
                                " entries (observer order q = 0.." +
                                std::to_string(kMaxObserverOrder) + ")");
  return KernelGainsOf(g);
}

GainsT<double> KernelGainsOf(const Gains& g) noexcept {
  GainsT<double> k{};
  k.delta1 = g.delta1;
  k.delta2 = g.delta2;
  k.K = g.K;
  k.L = g.L;
  for (int j = 0; j <= kMaxObserverOrder; ++j)
    k.Gamma[j] = j <= g.Order() ? g.Gamma[static_cast<std::size_t>(j)] : 0.0;
  return k;
}

}  // namespace dobtc
