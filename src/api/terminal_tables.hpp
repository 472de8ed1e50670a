#pragma once
// The terminal tables of simulate and check (what `dobtc simulate` and `dobtc check` print),
// for both problem kinds. A channel problem's check table is the report layer's CheckTable
// (check_report.hpp).

#include <string>
#include <vector>

#include "dobtc/metrics.hpp"
#include "dobtc/problem.hpp"
#include "dobtc/vehicle_problem.hpp"
#include "dobtc/vehicle_runs.hpp"
#include "dobtc/vehicle_stability.hpp"

namespace dobtc::api_internal {

/// The SPEC 6 metrics (kMetrics rows marked spec6, in order) as table columns: " %11s" each,
/// the names, and " %11.4e" each, the values of `m`.
std::string Spec6Columns();
std::string Spec6Values(const Metrics& m);

/// A channel problem's simulate table: one row per rollout (scenario, or scenario:draw with
/// sensors): family, the SPEC 6 metrics (or "DIVERGED at t").
std::string MetricsTable(const Problem& problem, const std::vector<Metrics>& metrics);

/// A vehicle problem's first line: name, rotors, switching function, quadrature, h, T, counts.
std::string VehicleHeader(const VehicleProblem& p);
/// A vehicle simulate's tables after the header: one rollout's table per scenario (`rollouts`
/// in scenario order; one plant, one draw), or the summary over the draws (a Monte Carlo), and
/// the altitude reference's note.
std::string VehicleSimulateText(const VehicleProblem& p, const std::vector<VehicleMetrics>& rollouts,
                                const VehicleDrawSummary& summary);
/// A vehicle check's table: per channel its gains and criteria, C6 on the vehicle, the rotor
/// saturation, the notes, and what fails.
std::string VehicleCheckTable(const VehicleProblem& p, const VehicleGains& g,
                              const VehicleStabilityReport& r);

}  // namespace dobtc::api_internal
