#pragma once
/// \file reference.hpp
/// The reference trajectory r(t) of the tracked state xa, with exact derivatives (SPEC 4):
/// a step r = value (the paper's 0.4, 0.5, 0.3 rad and 25 m; r' = r'' = 0) or a sine
/// offset + amplitude sin(2 pi f t).

#include <cmath>

namespace dobtc {

struct ReferenceSample {
  double r = 0.0, rd = 0.0, rdd = 0.0;  ///< r, r', r''
};

struct Reference {
  enum class Kind { kStep, kSine };
  Kind kind = Kind::kStep;
  double value = 0.0;                                     ///< step value
  double offset = 0.0, amplitude = 0.0, frequency = 0.0;  ///< sine [Hz]

  static Reference Step(double value) { return Reference{Kind::kStep, value, 0.0, 0.0, 0.0}; }
  static Reference Sine(double offset, double amplitude, double frequency) {
    return Reference{Kind::kSine, 0.0, offset, amplitude, frequency};
  }

  ReferenceSample operator()(double t) const {
    if (kind == Kind::kStep) return {value, 0.0, 0.0};
    constexpr double kTwoPi = 6.283185307179586476925286766559;
    const double w = kTwoPi * frequency;
    const double s = std::sin(w * t), c = std::cos(w * t);
    return {offset + amplitude * s, amplitude * w * c, -amplitude * w * w * s};
  }
};

}  // namespace dobtc
