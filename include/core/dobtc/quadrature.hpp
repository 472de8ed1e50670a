#pragma once
/// \file quadrature.hpp
/// The observer's "integrator-free" integrals (SPEC 3, Lemma 3): running quadratures of the
/// samples y_0..y_k with step h, each O(1) work per step (the history is never re-summed).
///
///   simpson         composite Simpson over [0, t_k]: k = 0: 0; k = 1: h/2 (y0 + y1);
///                   k even: S_k = S_{k-2} + h/3 (y_{k-2} + 4 y_{k-1} + y_k);
///                   k odd >= 3: S_k = S_{k-3} + 3h/8 (y_{k-3} + 3 y_{k-2} + 3 y_{k-1} + y_k).
///   simpson-window  Simpson over the last n intervals y_{k-n}..y_k once k >= n (n even),
///                   `simpson` before. Kept as P_k - P_{k-n}, where P is the running pair sum of
///                   k's parity chain (P_k = P_{k-2} + h/3 (...), P_0 = P_1 = 0) in a ring of n + 1.
///   trapezoid       S_k = S_{k-1} + h/2 (y_{k-1} + y_k)  (a discrete integrator)
///   euler           S_k = S_{k-1} + h y_{k-1}, S_0 = 0   (rectangle rule)

#include <cstddef>

#include "dobtc/enums.hpp"
#include "dobtc/scalar.hpp"

namespace dobtc {

/// Largest simpson-window n accepted (problem files and ValidateRolloutInputs): the ring holds
/// n + 1 entries per integral and lane, 1e6 is 100 s at h = 1e-4 and ~256 MB per 8-lane work
/// item at q = 4, so a larger n is taken for a typo rather than allocated.
constexpr int kMaxWindowIntervals = 1'000'000;

/// The rule and its step, shared by every lane of a batch (uniform control flow).
struct QuadratureRule {
  Quadrature kind = Quadrature::kSimpson;
  int window = 1000;  ///< n, intervals (simpson-window only); even, >= 2
  double h = 1e-4;

  /// Ring entries one accumulator needs (0 unless simpson-window).
  /// Computed in size_t: window is validated (<= kMaxWindowIntervals) but never trusted here.
  std::size_t RingSize() const {
    return kind == Quadrature::kSimpsonWindow && window > 0 ? static_cast<std::size_t>(window) + 1
                                                            : 0;
  }
};

/// The running state of one quadrature over one signal. T: double, Pack<N> or a Jet.
template <typename T>
struct QuadratureAccumulator {
  T y1, y2, y3;       ///< y_{k-1}, y_{k-2}, y_{k-3}
  T even_last;        ///< simpson: S at the latest even index <= k
  T even_prev;        ///< simpson: S at the even index before that
  T running;          ///< trapezoid / euler: S_{k-1}
  T* ring = nullptr;  ///< simpson-window: P_{k-n}..P_k, RingSize() entries owned by the caller

  /// Resets to "no samples yet"; `ring_storage` must hold rule.RingSize() entries.
  DOBTC_INLINE void Reset(T* ring_storage) {
    y1 = y2 = y3 = even_last = even_prev = running = T(0.0);
    ring = ring_storage;
  }

  /// Takes sample y_k (k = 0, 1, 2, ... in order) and returns the integral S_k.
  DOBTC_INLINE T Push(const T& y, long k, const QuadratureRule& rule) {
    const double h = rule.h;
    T s(0.0);  // every case assigns it; the initialiser only quiets -Wmaybe-uninitialized
    switch (rule.kind) {
      case Quadrature::kEuler:
        s = (k == 0) ? T(0.0) : running + h * y1;
        running = s;
        break;
      case Quadrature::kTrapezoid:
        s = (k == 0) ? T(0.0) : running + (h / 2.0) * (y1 + y);
        running = s;
        break;
      case Quadrature::kSimpson:
      case Quadrature::kSimpsonWindow: {
        if (k == 0) {
          s = T(0.0);
        } else if (k == 1) {
          s = (h / 2.0) * (y1 + y);
        } else if ((k & 1) == 0) {
          s = even_last + (h / 3.0) * (y2 + 4.0 * y1 + y);
          even_prev = even_last;
          even_last = s;
        } else {
          s = even_prev + (3.0 * h / 8.0) * (y3 + 3.0 * y2 + 3.0 * y1 + y);
        }
        if (rule.kind == Quadrature::kSimpsonWindow) {
          const long m = rule.window + 1;
          const T p = (k >= 2) ? ring[(k - 2) % m] + (h / 3.0) * (y2 + 4.0 * y1 + y) : T(0.0);
          ring[k % m] = p;
          if (k >= rule.window) s = p - ring[(k - rule.window) % m];
        }
        break;
      }
    }
    y3 = y2;
    y2 = y1;
    y1 = y;
    return s;
  }
};

}  // namespace dobtc
