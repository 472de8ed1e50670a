#include "dobtc/disturbance.hpp"

#include <cmath>
#include <stdexcept>

namespace dobtc {

double Disturbance::operator()(double t) const { return CoefficientsOf(*this)(t); }

Disturbance Disturbance::PaperPreset(Family family) {
  Disturbance d;
  d.family = family;
  switch (family) {  // SPEC 2, last column
    case Family::kConstant: d.d0 = 0.2; break;
    case Family::kRamp: d.d0 = 0.05; d.d1 = 0.03; break;
    case Family::kParabolic: d.d0 = 0.1; d.d1 = 0.08; d.d2 = -0.008; break;
    case Family::kChirp: d.v = 0.0; d.A = 0.2; d.f0 = 0.1; d.f1 = 1.0; d.Tc = 10.0; break;
  }
  return d;
}

DisturbanceCoefficients<double> CoefficientsOf(const Disturbance& d) {
  DisturbanceCoefficients<double> c{};
  switch (d.family) {
    case Family::kConstant: c.c0 = d.d0; break;
    case Family::kRamp: c.c0 = d.d0; c.c1 = d.d1; break;
    case Family::kParabolic: c.c0 = d.d0; c.c1 = d.d1; c.c2 = d.d2; break;
    case Family::kChirp:
      c.c0 = d.v;
      c.A = d.A;
      c.f0 = d.f0;
      c.kh = 0.5 * d.ChirpRate();
      c.any_chirp = true;
      break;
  }
  return c;
}

std::vector<DisturbanceParameter> FamilyParameters(Family family) {
  std::vector<DisturbanceParameter> out;
  for (const FamilyInfo& f : kFamilyTable)
    if (f.family == family)
      for (int i = 0; i < f.count; ++i)
        out.push_back(kDisturbanceParameters[static_cast<std::size_t>(f.parameters[i])]);
  return out;
}

std::vector<std::string> FamilyParameterNames(Family family) {
  std::vector<std::string> out;
  for (const DisturbanceParameter& p : FamilyParameters(family)) out.emplace_back(p.name);
  return out;
}

std::uint64_t SplitMix64::Next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::vector<Disturbance> SampleScenarios(const ScenarioSpec& s) {
  if (s.count < 1) throw std::invalid_argument("scenario count must be >= 1");
  SplitMix64 rng(s.seed);
  auto draw = [&rng](const Range& r) {
    if (r.IsPoint()) return r.lo;
    return r.lo + (r.hi - r.lo) * rng.Uniform();
  };
  const std::vector<DisturbanceParameter> params = FamilyParameters(s.family);
  std::vector<Disturbance> out;
  out.reserve(static_cast<std::size_t>(s.count));
  for (int i = 0; i < s.count; ++i) {
    Disturbance d;
    d.family = s.family;
    for (const DisturbanceParameter& p : params) d.*p.value = draw(s.*p.range);  // draw order
    out.push_back(d);
  }
  return out;
}

}  // namespace dobtc
