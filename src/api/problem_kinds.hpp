#pragma once
// The two kinds behind ProblemApi (problem_api.hpp), made by OpenProblem.

#include <memory>
#include <string>

#include "dobtc/problem_api.hpp"

namespace dobtc::api_internal {

std::unique_ptr<ProblemApi> MakeChannelProblemApi(std::string path, std::string text,
                                                  Problem problem);
std::unique_ptr<ProblemApi> MakeVehicleProblemApi(std::string path, std::string text,
                                                  VehicleProblem problem);

/// InputError naming `key` unless 0 <= index < count ("must be in 0..count-1", or `none` when
/// count is 1 and `none` is given: the problem has no such draws).
void CheckIndex(long index, std::size_t count, const std::string& key, const std::string& none = "");

/// Checks simulate's outputs before any work (atomic_file.hpp CheckOutputPath) and the
/// trajectory's size (steps / stride + 1 rows) before it is allocated; InputError naming the
/// flag (--json, --trajectory, --stride).
void CheckSimulateOutputs(const std::string& json, const std::string& trajectory, long steps,
                          long stride);

}  // namespace dobtc::api_internal
