#pragma once
/// \file gains.hpp
/// The design constants of one channel: the sliding surface (delta1, delta2), the reaching law
/// (K, L) and the observer gains Gamma_0..Gamma_q (eq. 5, 14). Read and written as the JSON
/// object {"delta1", "delta2", "K", "L", "Gamma"} (SPEC 9, `--gains` and tune's gains.json;
/// the JSON readers live in the io layer, json_io.hpp).

#include <array>
#include <string>
#include <vector>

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

/// The gain layout, one table: the four scalar gains in their fixed order, then Gamma_0..Gamma_q.
/// A gain's flat index is its row here (0..3), or kGammaIndex + j for Gamma_j. The JSON and TOML
/// readers, the search space, the evaluation journal and the CSV writers read it.
struct ScalarGain {
  const char* name;       ///< the key in JSON, TOML and CSV ("delta1")
  double Gains::*member;
};
inline constexpr std::array<ScalarGain, 4> kScalarGains{{{"delta1", &Gains::delta1},
                                                        {"delta2", &Gains::delta2},
                                                        {"K", &Gains::K},
                                                        {"L", &Gains::L}}};
/// The key of the observer gains' array, and the flat index of Gamma_0.
inline constexpr const char* kGammaKey = "Gamma";
constexpr int kGammaIndex = static_cast<int>(kScalarGains.size());
/// Every key of a gains object, in order: delta1, delta2, K, L, Gamma.
std::vector<std::string> GainKeys();
/// The gain at flat index `index` (throws std::out_of_range past Gamma_q).
double& GainAt(Gains& g, int index);
double GainAt(const Gains& g, int index);
/// "delta1" .. "L", "Gamma<j>" for flat index kGammaIndex + j.
std::string GainName(int index);

/// Gains as the kernel's scalar type T sees them (double, Pack<N> or a ceres::Jet).
template <typename T>
struct GainsT {
  T delta1, delta2, K, L;
  std::array<T, kMaxObserverOrder + 1> Gamma;
};

/// Gains converted to double kernel gains; throws std::invalid_argument if the order is out of
/// 0..kMaxObserverOrder.
GainsT<double> ToKernelGains(const Gains& g);
/// The same without the check, for callers that validated the order (the batch kernel's
/// parallel regions, which must not throw); Gamma_j beyond the order are 0.
GainsT<double> KernelGainsOf(const Gains& g) noexcept;

}  // namespace dobtc
