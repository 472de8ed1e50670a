#include "dobtc/json_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "dobtc/errors.hpp"
#include "dobtc/input_file.hpp"

namespace dobtc {
namespace {
/// A gains file is a few hundred bytes and a tune summary a few hundred kilobytes; more than
/// this is not one of ours (and is not read into memory).
constexpr std::uintmax_t kMaxJsonFileBytes = 16u << 20;
}  // namespace

nlohmann::ordered_json MetricsToJson(const Metrics& m) {
  nlohmann::ordered_json j;
  for (const MetricInfo& info : kMetrics) {
    const double v = m.Get(info.id);
    const std::string n(info.name);
    if (info.spec6 ? std::isfinite(v) : !m.diverged)
      j[n] = v;
    else
      j[n] = nullptr;  // JSON has no inf; a diverged rollout's cost is +inf (SPEC 6)
  }
  j["diverged"] = m.diverged;
  if (m.diverged) j["diverged_at"] = m.diverged_at;
  return j;
}

nlohmann::ordered_json DisturbanceToJson(const Disturbance& d) {
  nlohmann::ordered_json j;
  for (const DisturbanceParameter& p : FamilyParameters(d.family))
    j[std::string(p.name)] = d.*p.value;
  return j;
}

nlohmann::ordered_json GainsToOrderedJson(const Gains& g) {
  nlohmann::ordered_json j;
  for (const ScalarGain& k : kScalarGains) j[k.name] = g.*k.member;
  j[kGammaKey] = g.Gamma;
  return j;
}

nlohmann::ordered_json JsonNumber(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

Gains GainsFromJson(const nlohmann::json& j, const std::string& where,
                    const std::string& key_prefix) {
  // Keys are named key_prefix + key ("roll.delta1" in a vehicle gains file).
  const std::string object = key_prefix.empty() ? "" : key_prefix.substr(0, key_prefix.size() - 1);
  if (!j.is_object()) throw InputError(where, 0, object, "gains must be a JSON object");
  const std::vector<std::string> keys = GainKeys();
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) {
      std::string list;
      for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
      throw InputError(where, 0, key_prefix + it.key(), "unknown key (expected " + list + ")");
    }
  Gains g;
  auto number = [&](const char* key, double* out) {
    if (!j.contains(key)) throw InputError(where, 0, key_prefix + key, "missing");
    if (!j[key].is_number()) throw InputError(where, 0, key_prefix + key, "must be a number");
    *out = j[key].get<double>();
    if (!std::isfinite(*out)) throw InputError(where, 0, key_prefix + key, "must be finite");
  };
  for (const ScalarGain& k : kScalarGains) number(k.name, &(g.*k.member));
  const std::string gamma = key_prefix + kGammaKey;
  if (!j.contains(kGammaKey)) throw InputError(where, 0, gamma, "missing");
  const auto& G = j[kGammaKey];
  if (!G.is_array() || G.empty() || G.size() > static_cast<std::size_t>(kMaxObserverOrder + 1))
    throw InputError(where, 0, gamma,
                     "must be an array of 1.." + std::to_string(kMaxObserverOrder + 1) +
                         " numbers (Gamma_0..Gamma_q)");
  g.Gamma.clear();
  for (const auto& x : G) {
    if (!x.is_number()) throw InputError(where, 0, gamma, "entries must be numbers");
    g.Gamma.push_back(x.get<double>());
    if (!std::isfinite(g.Gamma.back())) throw InputError(where, 0, gamma, "entries must be finite");
  }
  return g;
}

nlohmann::json ParseJsonStrict(const std::string& text, const std::string& source) {
  // Duplicate keys are an error (nlohmann keeps the last one silently): the parser callback
  // sees every key with its depth, and one key set per open object is kept.
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const nlohmann::json::parser_callback_t check = [&](int depth, nlohmann::json::parse_event_t ev,
                                                      nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    const std::size_t d = static_cast<std::size_t>(depth);
    if (ev == E::object_start) {
      if (keys.size() < d + 1) keys.resize(d + 1);
      keys[d].clear();
    } else if (ev == E::key && d >= 1 && d <= keys.size()) {
      const std::string& k = parsed.get_ref<const std::string&>();
      if (!keys[d - 1].insert(k).second && duplicate.empty()) duplicate = k;
    }
    return true;
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, check);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source, 0, "", std::string("invalid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {  // e.g. a number out of double range
    throw InputError(source, 0, "", std::string("invalid JSON: ") + e.what());
  }
  if (!duplicate.empty()) throw InputError(source, 0, duplicate, "duplicate key");
  return j;
}

nlohmann::json LoadJsonFile(const std::string& path, const char* what) {
  return ParseJsonStrict(ReadInputFile(path, what, kMaxJsonFileBytes), path);
}

Gains ParseGainsJson(const std::string& text, const std::string& source) {
  return GainsFromJson(ParseJsonStrict(text, source), source);
}

Gains LoadGainsFile(const std::string& path) {
  return GainsFromJson(LoadJsonFile(path, "gains file"), path);
}

}  // namespace dobtc
