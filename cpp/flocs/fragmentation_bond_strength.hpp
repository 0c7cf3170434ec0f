#pragma once
// Fragmentation by internal bond forces (section 2.1c, Eq 14-15; physics notes item 7).
// After each DEM step, for each floc: the bond forces of bond_forces.hpp, split into the part
// along the bond's centre line (tension: straining) and the part across it (shearing), each
// against the bond strength (Table 2: 2.76e-7 N). The bond most over its strength breaks, at
// most one per floc per step; the floc splits into its connected parts, each keeping its rigid
// motion (linear and angular momentum conserved).
#include <algorithm>
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "dem/modules.hpp"
#include "flocs/floc_state.hpp"

namespace afloc::flocs {

struct FragmentationParameters {
  Real bond_strength_N = 2.76e-7;  ///< Table 2
  /// "tension": only a pulling normal force strains a bond (compression is taken by the
  /// primaries' contact); "magnitude": |normal force| either way (docs/flocs.md).
  std::string normal_mode = "tension";
};

/// Ratio of one bond's load to the strength, and which mode decides it.
struct BondRatio {
  Real ratio = 0;         ///< max(normal part, shear part) / strength
  bool shearing = false;  ///< true if the shear part decides
};

/// The ratio of a bond load to the strength under the normal mode (tension_only: compression
/// does not count).
inline BondRatio bond_ratio(const BondLoad& l, Real strength_N, bool tension_only) {
  const Real normal = tension_only ? std::max(l.tension_N, Real(0)) : std::abs(l.tension_N);
  BondRatio r;
  r.shearing = l.shear_N > normal;
  r.ratio = (r.shearing ? l.shear_N : normal) / strength_N;
  return r;
}

class FragmentationBondStrength final : public dem::FragmentationModel {
 public:
  /// The shared floc state (bonds, statistics) travels with this module's checkpoint.
  [[nodiscard]] std::string checkpoint_state() const override { return state_->checkpoint_state(); }
  void restore_state(const std::string& bytes) override { state_->restore_state(bytes); }
  /// Throws InputError for a strength <= 0 or an unknown normal mode.
  FragmentationBondStrength(const FragmentationParameters& q, std::shared_ptr<FlocState> state);
  [[nodiscard]] std::string name() const override { return "bond_strength"; }
  void check(dem::DemSystem& dem, Real dt_s) override;
  void check_bodies(dem::DemSystem& dem, Real dt_s, std::span<const Index> bodies) override;

  /// Largest load ratio found at the last check (over all flocs), for diagnostics.
  [[nodiscard]] Real last_max_ratio() const { return last_max_ratio_; }

 private:
  template <class BodyAt>
  void judge_and_break(dem::DemSystem& dem, Index n, BodyAt body_at);
  struct Break {
    Index i, j;
    bool shearing;
  };
  Real strength_N_;
  bool tension_only_;
  std::shared_ptr<FlocState> state_;
  std::vector<Break> breaks_;
  Real last_max_ratio_ = 0;
};

}  // namespace afloc::flocs
