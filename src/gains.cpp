#include "dobtc/gains.hpp"

#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "dobtc/errors.hpp"
#include "dobtc/input_file.hpp"

namespace dobtc {
namespace {
/// A gains file is a few hundred bytes; more is not one.
constexpr std::uintmax_t kMaxGainsFileBytes = 1u << 20;
}  // namespace

GainsT<double> ToKernelGains(const Gains& g) {
  if (g.Gamma.empty() || g.Order() > kMaxObserverOrder)
    throw std::invalid_argument("Gamma must have 1.." + std::to_string(kMaxObserverOrder + 1) +
                                " entries (observer order q = 0.." +
                                std::to_string(kMaxObserverOrder) + ")");
  GainsT<double> k{};
  k.delta1 = g.delta1;
  k.delta2 = g.delta2;
  k.K = g.K;
  k.L = g.L;
  for (int j = 0; j <= kMaxObserverOrder; ++j)
    k.Gamma[j] = j <= g.Order() ? g.Gamma[static_cast<std::size_t>(j)] : 0.0;
  return k;
}

Gains GainsFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where, 0, "", "gains must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k != "delta1" && k != "delta2" && k != "K" && k != "L" && k != "Gamma")
      throw InputError(where, 0, k, "unknown key (expected delta1, delta2, K, L, Gamma)");
  }
  Gains g;
  auto number = [&](const char* key, double* out) {
    if (!j.contains(key)) throw InputError(where, 0, key, "missing");
    if (!j[key].is_number()) throw InputError(where, 0, key, "must be a number");
    *out = j[key].get<double>();
    if (!std::isfinite(*out)) throw InputError(where, 0, key, "must be finite");
  };
  number("delta1", &g.delta1);
  number("delta2", &g.delta2);
  number("K", &g.K);
  number("L", &g.L);
  if (!j.contains("Gamma")) throw InputError(where, 0, "Gamma", "missing");
  const auto& G = j["Gamma"];
  if (!G.is_array() || G.empty() || G.size() > static_cast<std::size_t>(kMaxObserverOrder + 1))
    throw InputError(where, 0, "Gamma",
                     "must be an array of 1.." + std::to_string(kMaxObserverOrder + 1) +
                         " numbers (Gamma_0..Gamma_q)");
  g.Gamma.clear();
  for (const auto& x : G) {
    if (!x.is_number()) throw InputError(where, 0, "Gamma", "entries must be numbers");
    g.Gamma.push_back(x.get<double>());
    if (!std::isfinite(g.Gamma.back()))
      throw InputError(where, 0, "Gamma", "entries must be finite");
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

Gains ParseGainsJson(const std::string& text, const std::string& source) {
  return GainsFromJson(ParseJsonStrict(text, source), source);
}

Gains LoadGainsFile(const std::string& path) {
  return ParseGainsJson(ReadInputFile(path, "gains file", kMaxGainsFileBytes), path);
}

}  // namespace dobtc
