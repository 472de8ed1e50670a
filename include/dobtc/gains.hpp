#pragma once
/// \file gains.hpp
/// The design constants of one channel: the sliding surface (delta1, delta2), the reaching law
/// (K, L) and the observer gains Gamma_0..Gamma_q (eq. 5, 14). Read and written as the JSON
/// object {"delta1", "delta2", "K", "L", "Gamma"} (SPEC 9, `--gains` and tune's gains.json).

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace dobtc {

/// Highest observer order the kernel supports (SPEC 3 asks for q = 0, 1, 2).
constexpr int kMaxObserverOrder = 4;

struct Gains {
  double delta1 = 1.0;
  double delta2 = 0.1;
  double K = 25.0;
  double L = 10.0;
  std::vector<double> Gamma{100.0};  ///< Gamma_0..Gamma_q, length q + 1

  int Order() const { return static_cast<int>(Gamma.size()) - 1; }
  /// eta = delta1 F11 + delta2 F21 (eq. 14).
  double Eta(double F11, double F21) const { return delta1 * F11 + delta2 * F21; }
  bool operator==(const Gains& o) const {
    return delta1 == o.delta1 && delta2 == o.delta2 && K == o.K && L == o.L && Gamma == o.Gamma;
  }
};

/// Gains as the kernel's scalar type T sees them (double, Pack<N> or a ceres::Jet).
template <typename T>
struct GainsT {
  T delta1, delta2, K, L;
  std::array<T, kMaxObserverOrder + 1> Gamma;
};

/// Gains converted to double kernel gains; throws std::invalid_argument if the order is out of
/// 0..kMaxObserverOrder.
GainsT<double> ToKernelGains(const Gains& g);

/// Parses {"delta1", "delta2", "K", "L", "Gamma"}; `where` names the source in messages.
/// Throws dobtc::InputError on a missing or mistyped key or an unknown key.
Gains GainsFromJson(const nlohmann::json& j, const std::string& where);
/// Parses JSON text strictly (duplicate keys, numbers out of double range and syntax errors are
/// InputErrors naming `source`).
nlohmann::json ParseJsonStrict(const std::string& text, const std::string& source);
/// Parses gains JSON text (ParseJsonStrict, then GainsFromJson).
Gains ParseGainsJson(const std::string& text, const std::string& source);
/// Reads a gains JSON file, at most 1 MiB (throws InputError naming the file).
Gains LoadGainsFile(const std::string& path);

}  // namespace dobtc
