#pragma once
/// \file format.hpp
/// Numbers and gains as text, the one formatter every table, note and report uses:
/// printf's %.<digits>g with "inf", "-inf", "nan" for non-finite values.

#include <string>

#include "dobtc/gains.hpp"

namespace dobtc {

/// %.<digits>g; "inf" / "-inf" / "nan" for non-finite values.
std::string FormatNumber(double x, int digits = 6);

/// How GainsText separates names and values.
enum class GainsStyle {
  kAssign,  ///< "delta1 = 5, delta2 = 0.1, K = 25, L = 12, Gamma = [600, 20, 10]"
  kNamed,   ///< "delta1 5, delta2 0.1, K 25, L 12, Gamma [600, 20, 10]"
  kTuple,   ///< "5, 0.1, 25, 12; [600, 20, 10]"
};
std::string GainsText(const Gains& g, GainsStyle style = GainsStyle::kAssign, int digits = 6);
/// "[600, 20, 10]"
std::string GammaText(const Gains& g, int digits = 6);

}  // namespace dobtc
