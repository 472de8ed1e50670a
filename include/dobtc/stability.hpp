#pragma once
/// \file stability.hpp
/// The stability criteria of SPEC 7 for one channel's gains: the paper's (C1-C6) and the
/// sampled-data ones it leaves out (D1, D2). Each has a value, a margin (> 0 means it holds,
/// in the criterion's own units) and a one-line note naming the paper's equation. `check`
/// prints them; `tune` uses the same functions as its constraints.

#include <complex>
#include <string>
#include <vector>

#include "dobtc/gains.hpp"
#include "dobtc/problem.hpp"

namespace dobtc {

struct Criterion {
  std::string id;      ///< "C1".."C6", "D1", "D2"
  bool holds = false;  ///< margin > 0
  double value = 0;    ///< the criterion's quantity (see each function)
  double margin = 0;   ///< > 0 iff it holds
  std::string note;    ///< one line: what is checked and the paper's equation
};

/// Routh-Hurwitz on a real polynomial a[0] s^n + a[1] s^{n-1} + ... + a[n] (a[0] > 0).
struct RouthHurwitzResult {
  bool hurwitz = false;               ///< all roots in the open left half-plane
  std::vector<double> first_column;   ///< Routh array first column (n + 1 entries)
  int sign_changes = 0;               ///< = number of right-half-plane roots when regular
  bool marginal = false;              ///< a zero appeared in the first column
};
RouthHurwitzResult RouthHurwitz(const std::vector<double>& coefficients);

/// Roots of a[0] s^n + ... + a[n] as the eigenvalues of the companion matrix (Eigen).
std::vector<std::complex<double>> PolynomialRoots(const std::vector<double>& coefficients);

/// The observer polynomial p(s) = s^{q+1} + Gamma_0 s^q + ... + Gamma_q (eq. 6 corrected,
/// SPEC 3), highest power first.
std::vector<double> ObserverPolynomial(const Gains& gains);

/// D2: spectral radius of the discrete observer's error map at the problem's h (Euler z plus
/// the chosen quadrature; for simpson the 2-step map's radius, square-rooted).
double ObserverSpectralRadius(const SimulationOptions& sim, const Gains& gains);

struct StabilityReport {
  std::vector<Criterion> criteria;                    ///< in SPEC 7 order
  std::vector<std::complex<double>> observer_roots;   ///< roots of p(s)
  double slowest_time_constant = 0;                   ///< 1 / min |Re root| [s] (inf if not Hurwitz)
  bool AllHold() const;
  const Criterion* Find(const std::string& id) const;
};

/// C1-C5, D1, D2: the criteria that need no simulation.
StabilityReport CheckGains(const Problem& problem, const Gains& gains);
/// Everything, C6 from simulated rollouts of every scenario of the problem.
StabilityReport CheckStability(const Problem& problem, const Gains& gains, int threads = 2);

}  // namespace dobtc
