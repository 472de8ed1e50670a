#include "dobtc/gains.hpp"

#include <stdexcept>
#include <string>

namespace dobtc {

GainsT<double> ToKernelGains(const Gains& g) {
  if (g.Gamma.empty() || g.Order() > kMaxObserverOrder)
    throw std::invalid_argument("Gamma must have 1.." + std::to_string(kMaxObserverOrder + 1) +
                                " entries (observer order q = 0.." +
                                std::to_string(kMaxObserverOrder) + ")");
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
