#include "analysis/measured_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "reference/size_table_file.hpp"

namespace afloc::analysis {

namespace {
constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();
}

std::vector<FlocEvent> read_floc_events(const std::string& path) {
  const reference::SizeTable t =
      reference::read_size_table(path, {"time_s", "event", "size_i", "size_j", "fragment_i", "fragment_j", "outcome"});
  const std::size_t c_t = t.column("time_s"), c_e = t.column("event"), c_i = t.column("size_i"),
                    c_j = t.column("size_j"), c_fi = t.column("fragment_i"), c_fj = t.column("fragment_j"),
                    c_o = t.column("outcome");
  std::vector<FlocEvent> out;
  out.reserve(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    FlocEvent e;
    e.time_s = row[c_t];
    e.event = static_cast<int>(row[c_e]);
    e.size_i = static_cast<long>(row[c_i]);
    e.size_j = static_cast<long>(row[c_j]);
    e.fragment_i = static_cast<long>(row[c_fi]);
    e.fragment_j = static_cast<long>(row[c_fj]);
    e.outcome = static_cast<int>(row[c_o]);
    const bool collision_ok = e.event == 1 && e.size_i >= 1 && e.size_j >= 1 && (e.outcome == 0 || e.outcome == 1);
    const bool break_ok = e.event == 2 && e.size_i >= 2 && (e.outcome == 1 || e.outcome == 2) &&
                          ((e.fragment_j == 0 && e.fragment_i == e.size_i) ||
                           (e.fragment_i >= 1 && e.fragment_j >= 1 && e.fragment_i + e.fragment_j == e.size_i));
    if (!std::isfinite(e.time_s) || !(collision_ok || break_ok))
      throw InputError(t.where(r) + ": not a valid event (event 1: size_i, size_j >= 1, outcome 0 or 1; event 2: "
                       "fragments summing to size_i, or size_i and 0 for a loop bond, outcome 1 or 2)");
    out.push_back(e);
  }
  return out;
}

std::vector<long> size_bin_edges(long largest, Real ratio) {
  if (!(ratio > 1)) throw InputError("measured kernels: the bin ratio must be > 1");
  std::vector<long> e = {1};
  while (e.back() <= largest) e.push_back(std::max(e.back() + 1, static_cast<long>(std::ceil(ratio * static_cast<Real>(e.back())))));
  return e;
}

namespace {

struct Replay {
  std::vector<long> count;   // floc count by size
  std::vector<int> bin_of;   // bin by size
  std::vector<long> bin_n;   // flocs per bin
  void change(long size, long by) {
    count[static_cast<std::size_t>(size)] += by;
    bin_n[static_cast<std::size_t>(bin_of[static_cast<std::size_t>(size)])] += by;
  }
};

std::string histogram_difference(const std::vector<long>& replay, const PsdSnapshot& s) {
  std::vector<long> snap(replay.size(), 0);
  for (const auto& f : s.flocs) {
    if (f.primaries < 1 || static_cast<std::size_t>(f.primaries) >= snap.size())
      return "a floc of " + std::to_string(f.primaries) + " primaries the replay never made";
    ++snap[static_cast<std::size_t>(f.primaries)];
  }
  for (std::size_t k = 1; k < snap.size(); ++k)
    if (snap[k] != replay[k])
      return std::to_string(snap[k]) + " flocs of " + std::to_string(k) + " primaries, the replay has " +
             std::to_string(replay[k]);
  return "";
}

}  // namespace

MeasuredKernels measure_kernels(const RunFolder& run, Real bin_ratio, long bin_largest) {
  MeasuredKernels m;
  const std::string path = run.path + "/floc_events.csv";
  if (!std::filesystem::exists(path)) {
    m.message = "no floc_events.csv in the run folder (a run without coalescence or fragmentation, or from before "
                "the event log)";
    return m;
  }
  const std::vector<FlocEvent> events = read_floc_events(path);
  const Real R_p = run.scene_value("primary_radius_m"), phi = run.scene_value("volume_fraction");
  const long primaries = static_cast<long>(run.scene_value("primary_count"));
  if (!(phi > 0) || primaries < 1) {
    m.message = "no primaries (scene.txt primary_count, volume_fraction)";
    return m;
  }
  m.volume_m3 = static_cast<Real>(primaries) * (4.0 / 3.0) * kPi * R_p * R_p * R_p / phi;
  // The first population: the first PSD snapshot, else every primary on its own at t = 0.
  std::vector<long> initial(static_cast<std::size_t>(primaries + 1), 0);
  std::size_t next_snapshot = 0;
  if (!run.psd.empty()) {
    m.start_time_s = run.psd.front().time_s;
    for (const auto& f : run.psd.front().flocs)
      if (f.primaries >= 1 && f.primaries <= primaries) ++initial[static_cast<std::size_t>(f.primaries)];
    next_snapshot = 1;
  } else {
    initial[1] = primaries;
  }
  // Events of a step carry its start time: those before the first snapshot's time are in it.
  const auto after = [](Real t, Real t0) { return t >= t0 - 1e-12 * std::abs(t0); };
  long largest = 1;
  for (long k = 1; k <= primaries; ++k)
    if (initial[static_cast<std::size_t>(k)] > 0) largest = k;
  for (const auto& e : events)
    if (after(e.time_s, m.start_time_s)) largest = std::max(largest, e.event == 1 ? e.size_i + e.size_j : e.size_i);
  largest = std::min(largest, primaries);
  m.largest_size = largest;
  m.bin_edges = size_bin_edges(std::max(largest, bin_largest), bin_ratio);
  const int B = static_cast<int>(m.bin_edges.size()) - 1;
  Replay r;
  r.count.assign(static_cast<std::size_t>(primaries + 1), 0);
  r.bin_of.assign(static_cast<std::size_t>(primaries + 1), B - 1);
  for (int b = 0; b < B; ++b)  // sizes beyond the last edge cannot occur: the edges cover `largest`
    for (long k = m.bin_edges[static_cast<std::size_t>(b)]; k < m.bin_edges[static_cast<std::size_t>(b + 1)] && k <= primaries; ++k)
      r.bin_of[static_cast<std::size_t>(k)] = b;
  r.bin_n.assign(static_cast<std::size_t>(B), 0);
  for (long k = 1; k <= primaries; ++k)
    if (initial[static_cast<std::size_t>(k)]) r.change(k, initial[static_cast<std::size_t>(k)]);
  m.initial_counts.assign(static_cast<std::size_t>(largest + 1), 0.0);
  for (long k = 1; k <= largest; ++k) m.initial_counts[static_cast<std::size_t>(k)] = static_cast<Real>(initial[static_cast<std::size_t>(k)]);

  const auto pair_index = [B](int a, int b) { return static_cast<std::size_t>(std::min(a, b)) * B + std::max(a, b); };
  std::vector<Real> exposure(static_cast<std::size_t>(B) * B, 0.0), floc_exposure(static_cast<std::size_t>(B), 0.0);
  std::vector<std::uint64_t> attempts(exposure.size(), 0), coalesced(exposure.size(), 0);
  std::vector<std::uint64_t> splits(static_cast<std::size_t>(B), 0), loops(static_cast<std::size_t>(B), 0),
      straining(static_cast<std::size_t>(B), 0), shearing(static_cast<std::size_t>(B), 0);
  Real t_last = m.start_time_s;
  const auto advance = [&](Real t) {
    const Real dt = t - t_last;
    if (dt <= 0) return;
    for (int a = 0; a < B; ++a) {
      const Real na = static_cast<Real>(r.bin_n[static_cast<std::size_t>(a)]);
      floc_exposure[static_cast<std::size_t>(a)] += dt * na;
      exposure[pair_index(a, a)] += dt * na * (na - 1) / 2;
      for (int b = a + 1; b < B; ++b) exposure[pair_index(a, b)] += dt * na * static_cast<Real>(r.bin_n[static_cast<std::size_t>(b)]);
    }
    t_last = t;
  };
  const auto check_snapshots_before = [&](Real t) {  // snapshots at times <= the event's step start
    while (next_snapshot < run.psd.size() && run.psd[next_snapshot].time_s <= t) {
      advance(run.psd[next_snapshot].time_s);
      const std::string d = histogram_difference(r.count, run.psd[next_snapshot]);
      ++m.snapshots_checked;
      if (d.empty()) {
        ++m.snapshots_matched;
      } else if (m.first_mismatch.empty()) {
        m.first_mismatch = "t = " + std::to_string(run.psd[next_snapshot].time_s) + " s: " + d;
      }
      ++next_snapshot;
    }
  };
  const auto bad = [&](std::size_t k, const std::string& what) {
    m.message = path + ": event " + std::to_string(k + 1) + " (t = " + std::to_string(events[k].time_s) +
                " s) " + what + ": the log does not replay";
  };
  for (std::size_t k = 0; k < events.size(); ++k) {
    const FlocEvent& e = events[k];
    if (!after(e.time_s, m.start_time_s)) continue;
    check_snapshots_before(e.time_s);
    advance(e.time_s);
    if (e.size_i > primaries || e.size_j > primaries || (e.event == 1 && e.size_i + e.size_j > primaries)) {
      bad(k, "names a floc larger than the run's primaries");
      return m;
    }
    if (e.event == 1) {
      const std::size_t p = pair_index(r.bin_of[static_cast<std::size_t>(e.size_i)], r.bin_of[static_cast<std::size_t>(e.size_j)]);
      ++attempts[p];
      ++m.attempts;
      const long need_i = e.size_i == e.size_j ? 2 : 1;
      if (r.count[static_cast<std::size_t>(e.size_i)] < need_i || r.count[static_cast<std::size_t>(e.size_j)] < 1) {
        bad(k, "is a collision of flocs the replay does not have");
        return m;
      }
      if (e.outcome == 1) {
        ++coalesced[p];
        ++m.coalesced;
        r.change(e.size_i, -1);
        r.change(e.size_j, -1);
        r.change(e.size_i + e.size_j, +1);
      }
    } else {
      const std::size_t a = static_cast<std::size_t>(r.bin_of[static_cast<std::size_t>(e.size_i)]);
      ++m.breaks;
      ++(e.outcome == 2 ? shearing[a] : straining[a]);
      if (r.count[static_cast<std::size_t>(e.size_i)] < 1) {
        bad(k, "breaks a floc the replay does not have");
        return m;
      }
      if (e.fragment_j == 0) {
        ++loops[a];
        continue;
      }
      ++splits[a];
      ++m.splitting_breaks;
      auto& s = m.splits[e.size_i];
      s.resize(static_cast<std::size_t>(e.size_i / 2), 0.0);
      s[static_cast<std::size_t>(std::min(e.fragment_i, e.fragment_j) - 1)] += 1;
      r.change(e.size_i, -1);
      r.change(e.fragment_i, +1);
      r.change(e.fragment_j, +1);
    }
  }
  // To the end of the run: the last snapshot or time-series row, whichever is later.
  Real t_end = t_last;
  if (!run.psd.empty()) t_end = std::max(t_end, run.psd.back().time_s);
  if (run.timeseries.has("time_s") && !run.timeseries.at("time_s").empty())
    t_end = std::max(t_end, run.timeseries.at("time_s").back());
  check_snapshots_before(t_end);
  advance(t_end);
  m.end_time_s = t_end;
  const Real V = m.volume_m3;
  for (int a = 0; a < B; ++a)
    for (int b = a; b < B; ++b) {
      const std::size_t p = pair_index(a, b);
      if (!(exposure[p] > 0)) continue;
      MeasuredPair q;
      q.bin_a = a;
      q.bin_b = b;
      q.attempts = attempts[p];
      q.coalesced = coalesced[p];
      q.exposure_s = exposure[p];
      const Real C = static_cast<Real>(q.attempts), S = static_cast<Real>(q.coalesced);
      q.collision_kernel_m3_per_s = C * V / q.exposure_s;
      q.collision_kernel_se = std::sqrt(std::max<Real>(C, 1)) * V / q.exposure_s;
      q.efficiency = C > 0 ? S / C : kNaN;
      q.efficiency_se = C > 0 ? std::sqrt(q.efficiency * (1 - q.efficiency) / C) : kNaN;
      q.coalescence_kernel_m3_per_s = S * V / q.exposure_s;
      q.coalescence_kernel_se = std::sqrt(std::max<Real>(S, 1)) * V / q.exposure_s;
      m.kernel_attempts += q.collision_kernel_m3_per_s * q.exposure_s / V;
      m.kernel_coalesced += q.coalescence_kernel_m3_per_s * q.exposure_s / V;
      m.pairs.push_back(q);
    }
  for (int a = 0; a < B; ++a) {
    const std::size_t i = static_cast<std::size_t>(a);
    if (!(floc_exposure[i] > 0) || m.bin_edges[i + 1] <= 2) continue;  // a primary does not break
    MeasuredBreakage q;
    q.bin = a;
    q.splits = splits[i];
    q.loop_breaks = loops[i];
    q.straining = straining[i];
    q.shearing = shearing[i];
    q.floc_exposure_s = floc_exposure[i];
    q.rate_1_per_s = static_cast<Real>(q.splits) / q.floc_exposure_s;
    q.rate_se = std::sqrt(std::max<Real>(static_cast<Real>(q.splits), 1)) / q.floc_exposure_s;
    m.kernel_splits += q.rate_1_per_s * q.floc_exposure_s;
    m.breakage.push_back(q);
  }
  const Table& ts = run.timeseries;
  const auto last = [&](const char* name) -> long {
    return ts.has(name) && !ts.at(name).empty() ? static_cast<long>(ts.at(name).back()) : -1;
  };
  m.dem_attempts = last("collision_attempts");
  m.dem_coalesced = last("collision_successes");
  m.dem_breaks = last("breakages");
  m.ok = true;
  m.message = std::to_string(events.size()) + " events replayed over t = [" + std::to_string(m.start_time_s) + ", " +
              std::to_string(m.end_time_s) + "] s";
  return m;
}

MeasuredKernels pool_measured(const std::vector<MeasuredKernels>& members) {
  MeasuredKernels p;
  std::vector<const MeasuredKernels*> ok;
  for (const auto& m : members)
    if (m.ok) ok.push_back(&m);
  if (ok.empty()) {
    p.message = members.empty() ? "no members" : members.front().message;
    return p;
  }
  p = *ok.front();
  p.pairs.clear();
  p.breakage.clear();
  std::map<std::pair<int, int>, MeasuredPair> pairs;  // exposure_s holds sum E/V while pooling
  std::map<int, MeasuredBreakage> breakage;
  p.volume_m3 = 0;
  p.attempts = p.coalesced = p.breaks = p.splitting_breaks = 0;
  p.dem_attempts = p.dem_coalesced = p.dem_breaks = 0;
  p.snapshots_checked = p.snapshots_matched = 0;
  p.splits.clear();
  p.initial_counts.assign(1, 0.0);
  for (const MeasuredKernels* m : ok) {
    if (m->bin_edges != p.bin_edges || std::abs(m->start_time_s - p.start_time_s) > 1e-12 * std::abs(p.start_time_s) + 1e-300)
      throw InputError("measured kernels: ensemble members differ in their size bins or start time; they cannot be pooled");
    p.volume_m3 += m->volume_m3;
    p.attempts += m->attempts;
    p.coalesced += m->coalesced;
    p.breaks += m->breaks;
    p.splitting_breaks += m->splitting_breaks;
    const auto add_counter = [](long& to, long v) { to = (to < 0 || v < 0) ? -1 : to + v; };
    add_counter(p.dem_attempts, m->dem_attempts);
    add_counter(p.dem_coalesced, m->dem_coalesced);
    add_counter(p.dem_breaks, m->dem_breaks);
    p.snapshots_checked += m->snapshots_checked;
    p.snapshots_matched += m->snapshots_matched;
    if (p.first_mismatch.empty()) p.first_mismatch = m->first_mismatch;
    p.largest_size = std::max(p.largest_size, m->largest_size);
    p.end_time_s = std::max(p.end_time_s, m->end_time_s);
    for (const auto& q : m->pairs) {
      auto& t = pairs[{q.bin_a, q.bin_b}];
      t.bin_a = q.bin_a;
      t.bin_b = q.bin_b;
      t.attempts += q.attempts;
      t.coalesced += q.coalesced;
      t.exposure_s += q.exposure_s / m->volume_m3;
    }
    for (const auto& q : m->breakage) {
      auto& t = breakage[q.bin];
      t.bin = q.bin;
      t.splits += q.splits;
      t.loop_breaks += q.loop_breaks;
      t.straining += q.straining;
      t.shearing += q.shearing;
      t.floc_exposure_s += q.floc_exposure_s;
    }
    for (const auto& [parent, counts] : m->splits) {
      auto& t = p.splits[parent];
      t.resize(counts.size(), 0.0);
      for (std::size_t k = 0; k < counts.size(); ++k) t[k] += counts[k];
    }
    if (m->initial_counts.size() > p.initial_counts.size()) p.initial_counts.resize(m->initial_counts.size(), 0.0);
    for (std::size_t k = 0; k < m->initial_counts.size(); ++k) p.initial_counts[k] += m->initial_counts[k];
  }
  const Real V = p.volume_m3;
  p.kernel_attempts = p.kernel_coalesced = p.kernel_splits = 0;
  for (auto& [key, q] : pairs) {
    q.exposure_s *= V;  // E = V sum(E_m / V_m): the pooled exposure in the pooled volume
    const Real C = static_cast<Real>(q.attempts), S = static_cast<Real>(q.coalesced);
    q.collision_kernel_m3_per_s = C * V / q.exposure_s;
    q.collision_kernel_se = std::sqrt(std::max<Real>(C, 1)) * V / q.exposure_s;
    q.efficiency = C > 0 ? S / C : kNaN;
    q.efficiency_se = C > 0 ? std::sqrt(q.efficiency * (1 - q.efficiency) / C) : kNaN;
    q.coalescence_kernel_m3_per_s = S * V / q.exposure_s;
    q.coalescence_kernel_se = std::sqrt(std::max<Real>(S, 1)) * V / q.exposure_s;
    p.kernel_attempts += C;
    p.kernel_coalesced += S;
    p.pairs.push_back(q);
  }
  for (auto& [bin, q] : breakage) {
    q.rate_1_per_s = static_cast<Real>(q.splits) / q.floc_exposure_s;
    q.rate_se = std::sqrt(std::max<Real>(static_cast<Real>(q.splits), 1)) / q.floc_exposure_s;
    p.kernel_splits += q.rate_1_per_s * q.floc_exposure_s;
    p.breakage.push_back(q);
  }
  p.message = std::to_string(ok.size()) + " members pooled (" + std::to_string(p.attempts) + " collisions, " +
              std::to_string(p.breaks) + " breaks)";
  return p;
}

namespace {

// Piecewise constant in the bins; bins (or pairs) without exposure take the nearest measured one.
class MeasuredKernel final : public reference::AggregationKernel {
 public:
  MeasuredKernel(std::vector<long> edges, std::vector<Real> k) : edges_(std::move(edges)), k_(std::move(k)) {}
  std::string name() const override { return "measured"; }
  Real rate_m3_per_s(Real x, Real y) const override {
    const std::size_t B = edges_.size() - 1;
    return k_[bin(x) * B + bin(y)];
  }

