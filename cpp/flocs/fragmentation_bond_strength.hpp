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

#include "core/registry.hpp"
#include "dem/modules.hpp"
#include "flocs/floc_state.hpp"

namespace afloc::flocs {

/// The struct's initialisers are the case schema's defaults (app/case_definition.cpp; a test
/// in tests/app checks that they agree): for tests and benchmarks that build modules directly.
struct FragmentationParameters {
  /// The breakage criterion, a fragmentation_registry() name ("bond_strength", "none").
  std::string criterion = "bond_strength";
  Real bond_strength_N = 2.76e-7;  ///< Table 2
  /// A normal_mode_registry() name. "tension": only a pulling normal force strains a bond
  /// (compression is taken by the primaries' contact); "magnitude": |normal force| either way
  /// (docs/flocs.md).
  std::string normal_mode = "tension";
};

/// Which normal force strains a bond.
enum class NormalMode {
  tension,    ///< its tension only
  magnitude,  ///< its magnitude, pulling or pushing
};
/// &fragmentation normal_mode: "tension", "magnitude".
const Registry<NormalMode>& normal_mode_registry();

/// The breaking rule (bond_forces.hpp bond_load_ratio) for one bond load and a strength.
inline BondRatio bond_ratio(const BondLoad& l, Real strength_N, bool tension_only) {
  return bond_load_ratio(l.tension_N, l.shear_N, 1 / strength_N, tension_only);
}

/// A breakage criterion: the module built from the parameters around the shared floc state,
/// null for "none". Throws InputError for a bad parameter.
using FragmentationFactory = std::unique_ptr<dem::FragmentationModel> (*)(const FragmentationParameters&,
                                                                          std::shared_ptr<FlocState>);
/// &fragmentation criterion: "bond_strength" (FragmentationBondStrength), "none".
const Registry<FragmentationFactory>& fragmentation_registry();

class FragmentationBondStrength final : public dem::FragmentationModel {
 public:
  /// The shared floc state (bonds, statistics) travels with this module's checkpoint.
  [[nodiscard]] std::string checkpoint_state() const override { return state_->checkpoint_state(); }
  void restore_state(const std::string& bytes) override { state_->restore_state(bytes); }
  void renumber(const dem::Renumbering& r) override { state_->renumber(r); }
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
