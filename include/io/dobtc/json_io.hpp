#pragma once
/// \file json_io.hpp
/// The JSON forms the tool prints (SPEC 9): metrics of a rollout (a diverged rollout has null
/// metrics, "diverged": true and "diverged_at"), disturbance parameters, gains. Keys keep the
/// order of SPEC 6. And the readers of the gains form (`--gains`).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dobtc/disturbance.hpp"
#include "dobtc/gains.hpp"
#include "dobtc/metrics.hpp"

namespace dobtc {

nlohmann::ordered_json MetricsToJson(const Metrics& m);
nlohmann::ordered_json DisturbanceToJson(const Disturbance& d);
nlohmann::ordered_json GainsToOrderedJson(const Gains& g);
/// A JSON number, or null where JSON has none (a diverged rollout's inf).
nlohmann::ordered_json JsonNumber(double x);

/// Parses {"delta1", "delta2", "K", "L", "Gamma"}; `where` names the source in messages, and
/// keys are named `key_prefix` + key ("roll." in a vehicle gains file).
/// Throws dobtc::InputError on a missing or mistyped key or an unknown key.
Gains GainsFromJson(const nlohmann::json& j, const std::string& where,
                    const std::string& key_prefix = "");
/// Parses JSON text strictly: duplicate keys, numbers out of double range and syntax errors are
/// InputErrors naming `source`.
nlohmann::json ParseJsonStrict(const std::string& text, const std::string& source);
/// Parses gains JSON text (ParseJsonStrict, then GainsFromJson).
Gains ParseGainsJson(const std::string& text, const std::string& source);
/// Reads a JSON file of at most 16 MiB, strictly (throws InputError naming the file; `what` =
/// "gains file", ...; a directory, a FIFO that never ends or /dev/zero are errors, not hangs).
nlohmann::json LoadJsonFile(const std::string& path, const char* what);
/// Reads a gains JSON file (throws InputError naming the file).
Gains LoadGainsFile(const std::string& path);

}  // namespace dobtc