 private:
  std::size_t bin(Real x) const {
    const auto it = std::upper_bound(edges_.begin(), edges_.end(), static_cast<long>(x));
    const std::size_t b = static_cast<std::size_t>(it - edges_.begin());
    return std::clamp<std::size_t>(b == 0 ? 0 : b - 1, 0, edges_.size() - 2);
  }
  std::vector<long> edges_;
  std::vector<Real> k_;
};

class MeasuredSelection final : public reference::BreakageSelection {
 public:
  MeasuredSelection(std::vector<long> edges, std::vector<Real> s) : edges_(std::move(edges)), s_(std::move(s)) {}
  std::string name() const override { return "measured"; }
  Real rate_1_per_s(long x) const override {
    if (x < 2) return 0;
    const auto it = std::upper_bound(edges_.begin(), edges_.end(), x);
    const std::size_t b = std::clamp<std::size_t>(static_cast<std::size_t>(it - edges_.begin()) - 1, 0, s_.size() - 1);
    return s_[b];
  }

 private:
  std::vector<long> edges_;
  std::vector<Real> s_;
};

}  // namespace

reference::PopulationBalanceModel measured_model(const MeasuredKernels& m) {
  if (!m.ok || m.pairs.empty()) throw InputError("measured kernels: nothing measured (" + m.message + ")");
  const int B = static_cast<int>(m.bin_edges.size()) - 1;
  std::vector<Real> k(static_cast<std::size_t>(B) * B, 0.0);
  for (int a = 0; a < B; ++a)
    for (int b = 0; b < B; ++b) {
      const MeasuredPair* best = nullptr;
      int dist = std::numeric_limits<int>::max();
      for (const auto& q : m.pairs) {
        const int d = std::abs(q.bin_a - std::min(a, b)) + std::abs(q.bin_b - std::max(a, b));
        if (d < dist) {
          dist = d;
          best = &q;
        }
      }
      k[static_cast<std::size_t>(a) * B + b] = best->coalescence_kernel_m3_per_s;
    }
  std::vector<Real> s(static_cast<std::size_t>(B), 0.0);
  for (int a = 0; a < B; ++a) {
    const MeasuredBreakage* best = nullptr;
    int dist = std::numeric_limits<int>::max();
    for (const auto& q : m.breakage)
      if (std::abs(q.bin - a) < dist) {
        dist = std::abs(q.bin - a);
        best = &q;
      }
    s[static_cast<std::size_t>(a)] = best ? best->rate_1_per_s : 0.0;
  }
  reference::PopulationBalanceModel model;
  model.kernel = std::make_shared<MeasuredKernel>(m.bin_edges, std::move(k));
  model.selection = std::make_shared<MeasuredSelection>(m.bin_edges, std::move(s));
  std::vector<std::pair<long, std::vector<Real>>> w(m.splits.begin(), m.splits.end());
  model.daughters = reference::make_tabulated_daughters(std::move(w));
  return model;
}

MeasuredPrediction predict_from_measured(const MeasuredKernels& m, const std::vector<Real>& times_s,
                                         Real fractal_dimension, int max_classes) {
  MeasuredPrediction p;
  if (!m.ok) {
    p.message = m.message;
    return p;
  }
  try {
    const long classes = std::clamp<long>(2 * m.largest_size, 20, max_classes);
    if (static_cast<long>(m.initial_counts.size()) - 1 > classes) {
      p.message = "the first population has flocs beyond the class cap " + std::to_string(classes);
      return p;
    }
    reference::SizeGridSpec g;
    g.largest_size = classes;
    const reference::PopulationBalance pbe(reference::SizeGrid(g), measured_model(m));
    std::vector<Real> n0(static_cast<std::size_t>(classes), 0.0);
    for (std::size_t k = 1; k < m.initial_counts.size(); ++k) n0[k - 1] = m.initial_counts[k] / m.volume_m3;
    std::vector<Real> t_rel;
    for (Real t : times_s) t_rel.push_back(std::max<Real>(0, t - m.start_time_s));
    reference::CvodeOptions o;
    o.relative_tolerance = 1e-6;
    o.absolute_tolerance = 1e-12;
    const auto h = pbe.solve(n0, t_rel, o);
    for (const auto& n : h.number_density) {
      p.mean_primaries.push_back(pbe.mean_primaries(n));
      p.mean_radius_over_Rp.push_back(pbe.mean_radius_over_primary(n, fractal_dimension));
    }
    p.number_density = h.number_density;
    p.classes = static_cast<int>(classes);
    p.ok = true;
    p.message = "discrete population balance, " + std::to_string(classes) +
                " classes, measured coalescence kernel and breakage (no fitted parameter)";
  } catch (const Error& e) {
    p.message = std::string("population balance with measured kernels failed: ") + e.what();
  }
  return p;
}

}  // namespace afloc::analysis
