#include "analysis/ensemble_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "analysis/fractal_dimension.hpp"
#include "analysis/psd.hpp"
#include "analysis/special_functions.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "io/number_format.hpp"

namespace afloc::analysis {

namespace {

constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();

// t_{0.975, dof}, computed once per dof (an ensemble has a handful of member counts).
Real t_975(std::size_t dof) {
  static std::map<std::size_t, Real> cache;
  auto it = cache.find(dof);
  if (it != cache.end()) return it->second;
  const Real t = student_t_quantile(0.975, static_cast<Real>(dof));
  cache.emplace(dof, t);
  return t;
}

Real last_or_nan(const Table& t, const std::string& column) {
  if (!t.has(column) || t.at(column).empty()) return kNaN;
  return t.at(column).back();
}

}  // namespace

SampleStatistics sample_statistics(const std::vector<Real>& values) {
  SampleStatistics s;
  Real sum = 0;
  for (Real v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++s.count;
    }
  if (s.count == 0) {
    s.mean = s.standard_error = s.lower_95 = s.upper_95 = kNaN;
    return s;
  }
  const Real n = static_cast<Real>(s.count);
  s.mean = sum / n;
  if (s.count < 2) {
    s.standard_error = s.lower_95 = s.upper_95 = kNaN;
    return s;
  }
  Real ss = 0;  // two passes: the deviations are small next to the mean for most columns
  for (Real v : values)
    if (std::isfinite(v)) ss += (v - s.mean) * (v - s.mean);
  s.standard_error = std::sqrt(ss / (n - 1) / n);
  const Real half = t_975(s.count - 1) * s.standard_error;
  s.lower_95 = s.mean - half;
  s.upper_95 = s.mean + half;
  return s;
}

bool is_aggregated_column(const std::string& name) { return name != "time_s" && name != "wall_time_s"; }

TimeSeriesAggregate aggregate_timeseries(const std::vector<const RunFolder*>& members) {
  TimeSeriesAggregate a;
  if (members.empty()) return a;
  const Table& first = members.front()->timeseries;
  a.time_s = first.at("time_s");
  for (const auto& name : first.names)
    if (is_aggregated_column(name)) a.columns.push_back(name);
  for (const RunFolder* m : members) {
    const auto& t = m->timeseries.at("time_s");
    if (t.size() != a.time_s.size())
      throw InputError(m->path + "/timeseries.csv: " + std::to_string(t.size()) + " rows, but " +
                       members.front()->path + " has " + std::to_string(a.time_s.size()) +
                       ": the members of a group must share their time rows (same end time and intervals)");
    for (std::size_t r = 0; r < t.size(); ++r)
      if (t[r] != a.time_s[r])
        throw InputError(m->path + "/timeseries.csv: row " + std::to_string(r + 1) + " is at t = " +
                         io::format_real(t[r]) + " s, but at t = " + io::format_real(a.time_s[r]) + " s in " +
                         members.front()->path);
  }
  a.members = members.size();
  std::vector<Real> values(members.size());
  for (const auto& c : a.columns) {
    std::vector<SampleStatistics> column(a.time_s.size());
    for (std::size_t r = 0; r < a.time_s.size(); ++r) {
      for (std::size_t k = 0; k < members.size(); ++k) values[k] = members[k]->timeseries.at(c)[r];
      column[r] = sample_statistics(values);
    }
    a.statistics.push_back(std::move(column));
  }
  return a;
}

void write_timeseries_aggregate(const std::string& path, const TimeSeriesAggregate& a) {
  std::vector<std::string> names{"time_s", "members"};
  for (const auto& c : a.columns)
    for (const char* suffix : {"_mean", "_se", "_lo95", "_hi95"}) names.push_back(c + suffix);
  io::CsvWriter w(path, names);
  std::vector<Real> row(names.size());
  for (std::size_t r = 0; r < a.time_s.size(); ++r) {
    row[0] = a.time_s[r];
    row[1] = static_cast<Real>(a.members);
    for (std::size_t c = 0; c < a.columns.size(); ++c) {
      const SampleStatistics& s = a.statistics[c][r];
      row[2 + 4 * c] = s.mean;
      row[3 + 4 * c] = s.standard_error;
      row[4 + 4 * c] = s.lower_95;
      row[5 + 4 * c] = s.upper_95;
    }
    w.row(row);
  }
  w.flush();
}

MeasureAggregate aggregate_measures(const std::vector<const RunFolder*>& members) {
  MeasureAggregate a;
  a.names = {"final_mean_floc_radius_over_Rp", "final_mean_primaries_per_floc", "final_floc_count",
             "final_collision_efficiency", "fractal_dimension", "last_psd_mean_radius_over_Rp",
             "last_psd_mean_primaries_per_floc"};
  std::vector<std::vector<Real>> per(a.names.size());
  for (const RunFolder* m : members) {
    const Table& t = m->timeseries;
    per[0].push_back(last_or_nan(t, "mean_floc_radius_over_Rp"));
    per[1].push_back(last_or_nan(t, "mean_primaries_per_floc"));
    per[2].push_back(last_or_nan(t, "floc_count"));
    per[3].push_back(last_or_nan(t, "collision_efficiency"));
    Real df = kNaN;
    if (t.has("mean_floc_radius_over_Rp") && t.has("mean_primaries_per_floc")) {
      const FractalFit f = fit_fractal_dimension_over_time(t.at("time_s"), t.at("mean_floc_radius_over_Rp"),
                                                           t.at("mean_primaries_per_floc"), 0,
                                                           std::numeric_limits<Real>::infinity());
      if (f.ok) df = f.fractal_dimension;
    }
    per[4].push_back(df);
    if (m->psd.empty()) {
      per[5].push_back(kNaN);
      per[6].push_back(kNaN);
    } else {
      const SnapshotMeasures s = measure_snapshot(m->psd.back());
      per[5].push_back(s.floc_count > 0 ? s.mean_radius_over_Rp : kNaN);
      per[6].push_back(s.floc_count > 0 ? s.mean_primaries_per_floc : kNaN);
    }
  }
  for (const auto& v : per) a.statistics.push_back(sample_statistics(v));
  return a;
}

void write_measure_aggregate(const std::string& path, const MeasureAggregate& a) {
  std::string text = "measure,members,mean,se,lo95,hi95\n";
  for (std::size_t i = 0; i < a.names.size(); ++i) {
    const SampleStatistics& s = a.statistics[i];
    text += a.names[i] + "," + std::to_string(s.count) + "," + io::format_real(s.mean) + "," +
            io::format_real(s.standard_error) + "," + io::format_real(s.lower_95) + "," +
            io::format_real(s.upper_95) + "\n";
  }
  io::write_file_atomic(path, text);
}

std::size_t write_psd_aggregate(const std::string& path, const std::vector<const RunFolder*>& members, int bins) {
  if (members.empty() || members.front()->psd.empty()) return 0;
  const auto& ref = members.front()->psd;
  Real hi = 1;
  for (const RunFolder* m : members) {
    if (m->psd.size() != ref.size())
      throw InputError(m->path + "/psd: " + std::to_string(m->psd.size()) + " snapshots, but " +
                       members.front()->path + " has " + std::to_string(ref.size()));
    for (std::size_t s = 0; s < ref.size(); ++s) {
      if (m->psd[s].time_s != ref[s].time_s)
        throw InputError(m->path + "/psd: snapshot " + std::to_string(s) + " is at t = " +
                         io::format_real(m->psd[s].time_s) + " s, not " + io::format_real(ref[s].time_s) + " s");
      for (const auto& f : m->psd[s].flocs) hi = std::max(hi, f.radius_over_Rp);
    }
  }
  hi *= 1.05;
  io::CsvWriter w(path, {"snapshot", "time_s", "bin_lo_over_Rp", "bin_hi_over_Rp", "members",
                         "frequency_percent_mean", "frequency_percent_se", "frequency_percent_lo95",
                         "frequency_percent_hi95", "pooled_count", "pooled_frequency_percent"});
  // One block of rows: per member histogram frequencies over the selected snapshots, and the pool.
  auto block = [&](Real snapshot, Real time_s, const std::vector<std::size_t>& snaps) {
    std::vector<std::vector<Real>> freq(static_cast<std::size_t>(bins));
    std::vector<Real> pool;
    for (const RunFolder* m : members) {
      std::vector<Real> sample;
      for (std::size_t s : snaps)
        for (const auto& f : m->psd[s].flocs) sample.push_back(f.radius_over_Rp);
      pool.insert(pool.end(), sample.begin(), sample.end());
      const Histogram h = make_histogram(sample, bins, 0.0, hi);
      for (int b = 0; b < bins; ++b)
        freq[static_cast<std::size_t>(b)].push_back(sample.empty() ? kNaN : h.frequency_percent[static_cast<std::size_t>(b)]);
    }
    const Histogram hp = make_histogram(pool, bins, 0.0, hi);
    for (int b = 0; b < bins; ++b) {
      const auto ub = static_cast<std::size_t>(b);
      const SampleStatistics st = sample_statistics(freq[ub]);
      const Real row[] = {snapshot, time_s, hp.edges[ub], hp.edges[ub + 1], static_cast<Real>(st.count),
                          st.mean, st.standard_error, st.lower_95, st.upper_95,
                          static_cast<Real>(hp.counts[ub]), pool.empty() ? kNaN : hp.frequency_percent[ub]};
      w.row(row);
    }
  };
  for (std::size_t s = 0; s < ref.size(); ++s) block(static_cast<Real>(s), ref[s].time_s, {s});
  const Real t_cut = ref.front().time_s + 0.8 * (ref.back().time_s - ref.front().time_s);
  std::vector<std::size_t> steady;
  for (std::size_t s = 0; s < ref.size(); ++s)
    if (ref[s].time_s >= t_cut) steady.push_back(s);
  block(-1, ref.back().time_s, steady);
  w.flush();
  return ref.size();
}

}  // namespace afloc::analysis
