// The metric table lives in metrics.hpp (constexpr); nothing to compile here but the check
// that the table is in MetricId order, which InfoOf relies on.
#include "dobtc/metrics.hpp"

namespace dobtc {

namespace {
constexpr bool TableInOrder() {
  for (std::size_t i = 0; i < kMetrics.size(); ++i)
    if (static_cast<std::size_t>(kMetrics[i].id) != i) return false;
  return true;
}
static_assert(TableInOrder(), "kMetrics must list the metrics in MetricId order");
}  // namespace

}  // namespace dobtc
