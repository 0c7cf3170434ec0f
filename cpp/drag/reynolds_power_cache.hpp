#pragma once
// Re_p^0.687 of the Schiller-Naumann factor, once per primary per DEM step, without a pow call
// in almost every step. std::pow dominated the step of a 5000-primary scene (docs/performance.md).
//
// Each primary remembers the last Re_0 it evaluated exactly and p_0 = Re_0^a. While
// Re = Re_0 (1 + d) stays close, p = p_0 (1 + d)^a is summed to third order in d; the first
// omitted term is a(a-1)(a-2)(a-3)/24 d^4 = 0.027 d^4 for a = 0.687. A fresh std::pow is taken
// whenever that term could exceed 1e-16 of the drag factor 1 + 0.15 p, so the result equals
// the exact one to round-off (tested against std::pow in tests/dem/test_drag_cache.cpp).
// Slip velocities change on the particle relaxation time, thousands of steps, so the cache
// nearly always holds.
#include <cmath>
#include <vector>

#include "core/real.hpp"

namespace afloc::drag {

class ReynoldsPowerCache {
 public:
  static constexpr Real kExponent = 0.687;

  void resize(std::size_t n) {
    if (re0_.size() != n) {
      re0_.assign(n, Real(-1));  // negative: no value yet
      inv_re0_.assign(n, Real(0));
      p0_.assign(n, Real(0));
    }
  }

  /// Re^0.687 for primary i, equal to std::pow(re, 0.687) to within 1e-16 of (1 + 0.15 p).
  Real power(std::size_t i, Real re) {
    const Real d = re * inv_re0_[i] - 1;
    const Real d2 = d * d;
    // Allowed when 0.15 * 0.027 * p0 * d^4 <= 1e-16 (1 + 0.15 p0) and |d| < 0.1.
    if (re0_[i] > 0 && d2 < Real(0.01) &&
        Real(4.1e-3) * p0_[i] * d2 * d2 <= Real(1e-16) * (1 + Real(0.15) * p0_[i])) {
      constexpr Real a = kExponent;
      constexpr Real c1 = a, c2 = a * (a - 1) / 2, c3 = a * (a - 1) * (a - 2) / 6;
      return p0_[i] * (1 + d * (c1 + d * (c2 + d * c3)));
    }
    ++evaluations_;
    const Real p = std::pow(re, kExponent);
    if (re > 0) {
      re0_[i] = re;
      inv_re0_[i] = 1 / re;
      p0_[i] = p;
    }
    return p;
  }

  /// The cached values, for checkpoints.
  [[nodiscard]] std::vector<Real> state() const {
    std::vector<Real> s;
    s.insert(s.end(), re0_.begin(), re0_.end());
    s.insert(s.end(), inv_re0_.begin(), inv_re0_.end());
    s.insert(s.end(), p0_.begin(), p0_.end());
    return s;
  }
  void set_state(const std::vector<Real>& s) {
    const std::size_t n = s.size() / 3;
    re0_.assign(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(n));
    inv_re0_.assign(s.begin() + static_cast<std::ptrdiff_t>(n), s.begin() + static_cast<std::ptrdiff_t>(2 * n));
    p0_.assign(s.begin() + static_cast<std::ptrdiff_t>(2 * n), s.end());
  }

  /// Number of exact std::pow evaluations so far (for the benchmark's report).
  [[nodiscard]] std::uint64_t evaluations() const { return evaluations_; }

 private:
  std::vector<Real> re0_, inv_re0_, p0_;
  std::uint64_t evaluations_ = 0;
};

}  // namespace afloc::drag
