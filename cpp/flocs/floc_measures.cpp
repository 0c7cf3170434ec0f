#include "flocs/floc_measures.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <ostream>

#include "core/error.hpp"

namespace afloc::flocs {

using dem::Index;

namespace {

// Shortest decimal form that reads back to the same double.
std::string number(Real v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

const Registry<FlocRadius>& floc_radius_registry() {
  static const Registry<FlocRadius> r("floc radius",
                                      {{"gyration", FlocRadius::gyration}, {"equivalent_area", FlocRadius::equivalent_area}});
  return r;
}

FlocRadius parse_floc_radius(const std::string& name) { return floc_radius_registry().at(name); }

std::string floc_radius_name(FlocRadius r) { return floc_radius_registry().name_of(r); }

FlocMeasures measure_flocs(const dem::DemSystem& dem, FlocRadius definition) {
  const dem::BodyStore& B = dem.bodies();
  const dem::PrimaryStore& P = dem.primaries();
  FlocMeasures m;
  m.radius_definition = definition;
  m.floc_count = B.size();
  m.primary_count = P.size();
  m.flocs.reserve(static_cast<std::size_t>(B.size()));
  // R_p: the mean primary radius, summed as deviations from the smallest so that equal
  // primaries give their radius exactly (a singlet then has R_F / R_p = 1, not 1 - 7e-14).
  // Sums in id order and flocs in label order: what is measured does not depend on the
  // stores' order (a re-sort, DemSystem::reorder), to the last bit.
  if (P.size() > 0) {
    const Real r_min = *std::min_element(P.radius_m.begin(), P.radius_m.end());
    Real deviation_sum = 0;
    for (const Index i : dem::index_by_id(P)) deviation_sum += P.radius_m[i] - r_min;
    m.primary_radius_m = r_min + deviation_sum / P.size();
  }
  const std::vector<Index> label = dem::body_labels(P, B);
  std::vector<Index> by_label(static_cast<std::size_t>(B.size()));
  std::iota(by_label.begin(), by_label.end(), Index(0));
  std::sort(by_label.begin(), by_label.end(), [&](Index a, Index c) {
    return label[static_cast<std::size_t>(a)] < label[static_cast<std::size_t>(c)];
  });
  Real sum_r = 0;
  for (const Index b : by_label) {
    FlocSize f;
    f.floc_id = label[static_cast<std::size_t>(b)];
    f.primaries = B.count[b];
    Real mr2 = 0, r2 = 0;
    // The world offsets rx, ry are from the centre of gravity (Eq 8) and free of the periodic
    // wrap; a singlet has zero offset.
    for (Index i = B.first[b]; i != dem::kNone; i = P.next[i]) {
      const Real rr = P.radius_m[i] * P.radius_m[i];
      mr2 += P.mass_kg[i] * (P.rx_m[i] * P.rx_m[i] + P.ry_m[i] * P.ry_m[i] + rr);
      r2 += rr;
    }
    f.gyration_radius_m = std::sqrt(mr2 / B.mass_kg[b]);
    f.equivalent_area_radius_m = std::sqrt(r2);
    m.flocs.push_back(f);
    sum_r += m.radius_m(f);
  }
  if (m.floc_count > 0) {
    m.mean_primaries_per_floc = static_cast<Real>(m.primary_count) / m.floc_count;  // Eq 22
    m.mean_floc_radius_over_Rp = sum_r / m.floc_count / m.primary_radius_m;          // Eq 21
  }
  return m;
}

void write_psd_csv(std::ostream& out, Real time_s, const FlocMeasures& m) {
  out << "# time_s = " << number(time_s) << '\n';
  out << "floc_id,primaries,radius_m,radius_over_Rp,gyration_radius_m,equivalent_area_radius_m\n";
  for (const FlocSize& f : m.flocs) {
    const Real r = m.radius_m(f);
    out << f.floc_id << ',' << f.primaries << ',' << number(r) << ','
        << number(r / m.primary_radius_m) << ',' << number(f.gyration_radius_m) << ','
        << number(f.equivalent_area_radius_m) << '\n';
  }
}

void write_psd_file(const std::string& path, Real time_s, const FlocMeasures& m) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw InputError("cannot open PSD file '" + path + "' for writing");
  write_psd_csv(out, time_s, m);
  out.flush();
  if (!out) throw InputError("cannot write PSD file '" + path + "'");
}

}  // namespace afloc::flocs
