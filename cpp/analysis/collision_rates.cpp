#include "analysis/collision_rates.hpp"

#include <sstream>

#include "core/constants.hpp"

namespace afloc::analysis {

CollisionRates measure_collision_rates(const RunFolder& run) {
  CollisionRates r;
  const Table& ts = run.timeseries;
  if (!ts.has("time_s") || !ts.has("collisions_total") || !ts.has("encounters_total")) {
    r.message = "timeseries.csv has no collisions_total / encounters_total (a run written before encounters were counted)";
    return r;
  }
  const auto& t = ts.at("time_s");
  const auto& contacts = ts.at("collisions_total");
  const auto& encounters = ts.at("encounters_total");
  if (t.size() < 2) {
    r.message = "fewer than two time-series rows";
    return r;
  }
  r.primaries = run.scene_value_or("primary_count", 0);
  const Real volume_m3 = run.scene_value_or("domain_volume_m3", 0);
  const Real radius_m = run.scene_value_or("primary_radius_m", 0);
  const Real gamma = run.scene_value_or("mean_shear_rate_1_per_s", 0);
  if (!(r.primaries > 0) || !(volume_m3 > 0) || !(radius_m > 0)) {
    r.message = "scene.txt lacks primary_count, domain_volume_m3 or primary_radius_m";
    return r;
  }
  // the window: from the first row while the flocs are still mostly single primaries
  std::size_t last = t.size() - 1;
  std::string rule = "the whole run";
  if (ts.has("floc_count")) {
    const auto& flocs = ts.at("floc_count");
    std::size_t k = 0;
    while (k + 1 < t.size() && flocs[k + 1] >= Real(0.9) * r.primaries) ++k;
    if (k < last) rule = "the rows while the floc count is >= 90 % of the primaries";
    last = k;
  }
  if (last == 0) {
    r.message = "the floc count fell below 90 % of the primaries by the second row: no window for Eq 16";
    return r;
  }
  r.window_start_s = t[0];
  r.window_end_s = t[last];
  const Real span = t[last] - t[0];
  const Real c = contacts[last] - contacts[0], e = encounters[last] - encounters[0];
  r.contacts_per_primary_per_s = c / (r.primaries * span);
  r.encounters_per_primary_per_s = e / (r.primaries * span);
  r.contacts_per_encounter = e > 0 ? c / e : std::numeric_limits<Real>::quiet_NaN();
  const Real n = r.primaries / volume_m3;
  r.levich_per_primary_per_s = Real(16) / 3 * n * radius_m * radius_m * radius_m * gamma;
  if (ts.has("collision_successes")) {
    const Real s = ts.at("collision_successes").back();
    if (contacts.back() > 0) r.beta_per_contact = s / contacts.back();
    if (encounters.back() > 0) r.beta_per_encounter = s / encounters.back();
  }
  std::ostringstream msg;
  msg << "t = " << r.window_start_s << " to " << r.window_end_s << " s (" << rule << ")";
  r.message = msg.str();
  r.ok = true;
  return r;
}

}  // namespace afloc::analysis
