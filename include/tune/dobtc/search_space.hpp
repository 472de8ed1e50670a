#pragma once
/// \file search_space.hpp
/// The map between an optimiser's unit cube u in [0, 1]^n and gains: one coordinate per
/// searched gain of `[search]` (SPEC 8), in the order delta1, delta2, K, L, Gamma_0..Gamma_q.
/// A box that spans two decades or more with lo > 0 is searched in log space
/// (x = lo (hi/lo)^u), otherwise linearly (x = lo + u (hi - lo)). Gains without a box stay at
/// the baseline.

#include <string>
#include <vector>

#include "dobtc/gains.hpp"
#include "dobtc/problem.hpp"

namespace dobtc {

struct SearchParameter {
  std::string name;  ///< "delta1", "delta2", "K", "L", "Gamma0", ...
  int index = 0;     ///< 0..3: delta1, delta2, K, L; 4 + j: Gamma_j
  double lo = 0, hi = 0;
  bool log = false;
};

class SearchSpace01 {
 public:
  SearchSpace01(const SearchSpace& search, const Gains& baseline);

  int Dimension() const { return static_cast<int>(params_.size()); }
  const std::vector<SearchParameter>& Parameters() const { return params_; }
  const Gains& Baseline() const { return baseline_; }

  /// u in [0, 1]^n (clamped) -> gains.
  Gains ToGains(const std::vector<double>& u) const;
  /// gains -> u, each coordinate clamped to [0, 1] (a baseline outside its box lands on it).
  std::vector<double> ToUnit(const Gains& g) const;
  /// Whether every searched gain lies in its box.
  bool Contains(const Gains& g) const;

  /// The value of gain `index` (0..3: delta1, delta2, K, L; 4 + j: Gamma_j).
  static double Get(const Gains& g, int index);
  static void Set(Gains& g, int index, double value);

 private:
  std::vector<SearchParameter> params_;
  Gains baseline_;
};

}  // namespace dobtc
