#pragma once
// Re_p^0.687 of the Schiller-Naumann factor, once per primary per DEM step, without a pow call
// in almost every step. std::pow dominated the step of a 5000-primary scene (docs/performance.md).
//
// Each primary remembers the last Re_0 it evaluated exactly and p_0 = Re_0^a. While
// Re = Re_0 (1 + d) stays close, p = p_0 (1 + d)^a is summed to fifth order in d; the first
// omitted term is c_6 d^6 with |c_6| = 0.013 for a = 0.687. A fresh std::pow is taken
// whenever that term could exceed 1e-16 of the drag factor 1 + 0.15 p, so the result equals
// the exact one to round-off (tested against std::pow in tests/dem/test_drag_cache.cpp).
// Slip velocities change on the particle relaxation time, thousands of steps, so the cache
// nearly always holds. The same cache serves the voidage factor eps^-2.65 (power_relative).
#include <cmath>
#include <vector>

#include "core/real.hpp"

namespace afloc::drag {

class ReynoldsPowerCache {
 public:
  static constexpr Real kExponent = 0.687;

  /// x^a with another exponent (the voidage factor eps^-2.65 of Wen-Yu uses a = -2.65).
  explicit ReynoldsPowerCache(Real exponent = kExponent) : a_(exponent) {
    // binomial series (1 + d)^a = sum_k c_k d^k; c_6 bounds the first omitted term
    Real c = 1;
    for (int k = 1; k <= 6; ++k) {
      c *= (exponent - (k - 1)) / k;
      c_[k] = c;
    }
    c6_ = std::abs(c_[6]);
  }

  void resize(std::size_t n) {
    if (re0_.size() != n) {
      re0_.assign(n, Real(-1));  // negative: no value yet
      inv_re0_.assign(n, Real(0));
      p0_.assign(n, Real(0));
    }
  }

  /// Re^0.687 for primary i, equal to std::pow(re, 0.687) to within 1e-16 of (1 + 0.15 p).
  Real power(std::size_t i, Real re) { return power_within(i, re, Real(0.15), Real(1)); }

  /// x^a for primary i to within 2e-16 of the value itself.
  Real power_relative(std::size_t i, Real x) { return power_within(i, x, Real(1), Real(0)); }

  /// x^a for primary i with the omitted Taylor term below 1e-16 (offset + weight x^a) / weight.
  Real power_within(std::size_t i, Real re, Real weight, Real offset) {
    const Real d = re * inv_re0_[i] - 1;
    const Real d2 = d * d;
    // the first omitted term, |c6| d^6 p0, must stay below 1e-16 of (offset + weight p0)
    if (re0_[i] > 0 && d2 < Real(0.01) &&
        weight * c6_ * p0_[i] * d2 * d2 * d2 <= Real(1e-16) * (offset + weight * p0_[i])) {
      return p0_[i] * (1 + d * (c_[1] + d * (c_[2] + d * (c_[3] + d * (c_[4] + d * c_[5])))));
    }
    ++evaluations_;
    const Real p = std::pow(re, a_);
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
  Real a_, c_[7] = {}, c6_ = 0;
  std::vector<Real> re0_, inv_re0_, p0_;
  std::uint64_t evaluations_ = 0;
};

}  // namespace afloc::drag
