#include "analysis/psd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/error.hpp"

namespace afloc::analysis {

SnapshotMeasures measure_snapshot(const PsdSnapshot& s) {
  SnapshotMeasures m;
  m.time_s = s.time_s;
  m.floc_count = static_cast<long>(s.flocs.size());
  if (s.flocs.empty()) return m;
  Real r_sum = 0, n_sum = 0;
  for (const auto& f : s.flocs) {
    r_sum += f.radius_over_Rp;          // Eq 21 numerator, each floc counted once
    n_sum += static_cast<Real>(f.primaries);  // Eq 22 numerator
    m.max_primaries = std::max(m.max_primaries, f.primaries);
  }
  m.mean_radius_over_Rp = r_sum / static_cast<Real>(m.floc_count);
  m.mean_primaries_per_floc = n_sum / static_cast<Real>(m.floc_count);
  if (m.floc_count > 1) {
    Real ss = 0;
    for (const auto& f : s.flocs) ss += (f.radius_over_Rp - m.mean_radius_over_Rp) * (f.radius_over_Rp - m.mean_radius_over_Rp);
    const Real nf = static_cast<Real>(m.floc_count);
    m.mean_radius_standard_error = std::sqrt(ss / (nf - 1) / nf);
  }
  return m;
}

std::vector<Real> radii_over_Rp(const PsdSnapshot& s) {
  std::vector<Real> r;
  r.reserve(s.flocs.size());
  for (const auto& f : s.flocs) r.push_back(f.radius_over_Rp);
  return r;
}

Real SplitSample::singlet_fraction() const {
  return floc_count > 0 ? static_cast<Real>(singlet_count) / static_cast<Real>(floc_count)
                        : std::numeric_limits<Real>::quiet_NaN();
}

Real SplitSample::dimer_fraction() const {
  return floc_count > 0 ? static_cast<Real>(dimer_count) / static_cast<Real>(floc_count)
                        : std::numeric_limits<Real>::quiet_NaN();
}

SplitSample split_singlets(const std::vector<FlocRecord>& flocs, long min_primaries) {
  if (min_primaries < 2) throw InputError("split_singlets: min_primaries must be >= 2 (singlets are a point mass)");
  SplitSample s;
  s.min_primaries = min_primaries;
  for (const auto& f : flocs) {
    ++s.floc_count;
    s.singlet_count += f.primaries == 1;
    s.dimer_count += f.primaries == 2;
    if (f.primaries >= min_primaries) s.fitted.push_back(f.radius_over_Rp);
    else ++s.excluded_count;
  }
  return s;
}

Histogram make_histogram(const std::vector<Real>& values, int bins, Real lo, Real hi) {
  if (bins < 1 || !(hi > lo)) throw InputError("make_histogram: need bins >= 1 and hi > lo");
  Histogram h;
  for (int b = 0; b <= bins; ++b) h.edges.push_back(lo + (hi - lo) * b / bins);
  h.counts.assign(bins, 0);
  for (Real v : values) {
    int b = static_cast<int>(std::floor((v - lo) / (hi - lo) * bins));
    h.counts[std::clamp(b, 0, bins - 1)]++;
  }
  const Real total = static_cast<Real>(values.size());
  for (int b = 0; b < bins; ++b) {
    const Real c = static_cast<Real>(h.counts[b]);
    h.frequency_percent.push_back(total > 0 ? 100 * c / total : 0);
    h.density.push_back(total > 0 ? c / (total * (h.edges[b + 1] - h.edges[b])) : 0);
  }
  return h;
}

std::vector<std::size_t> choose_snapshots(const std::vector<PsdSnapshot>& psd, int count,
                                          const std::vector<Real>& times_s) {
  std::set<std::size_t> chosen;
  if (psd.empty()) return {};
  if (!times_s.empty()) {
    for (Real t : times_s) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < psd.size(); ++i)
        if (std::abs(psd[i].time_s - t) < std::abs(psd[best].time_s - t)) best = i;
      chosen.insert(best);
    }
  } else {
    const int n = std::max(1, std::min<int>(count, static_cast<int>(psd.size())));
    for (int k = 0; k < n; ++k)
      chosen.insert(n == 1 ? psd.size() - 1
                           : static_cast<std::size_t>(std::llround(
                                 static_cast<Real>(k) * static_cast<Real>(psd.size() - 1) / (n - 1))));
  }
  return {chosen.begin(), chosen.end()};
}

}  // namespace afloc::analysis
