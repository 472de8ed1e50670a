#include "dobtc/json_io.hpp"

#include <cmath>
#include <fstream>
#include <string>

#include "dobtc/errors.hpp"

namespace dobtc {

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
  j["delta1"] = g.delta1;
  j["delta2"] = g.delta2;
  j["K"] = g.K;
  j["L"] = g.L;
  j["Gamma"] = g.Gamma;
  return j;
}

nlohmann::ordered_json JsonNumber(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json CriteriaToJson(const std::vector<Criterion>& criteria) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const Criterion& k : criteria) {
    nlohmann::ordered_json e;
    e["id"] = std::string(k.Name());
    e["holds"] = k.holds;
    e["value"] = JsonNumber(k.value);
    e["margin"] = JsonNumber(k.margin);
    e["note"] = k.note;
    out.push_back(e);
  }
  return out;
}

Gains GainsFromJson(const nlohmann::json& j, const std::string& where,
                    const std::string& key_prefix) {
  // Keys are named key_prefix + key ("roll.delta1" in a vehicle gains file).
  const std::string object = key_prefix.empty() ? "" : key_prefix.substr(0, key_prefix.size() - 1);
  if (!j.is_object()) throw InputError(where, 0, object, "gains must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k != "delta1" && k != "delta2" && k != "K" && k != "L" && k != "Gamma")
      throw InputError(where, 0, key_prefix + k,
                       "unknown key (expected delta1, delta2, K, L, Gamma)");
  }
  Gains g;
  auto number = [&](const char* key, double* out) {
    if (!j.contains(key)) throw InputError(where, 0, key_prefix + key, "missing");
    if (!j[key].is_number()) throw InputError(where, 0, key_prefix + key, "must be a number");
    *out = j[key].get<double>();
  };
  number("delta1", &g.delta1);
  number("delta2", &g.delta2);
  number("K", &g.K);
  number("L", &g.L);
  const std::string gamma = key_prefix + "Gamma";
  if (!j.contains("Gamma")) throw InputError(where, 0, gamma, "missing");
  const auto& G = j["Gamma"];
  if (!G.is_array() || G.empty() || G.size() > static_cast<std::size_t>(kMaxObserverOrder + 1))
    throw InputError(where, 0, gamma,
                     "must be an array of 1.." + std::to_string(kMaxObserverOrder + 1) +
                         " numbers (Gamma_0..Gamma_q)");
  g.Gamma.clear();
  for (const auto& x : G) {
    if (!x.is_number()) throw InputError(where, 0, gamma, "entries must be numbers");
    g.Gamma.push_back(x.get<double>());
  }
  return g;
}

nlohmann::json LoadJsonFile(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", std::string("cannot open ") + what);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, 0, "", std::string("invalid JSON: ") + e.what());
  }
  return j;
}

Gains LoadGainsFile(const std::string& path) {
  return GainsFromJson(LoadJsonFile(path, "gains file"), path);
}

}  // namespace dobtc
