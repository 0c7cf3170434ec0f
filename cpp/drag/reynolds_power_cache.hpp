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
#include <algorithm>
#include <cmath>
#include <cstdint>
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
    if (entries_.size() != n) entries_.assign(n, Entry{});  // d6_max = 0: no value yet
  }

  /// Re^0.687 for primary i, equal to std::pow(re, 0.687) to within 1e-16 of (1 + 0.15 p).
  Real power(std::size_t i, Real re) { return power_within(i, re, Real(0.15), Real(1)); }

  /// x^a for primary i to within 2e-16 of the value itself.
  Real power_relative(std::size_t i, Real x) { return power_within(i, x, Real(1), Real(0)); }

  /// x^a for primary i with the omitted Taylor term below 1e-16 (offset + weight x^a) / weight.
  Real power_within(std::size_t i, Real x, Real weight, Real offset) {
    Entry& e = entries_[i];
    const Real d = x * e.inv_x0 - 1;
    // |c6| d^6 p0 weight <= 1e-16 (offset + weight p0), i.e. d^6 < d6_max (worked out once,
    // when p0 was evaluated), and |d| < 0.1. The sixth power is compared rather than d^2
    // against a cube root of the bound: the multi-rate flights evaluate each primary's drag at
    // several slips per macro step, so the cache misses often, and a cbrt per miss cost more
    // than the pow itself.
    const Real d2 = d * d;
    if (d2 < Real(0.01) && d2 * d2 * d2 < e.d6_max) {
      return e.p0 * (1 + d * (c_[1] + d * (c_[2] + d * (c_[3] + d * (c_[4] + d * c_[5])))));
    }
    // the drag passes run on threads (dem/parallel.hpp): the count is shared
#pragma omp atomic
    ++evaluations_;
    const Real p = std::pow(x, a_);
    if (x > 0 && std::isfinite(p) && p > 0) {
      e.inv_x0 = 1 / x;
      e.p0 = p;
      e.d6_max = Real(1e-16) * (offset + weight * p) / (weight * c6_ * p);
    } else {
      e = Entry{};
    }
    return p;
  }

  /// The cached values, for checkpoints: (1/x_0, x_0^a, -d6_max) per primary. The third is
  /// stored negated (-0 for an empty entry): checkpoints written before the sixth-power test
  /// hold min(0.01, cbrt(d6_max)) there, never negative, and set_state reads either.
  [[nodiscard]] std::vector<Real> state() const {
    std::vector<Real> s;
    s.reserve(3 * entries_.size());
    for (const Entry& e : entries_) {
      s.push_back(e.inv_x0);
      s.push_back(e.p0);
      s.push_back(-e.d6_max);
    }
    return s;
  }
  void set_state(const std::vector<Real>& s) {
    entries_.resize(s.size() / 3);
    for (std::size_t k = 0; k < entries_.size(); ++k) {
      const Real third = s[3 * k + 2];
      // an older checkpoint's d2_max (>= +0): its cube is the bound to round-off
      const Real d6_max = std::signbit(third) ? -third : third * third * third;
      entries_[k] = {s[3 * k], s[3 * k + 1], d6_max};
    }
  }

  /// Moves each primary's entry with it when the primaries are renumbered (DemSystem::reorder:
  /// r is a dem::Renumbering), so that a re-sort takes the same pow calls as no re-sort.
  template <class Renumbering>
  void renumber(const Renumbering& r) {
    r.permute_primaries(entries_);
  }

  /// Number of exact std::pow evaluations so far (for the benchmark's report).
  [[nodiscard]] std::uint64_t evaluations() const { return evaluations_; }

 private:
  struct Entry {  // one primary's cache line: 1/x_0, x_0^a and the admissible d^6
    Real inv_x0 = 0, p0 = 0, d6_max = 0;
  };
  Real a_, c_[7] = {}, c6_ = 0;
  std::vector<Entry> entries_;
  std::uint64_t evaluations_ = 0;
};

}  // namespace afloc::drag
