#include "dobtc/json_io.hpp"

#include <cmath>

namespace dobtc {

nlohmann::ordered_json MetricsToJson(const Metrics& m) {
  nlohmann::ordered_json j;
  for (const std::string& n : Metrics::Names()) {
    const double v = m.Get(n);
    if (std::isfinite(v))
      j[n] = v;
    else
      j[n] = nullptr;  // JSON has no inf; a diverged rollout's cost is +inf (SPEC 6)
  }
  j["zeta_crossings"] = m.diverged ? nlohmann::ordered_json(nullptr)
                                   : nlohmann::ordered_json(m.zeta_crossings);
  j["xa_max_abs"] = m.diverged ? nlohmann::ordered_json(nullptr)
                               : nlohmann::ordered_json(m.xa_max_abs);
  j["diverged"] = m.diverged;
  if (m.diverged) j["diverged_at"] = m.diverged_at;
  return j;
}

nlohmann::ordered_json DisturbanceToJson(const Disturbance& d) {
  nlohmann::ordered_json j;
  for (const std::string& n : FamilyParameterNames(d.family)) {
    if (n == "d0") j[n] = d.d0;
    if (n == "d1") j[n] = d.d1;
    if (n == "d2") j[n] = d.d2;
    if (n == "v") j[n] = d.v;
    if (n == "A") j[n] = d.A;
    if (n == "f0") j[n] = d.f0;
    if (n == "f1") j[n] = d.f1;
    if (n == "Tc") j[n] = d.Tc;
  }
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
    e["id"] = k.id;
    e["holds"] = k.holds;
    e["value"] = JsonNumber(k.value);
    e["margin"] = JsonNumber(k.margin);
    e["note"] = k.note;
    out.push_back(e);
  }
  return out;
}

}  // namespace dobtc
