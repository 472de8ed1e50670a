#pragma once
// Plain-text tables for the terminal.

#include <string>
#include <vector>

#include "dobtc/metrics.hpp"
#include "dobtc/problem.hpp"

namespace dobtc::cli {

/// One row per scenario: family, parameters, the SPEC 6 metrics (or "diverged at t").
std::string MetricsTable(const Problem& problem, const std::vector<Metrics>& metrics);

}  // namespace dobtc::cli
