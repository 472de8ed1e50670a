#pragma once
/// \file disturbance.hpp
/// Disturbance families of the paper (SPEC 2; Assumption 1, Remarks 1-2):
///   constant  d = d0
///   ramp      d = d0 + d1 t
///   parabolic d = d0 + d1 t + d2 t^2
///   chirp     d = v + A sin(2 pi (f0 t + k t^2 / 2)),  k = (f1 - f0) / Tc
/// and scenario specs whose parameters are numbers or [lo, hi] ranges drawn `count` times
/// from `seed` (SplitMix64, so the draws are the same on every platform and thread count).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "dobtc/enums.hpp"
#include "dobtc/scalar.hpp"

namespace dobtc {

/// One concrete disturbance d(t).
struct Disturbance {
  Family family = Family::kConstant;
  double d0 = 0.0, d1 = 0.0, d2 = 0.0;                     ///< polynomial families
  double v = 0.0, A = 0.0, f0 = 0.0, f1 = 0.0, Tc = 1.0;   ///< chirp

  /// d(t).
  double operator()(double t) const;
  /// The chirp rate k = (f1 - f0)/Tc [Hz/s]; 0 for the polynomial families.
  double ChirpRate() const { return family == Family::kChirp ? (f1 - f0) / Tc : 0.0; }
  /// The paper preset of SPEC 2's table for `family`.
  static Disturbance PaperPreset(Family family);
};

/// d(t) in the single form the kernel evaluates for every family, so that lanes of different
/// families can share a batch: c0 + c1 t + c2 t^2 (+ A sin(2 pi (f0 t + kh t^2)) if chirp).
/// D is double (scalar and autodiff paths) or Pack<N> (batch path, one coefficient per lane).
template <typename D>
struct DisturbanceCoefficients {
  D c0, c1, c2, A, f0, kh;  // kh = k/2
  bool any_chirp = false;   // uniform over the lanes: evaluate the sine at all

  DOBTC_INLINE D operator()(double t) const {
    constexpr double kTwoPi = 6.283185307179586476925286766559;
    D d = c0 + c1 * t + c2 * (t * t);
    if (any_chirp) d = d + A * Sin(kTwoPi * (f0 * t + kh * (t * t)));
    return d;
  }
};

/// The coefficients of one disturbance, for the scalar kernel.
DisturbanceCoefficients<double> CoefficientsOf(const Disturbance& d);

/// A closed interval; a number in a problem file is the interval [x, x].
struct Range {
  double lo = 0.0, hi = 0.0;
  bool IsPoint() const { return lo == hi; }
};

/// One `[[scenario]]` of a problem file: a family with each parameter a number or a range.
struct ScenarioSpec {
  Family family = Family::kConstant;
  Range d0, d1, d2, v, A, f0, f1, Tc{1.0, 1.0};
  int count = 1;
  std::uint64_t seed = 1;
  int line = 0;  ///< line in the problem file, for messages
};

/// One parameter of the disturbance families: its name (problem-file key, JSON key), where a
/// Disturbance keeps its value and where a ScenarioSpec keeps its range.
struct DisturbanceParameter {
  std::string_view name;
  double Disturbance::*value;
  Range ScenarioSpec::*range;
};

/// Every parameter, once (SPEC 2).
inline constexpr std::array<DisturbanceParameter, 8> kDisturbanceParameters{{
    {"d0", &Disturbance::d0, &ScenarioSpec::d0},
    {"d1", &Disturbance::d1, &ScenarioSpec::d1},
    {"d2", &Disturbance::d2, &ScenarioSpec::d2},
    {"v", &Disturbance::v, &ScenarioSpec::v},
    {"A", &Disturbance::A, &ScenarioSpec::A},
    {"f0", &Disturbance::f0, &ScenarioSpec::f0},
    {"f1", &Disturbance::f1, &ScenarioSpec::f1},
    {"Tc", &Disturbance::Tc, &ScenarioSpec::Tc},
}};

/// The families (SPEC 2): which parameters each takes, in draw order (indices into
/// kDisturbanceParameters). Adding a family: a row here, its Family enumerator and name
/// (enums), its preset and its coefficients (disturbance.cpp).
struct FamilyInfo {
  Family family;
  std::string_view name;           ///< as in problem files and JSON ("chirp")
  std::array<int, 5> parameters;  ///< indices into kDisturbanceParameters
  int count;                      ///< how many of `parameters` are used
};
inline constexpr std::array<FamilyInfo, 4> kFamilyTable{{
    {Family::kConstant, "constant", {0}, 1},
    {Family::kRamp, "ramp", {0, 1}, 2},
    {Family::kParabolic, "parabolic", {0, 1, 2}, 3},
    {Family::kChirp, "chirp", {3, 4, 5, 6, 7}, 5},
}};

/// The parameters of a family, in draw order (e.g. d0, d1 for ramp).
std::vector<DisturbanceParameter> FamilyParameters(Family family);
/// Their names (e.g. {"d0","d1"} for ramp).
std::vector<std::string> FamilyParameterNames(Family family);

/// Expands a spec into `count` disturbances. Ranged parameters are drawn uniformly, in the
/// order of FamilyParameterNames, from a SplitMix64 stream seeded with `seed`; a point range
/// is taken as is and consumes no draw. Deterministic and platform independent.
std::vector<Disturbance> SampleScenarios(const ScenarioSpec& spec);

/// SplitMix64 (Steele, Lea, Flood 2014): a tiny, fully specified generator.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next();
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

}  // namespace dobtc
