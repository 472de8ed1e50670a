#pragma once
/// \file search_space.hpp
/// The map between an optimiser's unit cube u in [0, 1]^n and a design (design.hpp): one
/// coordinate per searched gain of each channel's `[search]` (SPEC 8), channel by channel, in
/// the order delta1, delta2, K, L, Gamma_0..Gamma_q within a channel. A box that spans two
/// decades or more with lo > 0 is searched in log space (x = lo (hi/lo)^u), otherwise linearly
/// (x = lo + u (hi - lo)). Gains without a box stay at the baseline.

#include <string>
#include <vector>

#include "dobtc/design.hpp"
#include "dobtc/gains.hpp"
#include "dobtc/problem.hpp"

namespace dobtc {

struct SearchParameter {
  std::string name;  ///< "delta1", "K", "Gamma0", ...; "roll.K" when there are several channels
  int channel = 0;   ///< index into the design
  int index = 0;     ///< 0..3: delta1, delta2, K, L; 4 + j: Gamma_j
  double lo = 0, hi = 0;
  bool log = false;
};

/// One channel of a design's search: its name (a prefix of the parameter names when there
/// are several channels), its boxes and its baseline gains.
struct ChannelSearch {
  std::string name;
  SearchSpace search;
  Gains baseline;
};

class SearchSpace01 {
 public:
  /// A channel problem: a design of one channel.
  SearchSpace01(const SearchSpace& search, const Gains& baseline);
  /// A design of several channels (a vehicle: roll, pitch, yaw, altitude).
  explicit SearchSpace01(const std::vector<ChannelSearch>& channels);

  int Dimension() const { return static_cast<int>(params_.size()); }
  int Channels() const { return static_cast<int>(baseline_.size()); }
  const std::vector<SearchParameter>& Parameters() const { return params_; }
  const Design& Baseline() const { return baseline_; }

  /// u in [0, 1]^n (clamped) -> design.
  Design ToDesign(const std::vector<double>& u) const;
  /// design -> u, each coordinate clamped to [0, 1] (a baseline outside its box lands on it).
  std::vector<double> ToUnit(const Design& d) const;
  /// Whether every searched gain lies in its box.
  bool Contains(const Design& d) const;

  /// One-channel conveniences (Channels() == 1): the design's only entry.
  Gains ToGains(const std::vector<double>& u) const { return ToDesign(u).front(); }
  std::vector<double> ToUnit(const Gains& g) const { return ToUnit(Design{g}); }
  bool Contains(const Gains& g) const { return Contains(Design{g}); }

  /// The value of gain `index` (0..3: delta1, delta2, K, L; 4 + j: Gamma_j).
  static double Get(const Gains& g, int index);
  static void Set(Gains& g, int index, double value);

 private:
  void AddChannel(const std::string& prefix, int channel, const SearchSpace& search,
                  const Gains& baseline);

  std::vector<SearchParameter> params_;
  Design baseline_;
};

}  // namespace dobtc
