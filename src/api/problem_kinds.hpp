#pragma once
// The two kinds behind ProblemApi (problem_api.hpp), made by OpenProblem.

#include <memory>
#include <string>

#include "dobtc/objective.hpp"
#include "dobtc/problem_api.hpp"

namespace dobtc::api_internal {

std::unique_ptr<ProblemApi> MakeChannelProblemApi(std::string path, std::string text,
                                                  Problem problem);
std::unique_ptr<ProblemApi> MakeVehicleProblemApi(std::string path, std::string text,
                                                  VehicleProblem problem);

/// InputError naming `key` unless 0 <= index < count ("must be in 0..count-1", or `none` when
/// count is 1 and `none` is given: the problem has no such draws).
void CheckIndex(long index, std::size_t count, const std::string& key, const std::string& none = "");

/// Evaluate's array: per evaluation {"gains": gains[i], "cost", "feasible", "max_violation",
/// "constraints": {names[k]: c_k}} (non-finite numbers as null, as the CLI's JSON).
nlohmann::ordered_json EvaluationsJson(const std::vector<nlohmann::ordered_json>& gains,
                                       const std::vector<Evaluation>& evaluations,
                                       const std::vector<std::string>& names);
/// Evaluate's arguments: 1..kMaxEvaluateBatch gain sets (InputError naming `gains`; a batch
/// holds every rollout's metrics at once), threads in 1..256 (naming `threads`).
void CheckEvaluateArgs(std::size_t gain_sets, int threads);

/// Checks simulate's outputs before any work (atomic_file.hpp CheckOutputPath) and the
/// trajectory's size (steps / stride + 1 rows) before it is allocated; InputError naming the
/// flag (--json, --trajectory, --stride).
void CheckSimulateOutputs(const std::string& json, const std::string& trajectory, long steps,
                          long stride);

}  // namespace dobtc::api_internal
