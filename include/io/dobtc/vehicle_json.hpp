#pragma once
/// \file vehicle_json.hpp
/// The JSON forms of vehicle mode (SPEC 10):
///   gains   {"roll": {gains}, "pitch": {...}, "yaw": {...}, "altitude": {...}} (what `--gains`
///           reads for a vehicle problem and `tune` writes; each {gains} as SPEC 9)
///   metrics {"channels": {"roll": {"metrics": {...SPEC 6...}}, ...},
///            "vehicle": {"rotor_sat_frac", "omega_peak", "roll_max_abs", "pitch_max_abs",
///                        "diverged"[, "diverged_at"]}}
/// The channel metrics use json_io.hpp's channel form (a diverged rollout: null metrics).

#include <string>

#include <nlohmann/json.hpp>

#include "dobtc/vehicle.hpp"
#include "dobtc/vehicle_problem.hpp"

namespace dobtc {

/// Parses the vehicle gains form onto `base`: the channels named replace base's, the others
/// keep them (at least one channel is required). `where` names the source in messages, keys as
/// "roll.delta1". A channel gains object ({"delta1", ...}) is rejected with a hint.
VehicleGains VehicleGainsFromJson(const nlohmann::json& j, const std::string& where,
                                  const VehicleGains& base);
/// Reads a vehicle gains file (throws InputError naming the file).
VehicleGains LoadVehicleGainsFile(const std::string& path, const VehicleGains& base);

nlohmann::ordered_json VehicleGainsToJson(const VehicleGains& g);
/// {"channels": {...}, "vehicle": {...}} of one rollout.
nlohmann::ordered_json VehicleMetricsToJson(const VehicleMetrics& m);
/// {"roll": {"family", "parameters"}, ...}: the channels that have a disturbance.
nlohmann::ordered_json VehicleScenarioToJson(const VehicleScenario& s);
/// {"m", ..., "omega_max", "motor_tau"}.
nlohmann::ordered_json VehicleParametersToJson(const VehicleParameters& p);

}  // namespace dobtc
