#pragma once
// Contacts, encounters and Levich's collision rate (docs/analysis.md "Contacts, encounters and
// Levich"). The DEM counts every new primary-primary contact between different bodies
// (timeseries.csv collisions_total) and, of them, the first contact of an encounter
// (encounters_total: a pair that has not separated beyond the encounter gap since its last
// contact re-touches within one encounter; docs/model.md "Contacts and encounters"). Both are
// compared with the pair collision rate of Eq 16 in the same convention,
//   pair collisions per primary per second = N_C / (2 n) = (16/3) n R_p^3 gamma,
// (Levich's N_C counts each collision twice: docs/reference_models.md), n = N_p / V, and give a
// measured collision efficiency each: successes / contacts and successes / encounters.
#include <limits>
#include <string>

#include "analysis/run_folder.hpp"
#include "core/real.hpp"

namespace afloc::analysis {

struct CollisionRates {
  bool ok = false;
  std::string message;             ///< the window and its rule, or why nothing was measured
  Real window_start_s = 0, window_end_s = 0;  ///< the rows the rates are taken over
  Real primaries = 0;              ///< N_p (scene.txt primary_count)
  /// every new contact: pair contacts per primary per second (collisions_per_s / N_p)
  Real contacts_per_primary_per_s = std::numeric_limits<Real>::quiet_NaN();
  /// first contacts of encounters, per primary per second (encounters_per_s / N_p)
  Real encounters_per_primary_per_s = std::numeric_limits<Real>::quiet_NaN();
  /// (16/3) n R_p^3 gamma with the scene's mean shear rate: Eq 16's N_C / (2 n)
  Real levich_per_primary_per_s = std::numeric_limits<Real>::quiet_NaN();
  /// contacts / encounters over the window (re-touches per encounter plus one)
  Real contacts_per_encounter = std::numeric_limits<Real>::quiet_NaN();
  /// the run's collision_successes over every new contact and over encounters (whole run)
  Real beta_per_contact = std::numeric_limits<Real>::quiet_NaN();
  Real beta_per_encounter = std::numeric_limits<Real>::quiet_NaN();
};

/// Rates over the rows from the start while the floc count stays >= 90 % of the primaries
/// (Eq 16 counts collisions of primaries: once flocs form it overstates the partners), or over
/// the whole run without a floc_count column. Not ok (with a message) for a run written before
/// encounters were counted (no encounters_total column) or with fewer than two rows.
CollisionRates measure_collision_rates(const RunFolder& run);

}  // namespace afloc::analysis
